/// @file solid.cc
/// @brief The condensed three-field finite-strain solid (see solid.h, docs/fe.md).
///
/// Energy per cell (Hu-Washizu, Simo-Taylor-Pister; deal.II step-44 uses the same element):
/// \f[ \Pi = \int_{\Omega_0} \Psi_{iso}(\bar C) + U(\tilde J) + \tilde p (J - \tilde J)\,dV, \f]
/// with \f$\tilde p, \tilde J\f$ discontinuous P_{k-1} (P1 for Q2, P0 for Q1). Stationarity in
/// \f$\tilde p, \tilde J\f$ is solved exactly on each cell: \f$\tilde J = \Pi_h J\f$ and
/// \f$\tilde p = \Pi_h U'(\tilde J)\f$ (L2 projections), so only the displacement is global and
/// the consistent tangent is \f$K_{uu} + G^T M^{-1} K_{JJ} M^{-1} G\f$ (static condensation).

#include "solid.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <Eigen/Dense>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace mesowall::continuum::fe::detail {

using namespace dealii;

double mpi_sum(double x, MPI_Comm comm) {
  return Utilities::MPI::sum(x, comm);
}

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d to_eigen(const Tensor<2, 3>& t) {
  Eigen::Matrix3d m;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j)
      m(i, j) = t[i][j];
  return m;
}

constexpr int voigt_i[6] = {0, 1, 2, 1, 0, 0};
constexpr int voigt_j[6] = {0, 1, 2, 2, 2, 1};

/// (A ⊙ A)_IJKL = ½ (A_IK A_JL + A_IL A_JK) in Voigt tensor entries.
Matrix6d odot(const Eigen::Matrix3d& A) {
  Matrix6d m;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      const int I = voigt_i[a], J = voigt_j[a], K = voigt_i[b], L = voigt_j[b];
      m(a, b) = 0.5 * (A(I, K) * A(J, L) + A(I, L) * A(J, K));
    }
  return m;
}

Eigen::Matrix<double, 6, 1> voigt(const Eigen::Matrix3d& A) {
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
                           update_JxW_values) {}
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

} // namespace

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

void Solid::Impl::setup() {
  dof_handler.distribute_dofs(fe);
  owned = dof_handler.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);

  constraints.clear();
  constraints.reinit(relevant);
  DoFTools::make_hanging_node_constraints(dof_handler, constraints);
  const Functions::ZeroFunction<3> zero(3);
  for (const auto& [id, c] : boundary.zero_component)
    VectorTools::interpolate_boundary_values(mapping, dof_handler, types::boundary_id(id), zero,
                                             constraints,
                                             fe.component_mask(FEValuesExtractors::Scalar(c)));
  for (int id : boundary.clamped)
    VectorTools::interpolate_boundary_values(mapping, dof_handler, types::boundary_id(id), zero,
                                             constraints);
  if (boundary.axial_top >= 0) {
    const ComponentMask mz = fe.component_mask(FEValuesExtractors::Scalar(2));
    VectorTools::interpolate_boundary_values(
        mapping, dof_handler, types::boundary_id(boundary.axial_top), zero, constraints, mz);
    VectorTools::interpolate_boundary_values(
        mapping, dof_handler, types::boundary_id(boundary.axial_bottom), zero, constraints, mz);
  }
  constraints.close();

  DynamicSparsityPattern dsp(relevant);
  DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
  matrix.reinit(owned, owned, dsp, comm);

  u.reinit(owned, comm);
  saved_u.reinit(owned, comm);
  rhs.reinit(owned, comm);
  b.reinit(owned, comm);
  bt.reinit(owned, comm);
  g.reinit(owned, comm);
  x1.reinit(owned, comm);
  x2.reinit(owned, comm);
  b_row.reinit(owned, comm);
  path_last.reinit(owned, comm);
  path_prev.reinit(owned, comm);
  u_ghost.reinit(owned, relevant, comm);
  g_ghost.reinit(owned, relevant, comm);

  const unsigned nc = tria.n_active_cells();
  Eigen::VectorXd j0 = Eigen::VectorXd::Zero(n_proj);
  j0(0) = 1.0;
  state_j.assign(nc, j0);
  state_p.assign(nc, Eigen::VectorXd::Zero(n_proj));
  saved_j = state_j;
  saved_p = state_p;
  inc_j = state_p;
  inc_p = state_p;
  cond_A.assign(nc, Eigen::MatrixXd());
  cond_B.assign(nc, Eigen::MatrixXd());
  cond_a.assign(nc, Eigen::VectorXd());
  cond_b.assign(nc, Eigen::VectorXd());

  const std::string& ls = options.linear_solver;
  if (ls == "direct")
    use_direct = true;
  else if (ls == "iterative")
    use_direct = false;
  else if (ls == "auto")
    use_direct = static_cast<long>(dof_handler.n_dofs()) <= options.max_direct_dofs;
  else
    throw std::runtime_error("FE: unknown linear_solver '" + ls + "' (direct, iterative or auto)");
}

