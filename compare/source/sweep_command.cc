/// @file sweep_command.cc
/// @brief The `mesowall sweep` command: arguments, progress, report section.

#include "mesowall/compare/sweep.h"

#include "mesowall/compare/pipeline/ranks.h"

#include <iostream>
#include <stdexcept>
#include <string>

namespace mesowall::compare {

std::string sweep_usage() {
  return R"(  sweep [--cases N] [--seed S] [--out DIR] [--threads N] [--no-refinement] [--no-fe]
      draw N cases (default 200, seed 1: reproducible; case k is the same for every N >= k)
      from the parameter space of docs/verification-sweep.md and run each with the defaults:
      DPD at 20 particles around and at 4x, membrane / Cauchy-Born membrane, thick wall and
      FE (tubes); DIR/sweep/sweep.csv (one row per case), sweep_loads.csv (errors per load),
      sweep.md (report section), cases/*.prm, runs/<case>/
)";
}

int sweep_command(const std::vector<std::string>& a, std::ostream& out, std::ostream& err) {
  SweepOptions o;
  auto value = [&](std::size_t& i) -> std::string {
    if (i + 1 >= a.size())
      throw std::invalid_argument("option " + a[i] + " needs a value");
    return a[++i];
  };
  try {
    for (std::size_t i = 1; i < a.size(); ++i) {
      const std::string& s = a[i];
      if (s == "--cases")
        o.n_cases = std::stoi(value(i));
      else if (s == "--seed")
        o.seed = std::stoull(value(i));
      else if (s == "--out")
        o.out_dir = value(i);
      else if (s == "--threads")
        o.n_threads = std::stoi(value(i));
      else if (s == "--no-refinement")
        o.refine = false;
      else if (s == "--no-fe")
        o.fe = false;
      else
        throw std::invalid_argument("unknown argument " + s);
    }
    if (o.n_cases < 1 || o.n_cases > 100000)
      throw std::invalid_argument("--cases must be between 1 and 100000");
    if (o.n_threads < 1 || o.n_threads > 64)
      throw std::invalid_argument("--threads must be between 1 and 64");
  } catch (const std::exception& e) {
    err << "mesowall sweep: " << e.what() << "\n\nusage:\n" << sweep_usage();
    return 2;
  }
  o.progress = [&](const std::string& line) { out << line << std::endl; };
  const SweepResult r = run_sweep(o);
  if (world_rank() == 0)
    out << sweep_report(r);
  return r.n_failed == 0 ? 0 : 1;
}

} // namespace mesowall::compare
