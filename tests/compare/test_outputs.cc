/// The output layer and the results table: summary.json, read back with nlohmann::json, holds
/// the values of the in-memory run (bit for bit, keys in the documented order); the results
/// table lists each case's DPD errors against their goals and the FE's worst; the README's results section is
/// replaced between its markers only, and a README without markers stops `verify` before it
/// runs anything.

#include "mesowall/compare/app/cli.h"
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/case_run.h"
#include "mesowall/compare/report/report.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include "case_text_support.h"

using namespace mesowall;
using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {

const std::string kTube = test::cheap_tube_case("outputs_tube", 6, 3);

fs::path temp_dir(const std::string& tag) { return test::fresh_temp_dir("mesowall_test_outputs", tag); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

TEST(SummaryJson, ReadWithNlohmannHoldsTheValuesOfTheRun) {
  const fs::path dir = temp_dir("summary");
  RunOptions o;
  o.out_dir = dir.string();
  const CaseRun run = run_case(parse_case_string(kTube, "outputs_tube.prm"), o);
  ASSERT_EQ(run.output_dir, (dir / "outputs_tube").string());
  std::ifstream in(dir / "outputs_tube" / "summary.json");
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);

  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items())
    keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"case", "file", "description", "load_column",
                                            "geometry", "matrix_model", "wall_seconds",
                                            "elapsed_seconds", "cpu_seconds", "models",
                                            "comparisons", "tolerance"}));
  EXPECT_EQ(j["case"], "outputs_tube");
  EXPECT_EQ(j["geometry"], "tube");
  EXPECT_EQ(j["wall_seconds"].get<double>(), run.wall_seconds);
  EXPECT_EQ(j["elapsed_seconds"].get<double>(), run.elapsed_seconds);

  ASSERT_EQ(j["models"].size(), run.runs.size());
  for (const ModelResult& r : run.runs) {
    SCOPED_TRACE(to_string(r.model));
    const auto& m = j["models"][to_string(r.model)];
    EXPECT_EQ(m["status"], r.status);
    EXPECT_EQ(m["wall_seconds"].get<double>(), r.wall_seconds); // bit for bit
    EXPECT_EQ(m["cpu_seconds"].get<double>(), r.cpu_seconds);
    EXPECT_EQ(m["n_steps"].get<int>(), r.n_steps);
    EXPECT_EQ(m["csv"], to_string(r.model) + ".csv");
    EXPECT_EQ(m.contains("n_particles"), r.n_particles != 0);
    if (r.n_particles)
      EXPECT_EQ(m["n_particles"].get<long>(), r.n_particles);
    if (!r.iterations.empty()) {
      EXPECT_EQ(m["iterations"].get<std::vector<int>>(), r.iterations);
      long total = 0;
      for (int k : r.iterations)
        total += k;
      EXPECT_EQ(m["total_iterations"].get<long>(), total);
    }
  }
  EXPECT_EQ(j["models"]["thickwall"]["n_quadrature_points"].get<int>(), 64);
  ASSERT_FALSE(run.find(Model::dpd)->iterations.empty());

  ASSERT_EQ(j["comparisons"].size(), run.pairs.size());
  ASSERT_EQ(run.pairs.size(), 6u);
  for (std::size_t p = 0; p < run.pairs.size(); ++p) {
    const auto& jp = j["comparisons"][p];
    EXPECT_EQ(jp["model"], to_string(run.pairs[p].a));
    EXPECT_EQ(jp["reference"], to_string(run.pairs[p].b));
    for (const auto& q : run.pairs[p].difference.quantities) {
      SCOPED_TRACE(q.quantity);
      const auto& jq = jp["quantities"][q.quantity];
      EXPECT_EQ(jq["max_abs"].get<double>(), q.max_abs);
      EXPECT_EQ(jq["max_rel"].get<double>(), q.max_rel);
      EXPECT_EQ(jq["n_points"].get<int>(), q.n_points);
      if (q.range > 0)
        EXPECT_EQ(jq["max_rel_to_range"].get<double>(), q.max_abs / q.range);
    }
  }
  // The checks against the case's reference (membrane): one per compared quantity and model.
  const auto& checks = j["tolerance"]["checks"];
  EXPECT_EQ(j["tolerance"]["reference"], "membrane");
  EXPECT_EQ(checks.size(), 3u * 2u); // dpd, thickwall, cauchy_born x lambda_theta, lambda_z
  for (const auto& ch : checks)
    EXPECT_EQ(ch["normalised_by"], "value");
  fs::remove_all(dir);
}

TEST(ResultsTable, ListsTheDpdGoalsAndTheFeWorstAgainstItsGoal) {
  ReportData d;
  CaseReport c;
  c.name = "tube_x";
  c.cpu_seconds = 12.34;
  // lambda_theta at 0.8 of its goal, lambda_z at 1.2 of its goal: lambda_z is the worst, failed.
  c.errors = {{"dpd", "membrane", "lambda_theta", 0.008, false, 0.01},
              {"dpd", "membrane", "lambda_z", 0.03, false, 0.025},
              {"fe", "thickwall", "lambda_z", 0.001, false, 0.005},
              {"membrane", "cauchy_born", "lambda_z", 0.5, false, 0.0}};
  d.cases.push_back(c);
  const std::string t = results_table(d);
  EXPECT_NE(t.find("| tube_x | membrane | λθ 0.80 % (1 %), λz **3.00 %** (2.5 %) | λz 0.10 % "
                   "(0.5 %) vs thickwall | 2/3 | 12.3 |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("Goals met: 2 of 3"), std::string::npos) << t;
}

TEST(ResultsTable, ReplacesOnlyTheMarkedSection) {
  const fs::path dir = temp_dir("readme");
  const fs::path readme = dir / "README.md";
  const std::string before = "# title\n\ntext\n\n<!-- results:begin -->\nold table\n";
  const std::string after = "<!-- results:end -->\n\nmore text\n";
  std::ofstream(readme) << before << after;
  update_marked_section(readme.string(), "| a | b |\n");
  const std::string once = read(readme);
  EXPECT_EQ(once, "# title\n\ntext\n\n<!-- results:begin -->\n| a | b |\n" + after);
  update_marked_section(readme.string(), "| a | b |\n");
  EXPECT_EQ(read(readme), once) << "a second update with the same table changes nothing";

  const fs::path bare = dir / "BARE.md";
  std::ofstream(bare) << "# no markers\n";
  try {
    update_marked_section(bare.string(), "| a |\n");
    ADD_FAILURE() << "no markers: must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bare.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("<!-- results:begin -->"), std::string::npos);
  }
  EXPECT_EQ(read(bare), "# no markers\n");
  fs::remove_all(dir);
}

TEST(ResultsTable, VerifyWithAReadmeWithoutMarkersRunsNothing) {
  const fs::path dir = temp_dir("verify_readme");
  fs::create_directories(dir / "cases");
  std::ofstream(dir / "cases" / "outputs_tube.prm") << kTube;
  std::ofstream(dir / "README.md") << "# no markers\n";
  std::ostringstream out, err;
  const int rc = run_cli({"verify", "--quick", "--cases", (dir / "cases").string(), "--out",
                          (dir / "out").string(), "--update-readme",
                          (dir / "README.md").string()},
                         out, err);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.str().find((dir / "README.md").string()), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir / "out")) << "no case may have run";
  fs::remove_all(dir);
}
