// Peel case files: the shipped cases parse to the paper's table-4 values, malformed files name
// file:line:entry, and a small case runs end to end (CSV per seed and mean, summary.json).
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/peel_case.h"
#include "mesowall/compare/pipeline/peel_run.h"
#include "mesowall/compare/report/peel_section.h"
#include "mesowall/continuum/cohesive_law.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {
std::string cases_dir() {
  return (fs::path(MESOWALL_SOURCE_DIR) / "cases").string();
}

/// The CaseError of parsing text, or a failure.
CaseError error_of(const std::string& text) {
  try {
    parse_peel_case_string(text, "bad.prm");
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "no CaseError for:\n" << text;
  return CaseError("", 0, "", "", "");
}

const char* minimal = "set name = peel_x\nset label = x\n";
} // namespace

TEST(PeelCaseFiles, ShippedCasesCarryTable4AndTheFigureVariants) {
  std::vector<PeelCase> cases;
  for (const auto& c : all_peel_cases(cases_dir())) // the media cases (cases/tissue/): next test
    cases.push_back(c);
  ASSERT_EQ(cases.size(), 4u);
  int in_fig7 = 0, in_fig8a = 0, in_fig8b = 0;
  for (const auto& c : cases) {
    const auto& p = c.config;
    EXPECT_DOUBLE_EQ(p.matrix.mu0, 7.64);
    EXPECT_DOUBLE_EQ(p.fibres.diagonal.k1, 996.6);
    EXPECT_DOUBLE_EQ(p.fibres.diagonal.k2, 524.6);
    EXPECT_DOUBLE_EQ(p.fibres.k_mf, 0.1);
    EXPECT_DOUBLE_EQ(p.l_crit_mean, 0.01);
    EXPECT_DOUBLE_EQ(p.width, 10.0);
    EXPECT_DOUBLE_EQ(p.thickness, 0.5);
    EXPECT_EQ(p.seeds.size(), 5u);
    // folded pre-crack: the pulled edges 2 a0 + H/2 = 0.75 mm apart (paper's gap)
    EXPECT_NEAR(2.0 * p.precrack_length + 0.5 * p.thickness, 0.75, 1e-12);
    for (const auto& f : c.figures) {
      in_fig7 += f == "fig7";
      in_fig8a += f == "fig8a";
      in_fig8b += f == "fig8b";
    }
  }
  EXPECT_EQ(in_fig7, 2);
  EXPECT_EQ(in_fig8a, 2);
  EXPECT_EQ(in_fig8b, 2);
  const PeelCase a60 = parse_peel_case_file(cases_dir() + "/peel_a60.prm");
  EXPECT_DOUBLE_EQ(a60.config.fibres.alpha_deg, 60.0);
  const PeelCase k = parse_peel_case_file(cases_dir() + "/peel_a30_kmm010.prm");
  EXPECT_DOUBLE_EQ(k.config.k_mm_mean, 0.01);
  EXPECT_DOUBLE_EQ(k.config.k_mm_sd, 0.001);
  const PeelCase l = parse_peel_case_file(cases_dir() + "/peel_a30_lcrit_sd100.prm");
  EXPECT_DOUBLE_EQ(l.config.l_crit_sd, 0.01);
}

TEST(PeelCaseFiles, TissueInterfacesAreDerivedFromDissectionEnergyAndRadialStrength) {
  // Sommer et al. 2008 media: radial failure stress 140.1 +- 15.9 kPa; dissection energy
  // 5.1 +- 0.6 (circumferential) and 7.6 +- 2.7 mJ/cm^2 (axial), pooled 6.56 +- 2.40; bond CVs
  // from those spreads; bond area 0.0347 mm^2. The files must carry bonds_from_interface's values
  // and the measured peel force band.
  struct Expect {
    const char* file;
    double G, cv_k, cv_l, alpha, force, force_sd;
  };
  const double pooled = (5 * 51.0 + 7 * 76.0) / 12;
  for (const Expect& e :
       {Expect{"peel_tissue_circ.prm", 51.0, 0.1121, 0.0178, 30.0, 22.9, 2.9},
        Expect{"peel_tissue_axial.prm", 76.0, 0.0, 0.2056, 60.0, 34.8, 15.5},
        Expect{"peel_tissue_iso_circ.prm", pooled, 0.0, 0.2136, 30.0, 22.9, 2.9},
        Expect{"peel_tissue_iso_axial.prm", pooled, 0.0, 0.2136, 60.0, 34.8, 15.5}}) {
    const PeelCase c = parse_peel_case_file(cases_dir() + "/tissue/" + e.file);
    const mesowall::continuum::BondPopulation b =
        mesowall::continuum::bonds_from_interface(e.G, 140.1, e.cv_k, e.cv_l, 0.0347);
    EXPECT_NEAR(c.config.k_mm_mean, b.k_mean, 1e-3 * b.k_mean) << e.file;
    EXPECT_NEAR(c.config.l_crit_mean, b.l_crit_mean, 1e-3 * b.l_crit_mean) << e.file;
    EXPECT_NEAR(c.config.k_mm_sd, b.k_sd, 1e-3 * b.k_mean) << e.file;
    EXPECT_NEAR(c.config.l_crit_sd, b.l_crit_sd, 1e-3 * b.l_crit_mean) << e.file;
    EXPECT_DOUBLE_EQ(c.config.fibres.alpha_deg, e.alpha) << e.file;
    // the binding of the tube and sheet default, 1e4 mu0 h (h = H/2 = 0.25 mm): at table 4's
    // 0.1 N/m the fibres slide and the arms stretch ~4.5-fold (docs/peel.md)
    EXPECT_NEAR(c.config.fibres.k_mf, 1e4 * 7.64 * 0.25, 1e-9) << e.file;
    EXPECT_EQ(c.config.seeds.size(), 5u);
    EXPECT_DOUBLE_EQ(c.experiment.force, e.force) << e.file;
    EXPECT_DOUBLE_EQ(c.experiment.force_sd, e.force_sd) << e.file;
    const mesowall::continuum::CohesiveLaw law(b);
    EXPECT_NEAR(law.peak_traction(), 140.1, 1e-6);
  }
}

