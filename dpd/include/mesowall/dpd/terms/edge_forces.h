#pragma once
/// @file edge_forces.h
/// @brief Dead loads on particle groups (sheet edges, tube end rings), conventions §3 "Loads".

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <string>
#include <vector>

namespace mesowall::dpd {

/// Groups of particles, each with a total force vector F_g shared equally by its n_g particles:
/// \f[ f_i = \sum_{g \ni i} F_g / n_g, \qquad U = -\sum_g \sum_{i\in g} \frac{F_g}{n_g}\cdot x_i.
/// \f]
/// A particle in two groups (a sheet corner) receives both shares. Dead (constant) loads:
/// zero Hessian, zero stiffness.
class EdgeForces : public ForceTerm {
 public:
  /// Groups given as particle index lists; all total forces start at zero.
  explicit EdgeForces(std::vector<std::vector<int>> groups);
  /// Groups taken by name from mesh.topology.groups (throws if a name is missing).
  EdgeForces(const WallMesh& mesh, const std::vector<std::string>& group_names);

  std::string name() const override { return "edge_forces"; }
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions&) const override { return 0.0; }
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions&, Triplets&) const override {}
  bool is_internal() const override { return false; }

  /// Sets the total force (mN) of group i.
  void set_total_force(std::size_t group_index, const Eigen::Vector3d& total_force);
  /// Total force of group i.
  const Eigen::Vector3d& total_force(std::size_t group_index) const { return total_[group_index]; }
  /// Number of groups.
  std::size_t n_groups() const { return groups_.size(); }
  /// Particle indices of group i.
  const std::vector<int>& group(std::size_t group_index) const { return groups_[group_index]; }

 private:
  std::vector<std::vector<int>> groups_;
  std::vector<Eigen::Vector3d> total_;
  std::vector<Eigen::Vector3d> share_;
};

} // namespace mesowall::dpd
