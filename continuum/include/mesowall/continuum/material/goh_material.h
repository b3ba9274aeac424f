#pragma once
/// @file goh_material.h
/// @brief The GOH/HGO strain energy (conventions §2): neo-Hookean matrix plus any number of fibre
/// families, in the FE form (isochoric/volumetric split, stress and consistent tangent) and in the
/// incompressible principal form used by the membrane and thick-wall references.

#include "mesowall/continuum/material/goh_parameters.h"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace mesowall::continuum {

/// Thrown when a fibre exponent k2 E² exceeds GohMaterial::max_exponent (the energy would
/// overflow). Solvers catch it to know that a trial state is far beyond the physical range.
class FibreOverflowError : public std::overflow_error {
 public:
  explicit FibreOverflowError(const std::string& what)
      : std::overflow_error(what) {}
};

/// GOH material (conventions §2).
///
/// Per reference volume
/// \f[ \Psi = \frac{\mu}{2}(\bar I_1 - 3) + \sum_i \frac{k_{1i}}{2k_{2i}}
///     \left[e^{k_{2i} E_i^2} - 1\right] + U(J), \quad
///     E_i = \kappa_i(\bar I_1 - 3) + (1 - 3\kappa_i)(\bar I_{4i} - 1), \f]
/// \f$ U(J) = \frac{K}{4}(J^2 - 1 - 2\ln J) \f$ (FE form only), fibre terms active only where
/// \f$E_i > 0\f$ if `tension_only`. The k2 → 0 limit is \f$ \frac{k_1}{2} E^2 \f$.
class GohMaterial {
 public:
  using Matrix6d = Eigen::Matrix<double, 6, 6>;

  /// Largest fibre exponent k2 E² accepted; beyond it the evaluation throws FibreOverflowError.
  static constexpr double max_exponent = 600.0;

  /// Stores the parameters; throws std::invalid_argument for μ < 0, k1 < 0, k2 < 0,
  /// κ outside [0, 1/3] or a zero fibre direction.
  explicit GohMaterial(GohParameters parameters);

  /// The parameters (fibre directions normalised).
  const GohParameters& parameters() const { return parameters_; }
  /// Number of fibre families.
  int n_families() const { return static_cast<int>(parameters_.families.size()); }

  // ---------------------------------------------------------------- FE form (Cartesian F)

  /// Ψ(F) per reference volume with the isochoric/volumetric split; a0[i] is the Cartesian
  /// reference direction of family i (normalised internally). Throws if det F ≤ 0.
  double energy(const Eigen::Matrix3d& F, const std::vector<Eigen::Vector3d>& a0) const;

  /// Second Piola-Kirchhoff stress S = 2 ∂Ψ/∂C and the tangent C_IJ = ∂S_ij/∂E_kl (tensor
  /// entries, Voigt order 11, 22, 33, 23, 13, 12, no factors of 2), E = (C − I)/2.
  void stress_and_tangent(const Eigen::Matrix3d& F, const std::vector<Eigen::Vector3d>& a0,
                          Eigen::Matrix3d& S, Matrix6d& C) const;

  /// S only (same as stress_and_tangent without the tangent).
  Eigen::Matrix3d stress(const Eigen::Matrix3d& F, const std::vector<Eigen::Vector3d>& a0) const;

  /// Cauchy stress σ = F S Fᵀ / J.
  Eigen::Matrix3d cauchy_stress(const Eigen::Matrix3d& F,
                                const std::vector<Eigen::Vector3d>& a0) const;

  /// The fibre directions of the parameters (as given in GohParameters::families).
  std::vector<Eigen::Vector3d> directions() const;

  // ----------------------------------------- incompressible principal form (no volumetric part)

  /// W(λ1, λ2, λ3) = μ/2 (I1 − 3) + Σ Ψ_fi with I1 = Σ λ_k², I4i = Σ (a0i_k λ_k)², the fibre
  /// directions taken in the principal frame ((e_r, e_θ, e_z) for tubes, (x, y, z) for sheets).
  /// No isochoric split: callers pass incompressible stretches (λ1 λ2 λ3 = 1).
  double energy_principal(const Eigen::Vector3d& lambda) const;

  /// σ̂_k = λ_k ∂W/∂λ_k (Cauchy stress without the hydrostatic part), kPa.
  Eigen::Vector3d stress_hat(const Eigen::Vector3d& lambda) const;

  /// E_i of every family at the principal stretches (diagnostics, tests).
  std::vector<double> fibre_strains_principal(const Eigen::Vector3d& lambda) const;

  // ----------------------------------------------------------------- scalar fibre law helpers

  /// Ψ_f(E) of family i (0 for E ≤ 0 if tension_only).
  double fibre_energy(int i, double E) const;
  /// dΨ_f/dE of family i.
  double fibre_d1(int i, double E) const;
  /// d²Ψ_f/dE² of family i (the jump at E = 0 is taken from the E > 0 side only if E > 0).
  double fibre_d2(int i, double E) const;

 private:
  /// exp(k2 E²) with the overflow guard.
  double guarded_exp(int i, double E) const;
  /// True if family i contributes at strain E.
  bool active(double E) const { return !parameters_.tension_only || E > 0.0; }

  GohParameters parameters_;
};

} // namespace mesowall::continuum
