/// @file test_sweep.cc
/// @brief The verification sweep's draws: reproducible, inside the documented parameter space,
/// and each load sized to the case's limit (checked with the membrane solved here, not by the
/// sweep's own sizing code); the percentile used in its statistics; the table holds the errors of
/// the runs it wrote.

#include "mesowall/compare/sweep.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/membrane.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

using namespace mesowall;
using namespace mesowall::compare;

namespace {

std::vector<SweepSample> draw(int n, std::uint64_t seed) {
  SweepOptions o;
  o.n_cases = n;
  o.seed = seed;
  return draw_sweep_cases(o);
}

} // namespace

TEST(Sweep, EqualSeedsDrawEqualCasesAndCaseKDoesNotDependOnN) {
  const auto a = draw(12, 7), b = draw(12, 7), c = draw(5, 7), d = draw(12, 8);
  ASSERT_EQ(a.size(), 12u);
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_EQ(a[k].prm_text, b[k].prm_text) << k;
  for (std::size_t k = 0; k < c.size(); ++k)
    EXPECT_EQ(a[k].prm_text, c[k].prm_text) << k;
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    differ += a[k].prm_text != d[k].prm_text;
  EXPECT_EQ(differ, 12);
}

TEST(Sweep, DrawsStayInsideTheDocumentedParameterSpace) {
  const auto s = draw(80, 1);
  int tubes = 0, sheets = 0, wlc = 0, four = 0, open = 0, fixed = 0, force = 0, dispersed = 0,
      unequal = 0;
  for (const auto& x : s) {
    const Case& c = x.c;
    EXPECT_GE(c.fibres.alpha_deg, 5.0);
    EXPECT_LE(c.fibres.alpha_deg, 85.0);
    EXPECT_GE(c.matrix.mu0, 1.0);
    EXPECT_LE(c.matrix.mu0, 50.0);
    const double r1 = c.fibres.diagonal.k1 / c.matrix.mu0;
    EXPECT_GE(r1, 0.1 * (1 - 1e-5));
    EXPECT_LE(r1, 1000.0 * (1 + 1e-5));
    EXPECT_GE(c.fibres.diagonal.k2, 0.01 * (1 - 1e-5));
    EXPECT_LE(c.fibres.diagonal.k2, 600.0 * (1 + 1e-5));
    EXPECT_GT(c.loads().back(), 0.0);
    dispersed += c.fibres.kappa > 0.0;
    const double sx = c.loading.x_edge_share, sy = c.loading.y_edge_share;
    EXPECT_TRUE((sx == 1.0 && sy == 1.0) || (!c.is_tube() && sx * sy == 0.5)) << x.name;
    unequal += sx != sy;
    EXPECT_TRUE(c.fibres.kappa == 0.0 || (c.fibres.kappa >= 0.02 && c.fibres.kappa <= 0.25));
    if (c.is_tube()) {
      ++tubes;
      const double rh = c.geometry.radius / c.geometry.thickness;
      EXPECT_GE(rh, 5.0 * (1 - 1e-5));
      EXPECT_LE(rh, 50.0 * (1 + 1e-5));
      // the paper's resolution: 20 particles around
      EXPECT_NEAR(2.0 * M_PI * c.geometry.radius / c.geometry.l0, 20.0, 1e-4);
      open += x.axial == "open";
      fixed += x.axial == "fixed_stretch";
      force += x.axial == "axial_force";
    } else {
      ++sheets;
    }
    wlc += c.matrix.model == dpd::MatrixConfig::Model::wlc_pow;
    four += c.fibres.layout == dpd::FibreConfig::Layout::four_fibre;
    EXPECT_EQ(c.geometry.refinement, 0);
  }
  // every branch of the space is drawn
  EXPECT_GT(tubes, 40);
  EXPECT_GT(sheets, 5);
  EXPECT_GT(wlc, 20);
  EXPECT_GT(four, 5);
  EXPECT_GT(dispersed, 5);
  EXPECT_GT(unequal, 3);
  EXPECT_LT(dispersed, 40);
  EXPECT_GT(open, 5);
  EXPECT_GT(fixed, 5);
  EXPECT_GT(force, 5);
}

