/// @file test_sweep.cc
/// @brief The verification sweep's draws: reproducible, inside the documented parameter space,
/// and each load sized to the case's limit (checked with the membrane solved here, not by the
/// sweep's own sizing code); the percentile used in its statistics.

#include "mesowall/compare/sweep.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/membrane.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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
  int tubes = 0, sheets = 0, wlc = 0, four = 0, open = 0, fixed = 0, force = 0;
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
    const double a = c.fibres.alpha_deg * M_PI / 180.0;
    const double E = l1 * l1 * std::sin(a) * std::sin(a) + l2 * l2 * std::cos(a) * std::cos(a) - 1;
    double expo = E > 0 ? c.fibres.diagonal.k2 * E * E : 0.0;
    if (c.fibres.layout == dpd::FibreConfig::Layout::four_fibre) {
      const double Ec = l1 * l1 - 1, Ea = l2 * l2 - 1;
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
