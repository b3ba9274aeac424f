#pragma once
/// @file report.h
/// @brief The report page (results/report.md): every figure, the table of errors, the error
/// decomposition (discretization / model form, paper and calibrated parameters), calibration,
/// convergence orders and per-case times; plus the call of the plotting scripts.
///
/// Typical use after `verify` has run its cases (run_cases()) into DIR:
///   ReportData d = collect_results(dir, runs);    // errors from the runs' tables, studies
///   make_plots(dir);                               // compare/plots/plot_all.py
///   write_report(dir, d);                          // DIR/report.md
///   make_report_page(dir);                         // DIR/report.html (report_html.py)

#include "mesowall/common/table.h"
#include "mesowall/compare/case.h"
#include "mesowall/compare/convergence.h"
#include "mesowall/compare/pipeline/case_run.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mesowall::compare {

/// Reads a CSV written by Table::write_csv (numeric cells; a non-numeric cell becomes NaN).
/// Throws std::runtime_error if the file cannot be read.
Table read_csv_table(const std::string& path);

/// Wall time and size of one model run of a case.
struct ModelRun {
  std::string model;         ///< "dpd", "membrane", ...
  double wall_seconds = 0.0; ///< NaN if unknown
  double cpu_seconds = 0.0;  ///< CPU time of the run (NaN if unknown)
  long size = 0;             ///< particles or DoFs (0 if not applicable)
};

/// The largest difference of one quantity between a model and a reference along a case.
struct ErrorRow {
  std::string model, reference, quantity;
  double max_error = 0.0; ///< relative (or relative to the range, see by_range)
  bool by_range = false;  ///< normalised by the reference's range (forces)
  double tolerance = 0.0; ///< goal, if the verification states one (0: none)
  /// Goal met (only meaningful with a tolerance): max_error <= tolerance.
  bool pass() const { return tolerance > 0 && max_error <= tolerance; }
};

/// The goal (conventions §7) of one error row (0: none): DPD against the membrane (GOH or its own
/// Cauchy-Born limit) at the paper's resolution: two-fibre tube lambda_theta 1 %, lambda_z 2.5 %;
/// sheet lambda_x, lambda_y 2 %; four-fibre tube outer diameter 2 %, axial force 5 % of its range.
/// FE against the thick wall (sheets: against the membrane, exact for their homogeneous state)
/// 0.5 % on every quantity.
double error_goal(const Case& c, const std::string& model, const std::string& reference,
                  const std::string& quantity);

/// Error decomposition of one DPD curve (conventions §4.3): discretization = DPD vs its Cauchy-Born
/// membrane, model form = Cauchy-Born vs GOH membrane, total = DPD vs GOH membrane.
struct DecompositionRow {
  std::string parameters; ///< "paper" or "calibrated"
  std::string quantity;
  double discretization = 0.0, model_form = 0.0, total = 0.0;
};

/// Everything the report shows for one case.
struct CaseReport {
  std::string name, description;
  std::vector<ModelRun> runs;
  std::vector<ErrorRow> errors;
  std::vector<DecompositionRow> decomposition;
  /// Calibration (wlc_pow cases): k_a, l_max/l0 before -> after and the remaining error.
  std::optional<std::map<std::string, double>> calibration;
  double wall_seconds = 0.0;    ///< sum of the case's model run times (NaN if unknown)
  double elapsed_seconds = 0.0; ///< first model start to outputs written (NaN if unknown)
  double cpu_seconds = 0.0;     ///< sum of the case's model CPU times (NaN if unknown)
};

/// Goals met and goals stated (error rows with a tolerance) of one case.
std::pair<int, int> goals_met(const CaseReport& c);

/// The whole report.
struct ReportData {
  std::string title = "mesowall verification report";
  std::vector<CaseReport> cases;
  std::vector<ConvergenceStudy> convergence;  ///< DPD and FE studies (their CSVs in DIR)
  std::vector<std::string> convergence_files; ///< the CSV of each study (relative to DIR)
  /// Study runs that failed and were left out of the fits (DIR/convergence_*_failed.txt).
  std::vector<std::string> convergence_failures;
  /// Work-precision points per representative case (DIR/work_precision_<case>.csv).
  std::vector<std::pair<std::string, std::vector<WorkPoint>>> work_precision;
  std::vector<std::string> notes; ///< free lines shown at the top
  std::string peel_section;       ///< markdown of the peel tests (peel_report_section), if any
  double total_seconds = 0.0;
};

