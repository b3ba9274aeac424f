/// @file plots.cc
/// @brief The plotting scripts (compare/plots, matplotlib) called on a results folder.

#include "mesowall/compare/report/report.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace mesowall::compare {

namespace fs = std::filesystem;

std::string find_plot_script(const std::string& name) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("MESOWALL_PLOTS"))
    candidates.emplace_back(env);
  for (fs::path p = fs::current_path();; p = p.parent_path()) {
    candidates.push_back(p / "compare" / "plots");
    if (p == p.parent_path())
      break;
  }
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    exe[n] = '\0';
    for (fs::path p = fs::path(exe).parent_path(); p != p.parent_path(); p = p.parent_path())
      candidates.push_back(p / "compare" / "plots");
  }
  candidates.push_back(fs::path(__FILE__).parent_path().parent_path().parent_path() / "plots");
  for (const auto& c : candidates)
    if (fs::exists(c / name))
      return (c / name).string();
  return {};
}

namespace {

/// The first line of the file that starts with `prefix` (empty if none).
std::string line_starting_with(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0)
      return line;
  return {};
}

/// render_walls.py's line when it rendered nothing for want of VTK or a display, as a note on
/// stderr; false if there is no such line.
bool print_missing_renderer_note(const std::string& log) {
  const std::string note = line_starting_with(log, "render_walls: no pictures");
  if (!note.empty())
    std::cerr << "note: the walls were not rendered (no walls.png / peel_surface.png); " << note
              << "\n";
  return !note.empty();
}

/// Runs compare/plots/<script> on `dir`, its output to dir/<log_name>; says on stderr why it
/// failed (a missing renderer is a note). Returns its exit status (-1: script not found).
int run_on_folder(const std::string& script, const std::string& dir, const std::string& log_name) {
  const std::string log = dir + "/" + log_name;
  const int rc = run_plot_script(script, {dir}, log);
  if (rc == -1)
    std::cerr << "mesowall: compare/plots/" << script << " not found (set MESOWALL_PLOTS)\n";
  else if (!print_missing_renderer_note(log) && rc != 0)
    std::cerr << "mesowall: " << script << " " << dir << " failed, see " << log << "\n";
  return rc;
}

} // namespace

bool make_plots(const std::string& dir) {
  return run_on_folder("plot_all.py", dir, "plots.log") == 0;
}

bool make_wall_pictures(const std::string& dir) {
  return run_on_folder("render_walls.py", dir, "render_walls.log") == 0;
}

bool make_report_page(const std::string& dir) {
  return run_on_folder("report_html.py", dir, "report_html.log") == 0;
}

int run_plot_script(const std::string& script, const std::vector<std::string>& args,
                    const std::string& log) {
  const fs::path path = find_plot_script(script);
  if (path.empty())
    return -1;
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string cmd = python + " '" + path.string() + "'";
  for (const auto& a : args)
    cmd += " '" + a + "'";
  cmd += " > '" + log + "' 2>&1";
  return std::system(cmd.c_str());
}

} // namespace mesowall::compare
