#pragma once
/// @file peel.h
/// @brief The two-layer peel test (conventions §3 "Delamination", paper §2.4.2, §3.3, figures 6-8):
/// scene builder, dynamic run with breakable inter-layer bonds, ensembles over seeds, analysis.

#include <mesowall/common/table.h>
#include <mesowall/dpd/peel/peel_config.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/velocity_verlet.h>
#include <mesowall/dpd/terms/layer_bonds.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// Draws n values of N(mean, sd) from counter-based random numbers (value b depends only on
/// (b, stream, seed)). Draws <= 0: Truncation::resample redraws (a normal truncated at zero),
/// Truncation::clamp replaces them by clamp_fraction * mean. sd = 0 gives the mean.
std::vector<double> draw_positive_normal(std::size_t n, double mean, double sd,
                                         PeelConfig::Truncation truncation, double clamp_fraction,
                                         std::uint64_t seed, std::uint64_t stream);

/// The peel scene: both layers in one Scene (layer 0 matrix, layer 1 matrix, layer 0 fibres,
/// layer 1 fibres), the terms of each layer plus the LayerBonds term, and the grips.
struct PeelScene {
  Scene scene;
  LayerBonds* bonds = nullptr;          ///< owned by scene.terms
  std::array<std::vector<int>, 2> grip; ///< y_min edge particles of layer 0 and layer 1
  std::vector<double> bond_area;        ///< reference interface area of each bond (mm^2)
  std::vector<double> bond_y;           ///< reference y of each bond (mm)
  double precrack_area = 0.0;           ///< interface area without bonds (mm^2)
  double precrack_length = 0.0;         ///< actual (row-snapped) unbonded length (mm)
  double width = 0.0;                   ///< actual width (mm)
  double length = 0.0;                  ///< actual length (mm)
  int n_matrix_per_layer = 0;
  int n_particles_per_layer = 0;
  std::vector<Bond> base_pairs; ///< DPD pairs of the layers (matrix edges, fibre bonds)
};

/// Builds the peel scene of a config for one seed (bond stiffness and l_crit draws).
PeelScene build_peel_scene(const PeelConfig& config, std::uint64_t seed);

/// Options of a run that are not physics.
struct PeelRunOptions {
  std::string output_dir; ///< if set: <dir>/peel_seed<seed>.csv (and snapshots, see below)
  /// Snapshots (config.n_snapshots > 0): positions CSVs <dir>/peel_seed<s>_snapshot<NNN>.csv and a
  /// VTU series <dir>/seed<s>/particles_NNNN.vtu, bonds_NNNN.vtp, *.pvd; dir = snapshot_dir, or
  /// output_dir if empty (nothing if both are empty).
  std::string snapshot_dir;
  std::uint64_t snapshot_seed = 0; ///< only this seed writes snapshots; 0: every seed
  bool verbose = false;            ///< progress lines on stderr
};

/// One peel run (one seed).
struct PeelRun {
  std::uint64_t seed = 0;
  /// Columns: delamination_length_mm, peel_force_per_width_mN_per_mm (mean over the output
  /// interval), broken_bonds, grip_displacement_mm (each grip), time_s, drive_work_mJ,
  /// elastic_energy_mJ, broken_energy_mJ, dissipated_mJ, kinetic_mJ, audit_residual_mJ,
  /// arm_stretch (area-weighted mean |dx/dY| of the peeled arms' matrix triangles at least two
  /// rows behind the front, grip row excluded; 0 while there is no such triangle).
  Table table;
  EnergyAudit audit;                ///< at the end of the run
  double interface_toughness = 0.0; ///< G = broken-bond energy / broken-bond area (mJ/mm^2)
  double broken_area = 0.0;         ///< mm^2
  long n_bonds = 0, n_broken = 0, n_steps = 0;
  int max_broken_in_one_step = 0;
  double time_step = 0.0;      ///< s (last)
  double max_step_ratio = 0.0; ///< largest dt / stable limit seen
  double particle_mass = 0.0, gamma = 0.0, pull_velocity = 0.0, drag = 0.0;
  double wave_speed_estimate = 0.0;  ///< c_t of the arms at the energy-balance tension (mm/s)
  double max_kinetic_fraction = 0.0; ///< max over output rows of K / drive work (after 10% travel)
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0; ///< CPU time of the thread that ran the seed
  long n_particles = 0;
  bool fully_released = false;
  std::vector<std::string> snapshot_files; ///< positions CSVs written (x,y,z,layer,kind)
};

/// An ensemble: one run per seed, and the mean over seeds at equal grip displacement.
struct PeelResult {
  std::vector<PeelRun> runs;
  Table mean; ///< same columns as the runs, rows up to the shortest run
  double wall_seconds = 0.0;
};

/// Runs one seed.
PeelRun run_peel_seed(const PeelConfig& config, std::uint64_t seed,
                      const PeelRunOptions& options = {});

/// Runs every seed of config.seeds, config.n_threads at a time (std::thread), and their mean.
/// Writes <output_dir>/peel_seed<s>.csv, peel_mean.csv if options.output_dir is set.
PeelResult run_peel(const PeelConfig& config, const PeelRunOptions& options = {});

/// Mean peel force per width over the rows whose delamination length lies in [a_lo, a_hi].
double mean_peel_force(const Table& table, double a_lo, double a_hi);

/// Energy-balance peel force per width of a T-peel with inextensible arms, G/2 (each grip travels
/// as far as the front advances; both grips work against one crack).
inline double t_peel_energy_balance_force(double interface_toughness) {
  return 0.5 * interface_toughness;
}

} // namespace mesowall::dpd
