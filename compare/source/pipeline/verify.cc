/// @file verify.cc
/// @brief The verify pipeline: read every case, plan the studies, run the batch, assemble the
/// studies, run the peel cases, write the report and the results table.

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/commands.h"
#include "mesowall/compare/pipeline/outputs.h"
#include "mesowall/compare/pipeline/peel_run.h"
#include "mesowall/compare/pipeline/ranks.h"
#include "mesowall/compare/pipeline/scheduler.h"
#include "mesowall/compare/pipeline/studies.h"
#include "mesowall/compare/report/peel_section.h"
#include "mesowall/compare/report/report.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

/// Every non-peel case file of a directory, sorted by name, each checked before any run.
std::vector<Case> all_cases(const std::string& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir))
    throw UsageError("no case directory '" + dir + "' (use --cases DIR)");
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().extension() == ".prm" && !is_peel_case_file(f.path().string()))
      files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<Case> cases;
  for (const auto& f : files)
    cases.push_back(parse_case_file(f.string()));
  return cases;
}

/// A stream that drops what it is given (the summary lines of the ranks other than 0).
struct NullStream : std::ostream {
  NullStream()
      : std::ostream(nullptr) {}
};

/// Under mpirun every rank runs the steps: the batch and the peel cases are split across the
/// ranks (ranks.h), and rank 0 alone writes the studies, the report and the summary lines; each
/// rank prints the progress of its own runs.
class Verify {
 public:
  Verify(const CommandOptions& o, std::ostream& out, std::ostream& err)
      : o_(o)
      , root_(world_rank() == 0)
      , out_(root_ ? out : null_)
      , err_(root_ ? err : null_)
      , progress_(out)
      , t0_(Clock::now()) {}

  int run() {
    read_cases();
    plan_studies();
    run_batch();
    count_failed_models();
    if (root_)
      write_studies();
    run_peel_cases();
    if (root_)
      write_report();
    out_ << "verify: " << cases_.size() << " cases, " << n_failed_ << " failed model runs, "
         << elapsed(t0_) << std::endl;
    return n_failed_ ? 1 : 0;
  }

