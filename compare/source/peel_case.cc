/// @file peel_case.cc
/// @brief Peel case files (cases/peel_*.prm): a line-aware parser reusing the
/// case parser's QuantityPattern and CaseError.

#include "mesowall/compare/peel_case.h"

#include "mesowall/compare/case_parser.h"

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

using Dim = QuantityPattern::Dimension;
constexpr double big = 1e300;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

/// Where a value came from, for the messages.
struct Where {
  const std::string& file;
  int line;
  const std::string& entry;
  const std::string& value;
  [[noreturn]] void fail(const std::string& what) const {
    throw CaseError(file, line, entry, what, value);
  }
};

/// One declared entry: how to parse its value into the case.
struct Entry {
  std::string section; ///< "" (top level), "geometry", ...
  std::string name;
  std::string default_value;
  std::string doc;
  std::function<void(const Where&, PeelCase&)> apply;
};

/// A quantity in [min, max] (min excluded if !incl); keyword "default" leaves
/// the config value.
std::function<void(const Where&, PeelCase&)> quantity(Dim d, double min, double max, bool incl,
                                                      std::function<double&(PeelCase&)> target,
                                                      bool allow_default = false) {
  return [=](const Where& w, PeelCase& c) {
    if (allow_default && lower(trim(w.value)) == "default")
      return;
    const QuantityPattern p(d, min, max, incl);
    const std::string why = p.explain(w.value);
    if (!why.empty())
      w.fail(why);
    target(c) = p.convert(w.value);
  };
}

