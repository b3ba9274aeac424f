// Peel test: energy audit over whole runs, broken-bond energies, peel force against the energy
// balance of a T-peel (conventions §3 "Delamination", paper §2.4.2).
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::dpd;

namespace {
const PeelRun& strip_run() {
  static const PeelRun run = run_peel_seed(peel_test::small_matrix_strip(), 1);
  return run;
}
} // namespace

TEST(PeelEnergyAudit, DriveWorkEqualsStoredBrokenDissipatedAndKineticWithin2Percent) {
  const PeelRun& r = strip_run();
  const EnergyAudit& a = r.audit;
  ASSERT_TRUE(r.fully_released);
  ASSERT_GT(a.drive_work, 0.0);
  const double rhs = (a.potential - a.potential0) + a.broken + a.dissipated + a.drag_dissipated +
                     (a.kinetic - a.kinetic0);
  std::printf(
      "audit: W %.4e, U %.3e, broken %.3e, DPD %.3e, drag %.3e, K %.3e, residual %.2e (%.4f%%)\n",
      a.drive_work, a.potential - a.potential0, a.broken, a.dissipated, a.drag_dissipated,
      a.kinetic - a.kinetic0, a.residual(), 100 * a.residual() / a.drive_work);
  EXPECT_NEAR(rhs, a.drive_work, 0.02 * a.drive_work);
  EXPECT_GE(a.dissipated, 0.0);
  EXPECT_GE(a.drag_dissipated, 0.0);
  // the audit is also closed row by row (whole run so far)
  const auto w = r.table.column("drive_work_mJ");
  const auto res = r.table.column("audit_residual_mJ");
  for (std::size_t i = 1; i < w.size(); ++i)
    EXPECT_LE(std::abs(res[i]), 0.02 * std::abs(w[i]) + 1e-12) << "row " << i;
}

TEST(PeelEnergyAudit, BrokenBondEnergyIsThatOfTheBondsAtTheirCriticalExtension) {
  // Independent reference: sum over all bonds of k_b l_crit_b^2 / 2 from the same seeded draws.
  const auto c = peel_test::small_matrix_strip();
  const PeelScene ps = build_peel_scene(c, 1);
  double e_crit = 0.0, area = 0.0;
  for (std::size_t b = 0; b < ps.bonds->n_bonds(); ++b) {
    e_crit += 0.5 * ps.bonds->k(b) * ps.bonds->l_crit(b) * ps.bonds->l_crit(b);
    area += ps.bond_area[b];
  }
  const PeelRun& r = strip_run();
  ASSERT_EQ(r.n_broken, static_cast<long>(ps.bonds->n_bonds()));
  EXPECT_NEAR(r.broken_area, area, 1e-12 * area);
  // every bond breaks just beyond l_crit: energy at least the critical one, and a few % above
  EXPECT_GE(r.audit.broken, e_crit);
  EXPECT_LE(r.audit.broken, 1.10 * e_crit);
  EXPECT_NEAR(r.interface_toughness, e_crit / area, 0.10 * e_crit / area);
}

TEST(PeelForce, WorkOfTheForceColumnMatchesTheAuditAndExceedsTheEnergyBalanceValue) {
  const PeelRun& r = strip_run();
  const auto f = r.table.column("peel_force_per_width_mN_per_mm");
  const auto d = r.table.column("grip_displacement_mm");
  const auto w = r.table.column("drive_work_mJ");
  // both grips work: W = 2 b sum F_mean dd (interval-mean forces, trapezoid-free)
  double work = 0.0;
  for (std::size_t i = 1; i < f.size(); ++i)
    work += 2.0 * 1.0 * f[i] * (d[i] - d[i - 1]);
  const double width = 1.0;
  EXPECT_NEAR(work * width, w.back(), 0.02 * w.back());
  // steady state: the middle of the strip
  const auto a = r.table.column("delamination_length_mm");
  const double lo = a.front() + 0.3, hi = a.back() - 0.3;
  const double f_ss = mean_peel_force(r.table, lo, hi);
  const double f_eb = t_peel_energy_balance_force(r.interface_toughness);
  std::printf("steady peel force %.4e mN/mm, energy-balance value G/2 %.4e mN/mm, ratio %.2f\n",
              f_ss, f_eb, f_ss / f_eb);
  // dissipation is never negative: the force cannot fall below the energy-balance value (this
  // drive is fast, v ~ 2 c_t: the excess is the arms' kinetic energy and its dissipation)
  EXPECT_GE(f_ss, 0.9 * f_eb);
}

namespace {
/// A short strip whose quasi-static run is cheap: stiffer, longer-reaching bonds than table 4 (a
/// faster arm wave speed c_t) and a light drag.
PeelConfig quasi_static_strip(double ratio) {
  auto c = peel_test::small_matrix_strip();
  c.width = 0.6;
  c.length = 1.2;
  c.k_mm_mean = 0.04;
  c.k_mm_sd = 0.004;
  c.l_crit_mean = 0.05;
  c.l_crit_sd = 0.0125;
  c.quasi_static_ratio = ratio; // grip speed = ratio * c_t
  c.drag_factor = 0.5;
  c.grip_drag_factor = 0.5;
  return c;
}
} // namespace

// Energy balance of a T-peel with (nearly) inextensible arms: each grip travels as far as the
// front advances, so 2 F b da = G b da, F = G/2, with G the broken-bond energy per area summed
// as the bonds break. Reached when the grips move slowly against the arms' transverse wave speed
// c_t = sqrt(T / rho_A); the excess falls as the drive slows down.
TEST(PeelForce, QuasiStaticSteadyForceIsTheEnergyBalanceValueWithin10Percent) {
  double previous_excess = 0.0;
  for (double ratio : {0.04, 0.01}) {
    const PeelRun r = run_peel_seed(quasi_static_strip(ratio), 7);
    ASSERT_TRUE(r.fully_released);
    const auto a = r.table.column("delamination_length_mm");
    const double lo = a.front(), hi = a.back();
    const double f_ss = mean_peel_force(r.table, lo + 0.2 * (hi - lo), lo + 0.8 * (hi - lo));
    // G from the bonds as they broke (independent of the force column): energy / area
    const double f_eb = t_peel_energy_balance_force(r.audit.broken / r.broken_area);
    const double excess = f_ss / f_eb - 1.0;
    std::printf("v = %.2f c_t: steady force %.4e, G/2 %.4e mN/mm, ratio %.3f (%ld steps, %.2f s "
                "CPU)\n",
                ratio, f_ss, f_eb, f_ss / f_eb, r.n_steps, r.cpu_seconds);
    EXPECT_LT(std::abs(r.audit.residual()), 0.02 * r.audit.drive_work);
    if (ratio == 0.01) {
      EXPECT_NEAR(f_ss, f_eb, 0.10 * f_eb);
      EXPECT_LT(excess, previous_excess); // converging to the energy balance as v -> 0
    }
    previous_excess = excess;
  }
}
