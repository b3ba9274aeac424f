/// Study plans of the full verify and `mesowall convergence` (no model runs): the DPD levels
/// halve the edge length (about 4x the particles each) with the case's own resolution among them,
/// the FE levels refine, the references are the right ones; assemble_study() on synthetic runs
/// whose errors follow a known power law recovers the errors and the order; the work-precision
/// CSV round-trips.

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/convergence.h"
#include "mesowall/compare/report/report.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

using namespace mesowall;
using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {

fs::path cases_dir() {
  for (fs::path p :
       {fs::path("cases"), fs::path("../cases"), fs::path(__FILE__).parent_path() / "../../cases"})
    if (fs::is_directory(p))
      return p;
  return "cases";
}

/// A table P_kPa, lambda_theta, lambda_z with lambda = 1 + a P.
Table linear_table(double a_theta, double a_z) {
  Table t;
  t.columns = {"P_kPa", "lambda_theta", "lambda_z"};
  for (int i = 0; i <= 4; ++i) {
    const double p = 5.0 * i;
    t.add_row({p, 1.0 + a_theta * p, 1.0 + a_z * p});
  }
  return t;
}

} // namespace

TEST(StudyPlan, DpdLevelsHalveL0AndContainTheCase) {
  for (const std::string name :
       {"tube_a30_neo_hookean", "sheet_a30_neo_hookean", "carotid_pd_lz164", "tube_a30_wlc_pow"}) {
    SCOPED_TRACE(name);
    const Case c = parse_case_file((cases_dir() / (name + ".prm")).string());
    StudyOptions o;
    o.dpd_levels = 4;
    o.fe = false;
    const StudyPlan p = plan_study(c, o);
    ASSERT_EQ(p.variants.size(), 4u);
    bool has_case = false;
    for (std::size_t k = 0; k < 4; ++k) {
      const Case& v = p.variants[k];
      EXPECT_EQ(v.models.front(), Model::dpd);
      const Model ref = c.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? Model::cauchy_born
                                                                                : Model::membrane;
      EXPECT_EQ(v.models.back(), ref);
      const double h = v.geometry.l0 / std::ldexp(1.0, v.geometry.refinement);
      EXPECT_DOUBLE_EQ(p.entries[k].h, h);
      if (k > 0)
        EXPECT_NEAR(p.entries[k - 1].h / h, 2.0, 1e-12); // about 4x the particles
      has_case = has_case || model_input_key(v, Model::dpd) == model_input_key(c, Model::dpd);
    }
    EXPECT_TRUE(has_case) << "the case's own resolution is a level (its run is reused)";
    // The coarsest level has at most about 150 matrix particles.
    const Case& v0 = p.variants[0];
    const double area = c.is_tube() ? 2 * M_PI * c.geometry.radius * c.geometry.length
                                    : c.geometry.width * c.geometry.length;
    EXPECT_LE(area / (v0.geometry.l0 * v0.geometry.l0 * std::sqrt(3.0) / 2), 150.0 * 1.01);
  }
}

TEST(StudyPlan, FeLevelsAndToleranceSeries) {
  const Case c = parse_case_file((cases_dir() / "tube_a30_neo_hookean.prm").string());
  StudyOptions o;
  o.dpd_levels = 0;
  o.dpd_tolerances = {1e-2, 1e-6};
  o.fe_levels = 3;
  o.fe_degrees = {1, 2};
  const StudyPlan p = plan_study(c, o);
  ASSERT_EQ(p.variants.size(), 2u + 6u);
  EXPECT_DOUBLE_EQ(p.variants[0].solver.force_tolerance, 1e-2);
  EXPECT_EQ(p.entries[0].kind, "dpd_tol");
  for (std::size_t i = 2; i < 8; ++i) {
    const Case& v = p.variants[i];
    EXPECT_EQ(v.models, (std::vector<Model>{Model::fe, Model::thickwall}));
    EXPECT_EQ(v.continuum.fe_degree, i < 5 ? 1 : 2);
    EXPECT_EQ(v.continuum.fe_refinement, static_cast<int>((i - 2) % 3));
    EXPECT_NEAR(p.entries[i].h, c.geometry.thickness / (2.0 * std::ldexp(1.0, (i - 2) % 3)), 1e-15);
  }
  // The FE level equal to the case reuses its run (same input key).
  EXPECT_EQ(model_input_key(p.variants[5], Model::fe), model_input_key(c, Model::fe));
  EXPECT_NE(model_input_key(p.variants[6], Model::fe), model_input_key(c, Model::fe));
}

