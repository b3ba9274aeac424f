/// @file cohesive_law.cc
/// @brief Homogenised bond-bundle cohesive law (see cohesive_law.h).

#include "mesowall/continuum/cohesive_law.h"

#include <cmath>
#include <stdexcept>

namespace mesowall::continuum {

namespace {
constexpr double inv_sqrt_2pi = 0.39894228040143267794;
double phi(double x) {
  return inv_sqrt_2pi * std::exp(-0.5 * x * x);
}
/// Upper tail 1 − Φ(x).
double tail(double x) {
  return 0.5 * std::erfc(x / std::sqrt(2.0));
}
/// Mean of N(mu, sd) truncated to (0, ∞) (the "resample" draw).
double truncated_mean(double mu, double sd) {
  if (sd == 0.0)
    return mu;
  const double a = -mu / sd;
  return mu + sd * phi(a) / tail(a);
}
} // namespace

CohesiveLaw::CohesiveLaw(const BondPopulation& b)
    : bonds_(b) {
  if (!(b.k_mean > 0.0) || !(b.l_crit_mean > 0.0) || !(b.bond_area > 0.0))
    throw std::invalid_argument("CohesiveLaw: k mean, l_crit mean and bond area must be > 0");
  if (b.k_sd < 0.0 || b.l_crit_sd < 0.0)
    throw std::invalid_argument("CohesiveLaw: standard deviations must be >= 0");
  k_bar_ = truncated_mean(b.k_mean, b.k_sd);
  K0_ = k_bar_ / b.bond_area;
  z_l_ = b.l_crit_sd > 0.0 ? tail(-b.l_crit_mean / b.l_crit_sd) : 1.0;
  // Peak of K0 d S(d): golden section on [0, mean + 8 SD] (unimodal for the normal survival).
  double lo = 0.0, hi = full_failure_opening();
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  auto f = [&](double d) { return -d * survival(d); };
  double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * b.l_crit_mean; ++i) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - r * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + r * (hi - lo);
      f2 = f(x2);
    }
  }
  peak_d_ = 0.5 * (lo + hi);
  if (b.l_crit_sd == 0.0)
    peak_d_ = b.l_crit_mean; // the left limit of the jump
  peak_t_ = K0_ * peak_d_ * (b.l_crit_sd == 0.0 ? 1.0 : survival(peak_d_));
}

double CohesiveLaw::full_failure_opening() const {
  return bonds_.l_crit_mean + 8.0 * bonds_.l_crit_sd;
}

double CohesiveLaw::survival(double d) const {
  if (d <= 0.0)
    return 1.0;
  if (bonds_.l_crit_sd == 0.0)
    return d < bonds_.l_crit_mean ? 1.0 : 0.0;
  return tail((d - bonds_.l_crit_mean) / bonds_.l_crit_sd) / z_l_;
}

double CohesiveLaw::survival_derivative(double d) const {
  if (d <= 0.0 || bonds_.l_crit_sd == 0.0)
    return 0.0;
  const double s = bonds_.l_crit_sd;
  return -phi((d - bonds_.l_crit_mean) / s) / (s * z_l_);
}

CohesiveLaw::Value CohesiveLaw::evaluate(double delta, double delta_max) const {
  Value v;
  v.history = std::max(delta, delta_max);
  if (delta <= 0.0) { // contact: the undamaged stiffness
    v.traction = K0_ * delta;
    v.tangent = K0_;
    return v;
  }
  if (delta >= delta_max) { // loading: damage grows with δ
    const double S = survival(delta);
    v.traction = K0_ * S * delta;
    v.tangent = K0_ * (S + delta * survival_derivative(delta));
    return v;
  }
  const double S = survival(delta_max); // elastic unloading / reloading on the damaged secant
  v.traction = K0_ * S * delta;
  v.tangent = K0_ * S;
  return v;
}

double CohesiveLaw::stored_energy(double delta, double delta_max) const {
  const double S = survival(std::max(delta, delta_max));
  return 0.5 * K0_ * (delta > 0.0 ? S : 1.0) * delta * delta;
}

double CohesiveLaw::toughness() const {
  // E[l²] of N(m, s) truncated to (0, ∞): m² + s² + m s φ(a)/(1 − Φ(a)), a = −m/s.
  const double m = bonds_.l_crit_mean, s = bonds_.l_crit_sd;
  double El2 = m * m;
  if (s > 0.0) {
    const double a = -m / s;
    El2 = m * m + s * s + m * s * phi(a) / tail(a);
  }
  return k_bar_ * El2 / (2.0 * bonds_.bond_area);
}

double CohesiveLaw::peak_traction() const {
  return peak_t_;
}
double CohesiveLaw::peak_opening() const {
  return peak_d_;
}

BondPopulation bonds_from_interface(double G, double peak_traction, double cv_k, double cv_l,
                                    double bond_area) {
  if (!(G > 0.0) || !(peak_traction > 0.0) || !(bond_area > 0.0) || cv_k < 0.0 || cv_l < 0.0)
    throw std::invalid_argument("bonds_from_interface: G, peak traction and bond area must be "
                                "> 0, coefficients of variation >= 0");
  BondPopulation unit;
  unit.k_mean = 1.0;
  unit.k_sd = cv_k;
  unit.l_crit_mean = 1.0;
  unit.l_crit_sd = cv_l;
  unit.bond_area = 1.0;
  const CohesiveLaw law1(unit);
  // T scales with k l / A, G with k l² / A at fixed CVs.
  BondPopulation b;
  b.l_crit_mean = (G / peak_traction) * (law1.peak_traction() / law1.toughness());
  b.k_mean = peak_traction * bond_area / (b.l_crit_mean * law1.peak_traction());
  b.k_sd = cv_k * b.k_mean;
  b.l_crit_sd = cv_l * b.l_crit_mean;
  b.bond_area = bond_area;
  return b;
}

} // namespace mesowall::continuum
