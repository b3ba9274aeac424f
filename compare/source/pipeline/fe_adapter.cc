/// @file fe_adapter.cc
/// @brief The deal.II FE of a case (tube or sheet), its rows in the output contract.

#include "adapters.h"

#include "mesowall/compare/pipeline/output_contract.h"
#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/thick_wall.h"

#include <mpi.h>

#include <filesystem>

namespace mesowall::compare::adapters {

namespace {

namespace fe = continuum::fe;

fe::FeSolverOptions solver_options(const Case& c) {
  fe::FeSolverOptions opt;
  opt.degree = c.continuum.fe_degree;
  opt.bulk_modulus_ratio = c.fe_bulk_ratio();
  return opt;
}

/// The FE prescribes the closed-vessel force f; the case ramps the end-ring force N of the
/// open tube. f = N − π r_in² P with r_in from the exact thick-wall solution.
std::vector<double> closed_vessel_forces(const Case& c) {
  continuum::ThickWallTube tw(continuum::GohMaterial(c.goh_parameters()), c.geometry.radius,
                              c.geometry.thickness, c.continuum.thick_wall_points);
  std::vector<double> f;
  for (double N : c.loads())
    f.push_back(tw.solve_wall_force(N, c.loading.fixed_pressure_kPa).axial_force_closed);
  return f;
}

fe::FeTubeProblem tube_problem(const Case& c) {
  const int scale = 1 << c.continuum.fe_refinement;
  fe::FeTubeProblem p;
  p.material = c.goh_parameters();
  p.R = c.geometry.radius;
  p.H = c.geometry.thickness;
  p.refinement = c.continuum.fe_refinement;
  p.n_radial = c.continuum.fe_n_radial_cells * scale;
  p.n_circumferential = c.continuum.fe_n_circumferential_cells * scale;
  p.options = solver_options(c);
  if (c.loading.protocol == Protocol::axial_force) {
    p.axial_mode = fe::AxialMode::force;
    p.sweep = fe::TubeSweep::axial_force;
    p.pressure_kPa = c.loading.fixed_pressure_kPa;
    p.loads = closed_vessel_forces(c);
  } else {
    p.axial_mode = c.loading.axial_stretch > 0 ? fe::AxialMode::stretch : fe::AxialMode::open;
    p.lambda_z = c.loading.axial_stretch > 0 ? c.loading.axial_stretch : 1.0;
    p.sweep = fe::TubeSweep::pressure;
    p.loads = c.loads();
  }
  return p;
}

fe::FeSheetProblem sheet_problem(const Case& c) {
  fe::FeSheetProblem p;
  p.material = c.goh_parameters();
  const auto size = c.sheet_size();
  p.Lx = size[0];
  p.Ly = size[1];
  p.H = c.geometry.thickness;
  p.forces_mN = c.loads();
  p.x_share = c.loading.x_edge_share;
  p.y_share = c.loading.y_edge_share;
  p.n_cells = c.continuum.fe_n_axial_cells * (1 << c.continuum.fe_refinement);
  p.options = solver_options(c);
  return p;
}

/// Under the axial-force protocol the FE's own wall resultant becomes the load column.
void wall_force_as_load(Table& t) {
  int w = t.find("wall_axial_force_mN");
  if (w < 0)
    w = t.find("axial_force_wall_mN");
  if (w >= 0)
    for (auto& row : t.rows)
      row[0] = row[static_cast<std::size_t>(w)];
}

/// Rank 0's `dir` on every rank (a staging folder is named after rank 0's process), created;
/// every rank then writes its piece of each load step there.
std::string shared_output_folder(std::string dir, MPI_Comm comm) {
  int n = static_cast<int>(dir.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, comm);
  dir.resize(static_cast<std::size_t>(n));
  MPI_Bcast(dir.data(), n, MPI_CHAR, 0, comm);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  MPI_Barrier(comm);
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  return dir;
}

} // namespace

ModelResult fe(const Case& c, const std::string& vtk_directory, bool alone) {
  ModelResult r;
  r.model = Model::fe;
  int mpi = 0;
  MPI_Initialized(&mpi);
  if (!mpi) {
    r.status = "unavailable";
    r.message = "MPI is not initialised (the FE runs inside the mesowall program)";
    return r;
  }
  const MPI_Comm comm = alone ? MPI_COMM_SELF : MPI_COMM_WORLD;
  const std::string output_dir =
      vtk_directory.empty() ? "" : shared_output_folder(vtk_directory, comm);
  fe::FeRun run;
  if (c.is_tube()) {
    fe::FeTubeProblem p = tube_problem(c);
    p.options.output_dir = output_dir;
    run = fe::solve_tube(p, comm);
    if (c.loading.protocol == Protocol::axial_force)
      wall_force_as_load(run.table);
  } else {
    fe::FeSheetProblem p = sheet_problem(c);
    p.options.output_dir = output_dir;
    run = fe::solve_sheet(p, comm);
  }
  if (!output_dir.empty()) // every rank's last piece is in place before rank 0 moves the folder
    MPI_Barrier(comm);
  r.n_dofs = run.n_dofs;
  r.n_cells = run.n_cells;
  r.iterations = run.newton_iterations;
  r.table = to_output_contract(c, r.model, run.table);
  r.n_steps = static_cast<int>(r.table.rows.size());
  r.message = run.linear_solver;
  return r;
}

} // namespace mesowall::compare::adapters
