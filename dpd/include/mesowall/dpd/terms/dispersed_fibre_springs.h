#pragma once
/// @file dispersed_fibre_springs.h
/// @brief Collagen fibre springs with the GOH dispersion kappa (conventions §2): the fibre
/// invariant of each bond mixes its own stretch with the first invariant of the matrix it is bound
/// to.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/scene_config.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// The GOH fibre energy of every fibre bond, with dispersion kappa:
/// \f[ U_b = V_0 \frac{k_1}{2k_2}\big[e^{k_2 E_b^2} - 1\big] \ (E_b > 0), \qquad
///     E_b = \kappa\,(\bar I_{1,b} - 3) + (1 - 3\kappa)(\lambda_b^2 - 1), \f]
/// \f$ \lambda_b = l/l_0 \f$ the bond stretch and \f$ \bar I_{1,b} \f$ the mean of the first
/// invariants of the matrix triangles its two particles are bound to (topology.bindings), each
/// \f[ I_{1,t} = \sum_{k} c_k\,|x_{k+1} - x_{k+2}|^2 + (A_{0t}/A_t)^2, \qquad
///     c_k = \frac{\cot\theta_k}{2A_{0t}} \f]
/// (theta_k the reference angle at vertex k: the sum is \f$ \lambda_1^2 + \lambda_2^2 \f$ of the
/// triangle's in-plane deformation exactly, as in NeoHookeanMatrix, and A0/A is the
/// incompressible thickness stretch). In every homogeneous state the bond sees the continuum's
/// \f$ E_i \f$ (GOH membrane with the same kappa), and kappa = 0 is FibreSprings exactly; the
/// tension switch is on E_b as in the continuum. V0 = d_f0 l0 h0 as in FibreSprings, and
/// the same exponent guard (FibreSprings::exponent_cap, Taylor continuation beyond it).
///
/// One element per bond: its two fibre particles and the (distinct) vertices of its two
/// triangles, at most 8 particles; forces, Hessian (dense per element, exact) and virial come from
/// the element's E, its gradient and its Hessian.
class DispersedFibreSprings : public ForceTerm {
 public:
  /// One law per fibre family (laws.size() == topology.fibre_families.size()), kappa in
  /// [0, 1/3]. Throws if a fibre particle of a bond has no binding.
  DispersedFibreSprings(const WallMesh& mesh, std::vector<FibreLaw> laws, double kappa);

  std::string name() const override { return "fibre_springs"; }
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  bool has_virial() const override { return true; }
  /// Sum over engaged bonds of w_b sum_k (x_k - c_b) (x) f_k^b, w_b the mean weight of the bond's
  /// two fibre particles (the bond is a site of the fibre lattice, whatever matrix vertices its
  /// invariant reads).
  void add_virial(const Positions& x, const Eigen::VectorXd& weight,
                  Eigen::Matrix3d& virial) const override;
  bool has_element_virials() const override { return true; }
  void for_each_element_virial(const Positions& x, const ElementVirialSink& sink) const override;
  std::optional<std::string> check(const Positions& x) const override;

  /// Number of bonds, the particle pair and family of bond b, its tension dU/dl (mN) at x.
  std::size_t n_bonds() const { return bonds_.size(); }
  std::array<int, 2> bond(std::size_t b) const { return {bonds_[b].p[0], bonds_[b].p[1]}; }
  int family(std::size_t b) const { return bonds_[b].family; }
  double tension(const Positions& x, std::size_t b) const;
  /// E_b at x (the fibre invariant of bond b).
  double invariant(const Positions& x, std::size_t b) const;

 private:
  static constexpr int max_particles = 8;
  struct Element {
    int n = 0;            ///< distinct particles of the element
    int p[max_particles]; ///< particles; p[0], p[1] the fibre ends
    int tri[2][3];        ///< local indices of the two triangles' vertices
    double c[2][3];       ///< c_k of each triangle (edge opposite vertex k)
    double a0[2];         ///< reference areas
    double inv_l0_sq, v0k1, k2;
    int family;
  };
  /// E_b and its gradient (3 n) at x; the Hessian (3n x 3n) of E_b too if h is not null.
  double invariant_and_derivatives(const Element& b, const Positions& x, Eigen::VectorXd& g,
                                   Eigen::MatrixXd* h) const;
  /// psi(E) and its first two derivatives (0 for E <= 0).
  static void law(const Element& b, double e, double& psi, double& d1, double& d2);

  std::vector<Element> bonds_;
  double kappa_;
};

} // namespace mesowall::dpd
