/// @file peel_case.cc
/// @brief Peel case files (cases/peel_*.prm): a line-aware parser reusing the
/// case parser's QuantityPattern and CaseError, the run of one case and the
/// report section.

#include "mesowall/compare/peel_case.h"

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/report.h"
#include "mesowall/compare/summary.h"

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

double steady_peel_force(const mesowall::Table& table) {
  const auto a = table.column("delamination_length_mm");
  if (a.empty())
    throw std::runtime_error("steady_peel_force: empty table");
  const double lo = *std::min_element(a.begin(), a.end());
  const double hi = *std::max_element(a.begin(), a.end());
  return dpd::mean_peel_force(table, lo + 0.2 * (hi - lo), lo + 0.8 * (hi - lo));
}

namespace {

int run_plot_script(const std::vector<std::string>& args, const std::string& log) {
  const fs::path script = find_plot_script("plot_peel.py");
  if (script.empty())
    return -1;
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string cmd = python + " '" + script.string() + "'";
  for (const auto& a : args)
    cmd += " '" + a + "'";
  cmd += " > '" + log + "' 2>&1";
  return std::system(cmd.c_str());
}

/// Minimal reader of the flat numbers of our own summary.json ("key": number).
std::map<std::string, double> read_numbers(const std::string& path) {
  std::map<std::string, double> m;
  std::ifstream in(path);
  std::string l;
  while (std::getline(in, l)) {
    const auto k0 = l.find('"');
    if (k0 == std::string::npos)
      continue;
    const auto k1 = l.find('"', k0 + 1);
    const auto colon = l.find(':', k1);
    if (k1 == std::string::npos || colon == std::string::npos)
      continue;
    const std::string v = trim(l.substr(colon + 1));
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    // the first occurrence wins: the ensemble's keys come before the per-seed "runs" array,
    // which repeats some of them (steady_force_mN_per_mm)
    if (end != v.c_str())
      m.emplace(l.substr(k0 + 1, k1 - k0 - 1), x);
  }
  return m;
}

} // namespace

