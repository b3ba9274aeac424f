#pragma once
/// @file peel_balance.h
/// @brief Steady-state energy balance of the symmetric T-peel with extensible arms (docs/peel.md):
/// each arm is a membrane in uniaxial tension along the peel direction y (lateral x free), and a
/// unit advance of the front turns a unit of bonded reference length of each layer into arm:
/// \f[ 2 F \lambda = G + 2 w(\lambda), \qquad F = N(\lambda), \qquad
///     w(\lambda) = \int_1^\lambda N(l)\,dl, \f]
/// F the grip force per reference width of one arm (the peel force per width of the DPD and FE
/// peels), N the arm's nominal uniaxial tension, w its stored energy per reference area, G the
/// interface toughness. Inextensible arms: F = G/2.

#include "mesowall/continuum/membrane.h"

namespace mesowall::continuum {

/// Uniaxial state of an arm stretched by lambda along y (sheet frame), free across (tension_x =
/// 0).
struct ArmState {
  double lambda = 1.0;          ///< stretch along the arm (y)
  double lambda_x = 1.0;        ///< lateral stretch that makes tension_x vanish
  double force_per_width = 0.0; ///< nominal tension N = σyy h λx (mN per mm of reference width)
};

/// The uniaxial arm state at stretch lambda >= 1 (GohMembraneLaw in the sheet frame, or any
/// MembraneLaw with l1 = λx, l2 = λy).
ArmState uniaxial_arm_state(const MembraneLaw& law, double lambda);

/// Stored energy per reference area of the uniaxial arm, w(λ) = ∫_1^λ N dl (mJ/mm²), by
/// composite Gauss-Legendre quadrature.
double uniaxial_arm_energy(const MembraneLaw& law, double lambda);

/// The steady T-peel state.
struct PeelBalance {
  double force_per_width = 0.0; ///< F = N(λ) (mN/mm)
  double lambda = 1.0;          ///< arm stretch behind the front
  double arm_energy = 0.0;      ///< w(λ) (mJ/mm²)
  double toughness = 0.0;       ///< G it was solved for (mJ/mm²)
};

/// Solves 2 (λ N(λ) − w(λ)) = G for λ (increasing in λ for an arm whose N increases) and returns
/// F = N(λ). Throws std::invalid_argument for G <= 0.
PeelBalance t_peel_steady_state(const MembraneLaw& law, double G);

} // namespace mesowall::continuum
