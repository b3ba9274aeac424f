/// @file outputs.cc
/// @brief summary.json and the atomic assembly of a case folder.

#include "mesowall/compare/pipeline/outputs.h"

#include "mesowall/compare/cauchy_born.h"

#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

/// A number, or null if it is not finite.
Json number(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}

Json model_entry(const ModelResult& r) {
  Json j;
  j["status"] = r.status;
  if (!r.message.empty())
    j["message"] = r.message;
  j["csv"] = r.table.rows.empty() ? "" : to_string(r.model) + ".csv";
  // A reused result cost this case nothing; its own run's time is kept beside it.
  const bool reused = !r.reused_from.empty();
  j["wall_seconds"] = reused ? 0.0 : r.wall_seconds;
  j["cpu_seconds"] = reused ? 0.0 : r.cpu_seconds;
  if (reused) {
    j["reused_from"] = r.reused_from;
    j["original_wall_seconds"] = r.wall_seconds;
  }
  if (r.n_particles)
    j["n_particles"] = r.n_particles;
  if (r.n_dofs)
    j["n_dofs"] = r.n_dofs;
  if (r.n_cells)
    j["n_cells"] = r.n_cells;
  if (r.n_quadrature_points)
    j["n_quadrature_points"] = r.n_quadrature_points;
  j["n_steps"] = r.n_steps;
  if (r.model == Model::dpd) {
    j["binding_slip_mm"] = number(r.binding_slip);
    j["binding_slip_over_edge"] = number(r.binding_slip_ratio);
    j["k_mf_mN_per_mm"] = number(r.binding_stiffness);
    j["binding_raises"] = r.binding_raises;
  }
  if (!r.warning.empty())
    j["warning"] = r.warning;
  if (!r.iterations.empty()) {
    long total = 0;
    for (int k : r.iterations)
      total += k;
    j[r.model == Model::fe ? "newton_iterations" : "iterations"] = r.iterations;
    j["total_iterations"] = total;
  }
  return j;
}

Json comparison_entry(const PairComparison& p) {
  Json j;
  j["model"] = to_string(p.a);
  j["reference"] = to_string(p.b);
  j["load_column"] = p.difference.load_column;
  j["load_range"] = Json::array({number(p.difference.load_min), number(p.difference.load_max)});
  Json& qs = j["quantities"] = Json::object();
  for (const auto& q : p.difference.quantities)
    qs[q.quantity] = {{"max_abs", number(q.max_abs)},
                      {"max_rel", number(q.max_rel)},
                      {"max_rel_to_range", number(q.range > 0 ? q.max_abs / q.range : NAN)},
                      {"load_at_max_abs", number(q.load_at_max_abs)},
                      {"n_points", q.n_points}};
  return j;
}

/// Tolerance checks against the case's reference (informative; the tests decide).
Json tolerance_entry(const CaseRun& run) {
  const Case& c = run.c;
  Json j;
  j["reference"] = c.comparison.reference;
  j["relative"] = number(c.comparison.relative_tolerance);
  j["absolute"] = number(c.comparison.absolute_tolerance);
  Json& checks = j["checks"] = Json::array();
  std::vector<std::pair<std::string, bool>> quantities;
  try {
    quantities = compared_quantities(c);
  } catch (const std::exception&) {
  }
  const Model ref = model_from_string(c.comparison.reference);
  for (const auto& p : run.pairs) {
    if (p.b != ref)
      continue;
    for (const auto& [name, by_range] : quantities) {
      const QuantityDifference* q = p.difference.find(name);
      if (!q)
        continue;
      const double err =
          by_range ? (q->range > 0 ? q->max_abs / q->range : q->max_abs) : q->max_rel;
      const bool pass =
          err <= c.comparison.relative_tolerance ||
          (c.comparison.absolute_tolerance > 0 && q->max_abs <= c.comparison.absolute_tolerance);
      checks.push_back({{"model", to_string(p.a)},
                        {"quantity", name},
                        {"error", number(err)},
                        {"normalised_by", by_range ? "range" : "value"},
                        {"pass", pass}});
    }
  }
  return j;
}

void rename_or_throw(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + from.string() + " to " + to.string() + ": " +
                             ec.message());
}

fs::path fresh_folder(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  fs::create_directories(p, ec);
  if (ec)
    throw std::runtime_error("cannot create " + p.string() + ": " + ec.message());
  return p;
}

