/// @file test_calibration.cc
/// @brief Calibration of wlc_pow (conventions §4.4): the bounded Nelder-Mead minimiser on functions
/// with known minima, recovery of known (k_a, l_max/l0) from a target made by a Cauchy-Born law
/// with those parameters, the fit to the GOH membrane (reported, and its case file), and the error
/// budget (discretization, model form, total).

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/cauchy_born.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

using namespace mesowall;
using namespace mesowall::compare;

namespace {

/// The table-1 open tube (fig. 3) at α, wlc_pow matrix, 0-20 kPa in 10 steps.
Case tube_case(double alpha_deg) {
  Case c;
  c.name = "calibration_test_tube";
  c.geometry.kind = dpd::GeometryConfig::Kind::tube;
  c.geometry.radius = 4.745;
  c.geometry.length = 15.4917;
  c.geometry.thickness = 0.43;
  c.fibres.alpha_deg = alpha_deg;
  c.matrix.model = dpd::MatrixConfig::Model::wlc_pow;
  c.geometry.l0 = 1.485;
  c.fibres.l0 = 1.484;
  c.loading.protocol = Protocol::pressure;
  c.loading.max_load = 20.0;
  c.loading.n_steps = 10;
  return c;
}

/// calibrate() of the table-1 α = 30° tube, computed once for the tests that need it.
const CalibrationResult& tube_a30_calibration() {
  static const CalibrationResult r = [] {
    const auto t0 = std::chrono::steady_clock::now();
    CalibrationResult out = calibrate(tube_case(30.0));
    std::cout << "[calibration] tube a30 against GOH: " << out.summary() << "  ("
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s)\n";
    return out;
  }();
  return r;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

TEST(MinimizeBounded, FindsTheRosenbrockMinimumInsideTheBox) {
  auto f = [](const std::vector<double>& x) {
    return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
  };
  MinimizeOptions o;
  o.max_evaluations = 2000;
  o.x_tolerance = 1e-9;
  o.f_tolerance = 1e-16;
  const auto r = minimize_bounded(f, {-1.2, 1.0}, {-2.0, -2.0}, {2.0, 2.0}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-3);
  EXPECT_NEAR(r.x[1], 1.0, 2e-3);
  EXPECT_LT(r.f, 1e-6);
}

TEST(MinimizeBounded, StopsOnTheBoxWhenTheMinimumIsOutside) {
  // Unconstrained minimum (-1, 3); on [0, 2]^2 the minimum is the corner (0, 2).
  int outside = 0;
  auto f = [&](const std::vector<double>& x) {
    if (x[0] < 0.0 || x[0] > 2.0 || x[1] < 0.0 || x[1] > 2.0)
      ++outside;
    return std::pow(x[0] + 1.0, 2) + std::pow(x[1] - 3.0, 2);
  };
  const auto r = minimize_bounded(f, {1.0, 1.0}, {0.0, 0.0}, {2.0, 2.0});
  EXPECT_NEAR(r.x[0], 0.0, 1e-4);
  EXPECT_NEAR(r.x[1], 2.0, 1e-4);
  EXPECT_EQ(outside, 0) << "objective evaluated outside the box";
}

TEST(Calibration, RecoversKnownParametersFromACauchyBornTarget) {
  // Target: the Cauchy-Born membrane of the same lattice with k_a = 25 kPa, l_max/l0 = 2.5 along
  // the case's load path (0-20 kPa, λθ and λz). The fit starts from the case's (7.64, 5).
  Case c = tube_case(30.0);
  Case truth = c;
  truth.matrix.k_a = 25.0;
  truth.matrix.l_max_ratio = 2.5;
  const Table target = case_membrane_table(truth, CauchyBornMembrane(truth));
  // The target differs from the start by much more than the tolerance below.
  const Table start = case_membrane_table(c, CauchyBornMembrane(c));
  const int it = target.find("lambda_theta");
  ASSERT_GE(it, 0);
  EXPECT_GT(std::abs(target.rows.back()[it] - start.rows.back()[it]), 1e-3);

  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationResult r = calibrate_to(c, target);
  std::cout << "[calibration] recovered k_a " << r.k_a << " (25), l_max/l0 " << r.l_max_ratio
            << " (2.5), max error " << r.error_initial << " -> " << r.error_calibrated << ", "
            << r.n_evaluations << " sweeps, " << seconds_since(t0) << " s\n";
  EXPECT_NEAR(r.k_a, 25.0, 0.02 * 25.0);
  EXPECT_NEAR(r.l_max_ratio, 2.5, 0.02 * 2.5);
  EXPECT_LT(r.error_calibrated, 1e-4);
  EXPECT_GT(r.error_initial, 1e-3);
}

TEST(Calibration, FitToTheGohMembraneItsCaseFileAndErrorBudget) {
  const Case c = tube_case(30.0);
  const CalibrationResult& r = tube_a30_calibration();
  // The fitted parameters are inside the box and do not do worse than the case's own (which the
  // fit evaluates first).
  EXPECT_LE(r.error_calibrated, r.error_initial + 1e-12);
  EXPECT_LE(r.rms_calibrated, r.rms_initial + 1e-12);
  EXPECT_GE(r.k_a, 0.0);
  EXPECT_GE(r.l_max_ratio, 1.3);
  EXPECT_LE(r.l_max_ratio, 10.0);
  // The reported remaining error is that of an independent sweep of the calibrated case.
  const Case cc = calibrated_case(c, r);
  const Table goh = case_membrane_table(c, goh_membrane_law(c));
  const Table cb = case_membrane_table(cc, CauchyBornMembrane(cc));
  double e = 0.0;
  for (const char* q : {"lambda_theta", "lambda_z"}) {
    const auto a = cb.column(q), b = goh.column(q);
    for (std::size_t k = 0; k < a.size(); ++k)
      e = std::max(e, std::abs(a[k] - b[k]) / std::abs(b[k]));
  }
  EXPECT_NEAR(e, r.error_calibrated, 1e-7);

  // The calibrated case file parses and carries the fitted values.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "mesowall_test_calibration";
  fs::create_directories(dir);
  const fs::path src = fs::path(MESOWALL_SOURCE_DIR) / "cases" /
                       "tube_a30_wlc_pow.prm";
  Case from_file = parse_case_file(src.string());
  write_calibrated_case_file(from_file, r, (dir / "calibrated.prm").string());
  const Case back = parse_case_file((dir / "calibrated.prm").string());
  EXPECT_NEAR(back.matrix.k_a, r.k_a, 1e-6 * std::max(1.0, r.k_a));
  EXPECT_NEAR(back.matrix.l_max_ratio, r.l_max_ratio, 1e-6 * r.l_max_ratio);
  EXPECT_EQ(back.name, from_file.name);
  EXPECT_EQ(back.loading.n_steps, from_file.loading.n_steps);
  fs::remove_all(dir);

  // The error budget with both parameter sets (no DPD tables here: model form only); the
  // calibrated row's model form is the calibration's remaining error.
  const auto t1 = std::chrono::steady_clock::now();
  const auto rows = error_budget_paper_and_calibrated(c, nullptr, nullptr, &tube_a30_calibration());
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    std::cout << "[error budget] " << row.parameters << " k_a " << row.k_a << " l_max/l0 "
              << row.l_max_ratio << " " << row.quantity << ": model form " << row.model_form
              << "\n";
    EXPECT_TRUE(std::isfinite(row.model_form)); // reported, never asserted small
  }
  std::cout << "[error budget] " << seconds_since(t1) << " s\n";
  EXPECT_EQ(rows[0].parameters, "paper");
  EXPECT_EQ(rows[2].parameters, "calibrated");
  EXPECT_NEAR(std::max(rows[2].model_form, rows[3].model_form), r.error_calibrated, 1e-7);
  EXPECT_LE(std::max(rows[2].model_form, rows[3].model_form),
            std::max(rows[0].model_form, rows[1].model_form) + 1e-12);
}