void Solid::Impl::local(const typename DoFHandler<3>::active_cell_iterator& cell, Scratch& s,
                        Copy& c, bool with_matrix, double pressure, double traction_scale,
                        std::atomic<bool>& bad) {
  const unsigned n = fe.n_dofs_per_cell();
  const unsigned nq = quadrature.size();
  c.active = true;
  c.dofs.resize(n);
  cell->get_dof_indices(c.dofs);
  c.R.reinit(n);
  c.Kg.reinit(n);
  c.KTg.reinit(n);
  c.gl.reinit(n);
  if (with_matrix)
    c.K.reinit(n, n);
  c.gKg = c.gR = c.scale2 = c.local_residual = 0;
  if (bad.load())
    return;
  try {
    s.fe_values.reinit(cell);
    Vector<double> ul(n);
    cell->get_dof_values(u_ghost, ul);
    if (boundary.axial_top >= 0)
      cell->get_dof_values(g_ghost, c.gl);

    std::vector<unsigned> comp(n);
    for (unsigned i = 0; i < n; ++i)
      comp[i] = fe.system_to_component_index(i).first;

    // Pass 1: deformation gradients, J, projections of J and U'(J̃).
    std::vector<Eigen::Matrix3d> F(nq);
    std::vector<std::vector<Eigen::Vector3d>> grad(nq, std::vector<Eigen::Vector3d>(n));
    Eigen::MatrixXd phi(n_proj, nq);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n_proj, n_proj);
    Eigen::VectorXd bJ = Eigen::VectorXd::Zero(n_proj);
    std::vector<double> Jq(nq), JxW(nq);
    for (unsigned q = 0; q < nq; ++q) {
      JxW[q] = s.fe_values.JxW(q);
      Eigen::Matrix3d Fq = Eigen::Matrix3d::Identity();
      for (unsigned i = 0; i < n; ++i) {
        const Tensor<1, 3> gr = s.fe_values.shape_grad_component(i, q, comp[i]);
        grad[q][i] = Eigen::Vector3d(gr[0], gr[1], gr[2]);
        Fq.row(comp[i]) += ul[i] * grad[q][i].transpose();
      }
      F[q] = Fq;
      Jq[q] = Fq.determinant();
      if (!(Jq[q] > 0))
        throw std::runtime_error("det F <= 0");
      const Point<3> xi = quadrature.point(q);
      phi(0, q) = 1.0;
      for (int a = 1; a < n_proj; ++a)
        phi(a, q) = xi[a - 1] - 0.5;
      M += phi.col(q) * phi.col(q).transpose() * JxW[q];
      bJ += phi.col(q) * Jq[q] * JxW[q];
    }
    // Cell fields (independent unknowns, condensed): Ĵ and p̂ of this cell.
    const unsigned ci = cell->active_cell_index();
    const Eigen::VectorXd& jhat = state_j[ci];
    const Eigen::VectorXd& phat = state_p[ci];
    const Eigen::LDLT<Eigen::MatrixXd> Mf(M);
    const Eigen::VectorXd Rp = bJ - M * jhat; // ∫ φ (J − J̃)
    Eigen::VectorXd bU = Eigen::VectorXd::Zero(n_proj);
    Eigen::MatrixXd KJJ = Eigen::MatrixXd::Zero(n_proj, n_proj);
    double vol = 0;
    for (unsigned q = 0; q < nq; ++q) {
      const double Jt = phi.col(q).dot(jhat);
      if (!(Jt > 0))
        throw std::runtime_error("J~ <= 0");
      const double dU = 0.5 * K_bulk * (Jt - 1.0 / Jt);
      const double ddU = 0.5 * K_bulk * (1.0 + 1.0 / (Jt * Jt));
      bU += phi.col(q) * dU * JxW[q];
      KJJ += phi.col(q) * phi.col(q).transpose() * ddU * JxW[q];
      vol += JxW[q];
    }
    const Eigen::VectorXd RJ = bU - M * phat; // ∫ φ (U'(J̃) − p̃)
    c.local_residual =
        std::max(Rp.lpNorm<Eigen::Infinity>() / vol, RJ.lpNorm<Eigen::Infinity>() / (vol * K_bulk));

    // Pass 2: stresses, residual, tangent.
    Eigen::MatrixXd Bm(6, n), Gm = Eigen::MatrixXd::Zero(n_proj, n), Kc;
    if (with_matrix)
      Kc = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd Rl = Eigen::VectorXd::Zero(n);
    for (unsigned q = 0; q < nq; ++q) {
      const Eigen::Matrix3d& Fq = F[q];
      const Point<3>& X = s.fe_values.quadrature_point(q);
      const std::vector<Eigen::Vector3d> a0 = fibres(X);
      Eigen::Matrix3d S;
      Matrix6d C;
      material.stress_and_tangent(Fq, a0, S, C);
      const Eigen::Matrix3d Cinv = (Fq.transpose() * Fq).inverse();
      const double p = phi.col(q).dot(phat);
      const double J = Jq[q];
      S += p * J * Cinv;
      const Eigen::Matrix<double, 6, 1> s6 = voigt(S);
      for (unsigned i = 0; i < n; ++i) {
        const int cc = static_cast<int>(comp[i]);
        const Eigen::Vector3d& gi = grad[q][i];
        Bm(0, i) = Fq(cc, 0) * gi(0);
        Bm(1, i) = Fq(cc, 1) * gi(1);
        Bm(2, i) = Fq(cc, 2) * gi(2);
        Bm(3, i) = Fq(cc, 1) * gi(2) + Fq(cc, 2) * gi(1);
        Bm(4, i) = Fq(cc, 0) * gi(2) + Fq(cc, 2) * gi(0);
        Bm(5, i) = Fq(cc, 0) * gi(1) + Fq(cc, 1) * gi(0);
      }
      Rl += Bm.transpose() * s6 * JxW[q];
      {
        const Eigen::Matrix3d Finv = Fq.inverse();
        for (unsigned i = 0; i < n; ++i) // G_ai = ∫ φ_a J F^{-T} : Grad δu_i
          Gm.col(i) += phi.col(q) * (J * Finv.col(comp[i]).dot(grad[q][i]) * JxW[q]);
      }
      if (!with_matrix)
        continue;
      const Eigen::Matrix<double, 6, 1> ci = voigt(Cinv);
      C += p * J * (ci * ci.transpose() - 2.0 * odot(Cinv));
      const Eigen::MatrixXd CB = C * Bm * JxW[q];
      Kc.noalias() += Bm.transpose() * CB;
      for (unsigned i = 0; i < n; ++i) {
        const Eigen::Vector3d Sg = S * grad[q][i] * JxW[q];
        for (unsigned j = 0; j < n; ++j)
          if (comp[i] == comp[j])
            Kc(i, j) += grad[q][j].dot(Sg);
      }
    }
    // Static condensation of the cell fields:
    //   Δĵ = M⁻¹(G Δu + R_p),  Δp̂ = M⁻¹(K_JJ Δĵ + R_J),
    //   (K_uu + Gᵀ M⁻¹ K_JJ M⁻¹ G) Δu = −R_u − Gᵀ M⁻¹ (K_JJ M⁻¹ R_p + R_J).
    const Eigen::MatrixXd MG = Mf.solve(Gm), MK = Mf.solve(KJJ);
    const Eigen::VectorXd mRp = Mf.solve(Rp), mRJ = Mf.solve(RJ);
    Rl += Gm.transpose() * Mf.solve(KJJ * mRp + RJ);
    if (with_matrix) {
      Kc.noalias() += MG.transpose() * (KJJ * MG);
      cond_A[ci] = MG;
      cond_a[ci] = mRp;
      cond_B[ci] = MK;
      cond_b[ci] = mRJ;
    }

    const Eigen::VectorXd Rint = Rl - Gm.transpose() * Mf.solve(KJJ * mRp + RJ);
    // Follower pressure on the faces of `pressure` boundaries, dead tractions.
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary())
        continue;
      const int id = cell->face(f)->boundary_id();
      bool is_p = false;
      for (int pid : boundary.pressure)
        is_p = is_p || (pid == id);
      const Tensor<1, 3>* t = nullptr;
      for (const auto& [tid, tv] : boundary.traction)
        if (tid == id)
          t = &tv;
      if (!(is_p && pressure != 0.0) && !(t && traction_scale != 0.0))
        continue;
      s.fe_face_values.reinit(cell, f);
      for (unsigned q = 0; q < face_quadrature.size(); ++q) {
        const double jxw = s.fe_face_values.JxW(q);
        if (t && traction_scale != 0.0)
          for (unsigned i = 0; i < n; ++i)
            Rl(i) -= traction_scale * (*t)[comp[i]] * s.fe_face_values.shape_value(i, q) * jxw;
        if (!(is_p && pressure != 0.0))
          continue;
        Eigen::Matrix3d Fq = Eigen::Matrix3d::Identity();
        std::vector<Eigen::Vector3d> gq(n);
        for (unsigned i = 0; i < n; ++i) {
          const Tensor<1, 3> gr = s.fe_face_values.shape_grad_component(i, q, comp[i]);
          gq[i] = Eigen::Vector3d(gr[0], gr[1], gr[2]);
          Fq.row(comp[i]) += ul[i] * gq[i].transpose();
        }
        const Tensor<1, 3> Nt = s.fe_face_values.normal_vector(q);
        const Eigen::Vector3d N(Nt[0], Nt[1], Nt[2]);
        const double J = Fq.determinant();
        const Eigen::Matrix3d Finv = Fq.inverse();
        const Eigen::Vector3d w = Finv.transpose() * N; // F^{-T} N
        const Eigen::Vector3d cofN = J * w;
        for (unsigned i = 0; i < n; ++i)
          Rl(i) += pressure * cofN(comp[i]) * s.fe_face_values.shape_value(i, q) * jxw;
        if (!with_matrix)
          continue;
        for (unsigned j = 0; j < n; ++j) {
          const unsigned cj = comp[j];
          const double tr = Finv.col(cj).dot(gq[j]);
          const Eigen::Vector3d dcofN = J * (tr * w - w(cj) * (Finv.transpose() * gq[j]));
          for (unsigned i = 0; i < n; ++i)
            Kc(i, j) += pressure * s.fe_face_values.shape_value(i, q) * dcofN(comp[i]) * jxw;
        }
      }
    }

    // Force scale of the residual: the unassembled cell force vectors.
    c.scale2 = Rint.squaredNorm() + (Rl - Rint).squaredNorm();
    for (unsigned i = 0; i < n; ++i)
      c.R[i] = -Rl(i);
    if (with_matrix)
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = 0; j < n; ++j)
          c.K(i, j) = Kc(i, j);
    if (boundary.axial_top >= 0) {
      Eigen::VectorXd gv(n);
      for (unsigned i = 0; i < n; ++i)
        gv(i) = c.gl[i];
      c.gR = gv.dot(Rl);
      if (with_matrix) {
        const Eigen::VectorXd kg = Kc * gv, ktg = Kc.transpose() * gv;
        c.gKg = gv.dot(kg);
        for (unsigned i = 0; i < n; ++i) {
          c.Kg[i] = kg(i);
          c.KTg[i] = ktg(i);
        }
      }
    }
  } catch (const std::exception&) {
    bad = true;
    c.active = false;
  }
}

