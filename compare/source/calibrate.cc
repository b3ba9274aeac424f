/// @file calibrate.cc
/// @brief calibrate(): k_a and l_max/l0 of wlc_pow fitted to the GOH membrane (conventions §4.4).

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/convergence.h"
#include "mesowall/compare/metrics.h"
#include "mesowall/compare/report/report.h"
#include "mesowall/compare/pipeline/model_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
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
      if (!std::isfinite(g))
        continue; // no target there (e.g. a reference that did not converge at this load)
      const double scale = by_range ? range : std::abs(g);
      r.push_back(scale > 0.0 ? (b - g) / scale : b - g);
    }
  }
  return r;
}

Case with_parameters(const Case& c, double k_a, double l_max_ratio) {
  Case out = c;
  out.matrix.k_a = k_a;
  out.matrix.l_max_ratio = l_max_ratio;
  return out;
}

} // namespace

CalibrationResult calibrate(const Case& c, const CalibrationOptions& options) {
  if (c.matrix.model != dpd::MatrixConfig::Model::wlc_pow)
    throw std::invalid_argument("calibrate: case '" + c.name +
                                "' does not use the wlc_pow matrix (nothing to calibrate)");
  const auto t0 = std::chrono::steady_clock::now();
  const Table goh = case_membrane_table(c, goh_membrane_law(c));
  CalibrationResult res = calibrate_to(c, goh, options);
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

CalibrationResult calibrate_to(const Case& c, const Table& target,
                               const CalibrationOptions& options) {
  if (c.matrix.model != dpd::MatrixConfig::Model::wlc_pow)
    throw std::invalid_argument("calibrate: case '" + c.name +
                                "' does not use the wlc_pow matrix (nothing to calibrate)");
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationResult res;
  res.k_a_initial = c.matrix.k_a < 0.0 ? c.matrix.mu0 : c.matrix.k_a;
  res.l_max_ratio_initial = c.matrix.l_max_ratio;
  res.goh = target;
  if (target.rows.size() != c.loads().size())
    throw std::invalid_argument("calibrate: case '" + c.name + "': target has " +
                                std::to_string(target.rows.size()) + " rows, the load path " +
                                std::to_string(c.loads().size()) + " loads");

  const double ka_hi = options.k_a_max > 0.0 ? options.k_a_max : 20.0 * c.matrix.mu0;
  const std::vector<double> lo{options.k_a_min, options.l_max_ratio_min};
  const std::vector<double> hi{ka_hi, options.l_max_ratio_max};

  auto sweep = [&](double k_a, double lm) {
    const Case cc = with_parameters(c, k_a, lm);
    // The smallest window is exact too (tests/compare/test_cauchy_born_membrane.cc,
    // IndependentOfPatchSize) and the smallest patch is the cheapest.
    CauchyBornOptions o;
    o.window_periods = 1;
    const CauchyBornMembrane cb(cc, o);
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

namespace {

/// Max error of quantity q of a against the reference b (relative, or by b's range); NaN if a
/// table lacks the column, or a does not cover b's whole load path.
double max_difference(const Table& a, const Table& b, const std::string& q, bool by_range) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.rows.empty() || b.rows.empty() || a.find(q) < 0 || b.find(q) < 0)
    return nan;
  try {
    const TableDifference d = compare_tables(a, b);
    const QuantityDifference* e = d.find(q);
    if (!e || e->n_points == 0)
      return nan;
    // a must cover the reference's whole load path: a run that stopped early (e.g. a DPD run that
    // did not converge at some load) has no error over the path, it is not a small one.
    // (Rows count where the load and the quantity are both finite.)
    auto load_range = [&q](const Table& t, double& lo, double& hi) {
      const auto iq = static_cast<std::size_t>(t.find(q));
      lo = std::numeric_limits<double>::infinity();
      hi = -lo;
      for (const auto& row : t.rows)
        if (std::isfinite(row[0]) && std::isfinite(row[iq])) {
          lo = std::min(lo, row[0]);
          hi = std::max(hi, row[0]);
        }
    };
    double a_lo, a_hi, b_lo, b_hi;
    load_range(a, a_lo, a_hi);
    load_range(b, b_lo, b_hi);
    const double slack = 1e-9 * std::max(1.0, std::abs(b_hi) + std::abs(b_lo));
    if (a_lo > b_lo + slack || a_hi < b_hi - slack)
      return nan;
    if (!by_range)
      return e->max_rel;
    return e->range > 0.0 ? e->max_abs / e->range : nan;
  } catch (const std::invalid_argument&) {
    return nan;
  }
}

/// A model's table of a case in the output contract (throws if the model failed).
Table contract_table(const Case& c, Model m) {
  RunOptions o;
  o.write = false;
  const ModelResult r = run_model(c, m, o);
  if (!r.ok())
    throw std::runtime_error("error_budget: case '" + c.name + "': model " + to_string(m) + " " +
                             r.status + ": " + r.message);
  return r.table;
}

} // namespace

std::vector<ErrorBudgetRow> error_budget(const Case& c, const Table* dpd,
                                         const std::string& parameters, const Table* cauchy_born,
                                         const Table* goh) {
  const Table cb = cauchy_born ? *cauchy_born : contract_table(c, Model::cauchy_born);
  const Table ref = goh ? *goh : contract_table(c, Model::membrane);
  const bool wlc = c.matrix.model == dpd::MatrixConfig::Model::wlc_pow;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ErrorBudgetRow> out;
  for (const auto& [q, by_range] : compared_quantities(c)) {
    ErrorBudgetRow r;
    r.parameters = parameters;
    r.k_a = wlc ? (c.matrix.k_a < 0.0 ? c.matrix.mu0 : c.matrix.k_a) : 0.0;
    r.l_max_ratio = wlc ? c.matrix.l_max_ratio : 0.0;
    r.quantity = q;
    r.by_range = by_range;
    const bool have_dpd = dpd && !dpd->rows.empty();
    r.discretization = have_dpd ? max_difference(*dpd, cb, q, by_range) : nan;
    r.model_form = max_difference(cb, ref, q, by_range);
    r.total = have_dpd ? max_difference(*dpd, ref, q, by_range) : nan;
    out.push_back(r);
  }
  return out;
}

std::vector<ErrorBudgetRow> error_budget_paper_and_calibrated(const Case& c, const Table* dpd_paper,
                                                              const Table* dpd_calibrated,
                                                              const CalibrationResult* cal) {
  const Table goh = contract_table(c, Model::membrane);
  auto out = error_budget(c, dpd_paper, "paper", nullptr, &goh);
  if (c.matrix.model != dpd::MatrixConfig::Model::wlc_pow)
    return out;
  CalibrationResult own;
  if (!cal) {
    own = calibrate(c);
    cal = &own;
  }
  for (auto& r :
       error_budget(calibrated_case(c, *cal), dpd_calibrated, "calibrated", nullptr, &goh))
    out.push_back(r);
  return out;
}

std::vector<std::string> write_calibration_outputs(const Case& c, const CalibrationResult& r,
                                                   const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::vector<std::string> written;
  const fs::path d(dir);
  write_calibration_csv(r, (d / "calibration.csv").string());
  written.push_back((d / "calibration.csv").string());
  const Case cc = calibrated_case(c, r);
  const Table cb = contract_table(cc, Model::cauchy_born);
  cb.write_csv((d / "cauchy_born_calibrated.csv").string());
  written.push_back((d / "cauchy_born_calibrated.csv").string());
  auto read = [&](const char* name) -> std::optional<Table> {
    const fs::path p = d / name;
    if (!fs::exists(p))
      return std::nullopt;
    try {
      return read_csv_table(p.string());
    } catch (const std::exception&) {
      return std::nullopt;
    }
  };
  const auto dpd_paper = read("dpd.csv");
  const auto dpd_cal = read("dpd_calibrated.csv");
  const auto rows = error_budget_paper_and_calibrated(c, dpd_paper ? &*dpd_paper : nullptr,
                                                      dpd_cal ? &*dpd_cal : nullptr, &r);
  Table t;
  t.columns = {"parameters",  "quantity_index", "by_range",   "k_a",
               "l_max_ratio", "discretization", "model_form", "total"};
  const auto qs = compared_quantities(c);
  for (const auto& row : rows) {
    double qi = -1;
    for (std::size_t i = 0; i < qs.size(); ++i)
      if (qs[i].first == row.quantity)
        qi = static_cast<double>(i);
    t.add_row({row.parameters == "paper" ? 0.0 : 1.0, qi, row.by_range ? 1.0 : 0.0, row.k_a,
               row.l_max_ratio, row.discretization, row.model_form, row.total});
  }
  t.write_csv((d / "error_budget.csv").string());
  written.push_back((d / "error_budget.csv").string());
  return written;
}

} // namespace mesowall::compare
