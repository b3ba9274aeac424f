/// @file solid.cc
/// @brief The condensed three-field finite-strain solid (see solid.h, docs/fe.md): set-up, the
/// linear solves, Newton and the output; the cell integrals are in solid_assembly.cc.
///
/// Energy per cell (Hu-Washizu, Simo-Taylor-Pister; deal.II step-44 uses the same element):
/// \f[ \Pi = \int_{\Omega_0} \Psi_{iso}(\bar C) + U(\tilde J) + \tilde p (J - \tilde J)\,dV, \f]
/// with \f$\tilde p, \tilde J\f$ discontinuous P_{k-1} (P1 for Q2, P0 for Q1). Stationarity in
/// \f$\tilde p, \tilde J\f$ is solved exactly on each cell: \f$\tilde J = \Pi_h J\f$ and
/// \f$\tilde p = \Pi_h U'(\tilde J)\f$ (L2 projections), so only the displacement is global and
/// the consistent tangent is \f$K_{uu} + G^T M^{-1} K_{JJ} M^{-1} G\f$ (static condensation).

#include "solid_impl.h"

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
