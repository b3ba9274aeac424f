/// @file test_cohesive_law.cc
/// @brief The homogenised bond-bundle cohesive law: toughness against the quadrature of the
/// traction and against sampled bonds, peak against a scan, tangent by finite differences,
/// irreversibility (damaged secant unloading, reloading rejoins the virgin curve).

#include "mesowall/continuum/cohesive_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace mesowall::continuum;

namespace {
BondPopulation tissue_like() {
  BondPopulation b;
  b.k_mean = 7.0;
  b.k_sd = 0.7;
  b.l_crit_mean = 0.7;
  b.l_crit_sd = 0.175;
  b.bond_area = 0.0367;
  return b;
}
/// ∫_0^dmax T(δ, δ) dδ on monotonic opening, composite Simpson.
double monotonic_work(const CohesiveLaw& law, double dmax, int n) {
  const double h = dmax / n;
  double s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double d = i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    s += w * law.evaluate(d, d).traction;
  }
  return s * h / 3.0;
}
} // namespace

TEST(CohesiveLaw, MonotonicWorkIsTheToughnessAndMatchesSampledBonds) {
  for (double sd_frac : {0.1, 0.25, 1.0}) {
    BondPopulation b = tissue_like();
    b.l_crit_sd = sd_frac * b.l_crit_mean;
    const CohesiveLaw law(b);
    const double G = law.toughness();
    EXPECT_NEAR(monotonic_work(law, law.full_failure_opening(), 20000), G, 1e-7 * G) << sd_frac;
    // The DPD draw: both normals redrawn until positive, every bond breaks at its l_crit with
    // energy k l²/2; the mean per bond area is G.
    std::mt19937_64 rng(7);
    std::normal_distribution<double> nk(b.k_mean, b.k_sd), nl(b.l_crit_mean, b.l_crit_sd);
    auto draw = [&](std::normal_distribution<double>& n) {
      double x;
      do
        x = n(rng);
      while (x <= 0.0);
      return x;
    };
    const int N = 400000;
    double e = 0.0;
    for (int i = 0; i < N; ++i) {
      const double k = draw(nk), l = draw(nl);
      e += 0.5 * k * l * l;
    }
    EXPECT_NEAR(e / N / b.bond_area, G, 0.01 * G) << sd_frac;
  }
}

TEST(CohesiveLaw, PeakTractionIsTheMaximumOfTheMonotonicCurve) {
  const CohesiveLaw law(tissue_like());
  double best = 0.0, at = 0.0;
  for (int i = 1; i <= 200000; ++i) {
    const double d = law.full_failure_opening() * i / 200000.0;
    const double t = law.evaluate(d, d).traction;
    if (t > best) {
      best = t;
      at = d;
    }
  }
  EXPECT_NEAR(law.peak_traction(), best, 1e-8 * best);
  EXPECT_NEAR(law.peak_opening(), at, 1e-4 * at);
  // Without l_crit scatter the peak is k l_crit / A (the bond's strength per area), at l_crit.
  BondPopulation b = tissue_like();
  b.l_crit_sd = 0.0;
  const CohesiveLaw brittle(b);
  EXPECT_NEAR(brittle.peak_traction(), brittle.k_mean_truncated() * 0.7 / 0.0367, 1e-12);
  EXPECT_NEAR(brittle.toughness(), brittle.k_mean_truncated() * 0.49 / (2 * 0.0367), 1e-12);
}

TEST(CohesiveLaw, TangentMatchesFiniteDifferencesOnEveryBranch) {
  const CohesiveLaw law(tissue_like());
  const double h = 1e-7;
  // loading (history follows δ), unloading below a committed history, contact.
  for (double d : {0.05, 0.4, 0.62, 0.7, 0.85, 1.1}) {
    const double fd =
        (law.evaluate(d + h, 0.0).traction - law.evaluate(d - h, 0.0).traction) / (2 * h);
    EXPECT_NEAR(law.evaluate(d, 0.0).tangent, fd, 1e-6 * std::abs(fd) + 1e-6) << "loading " << d;
    const double dm = 1.5 * d;
    const double fu =
        (law.evaluate(d + h, dm).traction - law.evaluate(d - h, dm).traction) / (2 * h);
    EXPECT_NEAR(law.evaluate(d, dm).tangent, fu, 1e-6 * std::abs(fu) + 1e-6) << "unloading " << d;
  }
  const double fc = (law.evaluate(-0.01 + h, 0.5).traction - law.evaluate(-0.01 - h, 0.5).traction) /
                    (2 * h);
  EXPECT_NEAR(law.evaluate(-0.01, 0.5).tangent, fc, 1e-6 * fc);
}

TEST(CohesiveLaw, DamageIsIrreversible) {
  const CohesiveLaw law(tissue_like());
  const double d1 = 0.8; // past the peak: part of the bonds broken
  const CohesiveLaw::Value v1 = law.evaluate(d1, 0.0);
  EXPECT_DOUBLE_EQ(v1.history, d1);
  EXPECT_LT(law.survival(d1), 0.9);
  // Unloading: linear through the origin on the damaged secant, below the virgin curve.
  for (double d : {0.1, 0.4, 0.7}) {
    const CohesiveLaw::Value u = law.evaluate(d, v1.history);
    EXPECT_DOUBLE_EQ(u.history, d1); // closing never heals
    EXPECT_NEAR(u.traction, v1.traction * d / d1, 1e-12 * v1.traction);
    EXPECT_LT(u.traction, law.evaluate(d, 0.0).traction);
  }
  // Reloading past d1 rejoins the virgin curve.
  EXPECT_DOUBLE_EQ(law.evaluate(0.9, d1).traction, law.evaluate(0.9, 0.0).traction);
  // A load-unload cycle to d1 dissipates the virgin work minus the stored energy.
  const double work = monotonic_work(law, d1, 20000);
  const double stored = law.stored_energy(d1, d1);
  EXPECT_NEAR(stored, 0.5 * v1.traction * d1, 1e-12);
  EXPECT_GT(work - stored, 0.0);
  // Fully broken: no traction in opening, contact still resists closing.
  const double dfail = law.full_failure_opening();
  EXPECT_LT(law.evaluate(0.3, dfail).traction, 1e-12 * law.peak_traction());
  EXPECT_LT(law.evaluate(-0.01, dfail).traction, 0.0);
}

TEST(CohesiveLaw, BondsFromInterfaceReproduceItsPeakAndToughness) {
  // Without scatter the closed form l = 2G/T, k = T² A/(2G); with scatter the homogenised law
  // (not the single bond) carries the prescribed peak and G.
  const BondPopulation b0 = bonds_from_interface(51.0, 140.1, 0.0, 0.0, 0.0367);
  EXPECT_NEAR(b0.l_crit_mean, 2 * 51.0 / 140.1, 1e-12);
  EXPECT_NEAR(b0.k_mean, 140.1 * 140.1 * 0.0367 / (2 * 51.0), 1e-12);
  for (double cv_l : {0.02, 0.2, 0.5}) {
    const BondPopulation b = bonds_from_interface(76.0, 140.1, 0.1, cv_l, 0.0367);
    const CohesiveLaw law(b);
    EXPECT_NEAR(law.peak_traction(), 140.1, 1e-9 * 140.1) << cv_l;
    EXPECT_NEAR(law.toughness(), 76.0, 1e-9 * 76.0) << cv_l;
    EXPECT_NEAR(b.l_crit_sd / b.l_crit_mean, cv_l, 1e-12);
    EXPECT_GT(b.l_crit_mean, 0.0);
  }
}
