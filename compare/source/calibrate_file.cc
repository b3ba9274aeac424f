/// @file calibrate_file.cc
/// @brief The calibrated copy of a case: in memory and as a .prm file with two entries changed.

#include "mesowall/compare/calibrate.h"

#include "mesowall/common/text.h"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

namespace {

/// Collapses runs of blanks to one space (deal.II compares entry names that way).
std::string squeeze(const std::string& s) {
  std::string out;
  bool blank = false;
  for (char ch : trim(s)) {
    if (ch == ' ' || ch == '\t') {
      blank = true;
      continue;
    }
    if (blank && !out.empty())
      out += ' ';
    blank = false;
    out += ch;
  }
  return out;
}

std::string format(double v) {
  std::ostringstream s;
  s << std::setprecision(8) << v;
  return s.str();
}

} // namespace

Case calibrated_case(const Case& c, const CalibrationResult& r) {
  Case out = c;
  out.name = c.name + "_calibrated";
  out.matrix.k_a = r.k_a;
  out.matrix.l_max_ratio = r.l_max_ratio;
  out.description = c.description + " [calibrated: k_a = " + format(r.k_a) +
                    " kPa, l_max/l0 = " + format(r.l_max_ratio) + "]";
  return out;
}

void write_calibrated_case_file(const Case& c, const CalibrationResult& r,
                                const std::string& path) {
  std::ifstream in(c.file);
  if (c.file.empty() || !in)
    throw std::runtime_error("write_calibrated_case_file: cannot read the case file '" + c.file +
                             "'");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);

  const std::string ka_line = "  set k_a         = " + format(r.k_a) + " kPa";
  const std::string lm_line = "  set l_max ratio = " + format(r.l_max_ratio);
  const std::string note = "# calibrated (mesowall calibrate): k_a and l_max ratio fitted to the "
                           "GOH membrane; initial k_a = " +
                           format(r.k_a_initial) +
                           " kPa, l_max ratio = " + format(r.l_max_ratio_initial);

  std::vector<std::string> out{note};
  std::vector<std::string> stack;
  bool done_ka = false, done_lm = false, seen_dpd = false;
  for (const auto& line : lines) {
    std::string code = line.substr(0, line.find('#'));
    const std::string t = squeeze(code);
    const bool in_dpd = stack.size() == 1 && stack[0] == "dpd";
    if (t.rfind("subsection ", 0) == 0) {
      stack.push_back(squeeze(t.substr(11)));
      if (stack.size() == 1 && stack[0] == "dpd")
        seen_dpd = true;
    } else if (t == "end") {
      if (in_dpd) {
        if (!done_ka)
          out.push_back(ka_line);
        if (!done_lm)
          out.push_back(lm_line);
        done_ka = done_lm = true;
      }
      if (!stack.empty())
        stack.pop_back();
    } else if (in_dpd && t.rfind("set ", 0) == 0) {
      const auto eq = t.find('=');
      const std::string entry = eq == std::string::npos ? "" : squeeze(t.substr(4, eq - 4));
      if (entry == "k_a") {
        out.push_back(ka_line);
        done_ka = true;
        continue;
      }
      if (entry == "l_max ratio") {
        out.push_back(lm_line);
        done_lm = true;
        continue;
      }
    }
    out.push_back(line);
  }
  if (!seen_dpd) {
    out.push_back("subsection dpd");
    out.push_back(ka_line);
    out.push_back(lm_line);
    out.push_back("end");
  }

  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o)
      throw std::runtime_error("cannot write " + tmp);
    for (const auto& l : out)
      o << l << '\n';
    if (!o)
      throw std::runtime_error("error while writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void write_calibration_csv(const CalibrationResult& r, const std::string& path) {
  Table t;
  t.columns = {"k_a_initial", "l_max_ratio_initial", "k_a",
               "l_max_ratio", "error_initial",       "error_calibrated",
               "rms_initial", "rms_calibrated",      "n_evaluations",
               "wall_s"};
  t.add_row({r.k_a_initial, r.l_max_ratio_initial, r.k_a, r.l_max_ratio, r.error_initial,
             r.error_calibrated, r.rms_initial, r.rms_calibrated,
             static_cast<double>(r.n_evaluations), r.wall_seconds});
  t.write_csv(path);
}

std::string CalibrationResult::summary() const {
  std::ostringstream s;
  s << std::setprecision(6);
  s << "k_a:          " << k_a_initial << " kPa -> " << k_a << " kPa\n";
  s << "l_max / l0:   " << l_max_ratio_initial << " -> " << l_max_ratio << "\n";
  s << "max error:    " << error_initial << " -> " << error_calibrated
    << " (Cauchy-Born vs GOH membrane, relative)\n";
  s << "rms error:    " << rms_initial << " -> " << rms_calibrated << "\n";
  s << "evaluations:  " << n_evaluations << " membrane sweeps in " << wall_seconds << " s\n";
  return s.str();
}

} // namespace mesowall::compare