bool Solid::Impl::assemble(bool with_matrix, double pressure, double traction_scale) {
  if (with_matrix) {
    matrix = 0;
    b = 0;
    bt = 0;
  }
  rhs = 0;
  double gKg_l = 0, gR_l = 0, scale2_l = 0, loc_l = 0;
  std::atomic<bool> bad{false};
  using CellFilter = FilteredIterator<typename DoFHandler<3>::active_cell_iterator>;
  auto worker = [&](const typename DoFHandler<3>::active_cell_iterator& cell, Scratch& s, Copy& c) {
    local(cell, s, c, with_matrix, pressure, traction_scale, bad);
  };
  auto copier = [&](const Copy& c) {
    if (!c.active || bad.load())
      return;
    if (with_matrix) {
      constraints.distribute_local_to_global(c.K, c.R, c.dofs, matrix, rhs);
      if (boundary.axial_top >= 0) {
        constraints.distribute_local_to_global(c.Kg, c.dofs, b);
        constraints.distribute_local_to_global(c.KTg, c.dofs, bt);
      }
    } else
      constraints.distribute_local_to_global(c.R, c.dofs, rhs);
    gKg_l += c.gKg;
    gR_l += c.gR;
    scale2_l += c.scale2;
    loc_l = std::max(loc_l, c.local_residual);
  };
  WorkStream::run(CellFilter(IteratorFilters::LocallyOwnedCell(), dof_handler.begin_active()),
                  CellFilter(IteratorFilters::LocallyOwnedCell(), dof_handler.end()), worker,
                  copier, Scratch(mapping, fe, quadrature, face_quadrature), Copy());
  if (with_matrix) {
    matrix.compress(VectorOperation::add);
    b.compress(VectorOperation::add);
    bt.compress(VectorOperation::add);
  }
  rhs.compress(VectorOperation::add);
  const double any_bad = Utilities::MPI::max(bad.load() ? 1.0 : 0.0, comm);
  gR = Utilities::MPI::sum(gR_l, comm);
  if (with_matrix)
    gKg = Utilities::MPI::sum(gKg_l, comm);
  scale = std::sqrt(Utilities::MPI::sum(scale2_l, comm));
  local_residual = Utilities::MPI::max(loc_l, comm);
  return any_bad == 0.0;
}

