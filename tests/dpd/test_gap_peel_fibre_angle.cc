// Paper figure 7: "the 30 deg peel force exceeds the 60 deg one", asked here of the interface
// mechanics (quasi-static, paired seeds). On the paper's own figure-7 cases (inertial drive) the
// claim holds: tests/compare/test_long_peel_figure7.cc (label long).
// Label "gap" (not in the default run): the claim does NOT hold here. Measured (3 paired seeds,
// ~56 s CPU): 30 deg 0.940, 60 deg 0.948 mN/mm, paired ratio 0.9917 +- 0.0062, while the energy
// balance with the measured arm strains (eps 0.126 vs 0.195) predicts 1.033; both forces are
// ~1.15 x their energy-balance value. See docs/peel.md.
//
// Why it can hold in this model: in a T-peel the energy balance with extensible arms is, per
// unit width and per unit advance of the front, 2 F lambda = G + 2 w(lambda) (each grip moves
// lambda = 1 + eps per unit of peeled length, each arm stores w per unit reference area). For a
// linear arm (w = F eps / 2) this is
//     F = G / (2 (1 + eps/2)),
// so at equal G the stiffer arm gives the higher force. The arms are in uniaxial tension along
// the pulling direction y: at 60 deg from y the fibres go slack under the lateral contraction and
// only the matrix carries the load (eps ~ F / (3 mu0 h)); at 30 deg the fibres are stretched and
// stiffen the arm many times over. The effect is eps/2: ~1e-6 at table 4 (G/2 ~ 4e-6 mN/mm
// against 3 mu0 h ~ 5.7 mN/mm), so it is measured here on a strip with a tough interface
// (G/2 ~ 0.3 mN/mm, eps_60 of several %) driven quasi-statically (v << c_t).
//
// Paired seeds: the bond draws are indexed by matrix particle, so seed s gives the same k_mm and
// l_crit for both angles; only the arms differ. Reference (independent of the force column):
// G from the energies of the bonds as they broke, eps from the arm geometry (arm_stretch).
#include "test_peel_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace mesowall::dpd;

namespace {

/// 0.6 x 3.6 mm two-layer strip (l0 0.2) with table-4 fibres at alpha from y and a tough,
/// long-reaching interface: k_mm = 0.1 mN/mm (0.05 mu0 h), l_crit = 0.85 mm (~4 l0), SDs 10 % and
/// 25 % as table 4. The bonds are compliant against the membranes (k_mm << mu0 h (l_crit/l0)^2),
/// so the front's load spreads over several rows (with stiff, short bonds the force is instead
/// their strength, ~k_mm l_crit per bond row: 10 x G/2 measured with k_mm 16, l_crit 0.05), and
/// G/2 ~ 0.87 mN/mm stretches the arms by 10-20 %. Grips at 0.01 c_t (the same for both angles).
PeelConfig tough_strip(double alpha_deg) {
  auto c = peel_test::small_fibre_strip(alpha_deg);
  c.width = 0.6;
  c.length = 3.6;
  c.k_mm_mean = 0.1;    // mN/mm
  c.k_mm_sd = 0.01;     // 10 %
  c.l_crit_mean = 0.85; // mm
  c.l_crit_sd = 0.2125; // 25 %
  c.quasi_static_ratio = 0.01; // grip speed / c_t, c_t from the mean bond: equal for both angles
  c.drag_factor = 0.5;
  c.grip_drag_factor = 0.5;
  c.n_output_rows = 100;
  return c;
}

struct Steady {
  double force = 0.0;   ///< mean peel force per width over the steady rows (mN/mm)
  double stretch = 0.0; ///< mean arm stretch over the same rows
  double g = 0.0;       ///< broken-bond energy per broken area (mJ/mm^2)
  double cpu = 0.0;
};

Steady steady_part(const PeelRun& r) {
  const auto a = r.table.column("delamination_length_mm");
  const auto f = r.table.column("peel_force_per_width_mN_per_mm");
  const auto l = r.table.column("arm_stretch");
  const double lo = a.front(), hi = a.back();
  const double a0 = lo + 0.3 * (hi - lo), a1 = lo + 0.8 * (hi - lo);
  Steady s;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] >= a0 && a[i] <= a1 && l[i] > 0.0) {
      s.force += f[i];
      s.stretch += l[i];
      ++n;
    }
  if (n > 0) {
    s.force /= n;
    s.stretch /= n;
  }
  s.g = r.audit.broken / r.broken_area;
  s.cpu = r.cpu_seconds;
  return s;
}

