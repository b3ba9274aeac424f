/// The mesowall program end to end (run_cli, no process): `run` on a cheap tube writes the
/// conventions §6 outputs (CSV headers, summary.json with per-model times / counts / iterations and
/// per-pair max differences that agree with the CSVs); a malformed case stops before any
/// computation with file:line:entry and writes nothing; the concurrent run_cases() gives the same
/// numbers as the sequential run_case() and reuses runs whose inputs are equal.

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/app/cli.h"
#include "mesowall/compare/report/report.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "case_text_support.h"

using namespace mesowall;
using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {

const std::string kCheapTube = test::cheap_tube_case("cli_tube", 8, 4);

/// A fresh empty temporary folder.
fs::path temp_dir(const std::string& tag) { return test::fresh_temp_dir("mesowall_test_cli", tag); }

fs::path write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto k = text.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return text.replace(k, from.size(), to);
}

/// The header line of a CSV file.
std::vector<std::string> csv_header(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');)
    out.push_back(c);
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

/// Every entry (recursively) below a folder.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> out;
  if (fs::exists(dir))
    for (const auto& e : fs::recursive_directory_iterator(dir))
      out.push_back(e.path().string());
  return out;
}

} // namespace

TEST(Cli, RunWritesContractCsvsAndSummary) {
  const fs::path dir = temp_dir("run");
  const fs::path prm = write_file(dir / "cli_tube.prm", kCheapTube);
  const fs::path out_dir = dir / "out";
  std::ostringstream out, err;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = run_cli({"run", prm.string(), "--out", out_dir.string()}, out, err);
  std::cout << "mesowall run on the cheap tube: "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n"
            << out.str();
  ASSERT_EQ(rc, 0) << err.str();
  // One progress line per model.
  for (const std::string m : {"dpd", "membrane", "thickwall", "cauchy_born"})
    EXPECT_NE(out.str().find(" " + m + " "), std::string::npos) << m;

  const fs::path cd = out_dir / "cli_tube";
  // conventions §6: one CSV per model, first column the load with its unit.
  for (const std::string m : {"dpd", "membrane", "thickwall", "cauchy_born"}) {
    const auto h = csv_header(cd / (m + ".csv"));
    ASSERT_FALSE(h.empty()) << m;
    EXPECT_EQ(h[0], "P_kPa") << m;
    EXPECT_TRUE(has(h, "lambda_theta")) << m;
    EXPECT_TRUE(has(h, "lambda_z")) << m;
    EXPECT_TRUE(has(h, "outer_diameter_mm")) << m;
    EXPECT_EQ(read_csv_table((cd / (m + ".csv")).string()).rows.size(), 5u) << m;
  }
  EXPECT_TRUE(has(csv_header(cd / "dpd.csv"), "axial_force_mN"));
  EXPECT_TRUE(has(csv_header(cd / "dpd.csv"), "iterations"));
  EXPECT_FALSE(fs::exists(cd / "fe.csv"));
  // Nothing half-written next to the case folder.
  for (const auto& e : fs::directory_iterator(out_dir))
    EXPECT_EQ(e.path().filename().string(), "cli_tube") << e.path();
  for (const auto& f : listing(cd))
    EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;

  // summary.json, read with an independent JSON parser.
  boost::property_tree::ptree js;
  boost::property_tree::read_json((cd / "summary.json").string(), js);
  EXPECT_EQ(js.get<std::string>("case"), "cli_tube");
  EXPECT_EQ(js.get<std::string>("load_column"), "P_kPa");
  const auto& dpd = js.get_child("models.dpd");
  EXPECT_EQ(dpd.get<std::string>("status"), "ok");
  EXPECT_GT(dpd.get<double>("wall_seconds"), 0.0);
  const long n_particles = dpd.get<long>("n_particles");
  EXPECT_GT(n_particles, 100);
  EXPECT_LT(n_particles, 1500);
  EXPECT_EQ(dpd.get<int>("n_steps"), 5);
  EXPECT_EQ(dpd.get_child("iterations").size(), 5u);
  long total = 0;
  for (const auto& it : dpd.get_child("iterations"))
    total += it.second.get_value<long>();
  EXPECT_EQ(total, dpd.get<long>("total_iterations"));
  EXPECT_GT(total, 0);
  EXPECT_EQ(js.get<int>("models.thickwall.n_quadrature_points"), 64);
  EXPECT_GT(js.get<long>("models.cauchy_born.n_particles"), 0);
  for (const std::string m : {"membrane", "thickwall", "cauchy_born"})
    EXPECT_GE(js.get<double>("models." + m + ".wall_seconds"), 0.0) << m;

  // Per pair: max abs / rel difference, checked against the CSVs (same loads in both).
  const Table td = read_csv_table((cd / "dpd.csv").string());
  const Table tm = read_csv_table((cd / "membrane.csv").string());
  bool found = false;
  int n_pairs = 0;
  for (const auto& [_, p] : js.get_child("comparisons")) {
    ++n_pairs;
    if (p.get<std::string>("model") != "dpd" || p.get<std::string>("reference") != "membrane")
      continue;
    found = true;
    for (const std::string q : {"lambda_theta", "lambda_z", "outer_diameter_mm"}) {
      const auto a = td.column(q), b = tm.column(q);
      ASSERT_EQ(a.size(), b.size());
      double max_abs = 0, max_rel = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        max_abs = std::max(max_abs, std::abs(a[i] - b[i]));
        max_rel = std::max(max_rel, std::abs(a[i] - b[i]) / std::abs(b[i]));
      }
      EXPECT_NEAR(p.get<double>("quantities." + q + ".max_abs"), max_abs, 1e-12 + 1e-9 * max_abs)
          << q;
      EXPECT_NEAR(p.get<double>("quantities." + q + ".max_rel"), max_rel, 1e-12 + 1e-9 * max_rel)
          << q;
    }
    // Physics: the neo_hookean DPD tube follows its membrane limit in the hoop direction
    // (paper resolution, 8 kPa) to within a few per cent.
    EXPECT_LT(p.get<double>("quantities.lambda_theta.max_rel"), 0.03);
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(n_pairs, 6); // every pair of the four models
  fs::remove_all(dir);
}

