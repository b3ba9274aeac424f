/// @file solid_assembly.cc
/// @brief The FE solid's cell integrals (the condensed three-field element, follower pressure,
/// surface law, dead tractions) and their WorkStream assembly (see solid.cc for the element).

#include "solid_impl.h"

#include <deal.II/base/work_stream.h>
#include <deal.II/grid/filtered_iterator.h>

#include <cmath>
#include <stdexcept>

namespace mesowall::continuum::fe::detail {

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
      if (id == boundary.surface_id && boundary.surface_law) {
        s.fe_face_values.reinit(cell, f);
        for (unsigned q = 0; q < face_quadrature.size(); ++q) {
          const double jxw = s.fe_face_values.JxW(q);
          Tensor<1, 3> uq, t;
          Tensor<2, 3> dt;
          for (unsigned i = 0; i < n; ++i)
            uq[comp[i]] += ul[i] * s.fe_face_values.shape_value(i, q);
          boundary.surface_law(surface_key(ci, f, q, face_quadrature.size()),
                               s.fe_face_values.quadrature_point(q), jxw, uq, t, dt);
          for (unsigned i = 0; i < n; ++i) {
            const double phi_i = s.fe_face_values.shape_value(i, q) * jxw;
            Rl(i) -= t[comp[i]] * phi_i;
            if (with_matrix)
              for (unsigned j = 0; j < n; ++j)
                Kc(i, j) -= dt[comp[i]][comp[j]] * phi_i * s.fe_face_values.shape_value(j, q);
          }
        }
        continue;
      }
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

} // namespace mesowall::continuum::fe::detail
