/// @file test_convergence_fit.cc
/// @brief Order fits, pairwise rates, error norms and the minimiser, against closed forms.

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/convergence.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mesowall;
using namespace mesowall::compare;

TEST(ConvergenceFit, RecoversExactPowerLaw) {
  std::vector<double> h{0.8, 0.4, 0.2, 0.1}, e;
  for (double x : h)
    e.push_back(3.0 * std::pow(x, 2.0));
  const OrderFit f = fit_order(h, e);
  EXPECT_NEAR(f.order, 2.0, 1e-12);
  EXPECT_NEAR(f.constant, 3.0, 1e-12);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  const auto r = pairwise_orders(h, e);
  EXPECT_TRUE(std::isnan(r[0]));
  for (std::size_t i = 1; i < r.size(); ++i)
    EXPECT_NEAR(r[i], 2.0, 1e-12);
}

TEST(ConvergenceFit, LeastSquaresSlopeOfNoisyDataMatchesNormalEquations) {
  // log e = log C + p log h + noise: compare with the 2x2 normal equations solved by hand.
  std::vector<double> h{1.0, 0.5, 0.25, 0.125}, e{1.1, 0.24, 0.071, 0.0149};
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double n = 4.0;
  const double p = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(fit_order(h, e).order, p, 1e-12);
  EXPECT_LT(fit_order(h, e).r_squared, 1.0);
}

TEST(ConvergenceFit, SkipsNonPositiveErrorsAndRejectsTooFewPoints) {
  EXPECT_NEAR(fit_order({1.0, 0.5, 0.25}, {0.0, 0.25, 0.0625}).order, 2.0, 1e-12);
  EXPECT_THROW(fit_order({1.0, 0.5}, {1.0, 0.0}), std::invalid_argument);
}

TEST(ErrorNorms, InterpolatesReferenceOntoModelLoads) {
  Table ref{{"P_kPa", "lambda_theta"}, {}};
  ref.add_row({0.0, 1.0});
  ref.add_row({10.0, 2.0});
  Table model{{"P_kPa", "lambda_theta"}, {}};
  model.add_row({5.0, 1.515}); // reference 1.5 at 5 kPa: 1% off
  model.add_row({20.0, 9.0});  // outside the reference: skipped
  EXPECT_NEAR(interpolate_column(ref, "lambda_theta", 2.5), 1.25, 1e-14);
  EXPECT_NEAR(max_error(model, ref, "lambda_theta"), 0.01, 1e-12);
  // Range norm: difference 0.015 over a range of 1.
  EXPECT_NEAR(max_error(model, ref, "lambda_theta", ErrorNorm::range), 0.015, 1e-12);
  EXPECT_TRUE(std::isnan(max_error(model, ref, "lambda_z")));
}

TEST(ConvergenceStudyTable, TextTableHasRatesAndFittedOrder) {
  ConvergenceStudy s;
  s.name = "synthetic";
  s.size_label = "particles";
  for (int k = 0; k < 4; ++k) {
    ConvergenceLevel l;
    l.level = k;
    l.h = std::pow(0.5, k);
    l.n_unknowns = 100L << (2 * k);
    l.errors["lambda_theta"] = 0.02 * l.h * l.h;
    s.levels.push_back(l);
  }
  EXPECT_NEAR(s.fit("lambda_theta").order, 2.0, 1e-12);
  const std::string t = s.text_table();
  EXPECT_NE(t.find("2.00"), std::string::npos) << t;
  const Table tab = s.to_table();
  EXPECT_EQ(tab.rows.size(), 4u);
  EXPECT_EQ(tab.columns.back(), "error_lambda_theta");
}

TEST(MinimizeBounded, FindsRosenbrockMinimum) {
  auto rosen = [](const std::vector<double>& x) {
    return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
  };
  MinimizeOptions o;
  o.max_evaluations = 2000;
  o.x_tolerance = 1e-9;
  const auto r = minimize_bounded(rosen, {-1.2, 1.0}, {-2, -2}, {2, 2}, o);
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 1.0, 1e-4);
}

TEST(MinimizeBounded, StopsOnTheBoundWhenTheMinimumIsOutside) {
  // Unconstrained minimum at (3, -1); box [0,2] x [0,2]: constrained minimum (2, 0).
  auto q = [](const std::vector<double>& x) {
    return std::pow(x[0] - 3, 2) + std::pow(x[1] + 1, 2);
  };
  const auto r = minimize_bounded(q, {1, 1}, {0, 0}, {2, 2});
  EXPECT_NEAR(r.x[0], 2.0, 1e-5);
  EXPECT_NEAR(r.x[1], 0.0, 1e-5);
  for (double v : r.x) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 2.0);
  }
}
