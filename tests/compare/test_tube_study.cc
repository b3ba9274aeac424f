// The tube refinement study of the full verify, run for real on its three cheapest DPD levels
// (140, 520, 2000 particles: the table-1 tube at 2 l0, l0, l0/2): every level runs (the 140-
// particle tube needed Newton's stagnation shift) and the error against the GOH membrane falls at
// second order (the neo_hookean matrix is a linear-triangle membrane). About 2 s.
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/convergence.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

using namespace mesowall::compare;

TEST(TubeStudy, ThreeCoarsestLevelsAllRunAndConvergeAtSecondOrder) {
  const Case c = parse_case_file(
      (std::filesystem::path(MESOWALL_SOURCE_DIR) / "cases" / "tube_a30_neo_hookean.prm").string());
  StudyOptions o;
  o.dpd_levels = 3;
  o.fe = false;
  o.dpd_tolerances.clear();
  const StudyPlan p = plan_study(c, o);
  ASSERT_EQ(p.variants.size(), 3u);
  RunOptions ro;
  ro.write = false;
  const StudyResult s = assemble_study(p, run_cases(p.variants, ro));
  ASSERT_TRUE(s.failures.empty()) << s.failures.front();
  ASSERT_EQ(s.studies.size(), 1u);
  const ConvergenceStudy& st = s.studies[0];
  ASSERT_EQ(st.levels.size(), 3u);
  EXPECT_EQ(st.levels[0].n_unknowns, 140);
  for (const char* q : {"lambda_theta", "lambda_z"}) {
    for (std::size_t k = 1; k < 3; ++k) {
      const double ratio = st.levels[k - 1].errors.at(q) / st.levels[k].errors.at(q);
      std::printf("%s: level %zu -> %zu error %.4f %% -> %.4f %% (ratio %.2f)\n", q, k - 1, k,
                  100 * st.levels[k - 1].errors.at(q), 100 * st.levels[k].errors.at(q), ratio);
      EXPECT_GT(ratio, 3.0) << q; // second order: 4 per halving of l0
    }
    EXPECT_GT(st.fit(q).order, 1.7) << q;
    EXPECT_LT(st.fit(q).order, 2.8) << q;
  }
}
