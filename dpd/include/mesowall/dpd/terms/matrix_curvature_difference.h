#pragma once
/// @file matrix_curvature_difference.h
/// @brief Stabiliser of the matrix surface against wrinkling that leaves every homogeneous state
/// untouched: it penalises the difference of the dihedral angles of consecutive edges along each
/// lattice line (not in the paper; enabled only by the case entry `matrix curvature difference
/// stiffness`, docs/dpd-engine.md "Matrix curvature difference").

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <vector>

namespace mesowall::dpd {

/// Energy over pairs (a, b) of interior matrix edges that are translates of each other on the
/// lattice: the opposite sides of each rhombus formed by the two triangles of an interior edge
/// (every edge is paired with its neighbours along the two other lattice directions):
/// \f[ U = \sum_{(a,b)} \kappa_{ab} \big[1 - \cos(\varphi_a - \varphi_b)\big], \qquad
///     \kappa_{ab} = \frac{D}{2}\Big(\frac{|e_{0a}|^2}{A_{0,a}} + \frac{|e_{0b}|^2}{A_{0,b}}\Big) \f]
/// with \f$\varphi\f$ the signed dihedral angle of an edge's two triangles (orientation-
/// consistent), \f$A_{0,e}\f$ the reference area of edge e's two triangles and D a stiffness
/// (mN mm; \f$\kappa\f$ is the MatrixBending weight, so D has the same scale). For small
/// differences \f$U \approx \sum \kappa/2\, (\varphi_a - \varphi_b)^2\f$: a discrete penalty on
/// the gradient of the curvature.
///
/// Why: where fibre particles sit inside matrix triangles (alpha != 30 deg tubes) the matrix
/// alone is compressed and its nodes buckle out of the surface. A hinge bending energy stops
/// that but also resists the homogeneous change of curvature and stretch, biasing the result.
/// Here U and its force vanish in every state where translated edges have equal dihedral
/// angles: any homogeneous stretch of a flat lattice, and any uniform radial and axial stretch
/// and twist of a structured tube (a lattice translation is then a symmetry of the deformed
/// state), so it changes no homogeneous equilibrium. Conversely U = 0 forces equal angles for all
/// edges of each lattice direction, so a corrugation (e.g. rings of alternating radius) or a
/// node out of the surface costs energy. On an irregular mesh the pairs are not translates and
/// the term is not bias-free.
class MatrixCurvatureDifference : public ForceTerm {
 public:
  /// Finds the hinges of mesh.topology.triangles (consistently oriented: throws otherwise) and
  /// the rhombus pairs. Throws if D < 0 or not finite.
  MatrixCurvatureDifference(const WallMesh& mesh, double stiffness);

  std::string name() const override { return "matrix_curvature_difference"; }
  double energy(const Positions& x) const override;
  void add_forces(const Positions& x, Positions& f) const override;
  double stiffness_bound(const Positions& x) const override;
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& hessian) const override;
  std::optional<std::string> check(const Positions& x) const override;

  /// Hinges (i, j, k, l): edge (i, j), k opposite in the triangle holding i -> j, l in the other.
  const std::vector<std::array<int, 4>>& hinges() const { return hinges_; }
  /// Pairs of hinge indices (opposite sides of a rhombus).
  const std::vector<std::array<int, 2>>& pairs() const { return pairs_; }
  /// kappa_ab (mN mm) per pair.
  const std::vector<double>& pair_stiffness() const { return kappa_; }
  /// Signed dihedral angle of hinge h at x (rad).
  double dihedral_angle(const Positions& x, std::size_t h) const;

 private:
  std::vector<std::array<int, 4>> hinges_;
  std::vector<std::array<int, 2>> pairs_;
  std::vector<double> kappa_;
};

} // namespace mesowall::dpd