std::function<void(const Where&, PeelCase&)> integer(long min, long max,
                                                     std::function<void(PeelCase&, long)> set) {
  return [=](const Where& w, PeelCase& c) {
    const std::string s = trim(w.value);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0')
      w.fail("not an integer");
    if (v < min || v > max)
      w.fail("must lie in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    set(c, v);
  };
}

std::function<void(const Where&, PeelCase&)> boolean(std::function<bool&(PeelCase&)> target) {
  return [=](const Where& w, PeelCase& c) {
    const std::string s = lower(trim(w.value));
    if (s == "true" || s == "yes" || s == "on")
      target(c) = true;
    else if (s == "false" || s == "no" || s == "off")
      target(c) = false;
    else
      w.fail("not a boolean (true|false)");
  };
}

std::function<void(const Where&, PeelCase&)> text(std::function<std::string&(PeelCase&)> target,
                                                  bool nonempty) {
  return [=](const Where& w, PeelCase& c) {
    if (nonempty && trim(w.value).empty())
      w.fail("must not be empty");
    target(c) = trim(w.value);
  };
}

const std::vector<Entry>& entries() {
  using C = PeelCase;
  static const std::vector<Entry> t = {
      {"", "name", "peel", "output folder name",
       [](const Where& w, C& c) {
         const std::string s = trim(w.value);
         if (s.empty() || s.find_first_of("/\\ \t") != std::string::npos)
           w.fail("must be a non-empty name without spaces or slashes");
         c.name = s;
       }},
      {"", "description", "", "one line for the report",
       text([](C& c) -> std::string& { return c.description; }, false)},
      {"", "figures", "fig7",
       "comparison groups, comma separated (variants of one figure are "
       "plotted together)",
       [](const Where& w, C& c) {
         c.figures.clear();
         std::stringstream in(w.value);
         std::string item;
         while (std::getline(in, item, ',')) {
           const std::string s = trim(item);
           if (s.empty() || s.find_first_of("/\\ \t") != std::string::npos)
             w.fail("figure names are non-empty words without slashes");
           c.figures.push_back(s);
         }
         if (c.figures.empty())
           w.fail("needs at least one figure name");
       }},
      {"", "label", "", "variant name in the figure's legend",
       text([](C& c) -> std::string& { return c.label; }, true)},
      // geometry
      {"geometry", "width", "10 mm", "x extent of each layer",
       quantity(Dim::length, 0, big, false, [](C& c) -> double& { return c.config.width; })},
      {"geometry", "length", "10 mm", "y extent (pulling direction)",
       quantity(Dim::length, 0, big, false, [](C& c) -> double& { return c.config.length; })},
      {"geometry", "thickness", "0.5 mm", "H of the two-layer wall (each layer H/2)",
       quantity(Dim::length, 0, big, false, [](C& c) -> double& { return c.config.thickness; })},
      {"geometry", "l0", "0.206 mm", "requested matrix edge length",
       quantity(Dim::length, 0, big, false, [](C& c) -> double& { return c.config.l0; })},
      {"geometry", "refinement", "0", "each level halves l0",
       integer(0, 4, [](C& c, long v) { c.config.refinement = static_cast<int>(v); })},
      {"geometry", "precrack length", "0.25 mm",
       "unbonded length at the pulled edge (snapped to a row); folded: gap "
       "2 a0 + H/2",
       quantity(Dim::length, 0, big, true,
                [](C& c) -> double& { return c.config.precrack_length; })},
      {"geometry", "fold precrack", "true", "start with the unbonded flaps folded into a T",
       boolean([](C& c) -> bool& { return c.config.fold_precrack; })},
      // material
      {"material", "matrix model", "neo_hookean",
       "neo_hookean (exact network) | wlc_pow (the paper's WLC+POW springs + area constraint)",
       [](const Where& w, C& c) {
         const std::string s = lower(trim(w.value));
         if (s == "neo_hookean")
           c.config.matrix.model = dpd::MatrixConfig::Model::neo_hookean;
         else if (s == "wlc_pow")
           c.config.matrix.model = dpd::MatrixConfig::Model::wlc_pow;
         else
           w.fail("must be neo_hookean or wlc_pow");
       }},
      {"material", "mu0", "7.64 kPa", "matrix shear modulus",
       quantity(Dim::pressure, 0, big, false, [](C& c) -> double& { return c.config.matrix.mu0; })},
      {"material", "k_a", "default", "wlc_pow area constraint (eq. 2.10); default k_a = mu0",
       quantity(
           Dim::pressure, 0, big, true, [](C& c) -> double& { return c.config.matrix.k_a; },
           true)},
      {"material", "l_max ratio", "5", "wlc_pow: l_max / l0 of the WLC springs",
       quantity(Dim::none, 1, big, false,
                [](C& c) -> double& { return c.config.matrix.l_max_ratio; })},
      {"material", "pow exponent", "2", "wlc_pow: exponent m of the POW springs (eq. 2.8)",
       quantity(Dim::none, 0, big, false,
                [](C& c) -> double& { return c.config.matrix.pow_exponent; })},
      {"material", "fibres", "two_fibre", "two_fibre | none",
       [](const Where& w, C& c) {
         const std::string s = lower(trim(w.value));
         if (s == "two_fibre")
           c.config.fibres.layout = dpd::FibreConfig::Layout::two_fibre;
         else if (s == "none")
           c.config.fibres.layout = dpd::FibreConfig::Layout::none;
         else
           w.fail("must be two_fibre or none");
       }},
      {"material", "alpha", "30 deg", "fibre angle from the pulling direction (y)",
       quantity(Dim::angle, 0, 90, true,
                [](C& c) -> double& { return c.config.fibres.alpha_deg; })},
      {"material", "k1", "996.6 kPa", "fibre k1",
       quantity(Dim::pressure, 0, big, true,
                [](C& c) -> double& { return c.config.fibres.diagonal.k1; })},
      {"material", "k2", "524.6", "fibre k2 (dimensionless)",
       quantity(Dim::none, 0, big, true,
                [](C& c) -> double& { return c.config.fibres.diagonal.k2; })},
      {"material", "k_mf", "0.1 N/m", "fibre-matrix binding stiffness",
       quantity(Dim::stiffness, 0, big, true,
                [](C& c) -> double& { return c.config.fibres.k_mf; })},
      // interface
      {"interface", "k_mm mean", "0.005 N/m", "mean inter-layer bond stiffness",
       quantity(Dim::stiffness, 0, big, false, [](C& c) -> double& { return c.config.k_mm_mean; })},
      {"interface", "k_mm sd", "0.0005 N/m", "its standard deviation",
       quantity(Dim::stiffness, 0, big, true, [](C& c) -> double& { return c.config.k_mm_sd; })},
      {"interface", "l_crit mean", "0.01 mm", "mean critical extension",
       quantity(Dim::length, 0, big, false, [](C& c) -> double& { return c.config.l_crit_mean; })},
      {"interface", "l_crit sd", "0.0025 mm", "its standard deviation",
       quantity(Dim::length, 0, big, true, [](C& c) -> double& { return c.config.l_crit_sd; })},
      {"interface", "truncation", "resample",
       "draws <= 0: resample (normal truncated at zero) | clamp (to 1e-3 "
       "of the mean)",
       [](const Where& w, C& c) {
         const std::string s = lower(trim(w.value));
         if (s == "resample")
           c.config.truncation = dpd::PeelConfig::Truncation::resample;
         else if (s == "clamp")
           c.config.truncation = dpd::PeelConfig::Truncation::clamp;
         else
           w.fail("must be resample or clamp");
       }},
      // drive
      {"drive", "travel per step", "default", "grip travel per time step; default l_crit mean / 50",
       quantity(
           Dim::length, 0, big, false, [](C& c) -> double& { return c.config.travel_per_step; },
           true)},
      {"drive", "pull velocity", "default", "grip speed in mm/s (overrides travel per step)",
       quantity(
           Dim::none, 0, big, false, [](C& c) -> double& { return c.config.pull_velocity; }, true)},
      {"drive", "drag factor", "2", "lab-frame drag rate in units of c_t / length",
       quantity(Dim::none, 0, big, true, [](C& c) -> double& { return c.config.drag_factor; })},
      {"drive", "grip drag factor", "2", "drag on the grips' free y motion, units of c_t / length",
       quantity(Dim::none, 0, big, true,
                [](C& c) -> double& { return c.config.grip_drag_factor; })},
      {"drive", "release travel", "0.2 mm", "grip travel after the last bond broke",
       quantity(Dim::length, 0, big, true,
                [](C& c) -> double& { return c.config.release_travel; })},
      {"drive", "end displacement", "default",
       "grip travel at which to stop; default: full release",
       quantity(
           Dim::length, 0, big, false, [](C& c) -> double& { return c.config.end_displacement; },
           true)},
      {"drive", "time step safety", "0.3", "fraction of the stable step 2 sqrt(m / k_max)",
       quantity(Dim::none, 0, 1, false, [](C& c) -> double& { return c.config.time_step_safety; })},
      {"drive", "max steps", "2000000", "hard limit on the number of time steps",
       integer(1, 1000000000L, [](C& c, long v) { c.config.max_steps = v; })},
      {"drive", "gamma fraction", "0.1",
       "DPD gamma as a damping fraction per step at the stiff end",
       quantity(Dim::none, 0, 1, true, [](C& c) -> double& { return c.config.gamma_fraction; })},
      {"drive", "temperature", "0", "DPD random-force energy kBT in mJ (0: none)",
       quantity(Dim::none, 0, big, true, [](C& c) -> double& { return c.config.temperature_kBT; })},
      // ensemble
      {"ensemble", "seeds", "1, 2, 3, 4, 5", "one run per seed (bond draws and noise)",
       [](const Where& w, C& c) {
         std::vector<std::uint64_t> seeds;
         std::stringstream in(w.value);
         std::string item;
         while (std::getline(in, item, ',')) {
           const std::string s = trim(item);
           char* end = nullptr;
           const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
           if (s.empty() || *end != '\0' || s[0] == '-')
             w.fail("seed '" + s + "' is not a non-negative integer");
           if (std::find(seeds.begin(), seeds.end(), v) != seeds.end())
             w.fail("seed " + s + " appears twice");
           seeds.push_back(v);
         }
         if (seeds.empty())
           w.fail("needs at least one seed");
         c.config.seeds = seeds;
       }},
      {"ensemble", "threads", "2", "seeds run in parallel on this many threads",
       integer(1, 64, [](C& c, long v) { c.config.n_threads = static_cast<int>(v); })},
      {"ensemble", "output rows", "400", "rows of each peel CSV",
       integer(2, 100000, [](C& c, long v) { c.config.n_output_rows = static_cast<int>(v); })},
      {"ensemble", "snapshots", "8", "VTU / positions snapshots of the first seed (0: none)",
       integer(0, 1000, [](C& c, long v) { c.config.n_snapshots = static_cast<int>(v); })},
  };
  return t;
}

const Entry* find_entry(const std::string& section, const std::string& name) {
  for (const auto& e : entries())
    if (e.section == section && e.name == name)
      return &e;
  return nullptr;
}

std::string qualified(const std::string& section, const std::string& name) {
  return section.empty() ? name : section + "/" + name;
}

PeelCase defaults() {
  PeelCase c;
  c.config.n_threads = 2;
  c.config.n_snapshots = 8;
  c.config.seeds = {1, 2, 3, 4, 5};
  return c;
}

std::string fmt(double x, int precision = 4) {
  std::ostringstream o;
  o << std::setprecision(precision) << x;
  return o.str();
}

} // namespace