 private:
  static std::string elapsed(Clock::time_point t0) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(1)
      << std::chrono::duration<double>(Clock::now() - t0).count() << " s";
    return o.str();
  }

  /// "[   12.3 s] line" on the output.
  void progress(const std::string& line) {
    progress_ << "[" << std::setw(8) << elapsed(t0_) << "] " << line << std::endl;
  }

  /// Every case file (peel cases included) and the README to update are checked before
  /// anything runs: a malformed one stops verify here.
  void read_cases() {
    if (!o_.positional.empty())
      throw UsageError("verify takes no case file (it runs every case in the case directory)");
    dir_ = o_.cases.empty() ? default_cases_dir() : o_.cases;
    cases_ = all_cases(dir_);
    peel_cases_ = all_peel_cases(dir_);
    if (!o_.update_readme.empty())
      check_marked_section(o_.update_readme);
    out_ << "verify" << (o_.quick ? " --quick" : "") << ": " << cases_.size() << " cases from "
         << dir_ << " -> " << o_.out << std::endl;
  }

  /// Full verify: the refinement and work-precision studies of one case per family run in the
  /// same batch as the cases (both cores busy; runs equal to a case's are reused).
  void plan_studies() {
    batch_ = cases_;
    if (o_.quick)
      return;
    for (std::size_t k : representative_cases(cases_)) {
      plans_.push_back(plan_study(cases_[k], full_verify_study_options(cases_[k], o_.levels)));
      batch_.insert(batch_.end(), plans_.back().variants.begin(), plans_.back().variants.end());
      out_ << "verify: studies of " << cases_[k].name << ": " << plans_.back().variants.size()
           << " variants" << std::endl;
    }
  }

  void run_batch() {
    RunOptions ro;
    ro.out_dir = o_.out;
    ro.models = o_.models;
    ro.quick = o_.quick;
    ro.n_threads = o_.threads;
    ro.across_ranks = true;
    ro.n_written = static_cast<long>(cases_.size()); // study variants are returned only
    ro.progress = [this](const std::string& s) { progress(s); };
    std::size_t n_done = 0;
    auto on_case = [&](const CaseRun& run) {
      std::ostringstream s;
      s << "done " << ++n_done << "/" << batch_.size() << " " << run.c.name << ": models "
        << std::fixed << std::setprecision(1) << run.wall_seconds << " s, elapsed "
        << run.elapsed_seconds << " s" << (run.output_dir.empty() ? "" : " -> " + run.output_dir);
      progress(s.str());
    };
    try {
      runs_ = run_cases(batch_, ro, on_case);
    } catch (const std::exception& e) {
      err_ << "mesowall verify: " << e.what() << std::endl;
      ++n_failed_;
    }
    seconds_models_ = std::chrono::duration<double>(Clock::now() - t0_).count();
    out_ << "verify: models of " << batch_.size() << " runs done in " << elapsed(t0_) << " ("
         << ranks_and_threads() << ")" << std::endl;
  }

  void count_failed_models() {
    for (std::size_t k = 0; k < runs_.size() && k < cases_.size(); ++k)
      for (const auto& r : runs_[k].runs)
        if (r.status == "failed") {
          ++n_failed_;
          err_ << "mesowall verify: " << runs_[k].c.name << " " << to_string(r.model)
               << " failed: " << r.message << std::endl;
        }
  }

  /// The studies' tables on the output, their CSVs for the plots and the report.
  void write_studies() {
    if (runs_.size() != batch_.size())
      return;
    std::size_t first = cases_.size();
    for (const auto& plan : plans_) {
      const std::vector<CaseRun> part(runs_.begin() + static_cast<long>(first),
                                      runs_.begin() +
                                          static_cast<long>(first + plan.variants.size()));
      first += plan.variants.size();
      const StudyResult r = assemble_study(plan, part);
      for (const auto& st : r.studies)
        out_ << st.text_table();
      for (const auto& f : r.failures)
        err_ << "mesowall verify: study run failed (left out of the fit): " << f << std::endl;
      for (const auto& f : write_study(o_.out, plan.base, r))
        out_ << "wrote " << f << std::endl;
    }
  }

  /// "2 threads" or "2 threads on each of 2 MPI ranks".
  std::string ranks_and_threads() const {
    const int n = world_size();
    return std::to_string(o_.threads) + " threads" +
           (n > 1 ? " on each of " + std::to_string(n) + " MPI ranks" : "");
  }

  /// The peel cases (not with --model: they are no model of a case); under mpirun split across
  /// the ranks, one case per item.
  void run_peel_cases() {
    if (peel_cases_.empty() || !o_.models.empty())
      return;
    const auto tp = Clock::now();
    const std::vector<int> rank_of =
        assign_to_ranks(std::vector<double>(peel_cases_.size(), 1.0), world_size());
    std::vector<PeelCase> mine;
    for (std::size_t k = 0; k < peel_cases_.size(); ++k)
      if (rank_of[k] == world_rank())
        mine.push_back(peel_cases_[k]);
    const std::string tag = world_size() > 1 ? "rank " + std::to_string(world_rank()) + "/" +
                                                   std::to_string(world_size()) + ": "
                                             : "";
    long n_failed = 0;
    try {
      n_failed = compare::run_peel_cases(mine, o_.out, o_.quick,
                                         [this, tag](const std::string& s) { progress(tag + s); });
    } catch (const std::exception& e) {
      progress(tag + "peel cases: " + e.what());
      ++n_failed;
    }
    n_failed_ += static_cast<int>(sum_over_ranks(n_failed)); // every rank's folders are written
    if (root_)
      try {
        peel_section_ = peel_report_section(o_.out, peel_cases_);
      } catch (const std::exception& e) {
        err_ << "mesowall verify: peel cases: " << e.what() << std::endl;
        ++n_failed_;
      }
    out_ << "verify: " << peel_cases_.size() << " peel cases in " << elapsed(tp) << std::endl;
  }

  /// The runs of the cases (not the study variants); a case without a run (the batch failed)
  /// is listed without data.
  std::vector<CaseRun> case_runs() const {
    std::vector<CaseRun> runs(
        runs_.begin(), runs_.begin() + static_cast<long>(std::min(runs_.size(), cases_.size())));
    for (std::size_t k = runs.size(); k < cases_.size(); ++k)
      runs.push_back(CaseRun{cases_[k], {}, {}, 0.0, 0.0, {}});
    return runs;
  }

  std::string command_note() const {
    std::ostringstream note;
    note << "Command: `mesowall verify" << (o_.quick ? " --quick" : "") << "` with "
         << ranks_and_threads() << "; models of " << cases_.size() << " cases"
         << (plans_.empty()
                 ? ""
                 : " and " + std::to_string(batch_.size() - cases_.size()) + " study variants")
         << " took " << std::fixed << std::setprecision(1) << seconds_models_ << " s wall.";
    return note.str();
  }

  /// The figures, report.md and the results table (and the README's copy of it).
  void write_report() {
    try {
      ReportData data = collect_results(o_.out, case_runs());
      data.peel_section = peel_section_;
      data.notes.push_back(command_note());
      if (!make_plots(o_.out))
        err_ << "mesowall verify: plots were not made (see above); the report has no figures"
             << std::endl;
      data.total_seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
      write_report_files(data);
    } catch (const std::exception& e) {
      err_ << "mesowall verify: report skipped: " << e.what() << std::endl;
    }
  }

  void write_report_files(const ReportData& data) {
    compare::write_report(o_.out, data);
    out_ << "report: " << (fs::path(o_.out) / "report.md").string() << std::endl;
    if (make_report_page(o_.out))
      out_ << "report page: " << (fs::path(o_.out) / "report.html").string() << std::endl;
    const std::string table = results_table(data);
    const std::string table_file = (fs::path(o_.out) / "results_table.md").string();
    write_file_atomically(table_file, table);
    out_ << "results table: " << table_file << std::endl;
    if (!o_.update_readme.empty()) {
      update_marked_section(o_.update_readme, table);
      out_ << "updated the results table of " << o_.update_readme << std::endl;
    }
  }

  const CommandOptions& o_;
  const bool root_;
  NullStream null_;
  std::ostream& out_;
  std::ostream& err_;
  std::ostream& progress_;
  const Clock::time_point t0_;
  std::string dir_;
  std::vector<Case> cases_;
  std::vector<PeelCase> peel_cases_;
  std::vector<StudyPlan> plans_;
  std::vector<Case> batch_;
  std::vector<CaseRun> runs_;
  std::string peel_section_;
  double seconds_models_ = 0.0;
  int n_failed_ = 0;
};

} // namespace

int verify_command(const CommandOptions& o, std::ostream& out, std::ostream& err) {
  return Verify(o, out, err).run();
}

} // namespace mesowall::compare
