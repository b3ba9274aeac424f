/// @file studies.cc
/// @brief The studies of the full verify and the `convergence` command.

#include "mesowall/compare/pipeline/studies.h"

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/commands.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

namespace mesowall::compare {

std::vector<std::size_t> representative_cases(const std::vector<Case>& cases) {
  auto family = [](const Case& c) -> std::string {
    if (!c.is_tube())
      return "sheet";
    return c.fibres.layout == dpd::FibreConfig::Layout::four_fibre ? "four-fibre" : "tube";
  };
  auto good = [](const Case& x) {
    return x.matrix.model == dpd::MatrixConfig::Model::neo_hookean &&
           x.loading.protocol != Protocol::axial_force;
  };
  std::map<std::string, std::size_t> best;
  std::vector<std::string> order;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string f = family(cases[k]);
    auto it = best.find(f);
    if (it == best.end()) {
      best[f] = k;
      order.push_back(f);
    } else if (!good(cases[it->second]) && good(cases[k])) {
      it->second = k;
    }
  }
  std::vector<std::size_t> out;
  for (const auto& f : order)
    out.push_back(best[f]);
  return out;
}

StudyOptions full_verify_study_options(const Case& c, int dpd_levels) {
  StudyOptions so;
  so.dpd_levels = dpd_levels;
  so.fe_levels = 3;             // Q1: levels 0, 1, 2
  so.fe_levels_high_degree = 2; // Q2: levels 0, 1 (level 2 costs minutes per case)
  so.fe_degrees = {1, 2};
  so.dpd_tolerances = {1e-2, 1e-4, 1e-6, c.solver.force_tolerance};
  std::sort(so.dpd_tolerances.begin(), so.dpd_tolerances.end());
  so.dpd_tolerances.erase(std::unique(so.dpd_tolerances.begin(), so.dpd_tolerances.end()),
                          so.dpd_tolerances.end());
  return so;
}

namespace {

std::string elapsed(std::chrono::steady_clock::time_point t0) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1)
    << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s";
  return o.str();
}

/// The studies of `convergence`: both, or those of the --model list (dpd, fe).
StudyOptions convergence_study_options(const Case& c, const CommandOptions& o) {
  StudyOptions so;
  so.dpd_levels = o.levels;
  so.fe_levels = std::min(o.levels, 3);
  so.fe_degrees = {c.continuum.fe_degree};
  so.dpd = o.models.empty();
  so.fe = o.models.empty();
  for (Model m : o.models) {
    if (m != Model::dpd && m != Model::fe)
      throw UsageError("convergence studies exist for --model dpd and fe only");
    (m == Model::dpd ? so.dpd : so.fe) = true;
  }
  return so;
}

} // namespace

int convergence_command(const CommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.positional.size() != 1)
    throw UsageError("convergence needs exactly one case file (got " +
                     std::to_string(o.positional.size()) + ")");
  const Case c = parse_case_file(o.positional[0]);
  const auto t0 = std::chrono::steady_clock::now();
  const StudyPlan plan = plan_study(c, convergence_study_options(c, o));
  RunOptions ro;
  ro.write = false;
  ro.n_threads = o.threads;
  ro.progress = [&](const std::string& s) {
    out << "[" << std::setw(8) << elapsed(t0) << "] " << s << std::endl;
  };
  const StudyResult r = assemble_study(plan, run_cases(plan.variants, ro));
  for (const auto& st : r.studies)
    out << st.text_table() << std::endl;
  for (const auto& f : r.failures)
    err << "mesowall convergence: failed (left out of the fit): " << f << std::endl;
  for (const auto& f : write_study(o.out, c, r))
    out << "wrote " << f << std::endl;
  out << "convergence: " << plan.variants.size() << " runs, " << elapsed(t0) << std::endl;
  return r.failures.empty() ? 0 : 1;
}

} // namespace mesowall::compare