TEST(StudyPlan, AssembleRecoversKnownErrorsAndOrder) {
  // Synthetic DPD levels with lambda_theta error 0.1 h^2 and lambda_z error 0.05 h exactly at
  // P = 20 (the max over the path: the deviation grows linearly with P).
  Case c = parse_case_file((cases_dir() / "tube_a30_neo_hookean.prm").string());
  StudyOptions o;
  o.dpd_levels = 4;
  o.fe = false;
  const StudyPlan p = plan_study(c, o);
  const double a_t = 0.05, a_z = -0.02;
  const Table ref = linear_table(a_t, a_z);
  std::vector<CaseRun> runs;
  for (std::size_t k = 0; k < p.variants.size(); ++k) {
    const double h = p.entries[k].h;
    const double et = 0.1 * h * h, ez = 0.05 * h; // relative errors at P = 20
    const double lz = 1 + a_z * 20;
    CaseRun r;
    r.c = p.variants[k];
    ModelResult d;
    d.model = Model::dpd;
    d.table = linear_table(a_t * (1 + et), a_z + ez * lz / 20.0);
    d.n_particles = 100 * (1L << (2 * k));
    d.wall_seconds = 1.0 + k;
    d.cpu_seconds = 0.5 + k;
    ModelResult m;
    m.model = Model::membrane;
    m.table = ref;
    r.runs = {d, m};
    runs.push_back(r);
  }
  const StudyResult s = assemble_study(p, runs);
  ASSERT_TRUE(s.failures.empty());
  ASSERT_EQ(s.studies.size(), 1u);
  const ConvergenceStudy& st = s.studies[0];
  ASSERT_EQ(st.levels.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const double h = p.entries[k].h, lt = 1 + a_t * 20;
    EXPECT_NEAR(st.levels[k].errors.at("lambda_theta"), 0.1 * h * h * (lt - 1) / lt, 1e-12);
    EXPECT_NEAR(st.levels[k].errors.at("lambda_z"), 0.05 * h, 1e-12);
  }
  EXPECT_NEAR(st.fit("lambda_z").order, 1.0, 1e-9);
  EXPECT_NEAR(st.fit("lambda_theta").order, 2.0, 1e-9);
  ASSERT_EQ(s.work_precision.size(), 4u);
  EXPECT_EQ(s.work_precision[2].cpu_seconds, 2.5);
  EXPECT_EQ(s.work_precision[2].series, "DPD particles");

  // A failed level is left out of the fit and reported.
  runs[3].runs[0].status = "failed";
  runs[3].runs[0].message = "step 7 did not converge";
  const StudyResult s2 = assemble_study(p, runs);
  ASSERT_EQ(s2.failures.size(), 1u);
  EXPECT_NE(s2.failures[0].find("step 7"), std::string::npos);
  EXPECT_EQ(s2.studies[0].levels.size(), 3u);
  // ... and written beside the study, where the report finds it; a later study without failures
  // removes the file.
  const fs::path dir =
      fs::temp_directory_path() / ("mesowall_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_study(dir.string(), c, s2);
  const ReportData data = collect_results(dir.string(), {});
  ASSERT_EQ(data.convergence_failures.size(), 1u);
  EXPECT_NE(data.convergence_failures[0].find("step 7"), std::string::npos);
  EXPECT_EQ(data.convergence.size(), 1u);
  write_study(dir.string(), c, s);
  EXPECT_TRUE(collect_results(dir.string(), {}).convergence_failures.empty());
  fs::remove_all(dir);

  // Work-precision CSV round trip.
  const fs::path f =
      fs::temp_directory_path() / ("mesowall_wp_" + std::to_string(::getpid()) + ".csv");
  write_work_precision_csv(s.work_precision, f.string());
  const auto back = read_work_precision_csv(f.string());
  ASSERT_EQ(back.size(), s.work_precision.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].series, s.work_precision[i].series);
    EXPECT_EQ(back[i].n_unknowns, s.work_precision[i].n_unknowns);
    EXPECT_NEAR(back[i].error, s.work_precision[i].error, 1e-9 * s.work_precision[i].error);
    EXPECT_NEAR(back[i].cpu_seconds, s.work_precision[i].cpu_seconds, 1e-9);
  }
  fs::remove(f);
}
