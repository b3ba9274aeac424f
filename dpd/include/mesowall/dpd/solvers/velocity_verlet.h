#pragma once
/// @file velocity_verlet.h
/// @brief Velocity-Verlet dynamics of a scene with DPD pair forces, rigid groups moved at a
/// prescribed velocity, automatic time step from the stiffest active term, and an energy audit.

#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/terms/dpd_pair_forces.h>

#include <array>
#include <functional>
#include <optional>
#include <vector>

namespace mesowall::dpd {

/// A group of particles moved as one rigid body (translation only). Components with
/// prescribed[c] move at the constant velocity[c] (mm/s); the other components are free: the group
/// moves in them as one rigid body of mass sum m_i under the sum of the forces on its particles
/// (a roller), starting at rest.
struct RigidDrive {
  std::vector<int> particles;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  std::array<bool, 3> prescribed = {true, true, true};
};

/// Where the energy went since initialize() (mJ). Balance:
/// drive_work + random_work + coefficient_work
///   = (potential - potential0) + (kinetic - kinetic0) + dissipated + broken + shadow.
struct EnergyAudit {
  double potential0 = 0.0;       ///< U at the start
  double kinetic0 = 0.0;         ///< K at the start
  double potential = 0.0;        ///< U now (intact terms only)
  double kinetic = 0.0;          ///< K now
  double drive_work = 0.0;       ///< work of the rigid drives, -sum f . dx over driven particles
  double random_work = 0.0;      ///< work of the DPD random forces
  double dissipated = 0.0;       ///< energy removed by the DPD dissipative forces (>= 0)
  double drag_dissipated = 0.0;  ///< energy removed by the lab-frame drag (>= 0; 0 without drag)
  double broken = 0.0;           ///< energy held by bonds when they broke (as reported by the hook)
  double coefficient_work = 0.0; ///< energy changes caused by update_state() at fixed positions
  /// The velocity-Verlet's exact discrete work-energy identity uses the shadow kinetic energy
  /// K - sum dt^2 |f|^2 / (8 m); this is the change of that correction (small, O(dt^2)).
  double shadow = 0.0;
  /// Left-hand side minus right-hand side of the balance.
  double residual() const {
    return drive_work + random_work + coefficient_work -
           (potential - potential0 + kinetic - kinetic0 + dissipated + drag_dissipated + broken +
            shadow);
  }
};

/// Options of the integrator.
struct VerletOptions {
  double time_step = 0.0;     ///< s; <= 0: safety * stable limit from the stiffest term
  double safety = 0.25;       ///< fraction of the stable limit used (automatic time step)
  int update_state_every = 0; ///< call scene.update_state() every this many steps; 0: never
  int check_every = 100;      ///< stiffness / finiteness checks every this many steps
  /// Lab-frame drag rate zeta (1/s): f_i = -zeta m_i v_i on free particles and on the free
  /// components of drives (a relaxation device for quasi-static runs, not Galilean invariant:
  /// its dissipation is tallied separately in the audit). 0: off.
  double drag = 0.0;
  /// Lab-frame drag rate (1/s) on the free components of drives only (damps a roller grip).
  double drive_drag = 0.0;
};

/// Velocity-Verlet (DPD-VV: dissipative forces evaluated with a predicted velocity) for
/// \f$ m_i \ddot x_i = f^C_i + f^D_i + f^R_i \f$: conservative forces of the scene's terms, DPD
/// pair forces (optional). Particles of rigid drives move at their prescribed velocity; the force
/// a drive exerts is minus the total force of the other effects on its particles.
/// Stable limit: \f$ \Delta t < \min(2\sqrt{m_{min}/K}, 2 m_{min}/\Gamma) \f$ with K the sum of the
/// terms' stiffness bounds and \f$\Gamma\f$ the damping bound. With an automatic step, dt is
/// lowered (never raised) whenever a check finds the bound smaller; with a fixed step a check that
/// finds dt above the stable limit throws. Non-finite forces throw with step, term and particle.
class VelocityVerlet {
 public:
  /// The scene must outlive the integrator; pairs may be nullptr (no DPD pair forces).
  VelocityVerlet(Scene& scene, DpdPairForces* pairs, std::vector<RigidDrive> drives,
                 VerletOptions options = {});

