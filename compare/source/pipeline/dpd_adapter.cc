/// @file dpd_adapter.cc
/// @brief The quasi-static DPD run of a case, its reported rows in the output contract.

#include "adapters.h"

#include "mesowall/compare/pipeline/output_contract.h"
#include "mesowall/dpd/run.h"

#include <cmath>
#include <sstream>

namespace mesowall::compare::adapters {

namespace {

/// The rows after the preload steps, with the load column taken from the case's reported loads
/// (row k <-> load k) and put first.
Table reported_rows(const Case& c, const Table& run_table) {
  const std::size_t np = static_cast<std::size_t>(c.n_preload_steps());
  const auto loads = c.loads();
  const std::string load = c.loading.protocol == Protocol::pressure ? "P_kPa" : "F_mN";
  Table t;
  t.columns.push_back(load);
  for (const auto& col : run_table.columns)
    if (col != load)
      t.columns.push_back(col);
  for (std::size_t k = 0; np + k < run_table.rows.size() && k < loads.size(); ++k) {
    std::vector<double> row{loads[k]};
    for (std::size_t j = 0; j < run_table.columns.size(); ++j)
      if (run_table.columns[j] != load)
        row.push_back(run_table.rows[np + k][j]);
    t.add_row(std::move(row));
  }
  return t;
}

} // namespace

ModelResult dpd(const Case& c, const std::string& vtk_directory) {
  dpd::RunOptions o;
  o.throw_on_failure = false;
  o.vtk_directory = vtk_directory; // empty: no VTK output
  const dpd::DpdRun run = dpd::run_quasi_static(c.to_scene_config(), o);
  ModelResult r;
  r.model = Model::dpd;
  r.n_particles = run.n_particles;
  const std::size_t np = static_cast<std::size_t>(c.n_preload_steps());
  for (std::size_t i = np; i < run.iterations_per_step.size(); ++i)
    r.iterations.push_back(run.iterations_per_step[i]);
  r.table = to_output_contract(c, r.model, reported_rows(c, run.table));
  r.n_steps = static_cast<int>(r.table.rows.size());
  r.binding_slip = run.max_binding_slip;
  r.binding_stiffness = run.binding_stiffness;
  r.binding_raises = run.n_binding_raises;
  r.binding_slip_ratio =
      run.max_binding_slip / (c.geometry.l0 / std::ldexp(1.0, c.geometry.refinement));
  if (r.binding_slip_ratio > binding_slip_warning_ratio) {
    std::ostringstream w;
    w << "the fibres slide against the matrix by up to " << r.binding_slip << " mm ("
      << 100.0 * r.binding_slip_ratio << " % of the lattice edge): the binding k_mf is soft for "
      << "these fibre forces, so the DPD is not the homogenised wall; raise dpd/k_mf (it ended at "
      << r.binding_stiffness << " mN/mm)";
    r.warning = w.str();
  }
  if (!run.completed) {
    r.status = "failed";
    r.message =
        "DPD run stopped after " + std::to_string(r.n_steps) + " reported steps: " + run.failure;
  }
  return r;
}

} // namespace mesowall::compare::adapters
