#pragma once
/// @file scene.h
/// @brief A DPD scene: particles, reference mesh and exactly the force terms its case enables.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// Computes the current thickness field from positions: per particle (into the first vector,
/// eqs. 2.4-2.5) and per triangle (into the second, h_t = h_t0 A_t0 / A_t).
using ThicknessModel = std::function<void(const Positions& x, Eigen::VectorXd& particle_thickness,
                                          Eigen::VectorXd& triangle_thickness)>;

/// Particles + reference mesh + the list of active terms. build_scene() is the only place where
/// terms are chosen; solvers see a scene only through update_state() and compute_forces().
class Scene {
 public:
  Particles particles;
  WallMesh mesh;
  std::vector<std::unique_ptr<ForceTerm>> terms;

  /// Thickness field evaluator (set by build_scene from dpd::ThicknessField); empty: thickness
  /// stays as it is (e.g. a mock scene in tests).
  ThicknessModel thickness_model;
  /// Current triangle thickness (mm), filled by update_state() when thickness_model is set.
  Eigen::VectorXd triangle_thickness;
  /// Natural force unit of the scene (mN), mu0 H l0: floor of the load scale that the relative
  /// force residual is measured against (solvers/residual.h), so that an unloaded step is judged
  /// against the elastic force of a unit strain of one cell instead of zero.
  double force_unit = 1.0;
  /// False when a follower load without a work potential is active (luminal pressure on an open
  /// tube): the Newton line search then judges steps by the force residual only.
  bool conservative = true;
  /// The configuration the scene was built from (empty for hand-made scenes).
  SceneConfig config;

  /// Recomputes the thickness field (eqs. 2.4-2.5) from the current positions and refreshes every
  /// term's frozen coefficients (with thickness_model set: ForceTerm::update_coefficients_with the
  /// triangle thickness of this pass, so the triangle areas are computed once per refresh).
  void update_state();

  /// particles.f = sum of the terms' forces at particles.x; returns the total energy.
  double compute_forces();

  /// Total energy of all terms at x (coefficients as frozen by the last update_state()).
  double energy(const Positions& x) const;

  /// Largest stiffness bound over all terms at x (mN/mm).
  double stiffness_bound(const Positions& x) const;

  /// The name of the term with the largest stiffness bound at x ("" if there are no terms).
  std::string stiffest_term(const Positions& x) const;

  /// Sum of the forces of the external terms (is_internal() false) at x into f (set, not added).
  void external_forces(const Positions& x, Positions& f) const;

  /// The first term with this name, or nullptr.
  ForceTerm* find_term(const std::string& name) const;

  /// Term names in order, comma separated (for logs).
  std::string term_list() const;
};

/// Builds the scene of a case: mesh, particles, and the terms the config enables.
Scene build_scene(const SceneConfig& config);
/// The same on a given mesh (e.g. a modified reference geometry of config's kind): the config's
/// terms on it.
Scene build_scene(const SceneConfig& config, WallMesh mesh);

} // namespace mesowall::dpd
