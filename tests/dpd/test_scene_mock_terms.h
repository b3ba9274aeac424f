#pragma once
/// @file test_scene_mock_terms.h
/// @brief Small hand-written ForceTerms for the solver tests (independent of dpd/terms/).

#include <mesowall/dpd/force_term.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace mesowall::dpd::testing {

/// Pair springs with tension T(u), u = l - L:
///  law 0: T = k u + k3 u^3 (stiffening), law 1: T = Tmax tanh(u / s) (bounded tension),
///  law 2: T = k u / (1 - (l / lmax)^2) with check() failing for l >= lmax (WLC-like).
class MockSprings : public ForceTerm {
 public:
  struct Spring {
    int i, j;
    double L;
  };
  std::vector<Spring> springs;
  int law = 0;
  double k = 1.0, k3 = 0.0, t_max = 1.0, s = 1.0, l_max_ratio = 2.0;

  std::string name() const override { return "mock_springs"; }

  double tension(double l, double L) const {
    const double u = l - L;
    if (law == 0)
      return k * u + k3 * u * u * u;
    if (law == 1)
      return t_max * std::tanh(u / s);
    const double r = l / (l_max_ratio * L);
    return k * u / (1.0 - r * r);
  }
  double dtension(double l, double L) const {
    const double u = l - L;
    if (law == 0)
      return k + 3.0 * k3 * u * u;
    if (law == 1) {
      const double c = std::cosh(u / s);
      return t_max / (s * c * c);
    }
    const double lm = l_max_ratio * L, r = l / lm, d = 1.0 - r * r;
    return k / d + k * u * 2.0 * l / (lm * lm) / (d * d);
  }
  double potential(double l, double L) const {
    const double u = l - L;
    if (law == 0)
      return 0.5 * k * u * u + 0.25 * k3 * u * u * u * u;
    if (law == 1)
      return t_max * s * std::log(std::cosh(u / s));
    // integral of k (l - L) / (1 - l^2/lm^2) dl from L to l
    const double lm = l_max_ratio * L;
    auto prim = [&](double x) {
      // k * [ -lm^2/2 ln(lm^2 - x^2) - L * lm/2 * ln((lm + x)/(lm - x)) ]
      return k * (-0.5 * lm * lm * std::log(lm * lm - x * x) -
                  0.5 * L * lm * std::log((lm + x) / (lm - x)));
    };
    return prim(l) - prim(L);
  }

  double energy(const Positions& x) const override {
    double e = 0.0;
    for (const auto& b : springs)
      e += potential((x.col(b.j) - x.col(b.i)).norm(), b.L);
    return e;
  }
  void add_forces(const Positions& x, Positions& f) const override {
    for (const auto& b : springs) {
      const Eigen::Vector3d d = x.col(b.j) - x.col(b.i);
      const double l = d.norm();
      const Eigen::Vector3d fi = tension(l, b.L) * d / l;
      f.col(b.i) += fi;
      f.col(b.j) -= fi;
    }
  }
  double stiffness_bound(const Positions& x) const override {
    std::vector<double> kk(static_cast<std::size_t>(x.cols()), 0.0);
    for (const auto& b : springs) {
      const double l = (x.col(b.j) - x.col(b.i)).norm();
      const double kb = std::max(std::abs(dtension(l, b.L)), std::abs(tension(l, b.L) / l));
      kk[static_cast<std::size_t>(b.i)] += 2 * kb;
      kk[static_cast<std::size_t>(b.j)] += 2 * kb;
    }
    double m = 0.0;
    for (double v : kk)
      m = std::max(m, v);
    return m;
  }
  bool has_hessian() const override { return true; }
  void add_hessian(const Positions& x, Triplets& h) const override {
    for (const auto& b : springs) {
      const Eigen::Vector3d d = x.col(b.j) - x.col(b.i);
      const double l = d.norm();
      const Eigen::Vector3d n = d / l;
      const Eigen::Matrix3d K =
          dtension(l, b.L) * n * n.transpose() +
          (tension(l, b.L) / l) * (Eigen::Matrix3d::Identity() - n * n.transpose());
      const int idx[2] = {b.i, b.j};
      for (int a = 0; a < 2; ++a)
        for (int c = 0; c < 2; ++c) {
          const double sign = a == c ? 1.0 : -1.0;
          for (int r = 0; r < 3; ++r)
            for (int q = 0; q < 3; ++q)
              h.emplace_back(3 * idx[a] + r, 3 * idx[c] + q, sign * K(r, q));
        }
    }
  }
  std::optional<std::string> check(const Positions& x) const override {
    if (law != 2)
      return std::nullopt;
    for (std::size_t s_ = 0; s_ < springs.size(); ++s_) {
      const auto& b = springs[s_];
      if ((x.col(b.j) - x.col(b.i)).norm() >= (1.0 - 1e-9) * l_max_ratio * b.L)
        return "spring " + std::to_string(s_) + " (particles " + std::to_string(b.i) + ", " +
               std::to_string(b.j) + ") at or beyond l_max";
    }
    return std::nullopt;
  }
};

/// Dead loads: a force vector on each listed particle; energy -sum f.x.
class MockDeadLoad : public ForceTerm {
 public:
  std::vector<int> particles;
  std::vector<Eigen::Vector3d> forces;
  double factor = 1.0; ///< load multiplier (set by a LoadApplier)
  std::string name() const override { return "mock_dead_load"; }
  double energy(const Positions& x) const override {
    double e = 0.0;
    for (std::size_t k = 0; k < particles.size(); ++k)
      e -= factor * forces[k].dot(x.col(particles[k]));
    return e;
  }
  void add_forces(const Positions& x, Positions& f) const override {
    for (std::size_t k = 0; k < particles.size(); ++k)
      f.col(particles[k]) += factor * forces[k];
  }
  double stiffness_bound(const Positions&) const override { return 0.0; }
  bool has_hessian() const override { return true; }
  bool is_internal() const override { return false; }
};

} // namespace mesowall::dpd::testing