/// Errors of every model against the GOH membrane, of the DPD against the Cauchy-Born membrane
/// and of the FE against the thick wall (those present in `tables`, keyed by model name), on
/// compared_quantities(c), with their goals (error_goal()).
std::vector<ErrorRow> case_errors(const Case& c, const std::map<std::string, Table>& tables);

/// The decomposition rows of one DPD table, given its Cauchy-Born and GOH membrane tables.
std::vector<DecompositionRow> decompose_errors(const Case& c, const Table& dpd,
                                               const Table& cauchy_born, const Table& goh,
                                               const std::string& parameters);

/// The report of one case run: its models' tables (those with rows), times and sizes, plus what
/// `mesowall calibrate` left in DIR/<case>/ (calibration.csv, dpd_calibrated.csv,
/// cauchy_born_calibrated.csv), if present. A run without models is listed without data.
CaseReport case_report(const std::string& dir, const CaseRun& run);

/// A CaseReport for each run (case_report()), plus the studies found in DIR (convergence_*.csv
/// with their _failed.txt lists, work_precision_*.csv, as write_study() leaves them).
ReportData collect_results(const std::string& dir, const std::vector<CaseRun>& runs);

/// Runs compare/plots/plot_all.py on DIR with /usr/bin/python3 (the scripts are looked up in
/// $MESOWALL_PLOTS, then compare/plots below the working directory and its parents, then next
/// to the program's source tree). Returns false (and prints why on stderr) if it fails; the
/// report is still written, without the missing figures. Without VTK for Python or a display
/// (xvfb) the walls are not rendered: a note on stderr says so, and the plots still succeed.
bool make_plots(const std::string& dir);

/// Runs compare/plots/render_walls.py on DIR (a case folder or a results folder): walls.png
/// per tube or sheet case, peel_surface.png per peel case. Without VTK for Python or a display
/// (xvfb) it prints a note on stderr and returns false; a run never fails for it.
bool make_wall_pictures(const std::string& dir);

/// Runs compare/plots/report_html.py on DIR: DIR/report.html, the self-contained page of
/// DIR/report.md (its output in DIR/report_html.log). Returns false (and prints why on stderr)
/// if it fails; a figure the report names but that is missing stops the page.
bool make_report_page(const std::string& dir);

/// Runs compare/plots/<script> with the arguments, its output to `log`; returns its exit code
/// (-1 if the script is not found).
int run_plot_script(const std::string& script, const std::vector<std::string>& args,
                    const std::string& log);

/// Path of the plotting script compare/plots/<name>: looked up in $MESOWALL_PLOTS, then in
/// compare/plots below the current directory and its parents, below the executable's
/// directories, and in the source tree; empty if not found.
std::string find_plot_script(const std::string& name);

/// The text of DIR/report.md: notes, per-case times, the error table, the error decomposition,
/// calibration, convergence tables with fitted orders, work precision, the peel section and
/// every PNG found in DIR.
std::string report_page(const std::string& dir, const ReportData& data);

/// Writes report_page() to DIR/report.md (atomically).
void write_report(const std::string& dir, const ReportData& data);

/// The results table (markdown): per case the DPD's and the FE's largest error against their
/// goals, the goals met and the models' CPU time. What `verify` writes to DIR/results_table.md
/// and, with --update-readme, into the README.
std::string results_table(const ReportData& data);

/// The markers between which update_marked_section() replaces the text.
inline constexpr const char* results_begin_marker = "<!-- results:begin -->";
inline constexpr const char* results_end_marker = "<!-- results:end -->";

/// Throws std::runtime_error (naming the file) unless `path` can be read and holds
/// results_begin_marker and, after it, results_end_marker, each once.
void check_marked_section(const std::string& path);

/// Replaces the text between the two markers of `path` by `text` (the markers and everything
/// outside them stay) atomically; throws as check_marked_section().
void update_marked_section(const std::string& path, const std::string& text);

} // namespace mesowall::compare
