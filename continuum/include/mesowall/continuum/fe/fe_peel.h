#pragma once
/// @file fe_peel.h
/// @brief Continuum cohesive-zone reference of the symmetric T-peel (docs/peel.md): the upper
/// layer of the two-layer strip as a 3D finite-strain GOH solid (the element of fe_problem.h), the
/// lower one by symmetry about the interface plane, the interface the homogenised DPD bond law
/// (cohesive_law.h) acting on opening δ = 2 u_z, grip displacement control with step cutting.
/// No deal.II header here.

#include "mesowall/common/table.h"
#include "mesowall/continuum/cohesive_law.h"
#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/material/goh_parameters.h"

#include <mpi.h>

#include <string>

namespace mesowall::continuum::fe {

/// The strip: x across (a slice of `width`, x = 0 the strip's mid-plane, x = width free), y along
/// the strip (bonded for 0 <= y <= bonded_length, held in y at its far end), z normal (interface
/// plane z = 0). The layer (thickness H/2) is folded at y = 0 into a flap that rises to the grip
/// at z = H/4 + precrack_length (as the DPD scene: grips 2 a0 + H/2 apart); the grip face moves
/// up by the grip displacement and is free to slide in y (a roller).
struct FePeelProblem {
  GohParameters material; ///< fibre a0 Cartesian in the bonded part: (±sin α, cos α, 0)
  BondPopulation bonds;   ///< the DPD bond draws the interface law homogenises
  double thickness = 0.5; ///< H of the two layers together, mm
  double bonded_length = 4.0;
  double precrack_length = 0.25; ///< a0 (mm), > H/4
  double width = 0.1;            ///< modelled slice across the strip (one cell), mm
  double grip_travel = 3.0;      ///< final grip displacement (each grip), mm
  double step = 0.01;            ///< nominal grip increment, mm
  int cells_through_layer = 1;   ///< cells across H/2 (level 0)
  double cell_length = 0.125;    ///< cell size along y (level 0), mm
  int refinement = 0;            ///< halvings of those cells in y and z (x stays one cell)
  /// Viscous regularisation of the interface: T += η dδ/ds, s the grip displacement (kPa); 0 off.
  double viscosity = 0.0;
  /// Steady part: rows whose delamination length lies in [a0 + f0 L, a0 + f1 L].
  double steady_from = 0.3, steady_to = 0.7;
  /// The run stops when the front reaches a0 + stop_fraction L (the last ligament snaps
  /// unstably under displacement control).
  double stop_fraction = 0.9;
  int output_every = 0;          ///< VTU every n steps if options.output_dir is set (0: 10 in all)
  FeSolverOptions options;
};

/// Result (identical on every rank).
struct FePeelRun {
  /// Columns: grip_displacement_mm, peel_force_per_width_mN_per_mm, delamination_length_mm,
  /// arm_stretch, drive_work_mJ_per_mm, dissipated_mJ_per_mm (broken-bond energy per width),
  /// viscous_mJ_per_mm, newton_iterations.
  Table table;
  double steady_force = 0.0;    ///< mean force over the steady part (mN/mm)
  double steady_force_sd = 0.0; ///< SD of the rows over that part
  double peak_force = 0.0;      ///< largest force before the front has moved 0.5 mm
  double steady_arm_stretch = 0.0;
  double toughness = 0.0; ///< G of the interface law (mJ/mm²)
  double apparent_toughness = 0.0; ///< dissipated energy / broken area over the run
  long n_dofs = 0, n_cells = 0;
  int n_steps = 0, n_step_cuts = 0, newton_iterations = 0;
  double wall_seconds = 0.0;
  std::string linear_solver;
};

/// Runs the peel. Throws std::runtime_error if a step fails after options.max_step_cuts halvings.
FePeelRun solve_peel(const FePeelProblem& problem, MPI_Comm comm = MPI_COMM_WORLD);

} // namespace mesowall::continuum::fe