void Solid::Impl::cell_increments(const Vec& dx_ghost) {
  Vector<double> du(fe.n_dofs_per_cell());
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    const unsigned ci = cell->active_cell_index();
    cell->get_dof_values(dx_ghost, du);
    Eigen::VectorXd d(du.size());
    for (unsigned i = 0; i < du.size(); ++i)
      d(i) = du[i];
    inc_j[ci] = cond_A[ci] * d + cond_a[ci];
    inc_p[ci] = cond_B[ci] * inc_j[ci] + cond_b[ci];
  }
}

void Solid::Impl::solve_linear(Vec& x, const Vec& r) {
  x = 0;
  if (use_direct) {
    direct->solve(x, r);
  } else {
    SolverControl control(2000, std::max(1e-14, 1e-11 * r.l2_norm()));
    SolverGMRES<Vec> gmres(control, SolverGMRES<Vec>::AdditionalData(200));
    gmres.solve(matrix, x, r, *amg);
  }
  constraints.distribute(x);
}

Solid::Solid(MPI_Comm comm, Tria& tria, const GohParameters& material, FibreField fibres,
             SolidBoundary boundary, const FeSolverOptions& options, double force_floor)
    : impl_(std::make_unique<Impl>(comm, tria, material, std::move(fibres), std::move(boundary),
                                   options))
    , comm_(comm) {
  impl_->force_floor = force_floor;
  impl_->setup();
  Impl& m = *impl_;
  // Support points of locally owned dofs and the axial mode g = Z / L on z components.
  const Quadrature<3> sq(m.fe.get_unit_support_points());
  FEValues<3> fv(m.mapping, m.fe, sq, update_quadrature_points);
  std::vector<types::global_dof_index> dofs(m.fe.n_dofs_per_cell());
  std::vector<bool> seen(m.owned.n_elements(), false);
  m.g = 0;
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fv.reinit(cell);
    cell->get_dof_indices(dofs);
    for (unsigned i = 0; i < dofs.size(); ++i) {
      if (!m.owned.is_element(dofs[i]))
        continue;
      const auto k = m.owned.index_within_set(dofs[i]);
      if (seen[k])
        continue;
      seen[k] = true;
      const unsigned c = m.fe.system_to_component_index(i).first;
      const Point<3> X = fv.quadrature_point(i);
      support_points_.push_back({dofs[i], c, X});
      if (m.boundary.axial_top >= 0 && c == 2)
        m.g[dofs[i]] = X[2] / m.boundary.axial_length;
    }
  }
  m.g.compress(VectorOperation::insert);
  m.g_ghost = m.g;
  double ext = 0;
  for (const auto& sp : support_points_)
    for (int d = 0; d < 3; ++d)
      ext = std::max(ext, std::abs(sp.X[d]));
  m.length_scale = Utilities::MPI::max(ext, comm);
  m.u = 0;
  m.u_ghost = m.u;
}

