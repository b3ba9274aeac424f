/// @file case_run.cc
/// @brief One case: its models in order, the pair comparisons, the progress lines.

#include "mesowall/compare/pipeline/case_run.h"

#include "mesowall/compare/pipeline/outputs.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace mesowall::compare {

const ModelResult* CaseRun::find(Model m) const {
  for (const auto& r : runs)
    if (r.model == m)
      return &r;
  return nullptr;
}

std::vector<Model> ordered_models(const Case& c, const RunOptions& options) {
  std::vector<Model> models = options.models.empty() ? c.models : options.models;
  const Model ref = model_from_string(c.comparison.reference);
  if (auto it = std::find(models.begin(), models.end(), ref); it != models.end())
    std::rotate(models.begin(), it, it + 1);
  return models;
}

namespace {

std::string fmt_seconds(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(s < 10 ? 2 : 1) << s << " s";
  return o.str();
}

} // namespace

std::string progress_line(const Case& c, const ModelResult& r) {
  std::ostringstream o;
  o << std::left << std::setw(22) << c.name << " " << std::setw(12) << to_string(r.model) << " "
    << std::setw(15) << r.status << " " << std::right << std::setw(9) << fmt_seconds(r.wall_seconds)
    << " (cpu " << fmt_seconds(r.cpu_seconds) << ")";
  if (r.n_particles)
    o << "  " << r.n_particles << " particles";
  if (r.n_dofs)
    o << "  " << r.n_dofs << " DoFs";
  if (!r.reused_from.empty())
    o << "  (reused: same inputs as " << r.reused_from << ")";
  if (!r.message.empty() && !r.ok())
    o << "  (" << r.message.substr(0, 160) << ")";
  if (!r.warning.empty())
    o << "  (warning: " << r.warning << ")";
  return o.str();
}

std::vector<PairComparison> compare_pairs(const std::vector<ModelResult>& runs) {
  std::vector<PairComparison> pairs;
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t j = i + 1; j < runs.size(); ++j) {
      const auto& b = runs[i];
      const auto& a = runs[j];
      if (a.table.rows.empty() || b.table.rows.empty())
        continue;
      PairComparison p{a.model, b.model, {}};
      try {
        p.difference = compare_tables(a.table, b.table,
                                      {"iterations", "residual", "newton_iterations",
                                       "step_seconds", "P_kPa", "F_mN", "n_evaluations"});
      } catch (const std::exception&) {
        continue;
      }
      pairs.push_back(std::move(p));
    }
  return pairs;
}

void finish_case(CaseRun& run, const RunOptions& options, bool write,
                 std::chrono::steady_clock::time_point started) {
  run.pairs = compare_pairs(run.runs);
  run.wall_seconds = 0.0;
  for (const auto& r : run.runs)
    if (r.reused_from.empty())
      run.wall_seconds += r.wall_seconds;
  // before summary.json is written, which reports it
  run.elapsed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (options.write && write && (options.rank_alone || writes_case_folders()))
    run.output_dir = write_case_outputs(run, options.out_dir);
  else if (options.write)
    drop_staged_outputs(options.out_dir, run.c.name);
}

CaseRun run_case(const Case& c, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseRun out;
  out.c = c;
  for (Model m : ordered_models(c, options)) {
    ModelResult r = run_model(c, m, options);
    if (options.progress)
      options.progress(progress_line(c, r));
    out.runs.push_back(std::move(r));
  }
  finish_case(out, options, true, t0);
  return out;
}

} // namespace mesowall::compare
