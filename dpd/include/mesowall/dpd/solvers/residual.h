#pragma once
/// @file residual.h
/// @brief The force residual that every quasi-static solver converges on, and failure diagnosis.
///
/// Definition (docs/dpd-quasi-static.md): with f_i the total force on particle i (all
/// terms, current coefficients) and f_i^free its free components,
///   residual = max_i |f_i^free| / S,
///   S = max( max_i |f_i^ext|, max_i |f_i^fixed|, force_unit ),
/// f^ext the forces of the external terms (pressure, edge loads), f^fixed the components on fixed
/// DOFs (the reactions of prescribed displacements and pins) and force_unit = mu0 H l0 (Scene).
/// A step is converged when residual <= SolverConfig::force_tolerance.

#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/constraints.h>

#include <string>

namespace mesowall::dpd {

/// The measured residual of a state.
struct Residual {
  double max_free_force = 0.0; ///< max_i |f_i^free| (mN)
  int worst_particle = -1;     ///< where it occurs
  double load_scale = 1.0;     ///< S (mN)
  double relative = 0.0;       ///< max_free_force / S
  bool finite = true;          ///< false if any force is NaN/inf
};

/// Load scale S of the current state (needs scene.particles.f to be current for the reactions).
double load_scale(const Scene& scene, const Constraints& constraints);

/// Residual of scene.particles.f (must be current) against the scale S.
Residual measure_residual(const Scene& scene, const Constraints& constraints, double scale);

/// Residual with S computed from the current state.
Residual measure_residual(const Scene& scene, const Constraints& constraints);

/// Why a state is bad: the first term whose check() fails, or the first term with a non-finite
/// force, or (if nothing is wrong locally) the term with the largest force on the particle with
/// the largest residual.
struct Diagnosis {
  std::string term;  ///< term name ("" if none)
  int particle = -1; ///< particle index (-1 if the term's message names it)
  std::string message;
  /// "term 'fibre_springs', particle 17: ..." in one line.
  std::string str() const;
};

/// Diagnoses positions x of the scene (coefficients as frozen).
Diagnosis diagnose(const Scene& scene, const Positions& x,
                   const Constraints* constraints = nullptr);

/// First failing check() over all terms at x, as "term: message", or "" if all pass.
std::string first_check_failure(const Scene& scene, const Positions& x);

} // namespace mesowall::dpd
