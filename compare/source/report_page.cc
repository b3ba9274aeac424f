/// @file report_page.cc
/// @brief DIR/report.html from DIR/report.md (compare/plots/report_html.py).

#include "mesowall/compare/report_page.h"

#include "mesowall/compare/report.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace mesowall::compare {

namespace fs = std::filesystem;

bool make_report_page(const std::string& dir) {
  const std::string script = find_plot_script("report_html.py");
  if (script.empty()) {
    std::cerr << "report page: compare/plots/report_html.py not found (set MESOWALL_PLOTS)\n";
    return false;
  }
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string log = (fs::path(dir) / "report_html.log").string();
  const std::string cmd = python + " '" + script + "' '" + dir + "' > '" + log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "report page: '" << cmd << "' failed (exit " << rc << "), see " << log << "\n";
    return false;
  }
  return true;
}

} // namespace mesowall::compare