namespace {

struct Malformed {
  std::string what, from, to, entry;
  int line;
};

/// The five classes of malformed case files, each as an edit of kCheapTube.
std::vector<Malformed> malformed_cases() {
  return {
      {"unknown entry", "  set radius = 4.745 mm", "  set radios = 4.745 mm", "geometry/radios", 5},
      {"missing value", "  set thickness = 0.43 mm", "  set thickness =", "geometry/thickness", 7},
      {"wrong unit", "  set thickness = 0.43 mm", "  set thickness = 0.43 kPa",
       "geometry/thickness", 7},
      {"negative thickness", "  set thickness = 0.43 mm", "  set thickness = -0.43 mm",
       "geometry/thickness", 7},
      {"alpha above 90", "  set alpha = 30 deg", "  set alpha = 95 deg", "material/alpha", 10},
      {"alpha below 0", "  set alpha = 30 deg", "  set alpha = -1 deg", "material/alpha", 10},
  };
}

} // namespace

TEST(Cli, MalformedCaseStopsBeforeComputingAndWritesNothing) {
  const fs::path dir = temp_dir("bad");
  for (const auto& m : malformed_cases()) {
    SCOPED_TRACE(m.what);
    const fs::path prm = write_file(dir / "bad.prm", with(kCheapTube, m.from, m.to));
    const fs::path out_dir = dir / "out";
    std::ostringstream out, err;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = run_cli({"run", prm.string(), "--out", out_dir.string()}, out, err);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(rc, 1);
    const std::string head =
        prm.string() + ":" + std::to_string(m.line) + ": entry '" + m.entry + "'";
    EXPECT_NE(err.str().find(head), std::string::npos) << err.str();
    EXPECT_EQ(out.str(), "") << "no model was started";
    EXPECT_FALSE(fs::exists(out_dir)) << "nothing written";
    std::cout << m.what << ": rejected in " << s * 1e3 << " ms: " << err.str();
  }
  fs::remove_all(dir);
}

