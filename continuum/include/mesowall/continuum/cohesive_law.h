#pragma once
/// @file cohesive_law.h
/// @brief The DPD inter-layer bond law homogenised over the interface (docs/peel.md): a bundle
/// of harmonic bonds per bond area A, stiffness k and critical extension l_crit drawn from
/// (truncated) normals, each bond breaking irreversibly at l_crit. Per reference area, at opening
/// δ and largest opening so far δ_m (the damage history):
/// \f[ T(\delta, \delta_m) = K_0\, S(\max(\delta, \delta_m))\, \delta, \qquad
///     K_0 = \bar k / A, \qquad S(d) = P(l_{crit} > d), \f]
/// S the survival of the l_crit draw (the fraction of bonds still intact), k and l_crit
/// independent. Monotonic opening dissipates G = k̄ E[l²] / (2A), the broken-bond energy per area
/// of the DPD interface; unloading is elastic with the damaged secant K_0 S(δ_m); closing
/// (δ < 0) is resisted by the undamaged stiffness (contact).

namespace mesowall::continuum {

/// Bond population of the interface (the DPD draws: LayerBonds, truncation "resample").
struct BondPopulation {
  double k_mean = 0.005;       ///< N/m = mN/mm
  double k_sd = 0.0;           ///< N/m
  double l_crit_mean = 0.01;   ///< mm
  double l_crit_sd = 0.0;      ///< mm (0: every bond breaks at l_crit_mean)
  double bond_area = 0.0425;   ///< reference interface area per bond, mm²
};

/// Homogenised traction-separation law (see the file comment). All values per reference area.
class CohesiveLaw {
 public:
  /// Throws std::invalid_argument for non-positive means or area, negative SDs.
  explicit CohesiveLaw(const BondPopulation& bonds);

  struct Value {
    double traction = 0.0; ///< T (kPa = mN/mm²), positive in opening
    double tangent = 0.0;  ///< dT/dδ at fixed committed history (mN/mm³)
    double history = 0.0;  ///< max(δ, δ_m): the history to commit if this state is accepted
  };
  /// T and dT/dδ at opening delta (mm) with committed largest opening delta_max.
  Value evaluate(double delta, double delta_max) const;

  /// Fraction of bonds intact after the largest opening d.
  double survival(double d) const;
  /// dS/dd.
  double survival_derivative(double d) const;
  /// Stored (recoverable) energy per area at (δ, δ_m): K_0 S(δ_m) δ²/2 for δ >= 0.
  double stored_energy(double delta, double delta_max) const;
  /// G = k̄ E[l_crit²] / (2A) (mJ/mm² = mN/mm), the closed form of the truncated normal.
  double toughness() const;
  /// Largest traction on monotonic opening (golden-section search; kPa).
  double peak_traction() const;
  /// Opening at the peak (mm).
  double peak_opening() const;
  /// K_0 = k̄ / A (mN/mm³).
  double initial_stiffness() const { return K0_; }
  /// Mean of the truncated k draw (N/m).
  double k_mean_truncated() const { return k_bar_; }
  /// Opening beyond which (essentially) every bond is broken: mean + 8 SD.
  double full_failure_opening() const;
  const BondPopulation& bonds() const { return bonds_; }

 private:
  BondPopulation bonds_;
  double k_bar_ = 0.0, K0_ = 0.0, z_l_ = 1.0, peak_d_ = 0.0, peak_t_ = 0.0;
};

/// The bond population whose homogenised law has peak traction `peak_traction` (kPa) and
/// toughness G (mN/mm), with the bonds' coefficients of variation cv_k (stiffness) and cv_l
/// (critical extension) and `bond_area` (mm²) per bond: l_crit = (G/T) (T₁/G₁) and
/// k = T A / (l_crit T₁) from the unit law (k = l_crit = A = 1) with the same CVs, whose peak T₁
/// and toughness G₁ fix the shape (without scatter: l_crit = 2G/T, k = T² A / (2G)).
BondPopulation bonds_from_interface(double G, double peak_traction, double cv_k, double cv_l,
                                    double bond_area);

} // namespace mesowall::continuum
