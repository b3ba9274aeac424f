#pragma once
/// @file verify_support.h
/// @brief Helpers of the DPD verification tests (test_verify_dpd.cc, test_long_verify_dpd.cc):
/// read a case of cases/, run a model through compare::run_model, and the error measures of the
/// report (max relative difference along the load path; forces relative to the reference range).

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/scheduler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mesowall::compare::verify {

/// cases/<name>.prm (the tests run in the project directory).
inline Case load_case(const std::string& name) {
  return parse_case_file("cases/" + name + ".prm");
}

/// Runs one model; a failed run fails the test with the model's message.
inline ModelResult run_ok(const Case& c, Model m) {
  ModelResult r = run_model(c, m);
  EXPECT_TRUE(r.ok()) << c.name << " " << to_string(m) << ": " << r.message;
  if (!r.ok())
    throw std::runtime_error(c.name + " " + to_string(m) + " failed: " + r.message);
  return r;
}

inline const std::vector<double> column(const Table& t, const std::string& name) {
  const int k = t.find(name);
  if (k < 0)
    throw std::runtime_error("verify: no column '" + name + "'");
  std::vector<double> v;
  for (const auto& row : t.rows)
    v.push_back(row[static_cast<std::size_t>(k)]);
  return v;
}

/// max_k |a_k - b_k| / |b_k| over the rows both tables have (same load path).
inline double max_relative(const Table& a, const Table& b, const std::string& name) {
  const auto va = column(a, name), vb = column(b, name);
  EXPECT_EQ(va.size(), vb.size()) << name;
  double e = 0.0;
  for (std::size_t k = 0; k < std::min(va.size(), vb.size()); ++k)
    e = std::max(e, std::abs(va[k] - vb[k]) / std::abs(vb[k]));
  return e;
}

/// max_k |a_k - b_k| / (max b - min b): forces, relative to the range of the reference.
inline double max_of_range(const Table& a, const Table& b, const std::string& name) {
  const auto va = column(a, name), vb = column(b, name);
  EXPECT_EQ(va.size(), vb.size()) << name;
  const auto [lo, hi] = std::minmax_element(vb.begin(), vb.end());
  double e = 0.0;
  for (std::size_t k = 0; k < std::min(va.size(), vb.size()); ++k)
    e = std::max(e, std::abs(va[k] - vb[k]));
  return e / (*hi - *lo);
}

/// One line per check: case, reference, particles, wall time, errors.
inline void report(const std::string& name, const std::string& ref, const ModelResult& dpd,
                   const std::vector<std::pair<std::string, double>>& errors) {
  std::cout << "[verify] " << name << " vs " << ref << ": " << dpd.n_particles << " particles, "
            << dpd.wall_seconds << " s;";
  for (const auto& [q, e] : errors)
    std::cout << " " << q << " " << 100.0 * e << " %";
  std::cout << std::endl;
}

/// The stiff sweep sheet 0006 (wlc_pow, k1 = 735 mu0, k2 = 303, 620 N at 1:0.5, at its fibre
/// limit) with DPD and its Cauchy-Born membrane, at DPD refinement `refinement`; `dpd_entries`
/// are further lines of subsection dpd.
inline std::string stiff_sweep_sheet(int refinement, const std::string& dpd_entries = "") {
  return R"(
set name = sweep_0006
set models = dpd, cauchy_born
subsection geometry
  set kind = sheet
  set length = 10 mm
  set width = 10 mm
  set thickness = 0.203205 mm
end
subsection material
  set mu0 = 7.97904 kPa
  set alpha = 46.7089 deg
  subsection diagonal fibres
    set k1 = 5867.23 kPa
    set k2 = 303.482
  end
end
subsection loading
  set protocol = edge_force
  set max load = 620462 mN
  set steps = 5
  set y edge force share = 0.5
end
subsection comparison
  set reference = cauchy_born
end
subsection dpd
  set matrix model = wlc_pow
  set l0 = 0.5 mm
  set refinement = )" +
         std::to_string(refinement) + "\n" + dpd_entries + "end\n";
}

/// Max relative errors of a tube run against a reference model.
struct Errors {
  double lambda_theta = 0.0, lambda_z = 0.0;
};

/// The continuum limit a DPD run is verified against (conventions §7): the GOH membrane for the
/// neo_hookean matrix, the lattice's own Cauchy-Born membrane for wlc_pow.
inline Model dpd_reference(const Case& c) {
  return c.matrix.model == dpd::MatrixConfig::Model::neo_hookean ? Model::membrane
                                                                 : Model::cauchy_born;
}

inline Errors tube_errors(const Case& c, Model reference) {
  const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, reference);
  Errors e;
  e.lambda_theta = max_relative(dpd.table, ref.table, "lambda_theta");
  e.lambda_z = max_relative(dpd.table, ref.table, "lambda_z");
  report(c.name + " (refinement " + std::to_string(c.geometry.refinement) + ")",
         to_string(reference), dpd, {{"lambda_theta", e.lambda_theta}, {"lambda_z", e.lambda_z}});
  return e;
}

/// Errors at the paper's resolution and at 4x the particles, with the observed order.
inline std::pair<Errors, Errors> tube_convergence(Case c, Model reference) {
  c.geometry.refinement = 0;
  const Errors e0 = tube_errors(c, reference);
  c.geometry.refinement = 1;
  const Errors e1 = tube_errors(c, reference);
  std::cout << "[verify] " << c.name << ": observed order lambda_theta "
            << std::log2(e0.lambda_theta / e1.lambda_theta) << ", lambda_z "
            << std::log2(e0.lambda_z / e1.lambda_z) << std::endl;
  return {e0, e1};
}

} // namespace mesowall::compare::verify