Solid::~Solid() = default;

void Solid::set_axial_delta(double delta) {
  impl_->u.add(delta - delta_, impl_->g);
  impl_->u_ghost = impl_->u;
  delta_ = delta;
}

void Solid::save() {
  impl_->saved_j = impl_->state_j;
  impl_->saved_p = impl_->state_p;
  impl_->saved_u = impl_->u;
  saved_delta_ = delta_;
}

void Solid::restore() {
  impl_->state_j = impl_->saved_j;
  impl_->state_p = impl_->saved_p;
  impl_->u = impl_->saved_u;
  impl_->u_ghost = impl_->u;
  delta_ = saved_delta_;
}

void Solid::reset_path() {
  impl_->n_path = 0;
}

void Solid::mark_converged() {
  Impl& m = *impl_;
  m.path_prev = m.path_last;
  m.path_prev_delta = m.path_last_delta;
  m.path_last = m.u;
  m.path_last_delta = delta_;
  m.path_prev_j.swap(m.path_last_j);
  m.path_prev_p.swap(m.path_last_p);
  m.path_last_j = m.state_j;
  m.path_last_p = m.state_p;
  ++m.n_path;
}

bool Solid::predict(double factor) {
  Impl& m = *impl_;
  if (m.n_path < 2 || !(std::abs(factor) > 0))
    return false;
  // Displacement and cell fields Ĵ, p̂ alike (a predicted u with the old Ĵ would carry a
  // constraint residual ∝ K).
  for (std::size_t c = 0; c < m.state_j.size(); ++c) {
    m.state_j[c] += factor * (m.path_last_j[c] - m.path_prev_j[c]);
    m.state_p[c] += factor * (m.path_last_p[c] - m.path_prev_p[c]);
  }
  m.u.add(factor, m.path_last);
  m.u.add(-factor, m.path_prev);
  m.u_ghost = m.u;
  delta_ += factor * (m.path_last_delta - m.path_prev_delta);
  return true;
}

