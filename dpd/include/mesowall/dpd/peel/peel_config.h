#pragma once
/// @file peel_config.h
/// @brief Plain parameters of the two-layer peel (delamination) test, conventions §3.8,
/// paper §2.4.2, §3.3, table 4, figures 6-8. Filled by compare::Case from `subsection Peel` of a
/// .prm file and consumed by dpd::run_peel(). Units of conventions §1 (mm, kPa, mN, s).
///
/// Geometry (see docs/delamination.md for the drawing): each layer is a width x length sheet in
/// the x-y plane (x across the width, y along the strip = the pulling direction of the arms in the
/// reference state). Layer 0 lies at z = 0, layer 1 at z = thickness / 2 (mid-surfaces H/2 apart,
/// each layer H/2 thick). Matching matrix particles are joined by harmonic bonds of rest length
/// H/2, except in the pre-crack (reference y < y_min + precrack_length), where no bond exists.
/// The y_min edge of each layer (its matrix and fibre particles) is a rigid grip: layer 1's grip
/// moves at +pull_velocity e_z, layer 0's at -pull_velocity e_z (a T-peel). The rest is free.

#include <mesowall/dpd/scene_config.h>

#include <cstdint>
#include <vector>

namespace mesowall::dpd {

/// Table 4 fibres: two-fibre ±30° diamonds, k1 = 996.6 kPa, k2 = 524.6, k_mf = 0.1 mN/mm.
inline FibreConfig peel_table4_fibres() {
  FibreConfig f;
  f.layout = FibreConfig::Layout::two_fibre;
  f.alpha_deg = 30.0;
  f.diagonal = FibreLaw{996.6, 524.6};
  f.k_mf = 0.1;
  return f;
}

/// Everything that defines one peel test and its ensemble of seeds.
struct PeelConfig {
  std::string name = "peel";

  // ---- layers (each one a full matrix + fibre wall of thickness H/2) ----
  double width = 10.0;     ///< x extent (mm)
  double length = 10.0;    ///< y extent (mm), the pulling direction of the arms
  double thickness = 0.5;  ///< H of the two-layer wall (mm); each layer H/2, mid-surfaces H/2 apart
  double l0 = 0.206;       ///< requested matrix edge length (mm), table 2 resolution
  int refinement = 0;      ///< each level halves l0
  /// Table 4: mu0 = 7.64 kPa. Model neo_hookean (exact network) or wlc_pow (the paper's
  /// WLC+POW springs with the area constraint; k_a < 0: k_a = mu0, l_max_ratio, pow_exponent).
  MatrixConfig matrix;
  /// wlc_pow only: refresh the thickness and the springs' coefficients every this many steps.
  int update_state_every = 1;
  FibreConfig fibres = peel_table4_fibres(); ///< table 4: k1 = 996.6 kPa, k2 = 524.6, k_mf = 0.1 mN/mm; alpha from y

  // ---- inter-layer bonds (table 4) ----
  double k_mm_mean = 0.005;    ///< bond stiffness mean (mN/mm = N/m)
  double k_mm_sd = 0.0005;     ///< bond stiffness standard deviation (mN/mm)
  double l_crit_mean = 0.01;   ///< critical extension mean (mm)
  double l_crit_sd = 0.0025;   ///< critical extension standard deviation (mm)
  /// How draws <= 0 of the normal distributions are handled: `resample` redraws (a normal
  /// truncated at zero), `clamp` replaces them by clamp_fraction * mean.
  enum class Truncation { resample, clamp };
  Truncation truncation = Truncation::resample;
  double clamp_fraction = 1e-3;  ///< used by Truncation::clamp
  /// Unbonded length at the pulled edge (mm), snapped to the nearest matrix row. With
  /// fold_precrack the two unbonded flaps start folded apart at right angles (a T), so that the
  /// pulled edges are 2 precrack_length + H/2 apart: 0.75 mm for the default 0.25 mm (paper's gap).
  double precrack_length = 0.25;
  bool fold_precrack = true;

  // ---- drive and dynamics ----
  /// Speed of each grip (mm/s), opposite directions along z; <= 0: travel_per_step / dt.
  double pull_velocity = 0.0;
  /// Grips free to slide along y as rigid bodies (rollers: the arms hang straight from the front,
  /// the tail needs no drag); false: grips fully prescribed (fixed y and x).
  bool grips_slide_in_y = true;
  /// Grip travel per time step (mm) when pull_velocity <= 0 and quasi_static_ratio <= 0;
  /// <= 0: l_crit_mean / 50.
  double travel_per_step = 0.0;
  /// If > 0 (and pull_velocity <= 0): pull_velocity = quasi_static_ratio * c_t, with c_t =
  /// sqrt(T / rho_A) the transverse wave speed of an arm under the energy-balance tension
  /// T = G_est / 2, G_est = k_mm_mean l_crit_mean^2 / (2 A_bond), rho_A the mass per area.
  double quasi_static_ratio = 0.0;
  /// Lab-frame drag rate (1/s) on the free particles and the grips' free y motion, which damps
  /// the swinging of the membrane arms (no bending stiffness); < 0: drag_factor * c_t / length.
  double drag = -1.0;
  double drag_factor = 2.0;     ///< used when drag < 0
  /// Drag rate (1/s) on the grips' free y motion only; < 0: grip_drag_factor * c_t / length.
  double grip_drag = -1.0;
  double grip_drag_factor = 2.0; ///< used when grip_drag < 0
  /// Hold the far (y_max) edge of each layer in y (a frictionless rail: free in x and z, as one
  /// rigid body), so that the tail cannot slide and the roller grips follow the front.
  bool hold_tail_in_y = true;
  double end_displacement = 0.0; ///< travel of each grip (mm); <= 0: until fully released
  /// Extra grip travel after the last bond broke (mm), so that the released layer is followed.
  double release_travel = 0.2;
  long max_steps = 2000000;      ///< hard limit on time steps
  double time_step = 0.0;        ///< s; <= 0: time_step_safety * min over terms of sqrt(m / k)
  double time_step_safety = 0.3; ///< fraction of the stability bound used when time_step <= 0
  /// Mass per particle (mN s^2/mm = kg); <= 0: density * layer volume / particles per layer.
  double particle_mass = 0.0;
  double density = 1.0e-6;       ///< kg/mm^3 (1 g/cm^3), used when particle_mass <= 0
  /// DPD gamma on bonded pairs (mN s/mm); < 0: gamma_fraction * m / (dt z_max), z_max the largest
  /// number of pairs of a particle (damping rate gamma_fraction per step at the stiff end).
  double dissipation_gamma = -1.0;
  double gamma_fraction = 0.1;   ///< used when dissipation_gamma < 0
  double temperature_kBT = 0.0;  ///< DPD random-force energy (mJ); 0: no random force
  std::vector<std::uint64_t> seeds = {1}; ///< one run per seed (bond draws and noise)
  int n_threads = 1;             ///< seeds run in parallel on this many threads
  int n_pair_threads = 1;        ///< threads for the DPD pair forces within one run

  // ---- output ----
  int n_output_rows = 400;       ///< rows of peel.csv (sampled evenly in grip travel)
  int n_snapshots = 0;           ///< particle snapshots per run (VTU / positions CSV); 0: none
};

} // namespace mesowall::dpd