PeelCaseRun run_peel_case(const PeelCase& c, const PeelCaseOptions& o) {
  PeelCaseRun out;
  dpd::PeelConfig cfg = c.config;
  if (o.quick) {
    // the quick form: the paper's resolution, drive and interface on a 5 x 5 mm patch, 2 seeds,
    // the first 2 mm of grip travel; ~5 % of the particle-steps of one full seed per seed (the
    // force level is that of the full patch within ~3 %, the 30/60 deg order is not: docs/peel.md)
    cfg.seeds.resize(std::min<std::size_t>(quick_peel_seeds, cfg.seeds.size()));
    cfg.width = std::min(cfg.width, quick_peel_width);
    cfg.length = std::min(cfg.length, quick_peel_length);
    cfg.end_displacement = std::min(cfg.length - cfg.precrack_length, quick_peel_travel);
  }
  const fs::path dir = fs::path(o.out_dir) / c.name;
  fs::create_directories(dir / "snapshots");
  out.output_dir = dir.string();
  if (o.progress)
    o.progress("peel " + c.name + ": " + std::to_string(cfg.seeds.size()) + " seeds on " +
               std::to_string(cfg.n_threads) + " threads");
  dpd::PeelRunOptions ro;
  ro.output_dir = dir.string();
  ro.snapshot_dir = (dir / "snapshots").string();
  ro.snapshot_seed = cfg.seeds.empty() ? 0 : cfg.seeds.front();
  out.result = dpd::run_peel(cfg, ro);
  const auto& runs = out.result.runs;
  out.result.mean.write_csv((dir / "peel.csv").string());
  // steady forces per seed and of the mean, energy-balance value, audit
  std::vector<double> f;
  double g = 0.0;
  for (const auto& r : runs) {
    f.push_back(steady_peel_force(r.table));
    g += r.interface_toughness / runs.size();
    out.max_audit_error = std::max(out.max_audit_error, std::abs(r.audit.residual()) /
                                                            std::max(1e-300, r.audit.drive_work));
  }
  out.steady_force = steady_peel_force(out.result.mean);
  double var = 0.0, fm = 0.0;
  for (double x : f)
    fm += x / f.size();
  for (double x : f)
    var += (x - fm) * (x - fm) / std::max<std::size_t>(1, f.size() - 1);
  out.steady_force_sd = std::sqrt(var);
  out.energy_balance_force = dpd::t_peel_energy_balance_force(g);

  JsonWriter j;
  j.begin_object();
  j.key("case").value(c.name);
  j.key("figures").begin_array();
  for (const auto& fg : c.figures)
    j.value(fg);
  j.end_array();
  j.key("label").value(c.label);
  j.key("description").value(c.description);
  j.key("quick").value(o.quick);
  j.key("matrix_model")
      .value(cfg.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean");
  j.key("width_mm").value(cfg.width);
  j.key("length_mm").value(cfg.length);
  j.key("alpha_deg").value(cfg.fibres.alpha_deg);
  j.key("k_mm_mean").value(cfg.k_mm_mean);
  j.key("k_mm_sd").value(cfg.k_mm_sd);
  j.key("l_crit_mean").value(cfg.l_crit_mean);
  j.key("l_crit_sd").value(cfg.l_crit_sd);
  j.key("n_seeds").value(static_cast<long>(runs.size()));
  j.key("n_threads").value(cfg.n_threads);
  j.key("ensemble_wall_seconds").value(out.result.wall_seconds);
  j.key("steady_force_mN_per_mm").value(out.steady_force);
  j.key("steady_force_sd_mN_per_mm").value(out.steady_force_sd);
  j.key("energy_balance_force_mN_per_mm").value(out.energy_balance_force);
  j.key("max_audit_error").value(out.max_audit_error);
  if (!runs.empty()) {
    j.key("n_particles").value(runs[0].n_particles);
    j.key("n_bonds").value(runs[0].n_bonds);
    j.key("time_step_s").value(runs[0].time_step);
  }
  j.key("runs").begin_array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    j.begin_object();
    j.key("seed").value(static_cast<long>(r.seed));
    j.key("wall_seconds").value(r.wall_seconds);
    j.key("cpu_seconds").value(r.cpu_seconds);
    j.key("steps").value(r.n_steps);
    j.key("broken").value(r.n_broken);
    j.key("bonds").value(r.n_bonds);
    j.key("fully_released").value(r.fully_released);
    j.key("max_broken_in_one_step").value(r.max_broken_in_one_step);
    j.key("steady_force_mN_per_mm").value(f[k]);
    j.key("interface_toughness_mJ_per_mm2").value(r.interface_toughness);
    j.key("audit_residual_over_work")
        .value(r.audit.residual() / std::max(1e-300, r.audit.drive_work));
    j.key("csv").value("peel_seed" + std::to_string(r.seed) + ".csv");
    j.end_object();
  }
  j.end_array();
  j.end_object();
  write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
  if (o.plots) {
    int rc = run_plot_script({"case", dir.string()}, (dir / "plots.log").string());
    // the figure plots of out_dir (peel_<figure>.png) with every case run there so far
    if (rc == 0)
      rc = run_plot_script({"figures", o.out_dir}, (dir / "plots_figures.log").string());
    if (rc != 0 && o.progress)
      o.progress("peel " + c.name + ": plots failed (see " + (dir / "plots.log").string() + ")");
  }
  if (o.progress) {
    std::ostringstream s;
    s << "peel " << c.name << ": steady force " << fmt(out.steady_force) << " +- "
      << fmt(out.steady_force_sd) << " mN/mm (G/2 = " << fmt(out.energy_balance_force)
      << "), audit error " << fmt(100 * out.max_audit_error, 2) << " %, " << std::fixed
      << std::setprecision(1) << out.result.wall_seconds << " s";
    o.progress(s.str());
  }
  return out;
}

