#pragma once
/// @file gmres.h
/// @brief Restarted GMRES with right preconditioning on Eigen vectors, for the linear strategies
/// of Newton (solvers/linear_strategy.cc) and the linear-solver study (bench/study_newton_linear).

#include <Eigen/Core>

#include <cmath>

namespace mesowall::dpd {

/// Restarted GMRES(restart) with right preconditioning for A x = b: A(v, out) sets out = A v,
/// M.solve(v) applies the preconditioner. Starts from x = M^-1 b. Returns true when the true
/// residual |b - A x| <= tol |b| within max_it iterations (n_it: the iterations taken).
template <class Op, class Preconditioner>
bool gmres(const Op& A, const Preconditioner& M, const Eigen::VectorXd& b, Eigen::VectorXd& x,
           double tol, int max_it, int restart, int* n_it) {
  const Eigen::Index n = b.size();
  const double bn = b.norm();
  *n_it = 0;
  if (bn == 0.0) {
    x.setZero(n);
    return true;
  }
  x = M.solve(b);
  if (!x.allFinite())
    return false;
  Eigen::MatrixXd V(n, restart + 1), H = Eigen::MatrixXd::Zero(restart + 1, restart);
  Eigen::VectorXd g(restart + 1), cs(restart), sn(restart), r(n), w(n);
  for (;;) {
    A(x, r);
    r = b - r;
    const double beta = r.norm();
    if (!std::isfinite(beta))
      return false;
    if (beta <= tol * bn)
      return true;
    if (*n_it >= max_it)
      return false;
    V.col(0) = r / beta;
    g.setZero();
    g(0) = beta;
    H.setZero();
    int k = 0;
    while (k < restart && *n_it < max_it) {
      A(M.solve(V.col(k)), w);
      for (int j = 0; j <= k; ++j) { // modified Gram-Schmidt
        H(j, k) = V.col(j).dot(w);
        w -= H(j, k) * V.col(j);
      }
      const double h_next = w.norm();
      if (!std::isfinite(h_next))
        return false;
      for (int j = 0; j < k; ++j) { // previous Givens rotations
        const double a = H(j, k), c = H(j + 1, k);
        H(j, k) = cs(j) * a + sn(j) * c;
        H(j + 1, k) = -sn(j) * a + cs(j) * c;
      }
      const double d = std::hypot(H(k, k), h_next);
      if (d == 0.0)
        return false;
      cs(k) = H(k, k) / d;
      sn(k) = h_next / d;
      H(k, k) = d;
      g(k + 1) = -sn(k) * g(k);
      g(k) = cs(k) * g(k);
      ++k;
      ++*n_it;
      if (h_next == 0.0 || std::abs(g(k)) <= tol * bn)
        break;
      V.col(k) = w / h_next;
    }
    const Eigen::VectorXd y = H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    x += M.solve(V.leftCols(k) * y);
    if (!x.allFinite())
      return false;
  }
}

} // namespace mesowall::dpd
