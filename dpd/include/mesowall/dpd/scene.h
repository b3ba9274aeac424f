#pragma once
/// @file scene.h
/// @brief A DPD scene: particles, reference mesh and exactly the force terms its case enables.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

#include <memory>
#include <vector>

namespace mesowall::dpd {

/// Particles + reference mesh + the list of active terms. build_scene() is the only place where
/// terms are chosen; solvers see a scene only through update_state() and compute_forces().
class Scene {
 public:
  Particles particles;
  WallMesh mesh;
  std::vector<std::unique_ptr<ForceTerm>> terms;

  /// Recomputes the thickness field (eqs. 2.4-2.5) from the current positions and refreshes every
  /// term's frozen coefficients.
  void update_state();

  /// particles.f = sum of the terms' forces at particles.x; returns the total energy.
  double compute_forces();

  /// Total energy of all terms at x (coefficients as frozen by the last update_state()).
  double energy(const Positions& x) const;

  /// Largest stiffness bound over all terms at x (mN/mm).
  double stiffness_bound(const Positions& x) const;
};

/// Builds the scene of a case: mesh, particles, and the terms the config enables.
Scene build_scene(const SceneConfig& config);

} // namespace mesowall::dpd
