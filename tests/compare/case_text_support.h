#pragma once
/// @file case_text_support.h
/// @brief The cheap table-1 open tube as case-file text, and fresh temporary folders, shared by the
/// command and output tests (test_cli.cc, test_outputs.cc).

#include <unistd.h>

#include <filesystem>
#include <string>

namespace mesowall::compare::test {

/// The table-1 open tube (alpha = 30 deg, 520 particles) with DPD, GOH membrane, thick wall and
/// Cauchy-Born membrane (no FE: MPI is not initialised in these tests), ramped to `max_load_kPa`
/// in `steps` steps.
inline std::string cheap_tube_case(const std::string& name, int max_load_kPa, int steps) {
  return "set name = " + name + R"(
set models = dpd, membrane, thickwall, cauchy_born
subsection geometry
  set kind = tube
  set radius = 4.745 mm
  set length = 15.4917 mm
  set thickness = 0.43 mm
end
subsection material
  set alpha = 30 deg
end
subsection dpd
  set matrix model = neo_hookean
  set l0 = 1.485 mm
  set fibre l0 = 1.484 mm
  set max iterations = 200
end
subsection loading
  set max load = )" +
         std::to_string(max_load_kPa) + " kPa\n  set steps = " + std::to_string(steps) +
         "\nend\n";
}

/// A fresh empty folder `<tmp>/<prefix>_<tag>_<pid>`.
inline std::filesystem::path fresh_temp_dir(const std::string& prefix, const std::string& tag) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  (prefix + "_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

} // namespace mesowall::compare::test
