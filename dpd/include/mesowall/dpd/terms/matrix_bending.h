#pragma once
/// @file matrix_bending.h
/// @brief Stabilising dihedral (hinge) bending of the matrix surface (not in the paper; enabled
/// only by the case entry `matrix bending stiffness`, docs/dpd-engine.md "Matrix bending").

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// Hinge energy over the interior matrix edges (edges shared by two matrix triangles):
/// \f[ U = \sum_e \kappa_e \big[1 - \cos(\varphi_e - \varphi_{0e})\big], \qquad
///     \kappa_e = \frac{D\, |e_0|^2}{A_{0,1} + A_{0,2}} \f]
/// with \f$\varphi_e\f$ the signed dihedral angle of the two triangles of edge e (between their
/// normals), \f$\varphi_{0e}\f$ its reference value (so the reference state is stress-free),
/// \f$|e_0|\f$ the reference edge length, \f$A_{0,1}, A_{0,2}\f$ the reference areas of the two
/// triangles, and D the bending stiffness (mN mm). For small angle changes
/// \f$U_e \approx \kappa_e/2\,(\varphi_e-\varphi_{0e})^2\f$: the discrete-shell hinge energy
/// (Grinspun et al. 2003). With this weight D is the plate's bending stiffness in cylindrical
/// bending: a flat equilateral lattice bent onto a cylinder of radius R stores \f$D/(2R^2)\f$
/// per area (any orientation of the cylinder axis, measured within 1 % at a/R = 1/40; tested),
/// the plate's value (for the incompressible plate \f$D = \mu h^3/3\f$).
/// For an edge (i, j) with opposite vertices k (first triangle) and l (second):
/// \f$ n_1 = e \times (x_k - x_i)\f$, \f$ n_2 = (x_l - x_i) \times e\f$, \f$e = x_j - x_i\f$,
/// \f$\cos\varphi = n_1\cdot n_2 / (|n_1||n_2|)\f$,
/// \f$\sin\varphi = (n_1 \times n_2)\cdot e / (|n_1||n_2||e|)\f$.
/// Energy, forces and the analytic Hessian are evaluated from these closed forms by exact
/// forward-mode differentiation (first and second order) of the 12 hinge coordinates.
class MatrixBending : public ForceTerm {
 public:
  /// Finds the interior edges of mesh.topology.triangles and precomputes kappa_e and phi0 from
  /// mesh.X0. Throws if D < 0 or a reference triangle is degenerate.
  MatrixBending(const WallMesh& mesh, double bending_stiffness);

  std::string name() const override { return "matrix_bending"; }
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  std::optional<std::string> check(const Positions& x) const override;

  /// Hinges (i, j, k, l): edge (i, j), k opposite in the first triangle, l in the second.
  const std::vector<std::array<int, 4>>& hinges() const { return hinges_; }
  /// kappa_e (mN mm) per hinge.
  const std::vector<double>& hinge_stiffness() const { return kappa_; }
  /// Reference dihedral angle per hinge (rad).
  const std::vector<double>& rest_angle() const { return phi0_; }
  /// Signed dihedral angle of hinge h at x (rad).
  double dihedral_angle(const Positions& x, std::size_t h) const;

 private:
  std::vector<std::array<int, 4>> hinges_;
  std::vector<double> kappa_;
  std::vector<double> phi0_, cos0_, sin0_;
};

} // namespace mesowall::dpd