TEST(ErrorBudget, NeoHookeanHasNoModelFormErrorAndTheTermsAdd) {
  Case c = tube_case(40.0);
  c.matrix.model = dpd::MatrixConfig::Model::neo_hookean;
  c.fibres.l0 = 1.440;
  // A stand-in "DPD" table: the GOH membrane with λθ scaled by 1.01 (a known 1 % discretization
  // error against a Cauchy-Born membrane that equals the GOH membrane).
  const auto none = error_budget(c, nullptr);
  ASSERT_EQ(none.size(), 2u);
  for (const auto& r : none) {
    EXPECT_LT(r.model_form, 1e-6) << r.quantity;
    EXPECT_TRUE(std::isnan(r.discretization));
  }
  Table goh = case_membrane_table(c, goh_membrane_law(c));
  Table fake = goh;
  const int it = fake.find("lambda_theta");
  for (auto& row : fake.rows)
    row[it] *= 1.01;
  const auto rows = error_budget(c, &fake);
  for (const auto& r : rows) {
    const double expect = r.quantity == "lambda_theta" ? 0.01 : 0.0;
    EXPECT_NEAR(r.discretization, expect, 1e-6) << r.quantity;
    EXPECT_NEAR(r.total, expect, 1e-6) << r.quantity;
  }
  // A DPD run that stopped half-way has no error over the load path (NaN), not a small one.
  fake.rows.resize(fake.rows.size() / 2);
  for (const auto& r : error_budget(c, &fake)) {
    EXPECT_TRUE(std::isnan(r.discretization)) << r.quantity;
    EXPECT_TRUE(std::isnan(r.total)) << r.quantity;
    EXPECT_LT(r.model_form, 1e-6) << r.quantity;
  }
}
