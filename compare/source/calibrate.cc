/// @file calibrate.cc
/// @brief calibrate(): k_a and l_max/l0 of wlc_pow fitted to the GOH membrane (SPEC §4.4).

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/convergence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mesowall::compare {

namespace {

/// Relative residuals of the Cauchy-Born membrane against the GOH membrane at every load and
/// compared quantity (forces relative to the GOH range).
std::vector<double> residuals(const Case& c, const Table& goh, const Table& cb) {
  std::vector<double> r;
  for (const auto& [q, by_range] : compared_quantities(c)) {
    const int ig = goh.find(q), ic = cb.find(q);
    if (ig < 0 || ic < 0)
      continue;
    double range = 0.0;
    if (by_range) {
      const auto v = goh.column(q);
      range = *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
    }
    for (std::size_t k = 0; k < goh.rows.size() && k < cb.rows.size(); ++k) {
      const double g = goh.rows[k][static_cast<std::size_t>(ig)];
      const double b = cb.rows[k][static_cast<std::size_t>(ic)];
      const double scale = by_range ? range : std::abs(g);
      r.push_back(scale > 0.0 ? (b - g) / scale : b - g);
    }
  }
  return r;
}

Case with_parameters(const Case& c, double k_a, double l_max_ratio) {
  Case out = c;
  out.dpd.k_a = k_a;
  out.dpd.l_max_ratio = l_max_ratio;
  return out;
}

} // namespace

CalibrationResult calibrate(const Case& c, const CalibrationOptions& options) {
  if (c.dpd.matrix_model != dpd::MatrixConfig::Model::wlc_pow)
    throw std::invalid_argument("calibrate: case '" + c.name +
                                "' does not use the wlc_pow matrix (nothing to calibrate)");
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationResult res;
  res.k_a_initial = c.dpd.k_a < 0.0 ? c.material.mu0 : c.dpd.k_a;
  res.l_max_ratio_initial = c.dpd.l_max_ratio;
  res.goh = case_membrane_table(c, goh_membrane_law(c));

  const double ka_hi = options.k_a_max > 0.0 ? options.k_a_max : 20.0 * c.material.mu0;
  const std::vector<double> lo{options.k_a_min, options.l_max_ratio_min};
  const std::vector<double> hi{ka_hi, options.l_max_ratio_max};

  auto sweep = [&](double k_a, double lm) {
    const Case cc = with_parameters(c, k_a, lm);
    const CauchyBornMembrane cb(cc);
    return case_membrane_table(cc, cb);
  };
  auto objective = [&](const std::vector<double>& p) {
    ++res.n_evaluations;
    try {
      const auto r = residuals(c, res.goh, sweep(p[0], p[1]));
      double s = 0.0;
      for (double v : r)
        s += v * v;
      return r.empty() ? std::numeric_limits<double>::infinity() : s / r.size();
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity(); // e.g. WLC beyond l_max: not admissible
    }
  };

  // Coarse grid (k_a quadratic in the grid index: finer near 0), then Nelder-Mead.
  std::vector<double> best{res.k_a_initial, res.l_max_ratio_initial};
  best[0] = std::clamp(best[0], lo[0], hi[0]);
  best[1] = std::clamp(best[1], lo[1], hi[1]);
  double f_best = objective(best);
  const int g = std::max(2, options.grid);
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const double s = static_cast<double>(i) / (g - 1), t = static_cast<double>(j) / (g - 1);
      const std::vector<double> p{lo[0] + (hi[0] - lo[0]) * s * s, lo[1] + (hi[1] - lo[1]) * t};
      const double f = objective(p);
      if (f < f_best) {
        f_best = f;
        best = p;
      }
    }
  MinimizeOptions mo;
  mo.max_evaluations = options.max_evaluations;
  mo.initial_step = 0.5 / (g - 1);
  mo.x_tolerance = 1e-5;
  mo.f_tolerance = 1e-14;
  const MinimizeResult m = minimize_bounded(objective, best, lo, hi, mo);
  if (m.f <= f_best) {
    best = m.x;
    f_best = m.f;
  }
  res.k_a = best[0];
  res.l_max_ratio = best[1];

  auto stats = [&](const Table& cb, double& max_e, double& rms) {
    const auto r = residuals(c, res.goh, cb);
    max_e = 0.0;
    rms = 0.0;
    for (double v : r) {
      max_e = std::max(max_e, std::abs(v));
      rms += v * v;
    }
    rms = r.empty() ? 0.0 : std::sqrt(rms / r.size());
  };
  res.cb_initial = sweep(res.k_a_initial, res.l_max_ratio_initial);
  res.cb_calibrated = sweep(res.k_a, res.l_max_ratio);
  stats(res.cb_initial, res.error_initial, res.rms_initial);
  stats(res.cb_calibrated, res.error_calibrated, res.rms_calibrated);
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace mesowall::compare