std::string peel_report_section(const std::string& dir, const std::vector<PeelCase>& cases) {
  std::ostringstream md;
  // no heading: the report writes "## Peel tests" above this section
  if (cases.empty()) {
    md << "No peel case.\n";
    return md.str();
  }
  // figure plots (all variants of a figure in one PNG)
  run_plot_script({"figures", dir}, (fs::path(dir) / "plots_peel.log").string());
  md << "Ensemble-mean steady peel force per width (middle 60 % of the "
        "delamination range), its "
        "seed-to-seed standard deviation, and the energy-balance value G/2 of "
        "a T-peel with "
        "inextensible arms (G = broken-bond energy per area).\n\n";
  md << "| figure | variant | case | seeds | steady force (mN/mm) | SD | G/2 "
        "(mN/mm) | "
        "force / (G/2) | audit error | ensemble time (s) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::vector<std::pair<const PeelCase*, std::map<std::string, double>>>> by;
  for (const auto& c : cases) {
    const fs::path s = fs::path(dir) / c.name / "summary.json";
    std::string figs;
    for (const auto& fg : c.figures)
      figs += (figs.empty() ? "" : ", ") + fg;
    if (!fs::exists(s)) {
      md << "| " << figs << " | " << c.label << " | " << c.name << " | not run | | | | | | |\n";
      continue;
    }
    auto n = read_numbers(s.string());
    for (const auto& fg : c.figures)
      by[fg].push_back({&c, n});
    md << "| " << figs << " | " << c.label << " | " << c.name << " | " << n["n_seeds"] << " | "
       << fmt(n["steady_force_mN_per_mm"]) << " | " << fmt(n["steady_force_sd_mN_per_mm"], 2)
       << " | " << fmt(n["energy_balance_force_mN_per_mm"]) << " | "
       << fmt(n["steady_force_mN_per_mm"] / n["energy_balance_force_mN_per_mm"], 3) << " | "
       << fmt(100 * n["max_audit_error"], 2) << " % | " << fmt(n["ensemble_wall_seconds"], 3)
       << " |\n";
  }
  md << "\nClaims of the paper, on the ensemble means:\n\n";
  auto claim = [&](const std::string& fig, const std::string& what,
                   const std::function<bool(const std::map<std::string, double>&,
                                            const std::map<std::string, double>&)>& is_first,
                   const std::string& name) {
    auto it = by.find(fig);
    if (it == by.end() || it->second.size() < 2) {
      md << "- " << what << ": not run\n";
      return;
    }
    const std::map<std::string, double>* hi = nullptr;
    const std::map<std::string, double>* lo = nullptr;
    for (const auto& [pc, n] : it->second) {
      (void)pc;
      for (const auto& [pc2, n2] : it->second)
        if (&n != &n2 && is_first(n, n2)) {
          hi = &n;
          lo = &n2;
        }
    }
    if (!hi) {
      md << "- " << what << ": variants not found in " << fig << "\n";
      return;
    }
    const double a = hi->at("steady_force_mN_per_mm"), b = lo->at("steady_force_mN_per_mm");
    md << "- " << what << ": " << fmt(a) << " vs " << fmt(b) << " mN/mm -> "
       << (a > b ? "**holds**" : "**does not hold**") << " (" << name << ")\n";
  };
  claim(
      "fig7", "30 deg peel force exceeds the 60 deg one",
      [](const auto& x, const auto& y) { return x.at("alpha_deg") < y.at("alpha_deg"); }, "fig7");
  claim(
      "fig8a", "doubling mean k_mm raises the peel force",
      [](const auto& x, const auto& y) { return x.at("k_mm_mean") > y.at("k_mm_mean"); }, "fig8a");
  claim(
      "fig8b", "l_crit SD 100% gives a slightly higher mean force than SD 25% (paper)",
      [](const auto& x, const auto& y) { return x.at("l_crit_sd") > y.at("l_crit_sd"); }, "fig8b");
  // Sommer et al. 2008: axial strips (fibres 60 deg from the peel direction) peel at a higher
  // force than circumferential ones (34.8 +- 15.5 vs 22.9 +- 2.9 mN/mm).
  auto axial_first = [](const auto& x, const auto& y) { return x.at("alpha_deg") > y.at("alpha_deg"); };
  claim("tissue", "axial strips peel above circumferential ones (Sommer 2008)", axial_first,
        "tissue, direction-dependent interface");
  claim("tissue_iso", "axial strips peel above circumferential ones (Sommer 2008)", axial_first,
        "tissue_iso, one isotropic interface");
  md << "\n";
  for (const auto& [fig, v] : by) {
    (void)v;
    const std::string png = "peel_" + fig + ".png";
    if (fs::exists(fs::path(dir) / png))
      md << "![" << fig << "](" << png << ")\n\n";
  }
  for (const auto& c : cases)
    if (fs::exists(fs::path(dir) / c.name / "peel_strip.png")) {
      md << "![snapshots " << c.name << "](" << c.name << "/peel_strip.png)\n\n";
      break;
    }
  return md.str();
}

std::string run_peel_cases_for_report(const std::string& case_dir, const std::string& out_dir,
                                      bool quick,
                                      const std::function<void(const std::string&)>& progress,
                                      int* n_failed) {
  const std::vector<PeelCase> cases = all_peel_cases(case_dir);
  for (const auto& c : cases) {
    PeelCaseOptions o;
    o.out_dir = out_dir;
    o.quick = quick;
    o.progress = progress;
    try {
      run_peel_case(c, o);
    } catch (const std::exception& e) {
      if (progress)
        progress("peel " + c.name + ": failed: " + e.what());
      if (n_failed)
        ++*n_failed;
    }
  }
  return peel_report_section(out_dir, cases);
}

} // namespace mesowall::compare