TEST(Cli, VerifyWithOneMalformedCaseRunsNothing) {
  const fs::path dir = temp_dir("verify_bad");
  fs::create_directories(dir / "cases");
  write_file(dir / "cases" / "a_good.prm", kCheapTube);
  write_file(dir / "cases" / "b_bad.prm",
             with(with(kCheapTube, "set name = cli_tube", "set name = b_bad"),
                  "  set alpha = 30 deg", "  set alpha = 91 deg"));
  std::ostringstream out, err;
  const int rc = run_cli(
      {"verify", "--quick", "--cases", (dir / "cases").string(), "--out", (dir / "out").string()},
      out, err);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.str().find("b_bad.prm:10: entry 'material/alpha'"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir / "out")) << "the good case must not have run either";
  fs::remove_all(dir);
}

TEST(Cli, BadArgumentsAreUsageErrors) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"run"}, out, err), 2);
  EXPECT_EQ(run_cli({"verify", "--bogus"}, out, err), 2);
  EXPECT_EQ(run_cli({"verify", "--threads", "0"}, out, err), 2);
  EXPECT_EQ(run_cli({"frobnicate"}, out, err), 2);
  EXPECT_EQ(run_cli({"run", "/nonexistent/x.prm"}, out, err), 1);
  EXPECT_EQ(run_cli({"--help"}, out, err), 0);
  EXPECT_NE(out.str().find("convergence CASE.prm"), std::string::npos);
}

TEST(RunCases, ConcurrentEqualsSequentialAndReusesEqualInputs) {
  Case a = parse_case_string(kCheapTube, "a.prm");
  a.models = {Model::dpd, Model::membrane, Model::thickwall};
  // b differs from a only in the DPD matrix: its continuum references are a's.
  Case b = a; // a twin differing only in the DPD matrix: its continuum references are a's
  b.name = "cli_tube_wlc";
  b.matrix.model = dpd::MatrixConfig::Model::wlc_pow;
  b.models = {Model::membrane, Model::thickwall}; // (its DPD is not needed here)
  RunOptions o;
  o.write = false;
  o.n_threads = 2;
  int n_lines = 0;
  o.progress = [&](const std::string&) { ++n_lines; };
  const auto t0 = std::chrono::steady_clock::now();
  const auto runs = run_cases({a, b}, o);
  const double t_conc =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(n_lines, 5); // one per case and model, reused ones included

  RunOptions so;
  so.write = false;
  const CaseRun seq = run_case(a, so);
  for (Model m : {Model::dpd, Model::membrane, Model::thickwall}) {
    const ModelResult* x = runs[0].find(m);
    const ModelResult* y = seq.find(m);
    ASSERT_TRUE(x && y) << to_string(m);
    ASSERT_TRUE(x->ok()) << x->message;
    ASSERT_EQ(x->table.rows.size(), y->table.rows.size());
    for (std::size_t i = 0; i < x->table.rows.size(); ++i)
      for (std::size_t j = 0; j < x->table.columns.size(); ++j)
        if (!(std::isnan(x->table.rows[i][j]) && std::isnan(y->table.rows[i][j])))
          EXPECT_EQ(x->table.rows[i][j], y->table.rows[i][j]) // deterministic
              << to_string(m) << " " << x->table.columns[j];
  }
  // b's membrane and thick wall are a's (same inputs).
  EXPECT_EQ(runs[1].find(Model::membrane)->reused_from, "cli_tube");
  EXPECT_EQ(runs[1].find(Model::thickwall)->reused_from, "cli_tube");
  EXPECT_EQ(runs[0].pairs.size(), 3u);
  EXPECT_EQ(runs[1].pairs.size(), 1u);
  std::cout << "run_cases of 2 cases on 2 threads: " << t_conc
            << " s; sequential case a: " << seq.wall_seconds << " s\n";
}
