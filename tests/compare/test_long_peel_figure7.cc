// Paper figure 7 (issue 5): "the peeling force for 30 deg orientation [is] higher than that for
// the 60 deg orientation", measured on the ensemble means of the two shipped figure-7 cases,
// cases/peel_a30.prm and cases/peel_a60.prm, run in their full form (table 4, the paper's
// resolution and 10 x 10 mm patch, 5 seeds each, every seed to full release, the grips at the
// same speed for both angles). Label `long`: 2 x 5 seeds x ~55 s CPU (~5 min wall on 2 cores).
//
// The paper attributes the difference to the arms: fibres closer to the pulling direction make
// the loaded layer stiffer. The interface cannot cause it here: the bond draws are indexed by
// matrix particle, so seed s gives the same k_mm and l_crit at both angles, and the test checks
// that the energy-balance force G/2 of the two ensembles agrees. Measured (full verify, idle
// machine): 30 deg 0.03052 (seeds 0.03037-0.03059), 60 deg 0.03026 (0.03020-0.03033) mN/mm,
// +0.86 %, 5.3 standard errors of the difference.
#include "mesowall/compare/peel_case.h"
#include "mesowall/compare/pipeline/peel_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {

struct Ensemble {
  std::vector<double> seed_forces; ///< steady peel force per width of each seed (mN/mm)
  double mean = 0.0;
  double sd = 0.0;             ///< sample standard deviation over the seeds
  double energy_balance = 0.0; ///< G/2 of the ensemble (mN/mm)
};

Ensemble run_case(const std::string& file, const fs::path& out) {
  const PeelCase c = parse_peel_case_file(file);
  PeelCaseOptions o;
  o.out_dir = out.string();
  o.plots = false;
  o.progress = [](const std::string& s) { std::printf("  %s\n", s.c_str()); };
  const PeelCaseRun r = run_peel_case(c, o);
  Ensemble e;
  for (const auto& run : r.result.runs)
    e.seed_forces.push_back(steady_peel_force(run.table));
  for (double f : e.seed_forces)
    e.mean += f / e.seed_forces.size();
  for (double f : e.seed_forces)
    e.sd += (f - e.mean) * (f - e.mean) / (e.seed_forces.size() - 1);
  e.sd = std::sqrt(e.sd);
  e.energy_balance = r.energy_balance_force;
  std::printf("%s: %zu seeds, steady force %.6f +- %.6f mN/mm (seeds:", c.name.c_str(),
              e.seed_forces.size(), e.mean, e.sd);
  for (double f : e.seed_forces)
    std::printf(" %.6f", f);
  std::printf("), G/2 %.4e, wall %.0f s\n", e.energy_balance, r.result.wall_seconds);
  return e;
}

} // namespace

TEST(PeelFigure7, ThirtyDegreeEnsembleMeanForceExceedsTheSixtyDegreeOne) {
  const fs::path cases = fs::path(MESOWALL_SOURCE_DIR) / "cases";
  const fs::path out = fs::temp_directory_path() / "mesowall_test_peel_figure7";
  fs::remove_all(out);
  const Ensemble a30 = run_case((cases / "peel_a30.prm").string(), out);
  const Ensemble a60 = run_case((cases / "peel_a60.prm").string(), out);
  ASSERT_EQ(a30.seed_forces.size(), 5u);
  ASSERT_EQ(a60.seed_forces.size(), 5u);
  // same interface at both angles (paired draws): G/2 agrees
  EXPECT_NEAR(a30.energy_balance / a60.energy_balance, 1.0, 0.01);
  // the claim, on the ensemble means, with the seed-to-seed spread: the excess is more than
  // three standard errors of the difference of the two means (Welch)
  const double se = std::sqrt(a30.sd * a30.sd / a30.seed_forces.size() +
                              a60.sd * a60.sd / a60.seed_forces.size());
  const double excess = a30.mean - a60.mean;
  std::printf("F30 - F60 = %.3e mN/mm (%.2f %%), %.1f standard errors\n", excess,
              100.0 * excess / a60.mean, excess / se);
  EXPECT_GT(excess, 3.0 * se);
  fs::remove_all(out);
}