double Solid::value(types::global_dof_index dof) const {
  return impl_->u[dof];
}

long Solid::n_dofs() const {
  return static_cast<long>(impl_->dof_handler.n_dofs());
}
long Solid::n_cells() const {
  return static_cast<long>(impl_->tria.n_global_active_cells());
}
std::string Solid::linear_solver_name() const {
  return impl_->use_direct ? "direct (Amesos_Mumps)" : "GMRES + AMG (ML)";
}

bool Solid::newton(int& iterations, std::string& reason) {
  Impl& m = *impl_;
  const bool has_axial = m.boundary.axial_top >= 0 && axial_free;
  iterations = 0;
  bool have_matrix = false;
  const bool verbose = m.options.verbose || std::getenv("MESOWALL_FE_VERBOSE");
  double du_inf = std::numeric_limits<double>::infinity();
  std::vector<double> history; // accepted residual norms (non-monotone line search)
  int n_nonmonotone = 0;
  double norm = 0, r_delta = 0;
  auto residual_norm = [&](bool ok) {
    if (!ok)
      return std::numeric_limits<double>::infinity();
    axial_reaction_ = m.gR;
    r_delta = has_axial ? m.gR - axial_target() : 0.0;
    const double r = std::sqrt(m.rhs.norm_sqr() + r_delta * r_delta);
    return std::isfinite(r) ? r : std::numeric_limits<double>::infinity();
  };
  for (;;) {
    if (!have_matrix)
      norm = residual_norm(m.assemble(true, pressure, traction_scale));
    const double tol = m.options.residual_tolerance * m.scale + m.force_floor;
    if (verbose && Utilities::MPI::this_mpi_process(comm_) == 0)
      std::printf("    newton %2d  |R| = %.3e  (tol %.1e)  |du| = %.2e  delta = %.6g\n", iterations,
                  norm, tol, du_inf, delta_);
    if (!std::isfinite(norm)) {
      reason = "invalid state (det F <= 0, projected J <= 0 or fibre overflow)";
      return false;
    }
    // Converged: residual below tolerance, or Newton stagnating at round-off (the penalty
    // K ≫ μ makes the round-off floor of the residual ~ eps K area): a tiny last update and a
    // residual already reduced far below the force scale.
    const bool local_ok = m.local_residual <= 1e-10;
    if ((norm <= tol && local_ok) ||
        (du_inf <= 1e-11 * m.length_scale && norm <= 1e-6 * m.scale && m.local_residual <= 1e-8))
      return true;
    if (iterations >= m.options.max_newton_iterations) {
      reason = "no convergence in " + std::to_string(iterations) +
               " Newton iterations (|R| = " + std::to_string(norm) + ")";
      return false;
    }
    ++iterations;
    double d_delta = 0;
    try {
      // Linear solve (bordered for the axial mode).
      if (m.use_direct) {
        m.direct = std::make_unique<TrilinosWrappers::SolverDirect>(
            m.direct_control,
            TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
        m.direct->initialize(m.matrix);
      } else {
        m.amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic = true;
        data.higher_order_elements = m.options.degree > 1;
        data.smoother_sweeps = 2;
        data.aggregation_threshold = 0.02;
        std::vector<std::vector<bool>> modes;
        DoFTools::extract_constant_modes(m.dof_handler, ComponentMask(3, true), modes);
        data.constant_modes = modes;
        m.amg->initialize(m.matrix, data);
      }
      m.solve_linear(m.x1, m.rhs);
      if (has_axial) {
        m.solve_linear(m.x2, m.b);
        // Row of the axial equation g·R(u) − T(u) = 0: (Kᵀg − ∂T/∂u)·Δu + gᵀKg ΔΔ = −r_Δ.
        // T depends on u when it contains π r_in² P (closed vessel): without ∂T/∂u Newton
        // only converges linearly.
        const Vec* row = &m.bt;
        if (axial_target_gradient) {
          std::vector<std::pair<types::global_dof_index, double>> dT;
          axial_target_gradient(dT);
          m.b_row = 0;
          for (const auto& [dof, v] : dT)
            if (m.owned.is_element(dof) && !m.constraints.is_constrained(dof))
              m.b_row[dof] += v;
          m.b_row.compress(VectorOperation::add);
          m.b_row.sadd(-1.0, 1.0, m.bt);
          row = &m.b_row;
        }
        const double a1 = *row * m.x1, a2 = *row * m.x2;
        d_delta = (-r_delta - a1) / (m.gKg - a2);
        m.x1.add(-d_delta, m.x2);
      }
      du_inf = std::max(m.x1.linfty_norm(), std::abs(d_delta));
      // Cell-field increments from the full displacement increment.
      m.x2 = m.x1;
      if (has_axial)
        m.x2.add(d_delta, m.g);
      Vec dx_ghost(m.owned, m.relevant, m.comm);
      dx_ghost = m.x2;
      m.cell_increments(dx_ghost);
    } catch (const std::exception& e) {
      // A failed factorization (e.g. a numerically singular tangent at a bad trial state) is a
      // failed Newton solve: the load step is cut.
      reason = std::string("linear solver failed: ") + e.what();
      return false;
    }
    // Backtracking line search on |R|.
    Vec u0 = m.u;
    m.trial_j0 = m.state_j;
    m.trial_p0 = m.state_p;
    const double delta0 = delta_, norm0 = norm;
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 6; ++ls) {
      m.u = u0;
      m.u.add(alpha, m.x1);
      if (has_axial)
        m.u.add(alpha * d_delta, m.g);
      m.u_ghost = m.u;
      delta_ = delta0 + alpha * d_delta;
      for (const auto& cell : m.tria.active_cell_iterators())
        if (cell->is_locally_owned()) {
          const unsigned ci = cell->active_cell_index();
          m.state_j[ci] = m.trial_j0[ci] + alpha * m.inc_j[ci];
          m.state_p[ci] = m.trial_p0[ci] + alpha * m.inc_p[ci];
        }
      const bool full = (ls == 0);
      norm = residual_norm(m.assemble(full, pressure, traction_scale));
      have_matrix = full;
      // Non-monotone acceptance: the constraint residuals of the cell fields (∝ K) can make
      // |R| grow on a good full Newton step, so a full step is accepted a few times even if
      // |R| grows (bounded), otherwise the max of the last 4 norms must decrease.
      double ref = norm0;
      for (std::size_t h = history.size() > 4 ? history.size() - 4 : 0; h < history.size(); ++h)
        ref = std::max(ref, history[h]);
      const bool finite = std::isfinite(norm);
      if (finite &&
          (norm < (1.0 - 1e-4 * alpha) * ref || norm <= m.options.residual_tolerance * m.scale)) {
        accepted = true;
        break;
      }
      if (finite && ls == 0 && n_nonmonotone < 5 && norm < 1e4 * norm0) {
        ++n_nonmonotone;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    history.push_back(norm0);
    if (!accepted && !std::isfinite(norm)) {
      reason = "line search found no valid state";
      return false;
    }
    // A non-decreasing step is kept (the smallest one): Newton may still recover.
  }
}

void Solid::set_displacement(const std::function<Tensor<1, 3>(const Point<3>&)>& f) {
  Impl& m = *impl_;
  for (const auto& sp : support_points_) {
    if (m.boundary.axial_top >= 0 && sp.component == 2)
      continue;
    m.u[sp.dof] = f(sp.X)[sp.component];
  }
  m.u.compress(VectorOperation::insert);
  m.u_ghost = m.u;
}

std::string Solid::write_output(const std::string& dir, const std::string& name, unsigned step) {
  Impl& m = *impl_;
  const unsigned nf = static_cast<unsigned>(m.material.n_families());
  const unsigned n_cells = m.tria.n_active_cells();
  std::vector<Vector<float>> sig(6, Vector<float>(n_cells));
  Vector<float> Jc(n_cells), rank(n_cells), material(n_cells);
  std::vector<Vector<float>> lam(nf, Vector<float>(n_cells));
  FEValues<3> fv(m.mapping, m.fe, m.quadrature,
                 update_gradients | update_JxW_values | update_quadrature_points);
  const FEValuesExtractors::Vector disp(0);
  std::vector<Tensor<2, 3>> grads(m.quadrature.size());
  const double mpi_rank = Utilities::MPI::this_mpi_process(comm_);
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    const unsigned k = cell->active_cell_index();
    fv.reinit(cell);
    fv[disp].get_function_gradients(m.u_ghost, grads);
    double vol = 0;
    Eigen::Matrix3d s_avg = Eigen::Matrix3d::Zero();
    double J_avg = 0;
    std::vector<double> l_avg(nf, 0.0);
    // The cell's pressure field p̃.
    const unsigned nq = m.quadrature.size();
    const Eigen::VectorXd& phat = m.state_p[cell->active_cell_index()];
    Eigen::MatrixXd phi(m.n_proj, nq);
    for (unsigned q = 0; q < nq; ++q) {
      const Point<3> xi = m.quadrature.point(q);
      phi(0, q) = 1.0;
      for (int a = 1; a < m.n_proj; ++a)
        phi(a, q) = xi[a - 1] - 0.5;
    }
    for (unsigned q = 0; q < nq; ++q) {
      Eigen::Matrix3d F = to_eigen(grads[q]) + Eigen::Matrix3d::Identity();
      const auto a0 = m.fibres(fv.quadrature_point(q));
      const double J = F.determinant();
      // σ = σ_iso + p̃ I (the three-field pressure).
      Eigen::Matrix3d s =
          m.material.cauchy_stress(F, a0) + phi.col(q).dot(phat) * Eigen::Matrix3d::Identity();
      const double w = fv.JxW(q);
      vol += w;
      s_avg += s * w;
      J_avg += J * w;
      for (unsigned i = 0; i < nf; ++i)
        l_avg[i] += std::sqrt(a0[i].dot(F.transpose() * F * a0[i])) * w;
    }
    for (int a = 0; a < 6; ++a)
      sig[a][k] = static_cast<float>(s_avg(voigt_i[a], voigt_j[a]) / vol);
    Jc[k] = static_cast<float>(J_avg / vol);
    rank[k] = static_cast<float>(mpi_rank);
    material[k] = static_cast<float>(cell->material_id());
    for (unsigned i = 0; i < nf; ++i)
      lam[i][k] = static_cast<float>(l_avg[i] / vol);
  }
  DataOut<3> out;
  out.attach_dof_handler(m.dof_handler);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vec(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(m.u_ghost, std::vector<std::string>(3, "displacement"),
                      DataOut<3>::type_dof_data, vec);
  const char* sn[6] = {"sigma_xx", "sigma_yy", "sigma_zz", "sigma_yz", "sigma_xz", "sigma_xy"};
  for (int a = 0; a < 6; ++a)
    out.add_data_vector(sig[a], sn[a], DataOut<3>::type_cell_data);
  out.add_data_vector(Jc, "J", DataOut<3>::type_cell_data);
  for (unsigned i = 0; i < nf; ++i)
    out.add_data_vector(lam[i], "fibre_stretch_" + std::to_string(i), DataOut<3>::type_cell_data);
  out.add_data_vector(material, "material_id", DataOut<3>::type_cell_data);
  out.add_data_vector(rank, "rank", DataOut<3>::type_cell_data);
  out.build_patches(m.mapping, m.options.degree, DataOut<3>::curved_inner_cells);
  return out.write_vtu_with_pvtu_record(dir + "/", name, step, comm_, 4, 0);
}

} // namespace mesowall::continuum::fe::detail
