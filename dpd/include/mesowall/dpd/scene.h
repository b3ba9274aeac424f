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
///
/// Threads: forces(), compute_forces(), energy() and hessian() run on up to dpd::threads()
/// threads (threads.h) once the mesh has at least two blocks of matrix particles
/// (BlockPartition, partition.h). The particles are split into a fixed partition, independent of
/// the thread count; every term that supports it (ForceTerm::partition) runs its elements in
/// groups: one parallel pass over the blocks' interiors (each task writes only its block), one
/// over the even seams (blocks s, s+1), one over the odd seams, then the rest serially; the terms
/// that are not grouped run whole, in term order, into a buffer of their own as one more task of
/// the first pass, added at the end. Every particle's sum therefore has one fixed order: the
/// results are bitwise the same for any thread count, and equal to the serial sums of the terms
/// to round-off. With one block the terms run as one serial loop each, as before.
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

  /// f = sum of the terms' forces at x (set, not added).
  void forces(const Positions& x, Positions& f) const;

  /// Every term's tangent at x as triplets into out (cleared first): its full tangent where it
  /// has one and full_load_tangents is set, else its Hessian, in term order (a grouped term's
  /// groups in group order). Returns false if a full (non-symmetric) tangent was taken.
  bool hessian(const Positions& x, bool full_load_tangents, Triplets& out) const;

  /// Matrix particles per block of the partition (<= 0: default_block_size); the partition is
  /// rebuilt on the next evaluation. Results depend on it (to round-off), not on the threads.
  void set_block_size(int block_size);
  /// The partition of the parallel passes (built on first use from mesh).
  const BlockPartition& partition() const;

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

 private:
  /// One unit of parallel work: group `group` of term `term`, or the whole term (group -1).
  struct Job {
    std::size_t term;
    long group;
  };
  /// Builds the partition and groups the terms' elements if the terms changed since the last
  /// build; true if the threaded passes apply (two blocks or more).
  bool grouped() const;
  /// Jobs of the energy (every term) or the Hessian (terms with one), in term and group order.
  std::vector<Job> jobs(bool hessian_only, bool full_load_tangents) const;
  double sum_by_term(const std::vector<Job>& jobs, const std::vector<double>& e) const;
  double threaded_forces(const Positions& x, Positions& f, bool with_energy) const;

  int block_size_ = 0;
  mutable BlockPartition blocks_;
  /// The terms the partition was built for and whether each one is grouped.
  mutable std::vector<const ForceTerm*> partitioned_terms_;
  mutable std::vector<char> term_grouped_;
  mutable std::vector<Triplets> job_triplets_;
  mutable Positions ungrouped_forces_;
};

/// Builds the scene of a case: mesh, particles, and the terms the config enables.
Scene build_scene(const SceneConfig& config);
/// The same on a given mesh (e.g. a modified reference geometry of config's kind): the config's
/// terms on it.
Scene build_scene(const SceneConfig& config, WallMesh mesh);

} // namespace mesowall::dpd
