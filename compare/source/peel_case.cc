/// @file peel_case.cc
/// @brief Peel case files: the entries of parameters/peel_parameters.h read by the case-file
/// machinery (ParameterFile); the run of a case is pipeline/peel_run.cc.

#include "mesowall/compare/peel_case.h"

#include "mesowall/common/text.h"

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/parameters/case_parameters.h"
#include "mesowall/compare/parameters/parameter_file.h"
#include "mesowall/compare/parameters/peel_parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

std::string fmt(double x, int precision = 4) {
  std::ostringstream o;
  o << std::setprecision(precision) << x;
  return o.str();
}

void peel_schema(parameters::Entries& e) {
  PeelCase scratch;
  parameters::entries_of(e, scratch);
}

/// The strip, the mesh and the interface's spread are physically meaningful.
void check_peel_case(const PeelCase& c, const parameters::ParameterFile& f) {
  if (!f.is_set("name"))
    throw CaseError(f.file(), 0, "name", "missing (every peel case names its output folder)", "");
  if (c.name.empty())
    throw f.error("name", "must be a non-empty name without spaces or slashes");
  if (!f.is_set("label"))
    throw CaseError(f.file(), 0, "label", "missing (the variant's name in the figure legend)", "");
  const auto& pc = c.config;
  if (pc.precrack_length >= pc.length)
    throw f.error("geometry/precrack length",
                  "must be shorter than the strip length " + fmt(pc.length) + " mm");
  if (pc.l0 > 0.5 * std::min(pc.width, pc.length))
    throw f.error("geometry/l0", "too coarse: needs at least two edges across width and length");
  if (pc.l_crit_sd > 0.0 && pc.l_crit_mean / pc.l_crit_sd < 0.2)
    throw f.error("interface/l_crit sd",
                  "more than 5 times the mean: the truncated normal is mostly resampling");
  if (pc.k_mm_sd > 0.0 && pc.k_mm_mean / pc.k_mm_sd < 0.2)
    throw f.error("interface/k_mm sd", "more than 5 times the mean");
}

} // namespace

PeelCase::PeelCase() {
  parameters::apply_defaults([this](parameters::Entries& e) { parameters::entries_of(e, *this); });
}

bool is_peel_case_file(const std::string& path) {
  return fs::path(path).extension() == ".prm" && case_file_kind(path) == CaseKind::peel;
}

PeelCase parse_peel_case_string(const std::string& text, const std::string& file) {
  parameters::ParameterFile f(peel_schema);
  f.parse(text, file);
  PeelCase c;
  f.read([&c](parameters::Entries& e) { parameters::entries_of(e, c); });
  c.file = file;
  check_peel_case(c, f);
  if (c.description.empty())
    c.description = c.label;
  c.config.name = c.name;
  return c;
}

PeelCase parse_peel_case_file(const std::string& path) {
  return parse_peel_case_string(read_case_text(path), path);
}

std::string peel_case_template() {
  return parameters::template_text(
      peel_schema, "mesowall peel case (delamination, paper figures 6-8, table 4): every entry at\n"
                   "its default; units: mm, kPa, mN, deg unless written after the number");
}

std::vector<PeelCase> all_peel_cases(const std::string& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& f : fs::directory_iterator(dir))
      if (is_peel_case_file(f.path().string()))
        files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<PeelCase> out;
  for (const auto& f : files)
    out.push_back(parse_peel_case_file(f.string()));
  return out;
}

} // namespace mesowall::compare
