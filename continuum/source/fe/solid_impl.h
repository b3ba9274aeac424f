#pragma once
/// @file solid_impl.h
/// @brief The inside of the FE solid (solid.h), shared by its sources: solid.cc (set-up, Newton,
/// output) and solid_assembly.cc (the cell integrals and their assembly). Not installed.

#include "solid.h"

#include <Eigen/Dense>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/numerics/vector_tools.h>

#include <atomic>
#include <memory>
#include <vector>

namespace mesowall::continuum::fe::detail {

using namespace dealii;

using Matrix6d = Eigen::Matrix<double, 6, 6>;

inline Eigen::Matrix3d to_eigen(const Tensor<2, 3>& t) {
  Eigen::Matrix3d m;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j)
      m(i, j) = t[i][j];
  return m;
}

inline constexpr int voigt_i[6] = {0, 1, 2, 1, 0, 0};
inline constexpr int voigt_j[6] = {0, 1, 2, 2, 2, 1};

/// (A ⊙ A)_IJKL = ½ (A_IK A_JL + A_IL A_JK) in Voigt tensor entries.
inline Matrix6d odot(const Eigen::Matrix3d& A) {
  Matrix6d m;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      const int I = voigt_i[a], J = voigt_j[a], K = voigt_i[b], L = voigt_j[b];
      m(a, b) = 0.5 * (A(I, K) * A(J, L) + A(I, L) * A(J, K));
    }
  return m;
}

inline Eigen::Matrix<double, 6, 1> voigt(const Eigen::Matrix3d& A) {
  Eigen::Matrix<double, 6, 1> v;
  for (int a = 0; a < 6; ++a)
    v(a) = A(voigt_i[a], voigt_j[a]);
  return v;
}

struct Scratch {
  Scratch(const Mapping<3>& mapping, const FiniteElement<3>& fe, const Quadrature<3>& q,
          const Quadrature<2>& qf)
      : fe_values(mapping, fe, q, update_gradients | update_JxW_values | update_quadrature_points)
      , fe_face_values(mapping, fe, qf,
                       update_values | update_gradients | update_normal_vectors |
                           update_JxW_values | update_quadrature_points) {}
  Scratch(const Scratch& s)
      : fe_values(s.fe_values.get_mapping(), s.fe_values.get_fe(), s.fe_values.get_quadrature(),
                  s.fe_values.get_update_flags())
      , fe_face_values(s.fe_face_values.get_mapping(), s.fe_face_values.get_fe(),
                       s.fe_face_values.get_quadrature(), s.fe_face_values.get_update_flags()) {}
  FEValues<3> fe_values;
  FEFaceValues<3> fe_face_values;
};

struct Copy {
  FullMatrix<double> K;
  Vector<double> R, Kg, KTg, gl;
  std::vector<types::global_dof_index> dofs;
  double gKg = 0, gR = 0, scale2 = 0, local_residual = 0;
  bool active = false;
};

struct Solid::Impl {
  Impl(MPI_Comm comm, Tria& tria, const GohParameters& material, FibreField fibres,
       SolidBoundary boundary, const FeSolverOptions& options)
      : comm(comm)
      , tria(tria)
      , fe(FE_Q<3>(options.degree), 3)
      , mapping(options.degree)
      , dof_handler(tria)
      , quadrature(options.degree + 1)
      , face_quadrature(options.degree + 1)
      , material(iso_parameters(material))
      , fibres(std::move(fibres))
      , boundary(std::move(boundary))
      , options(options) {
    K_bulk = material.bulk_modulus > 0 ? material.bulk_modulus
                                       : options.bulk_modulus_ratio * material.mu;
    n_proj = options.degree >= 2 ? 4 : 1;
  }

  static GohParameters iso_parameters(GohParameters p) {
    p.bulk_modulus = 0.0; // the volumetric part is handled by the three-field element
    return p;
  }

  MPI_Comm comm;
  Tria& tria;
  FESystem<3> fe;
  MappingQ<3> mapping;
  DoFHandler<3> dof_handler;
  QGauss<3> quadrature;
  QGauss<2> face_quadrature;
  GohMaterial material;
  FibreField fibres;
  SolidBoundary boundary;
  FeSolverOptions options;
  double K_bulk = 0;
  int n_proj = 4;
  double force_floor = 0;
  double length_scale = 1;

  IndexSet owned, relevant;
  AffineConstraints<double> constraints;
  TrilinosWrappers::SparseMatrix matrix;
  Vec u, u_ghost, saved_u, rhs, b, bt, b_row, g, g_ghost, x1, x2;
  double gKg = 0, gR = 0, scale = 0, local_residual = 0;
  bool use_direct = true;
  /// Cell fields Ĵ, p̂ (by active cell index), saved copies, and the condensation operators of
  /// the last matrix assembly (to recover Δĵ, Δp̂ from Δu).
  std::vector<Eigen::VectorXd> state_j, state_p, saved_j, saved_p, trial_j0, trial_p0, inc_j, inc_p;
  std::vector<Eigen::MatrixXd> cond_A, cond_B;
  std::vector<Eigen::VectorXd> cond_a, cond_b;
  /// Δĵ, Δp̂ of every locally owned cell from the global increment dx (ghosted).
  void cell_increments(const Vec& dx_ghost);
  /// Converged states of the load path (secant predictor): newest and the one before.
  Vec path_last, path_prev;
  double path_last_delta = 0, path_prev_delta = 0;
  int n_path = 0;
  std::vector<Eigen::VectorXd> path_last_j, path_prev_j, path_last_p, path_prev_p;

  void setup();
  /// Assembles at u_ghost (+ matrix if asked); returns false if a cell state was invalid.
  bool assemble(bool with_matrix, double pressure, double traction_scale);
  void local(const typename DoFHandler<3>::active_cell_iterator& cell, Scratch& s, Copy& c,
             bool with_matrix, double pressure, double traction_scale, std::atomic<bool>& bad);
  void solve_linear(Vec& x, const Vec& r);
  std::unique_ptr<TrilinosWrappers::SolverDirect> direct;
  std::unique_ptr<TrilinosWrappers::PreconditionAMG> amg;
  SolverControl direct_control;
};

} // namespace mesowall::continuum::fe::detail