/// Replaces `dir` by `assembled` in one step (as far as the file system allows).
void replace_folder(const fs::path& assembled, const fs::path& dir, const fs::path& old) {
  std::error_code ec;
  if (fs::exists(dir)) {
    fs::remove_all(old, ec);
    fs::rename(dir, old, ec);
    if (ec)
      throw std::runtime_error("cannot move the previous " + dir.string() +
                               " aside: " + ec.message());
  }
  rename_or_throw(assembled, dir);
  fs::remove_all(old, ec);
}

const Model all_models[] = {Model::dpd, Model::membrane, Model::thickwall, Model::fe,
                            Model::cauchy_born};

} // namespace

Json summary_json(const CaseRun& run) {
  const Case& c = run.c;
  Json j;
  j["case"] = c.name;
  j["file"] = c.file;
  j["description"] = c.description;
  j["load_column"] = c.load_column();
  j["geometry"] = c.is_tube() ? "tube" : "sheet";
  if (!c.is_tube()) {
    // the size every model solves: the requested one rounded to whole lattice cells
    const auto size = c.sheet_size();
    j["sheet_size_mm"] = {number(size[0]), number(size[1])};
  }
  j["matrix_model"] =
      c.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean";
  j["wall_seconds"] = number(run.wall_seconds);
  j["elapsed_seconds"] = number(run.elapsed_seconds);
  double cpu = 0.0;
  for (const auto& r : run.runs)
    if (r.reused_from.empty())
      cpu += r.cpu_seconds;
  j["cpu_seconds"] = number(cpu);
  Json& models = j["models"] = Json::object();
  for (const auto& r : run.runs) {
    Json& m = models[to_string(r.model)] = model_entry(r);
    if (r.model == Model::fe)
      m["bulk_ratio"] = number(c.fe_bulk_ratio()); // K / mu0 the FE solved with
  }
  Json& comparisons = j["comparisons"] = Json::array();
  for (const auto& p : run.pairs)
    comparisons.push_back(comparison_entry(p));
  j["tolerance"] = tolerance_entry(run);
  return j;
}

std::string vtk_folder(Model m) {
  switch (m) {
  case Model::dpd:
    return "vtk";
  case Model::fe:
    return "fe";
  default:
    return "vtk_" + to_string(m);
  }
}

fs::path vtk_staging(const std::string& out_dir, const std::string& name, Model m) {
  return fs::path(out_dir) / ("." + name + "." + vtk_folder(m) + "-" + std::to_string(::getpid()));
}

void link_staged_outputs(const std::string& out_dir, Model m, const std::string& from,
                         const std::string& to) {
  const fs::path src = vtk_staging(out_dir, from, m), dst = vtk_staging(out_dir, to, m);
  std::error_code ec;
  if (!fs::exists(src, ec))
    return;
  fs::remove_all(dst, ec);
  fs::copy(src, dst, fs::copy_options::recursive | fs::copy_options::create_hard_links, ec);
  if (ec) { // another file system: copy the bytes
    fs::remove_all(dst, ec);
    fs::copy(src, dst, fs::copy_options::recursive, ec);
  }
}

bool writes_case_folders() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (!initialised || finalised)
    return true;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}

void drop_staged_outputs(const std::string& out_dir, const std::string& name) {
  std::error_code ec;
  for (Model m : all_models)
    fs::remove_all(vtk_staging(out_dir, name, m), ec);
}

std::string write_case_outputs(const CaseRun& run, const std::string& out_dir) {
  const std::string pid = std::to_string(::getpid());
  const fs::path dir = fs::path(out_dir) / run.c.name;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());
  const fs::path tmp = fresh_folder(fs::path(out_dir) / ("." + run.c.name + ".tmp-" + pid));
  for (const auto& r : run.runs)
    if (!r.table.rows.empty())
      r.table.write_csv((tmp / (to_string(r.model) + ".csv")).string());
  write_json_atomically((tmp / "summary.json").string(), summary_json(run));
  for (Model m : all_models) // the VTK series the models staged
    if (const fs::path vtk = vtk_staging(out_dir, run.c.name, m); fs::exists(vtk))
      rename_or_throw(vtk, tmp / vtk_folder(m));
  replace_folder(tmp, dir, fs::path(out_dir) / ("." + run.c.name + ".old-" + pid));
  return dir.string();
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out)
      throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out)
      throw std::runtime_error("error while writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void write_json_atomically(const std::string& path, const Json& document) {
  // invalid UTF-8 in a message or description is replaced, not fatal
  write_file_atomically(path, document.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
}

} // namespace mesowall::compare
