#pragma once
/// @file fibre_matrix_binding.h
/// @brief Fibre-to-matrix binding springs, eqs. 2.2-2.3 (zero rest distance).

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// Each fibre particle j is tied to the point \f$ x_{j'} = \sum_i b_i x_i \f$ of its matrix
/// triangle (barycentric coordinates fixed in the reference state) by
/// \f[ U_{int} = \sum_j \frac{k_{mf}}{2} \Big| x_j - \sum_{i=1}^3 b_i x_i \Big|^2 \f]
/// (eq. 2.2 with d_{j0} = 0: the mesh places fibre particles on their triangle). The force
/// \f$ f_j = -k_{mf} d_j \f$, \f$ d_j = x_j - x_{j'} \f$, is eq. 2.3; the triangle vertices get
/// \f$ +k_{mf} b_i d_j \f$ (Newton's third law, zero total force and torque).
class FibreMatrixBinding : public ForceTerm {
 public:
  /// One spring per topology.bindings entry; k_mf in mN/mm.
  FibreMatrixBinding(const WallMesh& mesh, double k_mf);

  std::string name() const override { return "fibre_matrix_binding"; }
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  bool has_virial() const override { return true; }
  void add_virial(const Positions& x, const Eigen::VectorXd& weight,
                  Eigen::Matrix3d& virial) const override;
  bool has_element_virials() const override { return true; }
  void for_each_element_virial(const Positions& x, const ElementVirialSink& sink) const override;

  /// Groups the bindings by the blocks of their four particles.
  bool partition(const BlockPartition& p) override;
  double energy_group(const Positions& x, std::size_t g) const override;
  void add_forces_group(const Positions& x, Positions& f, std::size_t g) const override;
  void add_hessian_group(const Positions& x, Triplets& hessian, std::size_t g) const override;

  /// Largest binding distance |d_j| at x (mm), a slip diagnostic.
  double max_distance(const Positions& x) const;
  /// The binding stiffness k_mf (mN/mm).
  double stiffness() const { return k_; }
  /// Sets k_mf (> 0): a quasi-static run stiffens a binding that lets the fibres slide.
  void set_stiffness(double k_mf);

 private:
  double energy_range(const Positions& x, std::size_t b0, std::size_t b1) const;
  void forces_range(const Positions& x, Positions& f, std::size_t b0, std::size_t b1) const;
  void hessian_range(Triplets& hessian, std::size_t b0, std::size_t b1) const;

  ElementGroups groups_;
  /// Particles (fibre, v0, v1, v2) and weights (1, -b0, -b1, -b2): d = sum_k w_k x_k.
  std::vector<std::array<int, 4>> p_;
  std::vector<std::array<double, 4>> w_;
  double k_;
  double bound_ = 0.0;
};

} // namespace mesowall::dpd