TEST(PeelCaseFiles, FeMeshAndExperimentEntriesParseWithUnits) {
  const PeelCase c = parse_peel_case_string(
      std::string(minimal) + "subsection fe\n  set cell length = 250 um\n  set refinement = 2\n"
                             "  set viscosity = 1.4 kPa\nend\n"
                             "subsection experiment\n  set force = 22.9 N/m\nend\n");
  EXPECT_DOUBLE_EQ(c.fe.cell_length, 0.25);
  EXPECT_EQ(c.fe.refinement, 2);
  EXPECT_DOUBLE_EQ(c.fe.viscosity, 1.4);
  EXPECT_DOUBLE_EQ(c.experiment.force, 22.9);
  const CaseError e =
      error_of(std::string(minimal) + "subsection fe\n  set cell length = -1 mm\nend\n");
  EXPECT_EQ(e.entry, "fe/cell length");
}

TEST(PeelCaseFiles, UnitsAreConverted) {
  const PeelCase c = parse_peel_case_string(
      std::string(minimal) + "subsection geometry\n  set width = 5000 um\nend\n"
                             "subsection interface\n  set k_mm mean = 5 mN/mm\nend\n");
  EXPECT_DOUBLE_EQ(c.config.width, 5.0);
  EXPECT_DOUBLE_EQ(c.config.k_mm_mean, 5.0);
}

TEST(PeelCaseFiles, ErrorsNameFileLineAndEntry) {
  auto e = error_of(std::string(minimal) + "subsection geometry\n  set width = -1 mm\nend\n");
  EXPECT_EQ(e.file, "bad.prm");
  EXPECT_EQ(e.line, 4);
  EXPECT_EQ(e.entry, "geometry/width");
  e = error_of(std::string(minimal) + "subsection interface\n  set k_mm mean = 5 kPa\nend\n");
  EXPECT_EQ(e.line, 4);
  EXPECT_EQ(e.entry, "interface/k_mm mean");
  e = error_of(std::string(minimal) + "subsection drive\n  set warp = 9\nend\n");
  EXPECT_EQ(e.line, 4);
  EXPECT_EQ(e.entry, "drive/warp");
  e = error_of(std::string(minimal) + "subsection ensemble\n  set seeds = 1, 2, 2\nend\n");
  EXPECT_EQ(e.entry, "ensemble/seeds");
  e = error_of(std::string(minimal) + "subsection geometry\n  set length = 1 mm\n"
                                      "  set precrack length = 2 mm\nend\n");
  EXPECT_EQ(e.line, 5);
  EXPECT_EQ(e.entry, "geometry/precrack length");
  e = error_of(std::string(minimal) + "subsection geometry\n");
  EXPECT_EQ(e.line, 3);
  e = error_of("set label = x\n");
  EXPECT_EQ(e.entry, "name");
  const std::string what = error_of(std::string(minimal) + "set figures = \n").what();
  EXPECT_NE(what.find("bad.prm:3: entry 'figures'"), std::string::npos) << what;
}