bool is_peel_case_file(const std::string& path) {
  const fs::path p(path);
  return p.extension() == ".prm" && p.filename().string().rfind("peel_", 0) == 0;
}

PeelCase parse_peel_case_string(const std::string& text_in, const std::string& file) {
  PeelCase c = defaults();
  c.file = file;
  std::set<std::string> sections;
  for (const auto& e : entries())
    if (!e.section.empty())
      sections.insert(e.section);
  std::set<std::string> seen;
  std::string section;
  int section_line = 0;
  std::istringstream in(text_in);
  std::string raw;
  int line_no = 0;
  bool has_label = false, has_name = false;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string line = raw;
    const auto hash = line.find('#');
    if (hash != std::string::npos)
      line = line.substr(0, hash);
    line = trim(line);
    if (line.empty())
      continue;
    if (line.rfind("subsection", 0) == 0 && (line.size() == 10 || std::isspace(line[10]))) {
      const std::string name = trim(line.substr(10));
      if (!section.empty())
        throw CaseError(file, line_no, section, "nested subsection (peel cases have one level)",
                        name);
      if (!sections.count(name))
        throw CaseError(file, line_no, name,
                        "unknown subsection (geometry, material, interface, "
                        "drive, ensemble)",
                        name);
      section = name;
      section_line = line_no;
      continue;
    }
    if (line == "end") {
      if (section.empty())
        throw CaseError(file, line_no, "end", "'end' without an open subsection", line);
      section.clear();
      continue;
    }
    if (line.rfind("set", 0) != 0 || line.size() < 4 || !std::isspace(line[3]))
      throw CaseError(file, line_no, qualified(section, "?"),
                      "expected 'set <entry> = <value>', 'subsection <name>' or 'end'", line);
    const std::string rest = trim(line.substr(3));
    const auto eq = rest.find('=');
    if (eq == std::string::npos)
      throw CaseError(file, line_no, qualified(section, rest), "missing '=' and value", "");
    const std::string name = trim(rest.substr(0, eq));
    const std::string value = trim(rest.substr(eq + 1));
    const std::string q = qualified(section, name);
    const Entry* e = find_entry(section, name);
    if (!e)
      throw CaseError(file, line_no, q, "unknown entry", value);
    if (!seen.insert(q).second)
      throw CaseError(file, line_no, q, "entry set twice", value);
    e->apply(Where{file, line_no, q, value}, c);
    has_label = has_label || q == "label";
    has_name = has_name || q == "name";
  }
  if (!section.empty())
    throw CaseError(file, section_line, section, "subsection not closed by 'end'", section);
  if (!has_name)
    throw CaseError(file, 0, "name", "missing (every peel case names its output folder)", "");
  if (!has_label)
    throw CaseError(file, 0, "label", "missing (the variant's name in the figure legend)", "");
  // consistency of the whole file
  auto where_of = [&](const std::string& entry) {
    // line of an entry for the messages: scan again (files are small)
    std::istringstream again(text_in);
    std::string l, sec;
    int n = 0;
    while (std::getline(again, l)) {
      ++n;
      std::string t = trim(l.substr(0, l.find('#')));
      if (t.rfind("subsection", 0) == 0)
        sec = trim(t.substr(10));
      else if (t == "end")
        sec.clear();
      else if (t.rfind("set", 0) == 0) {
        const std::string r = trim(t.substr(3));
        if (qualified(sec, trim(r.substr(0, r.find('=')))) == entry)
          return n;
      }
    }
    return 0;
  };
  const auto& pc = c.config;
  if (pc.precrack_length >= pc.length)
    throw CaseError(file, where_of("geometry/precrack length"), "geometry/precrack length",
                    "must be shorter than the strip length " + fmt(pc.length) + " mm",
                    fmt(pc.precrack_length));
  if (pc.l0 > 0.5 * std::min(pc.width, pc.length))
    throw CaseError(file, where_of("geometry/l0"), "geometry/l0",
                    "too coarse: needs at least two edges across width and length", fmt(pc.l0));
  if (pc.l_crit_sd > 0.0 && pc.l_crit_mean / pc.l_crit_sd < 0.2)
    throw CaseError(file, where_of("interface/l_crit sd"), "interface/l_crit sd",
                    "more than 5 times the mean: the truncated normal is mostly resampling",
                    fmt(pc.l_crit_sd));
  if (pc.k_mm_sd > 0.0 && pc.k_mm_mean / pc.k_mm_sd < 0.2)
    throw CaseError(file, where_of("interface/k_mm sd"), "interface/k_mm sd",
                    "more than 5 times the mean", fmt(pc.k_mm_sd));
  if (c.description.empty())
    c.description = c.label;
  c.config.name = c.name;
  return c;
}

PeelCase parse_peel_case_file(const std::string& path) {
  return parse_peel_case_string(read_case_text(path), path);
}

std::string peel_case_template() {
  std::ostringstream o;
  o << "# peel case (delamination, paper figures 6-8, table 4); units as "
       "written or SPEC §1\n";
  std::string section;
  for (const auto& e : entries()) {
    if (e.section != section) {
      if (!section.empty())
        o << "end\n";
      if (!e.section.empty())
        o << "\nsubsection " << e.section << "\n";
      section = e.section;
    }
    o << (section.empty() ? "" : "  ") << "set " << e.name << " = "
      << (e.default_value.empty() ? "-" : e.default_value) << "   # " << e.doc << "\n";
  }
  if (!section.empty())
    o << "end\n";
  return o.str();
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
