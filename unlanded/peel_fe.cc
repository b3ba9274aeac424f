/// @file peel_fe.cc
/// @brief FE reference run of a peel case (see peel_fe.h).

#include "mesowall/compare/peel_fe.h"

#include "mesowall/dpd/peel/peel.h"

#include <mpi.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace mesowall::compare {

namespace {
constexpr double pi = 3.14159265358979323846;
}

continuum::fe::FePeelProblem fe_peel_problem(const PeelCase& c, bool quick) {
  const dpd::PeelConfig& d = c.config;
  continuum::fe::FePeelProblem pb;
  if (d.fibres.layout == dpd::FibreConfig::Layout::two_fibre)
    pb.material = continuum::GohParameters::two_fibre_sheet(
        d.matrix.mu0, d.fibres.diagonal.k1, d.fibres.diagonal.k2, d.fibres.alpha_deg * pi / 180.0);
  else if (d.fibres.layout == dpd::FibreConfig::Layout::none)
    pb.material.mu = d.matrix.mu0;
  else
    throw std::invalid_argument(c.file + ": the FE peel takes fibres two_fibre or none");
  // Mean bond area of the DPD scene (the homogenised law's A): built once, no dynamics.
  dpd::PeelConfig geo = d;
  if (quick) {
    geo.width = quick_peel_width;
    geo.length = quick_peel_length;
  }
  const dpd::PeelScene scene = dpd::build_peel_scene(geo, 1);
  double area = 0.0;
  for (double a : scene.bond_area)
    area += a / double(scene.bond_area.size());
  pb.bonds.k_mean = d.k_mm_mean;
  pb.bonds.k_sd = d.k_mm_sd;
  pb.bonds.l_crit_mean = d.l_crit_mean;
  pb.bonds.l_crit_sd = d.l_crit_sd;
  pb.bonds.bond_area = area;
  pb.thickness = d.thickness;
  pb.precrack_length = scene.precrack_length > 0 ? scene.precrack_length : d.precrack_length;
  pb.bonded_length = geo.length - pb.precrack_length;
  pb.width = 0.1;
  pb.cell_length = 0.125;
  pb.cells_through_layer = 1;
  pb.step = 0.02;
  pb.grip_travel = 4.0 * geo.length;
  pb.stop_fraction = 0.85;
  return pb;
}

continuum::fe::FePeelRun run_peel_case_fe(const PeelCase& c, const std::string& out_dir,
                                           bool quick) {
  continuum::fe::FePeelProblem pb = fe_peel_problem(c, quick);
  const std::string dir = out_dir + "/" + c.name;
  std::filesystem::create_directories(dir + "/fe");
  pb.options.output_dir = dir + "/fe";
  pb.options.output_name = "fe";
  const continuum::fe::FePeelRun run = continuum::fe::solve_peel(pb, MPI_COMM_SELF);
  std::ofstream o(dir + "/fe.csv");
  o << std::setprecision(10);
  for (std::size_t i = 0; i < run.table.columns.size(); ++i)
    o << (i ? "," : "") << run.table.columns[i];
  o << "\n";
  for (const auto& r : run.table.rows) {
    for (std::size_t i = 0; i < r.size(); ++i)
      o << (i ? "," : "") << r[i];
    o << "\n";
  }
  std::ofstream j(dir + "/fe_summary.json");
  j << std::setprecision(10) << "{\n  \"case\": \"" << c.name << "\",\n  \"quick\": "
    << (quick ? "true" : "false") << ",\n  \"bond_area_mm2\": " << pb.bonds.bond_area
    << ",\n  \"bonded_length_mm\": " << pb.bonded_length << ",\n  \"n_dofs\": " << run.n_dofs
    << ",\n  \"n_cells\": " << run.n_cells << ",\n  \"steps\": " << run.n_steps
    << ",\n  \"step_cuts\": " << run.n_step_cuts << ",\n  \"newton_iterations\": "
    << run.newton_iterations << ",\n  \"wall_seconds\": " << run.wall_seconds
    << ",\n  \"steady_force_mN_per_mm\": " << run.steady_force
    << ",\n  \"steady_force_row_sd_mN_per_mm\": " << run.steady_force_sd
    << ",\n  \"peak_force_mN_per_mm\": " << run.peak_force
    << ",\n  \"steady_arm_stretch\": " << run.steady_arm_stretch
    << ",\n  \"toughness_mN_per_mm\": " << run.toughness
    << ",\n  \"apparent_toughness_mN_per_mm\": " << run.apparent_toughness << "\n}\n";
  return run;
}

} // namespace mesowall::compare