TEST(Sweep, OpenTubeLoadsReachTheTargetStrainOrTheFibreLimit) {
  // Membrane solved here at the drawn case's last load: the largest principal log strain equals
  // ln(target), or the fibre exponent k2 E^2 of a family is at its limit (then the strain is
  // below the target).
  const auto s = draw(60, 3);
  int checked = 0;
  for (const auto& x : s) {
    if (x.axial != "open")
      continue;
    const Case& c = x.c;
    const continuum::GohMembraneLaw law(continuum::GohMaterial(c.goh_parameters()),
                                        c.geometry.thickness,
                                        continuum::GohMembraneLaw::Frame::tube);
    const auto st =
        continuum::solve_tube_open(law, c.geometry.radius, c.geometry.thickness, c.loads().back());
    const double l1 = st.lambda_theta, l2 = st.lambda_z;
    const double strain =
        std::max({std::abs(std::log(l1)), std::abs(std::log(l2)), std::abs(std::log(l1 * l2))});
    const double a = c.fibres.alpha_deg * M_PI / 180.0, k = c.fibres.kappa;
    const double i1 = l1 * l1 + l2 * l2 + 1.0 / (l1 * l1 * l2 * l2);
    auto strain_of = [&](double i4) { return k * (i1 - 3) + (1 - 3 * k) * (i4 - 1); };
    const double E = strain_of(l1 * l1 * std::sin(a) * std::sin(a) + l2 * l2 * std::cos(a) * std::cos(a));
    double expo = E > 0 ? c.fibres.diagonal.k2 * E * E : 0.0;
    if (c.fibres.layout == dpd::FibreConfig::Layout::four_fibre) {
      const double Ec = strain_of(l1 * l1), Ea = strain_of(l2 * l2);
      expo = std::max({expo, Ec > 0 ? c.fibres.circumferential.k2 * Ec * Ec : 0.0,
                       Ea > 0 ? c.fibres.axial.k2 * Ea * Ea : 0.0});
    }
    const double progress = std::max(strain / std::log(x.target), expo / sweep_exponent_limit);
    EXPECT_NEAR(progress, 1.0, 1e-3) << x.name;
    EXPECT_LE(strain, std::log(x.target) * (1 + 1e-3)) << x.name;
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(Sweep, PercentileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2, 4, 5}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5}, 0.95), 4.8);
  EXPECT_DOUBLE_EQ(percentile({1, 2, NAN, 4, 5}, 1.0), 5.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

namespace {

/// Columns of a CSV file by header name (numbers only; anything else is NaN).
std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& file) {
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  for (std::stringstream h(line); std::getline(h, line, ',');)
    names.push_back(line);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(f, line)) {
    std::stringstream r(line);
    std::string v;
    for (std::size_t k = 0; k < names.size() && std::getline(r, v, ','); ++k) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      cols[names[k]].push_back(end != v.c_str() ? x : std::nan(""));
    }
  }
  return cols;
}

} // namespace

TEST(Sweep, TheTableHoldsTheErrorsOfTheRunsItWrote) {
  SweepOptions o;
  o.n_cases = 2;
  o.refine = false;
  o.fe = false;
  o.out_dir = (std::filesystem::temp_directory_path() / "mesowall_test_sweep_table").string();
  std::filesystem::remove_all(o.out_dir);
  const SweepResult r = run_sweep(o);
  const auto dir = std::filesystem::path(o.out_dir) / "sweep";
  ASSERT_EQ(r.cases.size(), 2u);
  const auto table = read_columns(dir / "sweep.csv");
  ASSERT_EQ(table.at("err_1").size(), 2u);
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    const auto& c = r.cases[k];
    ASSERT_EQ(c.status, "converged") << c.sample.name << ": " << c.cause;
    // the errors again, from the CSVs the runs wrote (same load rows in both)
    const auto dpd = read_columns(dir / "runs" / c.sample.name / "dpd.csv");
    const auto ref = read_columns(dir / "runs" / c.sample.name / (c.reference + ".csv"));
    const bool tube = c.sample.c.is_tube();
    const std::string q[2] = {tube ? "lambda_theta" : "lambda_x", tube ? "lambda_z" : "lambda_y"};
    for (int i = 0; i < 2; ++i) {
      const auto& a = dpd.at(q[i]);
      const auto& b = ref.at(q[i]);
      ASSERT_EQ(a.size(), b.size()) << c.sample.name;
      double e = 0.0;
      for (std::size_t j = 0; j < a.size(); ++j)
        e = std::max(e, std::abs(a[j] - b[j]) / std::abs(b[j]));
      const double in_table = table.at(i == 0 ? "err_1" : "err_2")[k];
      EXPECT_NEAR(in_table, e, 1e-6 * e + 1e-15) << c.sample.name << " " << q[i];
    }
  }
  std::ifstream md(dir / "sweep.md");
  const std::string section((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(section.find("| converged to the last load | 2 (100.0 %) |"), std::string::npos)
      << section;
  EXPECT_TRUE(std::filesystem::exists(dir / "sweep_errors.png"))
      << "plot_sweep.py: " << (dir / "plot_sweep.log");
  EXPECT_TRUE(std::filesystem::exists(dir / "cases" / (r.cases[0].sample.name + ".prm")));
}
