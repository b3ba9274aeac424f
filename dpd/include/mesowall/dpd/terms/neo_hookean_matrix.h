#pragma once
/// @file neo_hookean_matrix.h
/// @brief The exact incompressible neo-Hookean matrix network (conventions §3 "neo_hookean").

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// Zero-rest-length cotangent springs on the matrix edges plus a per-triangle thickness term:
/// \f[ U = \sum_e \frac{k_e}{2} l_e^2 + \sum_t \frac{\mu_0 h_{0t} A_{0t}}{2}
///         \Big[\Big(\frac{A_{0t}}{A_t}\Big)^2 - 3\Big],\qquad
///     k_e = \sum_{t \ni e} \frac{\mu_0 h_{0t}}{2} \cot\theta_{e,t} \f]
/// (theta_{e,t} the reference angle of triangle t opposite edge e; one triangle on a boundary
/// edge). Since \f$ \frac12\sum_{e\in t}\cot\theta_e |F E_e|^2 = A_0 (\lambda_1^2 + \lambda_2^2)
/// \f$ for every linear map F of the triangle, the sum is exactly the incompressible neo-Hookean
/// membrane energy \f$ \sum_t A_{0t}\mu_0 h_{0t}/2\,(\lambda_1^2+\lambda_2^2+\lambda_3^2-3) \f$,
/// \f$ \lambda_3 = A_{0t}/A_t \f$ (the matrix counterpart of the paper's eqs. 2.6-2.8). The
/// constant -3 makes the reference energy zero. Springs are built from the triangles (not from
/// topology.matrix_edges); obtuse reference triangles give negative weights, which is still exact.
class NeoHookeanMatrix : public ForceTerm {
 public:
  /// Precomputes cotangent weights (with each triangle's own h0) and A0 from mesh.X0.
  NeoHookeanMatrix(const WallMesh& mesh, double mu0);

  std::string name() const override { return "neo_hookean_matrix"; }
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
  std::optional<std::string> check(const Positions& x) const override;
  /// Groups the springs and the triangles by the blocks of their particles.
  bool partition(const BlockPartition& p) override;
  double energy_group(const Positions& x, std::size_t g) const override;
  void add_forces_group(const Positions& x, Positions& f, std::size_t g) const override;
  void add_hessian_group(const Positions& x, Triplets& hessian, std::size_t g) const override;

  /// Spring (i, j) pairs and their stiffnesses k_e (mN/mm).
  const std::vector<std::array<int, 2>>& springs() const { return springs_; }
  const std::vector<double>& spring_stiffness() const { return k_; }

 private:
  double spring_energy(const Positions& x, std::size_t s0, std::size_t s1) const;
  double triangle_energy(const Positions& x, std::size_t t0, std::size_t t1) const;
  void spring_forces(const Positions& x, Positions& f, std::size_t s0, std::size_t s1) const;
  void triangle_forces(const Positions& x, Positions& f, std::size_t t0, std::size_t t1) const;
  void spring_hessian(Triplets& hessian, std::size_t s0, std::size_t s1) const;
  void triangle_hessian(const Positions& x, Triplets& hessian, std::size_t t0,
                        std::size_t t1) const;

  ElementGroups spring_groups_, triangle_groups_;
  std::vector<std::array<int, 2>> springs_;
  std::vector<double> k_; ///< per spring
  std::vector<std::array<int, 3>> tri_;
  std::vector<double> c_;               ///< per triangle mu0 h0 A0^3 / 2
  std::vector<double> e0_;              ///< per triangle 3 mu0 h0 A0 / 2 (energy offset)
  std::vector<double> a0_;              ///< per triangle reference area
  mutable std::vector<double> scratch_; ///< per-particle stiffness sums (stiffness_bound)
};

} // namespace mesowall::dpd
