/// The split of a batch across MPI ranks (pipeline/ranks.h) without MPI: the work items keep
/// the cases that share a DPD or FE run together, the assignment is longest first to the least
/// loaded rank, and a case's run survives its byte encoding bit for bit. The run on two ranks
/// itself is compared with one rank by compare-verify-across-ranks (tests/tools/).

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/ranks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace mc = mesowall::compare;

namespace {

mc::Case shipped(const std::string& name) {
  return mc::parse_case_file(std::string(MESOWALL_SOURCE_DIR) + "/cases/" + name + ".prm");
}

} // namespace

TEST(Ranks, TwinsShareAnItemOtherCasesDoNot) {
  const std::vector<mc::Case> cases = {shipped("tube_a30_neo_hookean"), shipped("tube_a50_wlc_pow"),
                                       shipped("tube_a30_wlc_pow"), shipped("carotid_pd_lz164")};
  const auto items = mc::work_items(cases, mc::RunOptions{});
  // The alpha = 30 twins share the FE (equal inputs): one item, named by its first case.
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[0], (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(items[1], (std::vector<std::size_t>{1}));
  EXPECT_EQ(items[2], (std::vector<std::size_t>{3}));
  // The twin's FE is not counted twice: the pair costs less than two separate cases.
  const double pair = mc::item_cost(cases, items[0], {});
  const double first = mc::item_cost(cases, {0}, {}), second = mc::item_cost(cases, {2}, {});
  EXPECT_LT(pair, first + second);
  EXPECT_GT(pair, std::max(first, second));
}

TEST(Ranks, LongestFirstToTheLeastLoadedRank) {
  // 7, 5, 4, 3, 1 on two ranks: 7 -> 0, 5 -> 1, 4 -> 1 (9), 3 -> 0 (10), 1 -> 1 (10).
  EXPECT_EQ(mc::assign_to_ranks({3, 7, 1, 5, 4}, 2), (std::vector<int>{0, 0, 1, 1, 1}));
  // Equal costs go round the ranks in order; one rank takes everything.
  EXPECT_EQ(mc::assign_to_ranks({1, 1, 1, 1, 1}, 3), (std::vector<int>{0, 1, 2, 0, 1}));
  EXPECT_EQ(mc::assign_to_ranks({2, 1}, 1), (std::vector<int>{0, 0}));
}

TEST(Ranks, EncodedRunIsTheSameBitForBit) {
  mc::CaseRun run;
  run.c = shipped("tube_a30_neo_hookean");
  mc::ModelResult a;
  a.model = mc::Model::dpd;
  a.table.columns = {"P_kPa", "lambda_theta"};
  a.table.rows = {{0.0, 1.0}, {2.0, 1.0 + 1e-15}, {4.0, std::numeric_limits<double>::quiet_NaN()}};
  a.wall_seconds = 1.25;
  a.cpu_seconds = 0.5;
  a.n_particles = 520;
  a.n_steps = 3;
  a.iterations = {0, 7, 4};
  mc::ModelResult b = a;
  b.model = mc::Model::membrane;
  b.status = "failed";
  b.message = "a message with\nnewlines and \xce\xbb";
  b.reused_from = "other_case";
  b.n_dofs = 1485;
  b.n_cells = 48;
  b.n_quadrature_points = 9;
  run.runs = {a, b};
  run.wall_seconds = 1.75;
  run.elapsed_seconds = 2.5;
  run.output_dir = "results/tube_a30_neo_hookean";
  const mc::CaseRun back = mc::decode_run(run.c, mc::encode_run(run));
  ASSERT_EQ(back.runs.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const mc::ModelResult &x = run.runs[k], &y = back.runs[k];
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.message, y.message);
    EXPECT_EQ(x.table.columns, y.table.columns);
    ASSERT_EQ(x.table.rows.size(), y.table.rows.size());
    for (std::size_t i = 0; i < x.table.rows.size(); ++i)
      EXPECT_EQ(0, std::memcmp(x.table.rows[i].data(), y.table.rows[i].data(),
                               x.table.rows[i].size() * sizeof(double)));
    EXPECT_EQ(x.wall_seconds, y.wall_seconds);
    EXPECT_EQ(x.cpu_seconds, y.cpu_seconds);
    EXPECT_EQ(x.n_particles, y.n_particles);
    EXPECT_EQ(x.n_dofs, y.n_dofs);
    EXPECT_EQ(x.n_cells, y.n_cells);
    EXPECT_EQ(x.n_quadrature_points, y.n_quadrature_points);
    EXPECT_EQ(x.n_steps, y.n_steps);
    EXPECT_EQ(x.iterations, y.iterations);
    EXPECT_EQ(x.reused_from, y.reused_from);
  }
  EXPECT_EQ(back.wall_seconds, run.wall_seconds);
  EXPECT_EQ(back.elapsed_seconds, run.elapsed_seconds);
  EXPECT_EQ(back.output_dir, run.output_dir);
  EXPECT_EQ(back.c.name, run.c.name);
  EXPECT_THROW(mc::decode_run(run.c, mc::encode_run(run).substr(0, 40)), std::runtime_error);
}
