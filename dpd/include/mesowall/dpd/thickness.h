#pragma once
/// @file thickness.h
/// @brief Local wall thickness from incompressibility (paper §2.1.1, eqs. 2.4-2.5; conventions §3).
///
/// Triangle: \f$ h_t = h_{t,0} A_{t,0} / A_t \f$. Matrix particle: mean of the h_t of its
/// triangles. Fibre particle f bound to triangle (1, 2, 3):
/// \f$ h_f = \sum_{i=1}^{3} h_i w_i,\quad w_i = \frac{D - d_i}{2D},\quad D = \sum_j d_j \f$
/// (2.4-2.5) with h_i the matrix-particle thicknesses of the triangle's vertices and d_i the
/// current distance from the fibre particle to vertex i.

#include <mesowall/dpd/particles.h>
#include <mesowall/dpd/wall_mesh.h>

#include <Eigen/Core>

#include <vector>

namespace mesowall::dpd {

/// Per-step thickness evaluation on flat arrays with precomputed incidence.
class ThicknessField {
 public:
  /// Stores the triangles, their reference areas (from mesh.X0) and thicknesses, the
  /// particle -> triangle incidence of matrix particles and the fibre bindings.
  explicit ThicknessField(const WallMesh& mesh);

  /// Current thickness of every particle and triangle at positions x (3 x n_particles).
  /// Particles in no triangle and not bound keep their reference h0.
  void compute(const Positions& x, Eigen::VectorXd& particle_thickness,
               Eigen::VectorXd& triangle_thickness) const;

  /// Current triangle areas at positions x.
  void triangle_areas(const Positions& x, Eigen::VectorXd& areas) const;

  /// Reference triangle areas A_t0.
  const Eigen::VectorXd& reference_areas() const { return area0_; }
  /// Reference triangle thicknesses h_t0.
  const Eigen::VectorXd& reference_thickness() const { return h0_t_; }

 private:
  Eigen::Index n_particles_ = 0;
  std::vector<int> tri_;           ///< 3 per triangle
  Eigen::VectorXd area0_;          ///< A_t0
  Eigen::VectorXd h0_t_;           ///< h_t0
  Eigen::VectorXd h0A0_;           ///< h_t0 A_t0
  Eigen::VectorXd h0_particle_;    ///< fallback for isolated particles
  std::vector<int> mean_particle_; ///< particles in at least one triangle
  std::vector<double> inv_count_;  ///< 1 / (number of their triangles)
  std::vector<int> inc_start_;     ///< CSR: mean_particle_[q] -> its triangles
  std::vector<int> inc_tri_;
  std::vector<int> fibre_particle_; ///< per binding
  std::vector<int> fibre_vertex_;   ///< 3 per binding
  std::vector<int> isolated_;       ///< particles neither in a triangle nor bound
  static constexpr std::size_t max_fibre_block = 128;
  /// Fibre particles evaluated per block (1 if a bound particle is also a triangle vertex, whose
  /// eq. 2.4 value a later binding may read).
  std::size_t fibre_block_ = max_fibre_block;
};

} // namespace mesowall::dpd
