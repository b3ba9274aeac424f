/// @file run_command.cc
/// @brief The `run` and `calibrate` commands (one case each).

#include "mesowall/compare/calibrate.h"
#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/case_run.h"
#include "mesowall/compare/pipeline/commands.h"
#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/pipeline/peel_run.h"
#include "mesowall/compare/report/report.h"

#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <ostream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

/// The one positional argument: a case file (throws CaseError before anything is written).
Case single_case(const CommandOptions& o, const std::string& command) {
  if (o.positional.size() != 1)
    throw UsageError(command + " needs exactly one case file (got " +
                     std::to_string(o.positional.size()) + ")");
  return parse_case_file(o.positional[0]);
}

int run_peel(const CommandOptions& o, std::ostream& out) {
  const PeelCase pc = parse_peel_case_file(o.positional[0]);
  PeelCaseOptions po;
  po.out_dir = o.out;
  po.quick = o.quick;
  po.models = o.models; // dpd and / or fe (peel_run.h)
  po.progress = [&](const std::string& s) { out << s << std::endl; };
  const PeelCaseRun run = run_peel_case(pc, po);
  out << "wrote " << run.output_dir << std::endl;
  if (run.ran_dpd)
    make_wall_pictures(run.output_dir); // peel_surface.png beside peel_strip.png
  return 0;
}

} // namespace

int run_command(const CommandOptions& o, std::ostream& out) {
  if (o.positional.size() == 1 && is_peel_case_file(o.positional[0]))
    return run_peel(o, out);
  const Case c = single_case(o, "run");
  RunOptions ro;
  ro.out_dir = o.out;
  ro.models = o.models;
  if (writes_case_folders()) // under mpirun: rank 0 speaks for all
    ro.progress = [&](const std::string& s) { out << s << std::endl; };
  const CaseRun run = run_case(c, ro);
  bool failed = false;
  for (const auto& r : run.runs)
    failed = failed || r.status == "failed";
  if (writes_case_folders()) {
    out << "wrote " << run.output_dir << " (" << std::fixed << std::setprecision(2)
        << run.wall_seconds << " s)" << std::endl;
    make_plots(run.output_dir); // figure.png, difference.png, walls.png
  }
  return failed ? 1 : 0;
}

int calibrate_command(const CommandOptions& o, std::ostream& out) {
  const Case c = single_case(o, "calibrate");
  const CalibrationResult r = calibrate(c);
  out << r.summary() << std::endl;
  const fs::path dir = fs::path(o.out) / c.name;
  fs::create_directories(dir);
  // calibration.csv, cauchy_born_calibrated.csv, error_budget.csv (compare/calibrate.h)
  for (const auto& f : write_calibration_outputs(c, r, dir.string()))
    out << "wrote " << f << std::endl;
  if (!o.write_case.empty()) {
    write_calibrated_case_file(c, r, o.write_case);
    out << "wrote " << o.write_case << std::endl;
  }
  return 0;
}

std::string default_cases_dir() {
  if (const char* e = std::getenv("MESOWALL_CASES"))
    return e;
  if (fs::is_directory("cases"))
    return "cases";
  const fs::path src =
      fs::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "cases";
  if (fs::is_directory(src))
    return src.string();
  return "cases";
}

} // namespace mesowall::compare