TEST(PeelCaseFiles, SmallCaseRunsEndToEnd) {
  const std::string text = std::string("set name = peel_small\nset label = small\n") +
                           "subsection geometry\n  set width = 1 mm\n  set length = 2 mm\n"
                           "  set l0 = 0.2 mm\nend\n"
                           "subsection material\n  set fibres = none\nend\n"
                           "subsection interface\n  set k_mm mean = 0.04 N/m\n"
                           "  set k_mm sd = 0.004 N/m\n  set l_crit mean = 0.02 mm\n"
                           "  set l_crit sd = 0.005 mm\nend\n"
                           "subsection ensemble\n  set seeds = 1, 2\n  set snapshots = 3\nend\n";
  const PeelCase c = parse_peel_case_string(text, "small.prm");
  const fs::path out = fs::temp_directory_path() / "mesowall_test_peel_case";
  fs::remove_all(out);
  PeelCaseOptions o;
  o.out_dir = out.string();
  o.plots = false;
  const PeelCaseRun r = run_peel_case(c, o);
  for (const char* f : {"peel.csv", "peel_seed1.csv", "peel_seed2.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(out / "peel_small" / f)) << f;
  EXPECT_TRUE(fs::exists(out / "peel_small" / "snapshots" / "seed1" / "particles.pvd"));
  EXPECT_FALSE(fs::exists(out / "peel_small" / "snapshots" / "seed2")); // first seed only
  EXPECT_LT(r.max_audit_error, 0.02);
  EXPECT_GT(r.steady_force, r.energy_balance_force);
  const std::string md = peel_report_section(out.string(), {c});
  EXPECT_NE(md.find("peel_small"), std::string::npos);
  fs::remove_all(out);
}

// The report's table and claims use the ensemble-mean steady force of summary.json, not the
// per-seed values of its "runs" array that follow it under the same key (until this was fixed
// the last seed's value was reported).
TEST(PeelCaseFiles, ReportUsesTheEnsembleMeanNotTheLastSeed) {
  // one folder per process: builds that run their tests side by side do not share it
  const fs::path out =
      fs::temp_directory_path() / ("mesowall_test_peel_report_" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::vector<PeelCase> cases;
  // ensemble means 0.7 (30 deg) > 0.6 (60 deg); the last seeds say the opposite (0.1 < 0.9)
  for (const auto& [alpha, mean, last] : {std::tuple{30, 0.7, 0.1}, std::tuple{60, 0.6, 0.9}}) {
    const std::string name = "peel_r" + std::to_string(alpha);
    cases.push_back(parse_peel_case_string(
        "set name = " + name + "\nset label = a" + std::to_string(alpha) +
            "\nsubsection material\n  set alpha = " + std::to_string(alpha) + "\nend\n",
        name + ".prm"));
    fs::create_directories(out / name);
    std::ofstream(out / name / "summary.json")
        << "{\n  \"alpha_deg\": " << alpha << ",\n  \"n_seeds\": 2,\n"
        << "  \"steady_force_mN_per_mm\": " << mean << ",\n"
        << "  \"steady_force_sd_mN_per_mm\": 0.01,\n  \"energy_balance_force_mN_per_mm\": 0.5,\n"
        << "  \"runs\": [\n    {\n      \"seed\": 1,\n      \"steady_force_mN_per_mm\": 0.5\n"
        << "    },\n    {\n      \"seed\": 2,\n      \"steady_force_mN_per_mm\": " << last
        << "\n    }\n  ]\n}\n";
  }
  const std::string md = peel_report_section(out.string(), cases);
  EXPECT_NE(md.find("0.7 vs 0.6 mN/mm -> **holds**"), std::string::npos) << md;
  fs::remove_all(out);
}

TEST(PeelCaseFiles, TemplateParsesOnceNamedAndHoldsTheDeclaredDefaults) {
  std::string t = peel_case_template();
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"set name = \n", "set name = peel_t\n"},
        {"set label = \n", "set label = t\n"}}) {
    const auto k = t.find(from);
    ASSERT_NE(k, std::string::npos) << from;
    t.replace(k, from.size(), to);
  }
  const PeelCase c = parse_peel_case_string(t, "template.prm");
  const PeelCase d = parse_peel_case_string(minimal, "minimal.prm");
  EXPECT_EQ(c.config.seeds, d.config.seeds);
  EXPECT_EQ(c.config.seeds.size(), 5u);
  EXPECT_EQ(c.config.n_threads, 2);
  EXPECT_DOUBLE_EQ(c.config.fibres.k_mf, 0.1);
  EXPECT_DOUBLE_EQ(c.config.l0, d.config.l0);
}

TEST(PeelCaseFiles, RecognisedByContentUnderAnyName) {
  const fs::path dir = fs::temp_directory_path() / "mesowall_test_peel_kind";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(cases_dir()) / "peel_a30.prm", dir / "baseline.prm");
  fs::copy_file(fs::path(cases_dir()) / "tube_a30_neo_hookean.prm", dir / "peel_tube.prm");
  const auto cases = all_peel_cases(dir.string());
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].name, "peel_a30");
  EXPECT_TRUE(is_peel_case_file((dir / "baseline.prm").string()));
  EXPECT_FALSE(is_peel_case_file((dir / "peel_tube.prm").string()));
  fs::remove_all(dir);
}