  /// Computes forces and energies at the current state and starts the audit. Sets the driven
  /// particles' velocities to their drive's velocity.
  void initialize();

  /// Advances one time step. Then calls after_step (if set); if it returns a value, the scene's
  /// terms changed (e.g. bonds broke and removed that much energy): forces are recomputed.
  void step();

  /// Hook after each step: returns the energy removed by a change of terms it made, or nothing.
  std::function<std::optional<double>(long step)> after_step;

  /// Recomputes all forces at the current state (after an outside change of the terms); the
  /// energy jump is charged to the audit as `removed` (broken) and any mismatch is kept.
  void terms_changed(double removed);

  /// Stable time-step limit at the current state (s).
  double stable_time_step() const;
  /// Current time step (s).
  double time_step() const { return dt_; }
  /// Largest ratio dt / stable limit seen at the checks (<= safety for automatic steps).
  double max_step_ratio() const { return max_ratio_; }
  /// Number of steps taken.
  long n_steps() const { return step_; }
  /// Time (s).
  double time() const { return time_; }
  /// The audit, up to date after every step (the works are integrated every step; the state
  /// functions U, K and the shadow term are evaluated here, on demand).
  const EnergyAudit& audit() const;
  /// |U jump - removed| summed over the terms_changed() calls made while the audit was up to date
  /// (mJ); zero if the hook reports exactly.
  double removal_mismatch() const { return removal_mismatch_; }
  /// Force the drive exerts on its group now (mN); zero in the free components up to the
  /// group's inertia (it is minus the sum of the other forces on the group).
  Eigen::Vector3d drive_force(std::size_t drive) const;
  /// Current displacement of a drive since initialize() (mm).
  Eigen::Vector3d drive_displacement(std::size_t drive) const { return disp_[drive]; }
  /// Kinetic energy (mJ).
  double kinetic_energy() const;
  /// Total force on each particle of the last evaluation: conservative + dissipative + random.
  const Positions& total_force() const { return ftot_; }
  /// Lab-frame drag rate (1/s).
  double drag() const { return opt_.drag; }
  /// Name of the stiffest term at the last check.
  const std::string& stiffest_term() const { return stiffest_; }
  /// The rigid drives.
  const std::vector<RigidDrive>& drives() const { return drives_; }

 private:
  void drag_forces(const Positions& v);
  void evaluate(double& potential);
  void conservative_forces(); // particles.f from every term, no energies (marks the audit stale) //
                              // fc (particles.f), fd_, fr_, ftot_ at current x, v_pred_
  void check_state();
  double shadow_term() const;

  Scene& scene_;
  DpdPairForces* pairs_;
  std::vector<RigidDrive> drives_;
  VerletOptions opt_;
  std::vector<std::uint8_t> driven_;
  std::vector<int> drive_of_;
  Positions fg_, fg_old_; ///< lab-frame drag forces
  Positions fd_, fr_, ftot_, x_old_, v_pred_, fd_old_, fr_old_, ftot_old_;
  double dt_ = 0.0;
  double m_min_ = 1.0;
  double time_ = 0.0;
  long step_ = 0;
  double max_ratio_ = 0.0;
  double removal_mismatch_ = 0.0;
  double shadow0_ = 0.0;
  std::string stiffest_;
  mutable EnergyAudit audit_;
  mutable bool stale_ = false; ///< U, K, shadow of audit_ not evaluated since the last change
  Positions x_start_;
  std::vector<Eigen::Vector3d> vel_, disp_; ///< per drive: current velocity and displacement
  std::vector<double> mass_;                ///< per drive: total mass
  void kick_drives(double half_dt, const Positions& f);
};

} // namespace mesowall::dpd