double energy_balance_force(const Steady& s) {
  const double eps = s.stretch - 1.0;
  return s.g / (2.0 * (1.0 + 0.5 * eps));
}

} // namespace

TEST(PeelFibreAngle, ThirtyDegreePeelForceExceedsSixtyOnPairedSeedsAsTheArmEnergyBalancePredicts) {
  const std::vector<std::uint64_t> seeds = {1, 2, 3};
  std::vector<Steady> s30, s60;
  for (double alpha : {30.0, 60.0}) {
    auto c = tough_strip(alpha);
    c.seeds = seeds;
    c.n_threads = 2;
    const PeelResult e = run_peel(c);
    for (const auto& r : e.runs) {
      ASSERT_TRUE(r.fully_released) << alpha << " deg, seed " << r.seed;
      EXPECT_LT(std::abs(r.audit.residual()), 0.02 * r.audit.drive_work);
      (alpha == 30.0 ? s30 : s60).push_back(steady_part(r));
    }
  }
  // the pairing: the same interface for both angles
  {
    const PeelScene a = build_peel_scene(tough_strip(30.0), seeds[0]);
    const PeelScene b = build_peel_scene(tough_strip(60.0), seeds[0]);
    ASSERT_EQ(a.bonds->n_bonds(), b.bonds->n_bonds());
    for (std::size_t k = 0; k < a.bonds->n_bonds(); ++k) {
      ASSERT_EQ(a.bonds->k(k), b.bonds->k(k));
      ASSERT_EQ(a.bonds->l_crit(k), b.bonds->l_crit(k));
    }
  }
  const double n = static_cast<double>(seeds.size());
  double f30 = 0, f60 = 0, e30 = 0, e60 = 0, p30 = 0, p60 = 0, g30 = 0, g60 = 0, cpu = 0;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    f30 += s30[k].force / n;
    f60 += s60[k].force / n;
    e30 += (s30[k].stretch - 1.0) / n;
    e60 += (s60[k].stretch - 1.0) / n;
    p30 += energy_balance_force(s30[k]) / n;
    p60 += energy_balance_force(s60[k]) / n;
    g30 += s30[k].g / n;
    g60 += s60[k].g / n;
    cpu += s30[k].cpu + s60[k].cpu;
    std::printf("seed %lu: 30 deg F %.5f eps %.4f G %.5f | 60 deg F %.5f eps %.4f G %.5f | "
                "F30/F60 %.4f\n",
                static_cast<unsigned long>(seeds[k]), s30[k].force, s30[k].stretch - 1.0,
                s30[k].g, s60[k].force, s60[k].stretch - 1.0, s60[k].g,
                s30[k].force / s60[k].force);
  }
  // seed-to-seed spread of the forces (unpaired) and of the paired ratio
  double sd30 = 0, sd60 = 0, rm = 0, rsd = 0;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    sd30 += std::pow(s30[k].force - f30, 2) / (n - 1);
    sd60 += std::pow(s60[k].force - f60, 2) / (n - 1);
    rm += s30[k].force / s60[k].force / n;
  }
  for (std::size_t k = 0; k < seeds.size(); ++k)
    rsd += std::pow(s30[k].force / s60[k].force - rm, 2) / (n - 1);
  sd30 = std::sqrt(sd30);
  sd60 = std::sqrt(sd60);
  rsd = std::sqrt(rsd);
  const double ratio = f30 / f60, predicted = p30 / p60;
  std::printf("ensemble means: 30 deg %.5f +- %.5f (eps %.4f, G/2 %.5f, energy balance %.5f), "
              "60 deg %.5f +- %.5f (eps %.4f, G/2 %.5f, energy balance %.5f) mN/mm\n"
              "F30/F60 = %.4f (paired ratio %.4f +- %.4f); energy balance with the measured arm "
              "strains: %.4f; CPU %.1f s\n",
              f30, sd30, e30, 0.5 * g30, p30, f60, sd60, e60, 0.5 * g60, p60, ratio, rm, rsd,
              predicted, cpu);
  // the claim, on the ensemble means, beyond the seed-to-seed spread of the paired ratio
  EXPECT_GT(f30, f60);
  EXPECT_GT(rm - 1.0, 3.0 * rsd / std::sqrt(n));
  // the cause the energy balance names: the 60 deg arm stretches more (its fibres go slack), at
  // equal toughness
  EXPECT_GT(e60, 1.3 * e30);
  EXPECT_NEAR(g30 / g60, 1.0, 0.02);
  // the size: the ratio's excess over 1 within half of the energy-balance prediction's
  EXPECT_NEAR(ratio - 1.0, predicted - 1.0, 0.5 * (predicted - 1.0));
}
