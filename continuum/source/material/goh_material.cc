/// @file goh_material.cc
/// @brief GOH/HGO strain energy, stress and tangent (conventions §2).

#include "mesowall/continuum/material/goh_material.h"

#include <Eigen/LU>

#include <cmath>
#include <sstream>

namespace mesowall::continuum {

namespace {

using Matrix6d = GohMaterial::Matrix6d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr int voigt_i[6] = {0, 1, 2, 1, 0, 0};
constexpr int voigt_j[6] = {0, 1, 2, 2, 2, 1};

/// (A ⊗ B)_IJ = A_ij B_kl.
Matrix6d outer(const Matrix3d& A, const Matrix3d& B) {
  Matrix6d T;
  for (int I = 0; I < 6; ++I)
    for (int J = 0; J < 6; ++J)
      T(I, J) = A(voigt_i[I], voigt_j[I]) * B(voigt_i[J], voigt_j[J]);
  return T;
}

/// (A ⊙ A)_IJ = ½ (A_ik A_jl + A_il A_jk) = −∂(C⁻¹)/∂C for A = C⁻¹.
Matrix6d odot(const Matrix3d& A) {
  Matrix6d T;
  for (int I = 0; I < 6; ++I)
    for (int J = 0; J < 6; ++J) {
      const int i = voigt_i[I], j = voigt_j[I], k = voigt_i[J], l = voigt_j[J];
      T(I, J) = 0.5 * (A(i, k) * A(j, l) + A(i, l) * A(j, k));
    }
  return T;
}

/// The isochoric invariants, J and their first and second derivatives with respect to C.
struct Kinematics {
  double J = 1.0, g = 1.0;   ///< J = det F, g = J^{-2/3}
  Matrix3d Cm, Ci;           ///< C = FᵀF and C⁻¹
  Matrix3d dg;               ///< ∂g/∂C
  Matrix6d d2g;              ///< ∂²g/∂C∂C
  double I1bar = 3.0;        ///< Ī1
  std::vector<double> I4bar; ///< Ī4 per family
  std::vector<Matrix3d> A;   ///< a0 ⊗ a0 per family
};

Kinematics kinematics(const Matrix3d& F, const std::vector<Vector3d>& a0, bool second) {
  Kinematics k;
  k.J = F.determinant();
  if (!(k.J > 0.0)) {
    std::ostringstream os;
    os << "GohMaterial: det F = " << k.J << " <= 0 (inverted element)";
    throw std::runtime_error(os.str());
  }
  k.g = std::pow(k.J, -2.0 / 3.0);
  k.Cm = F.transpose() * F;
  k.Ci = k.Cm.inverse();
  k.dg = -k.g / 3.0 * k.Ci;
  if (second)
    k.d2g = k.g / 9.0 * outer(k.Ci, k.Ci) + k.g / 3.0 * odot(k.Ci);
  k.I1bar = k.g * k.Cm.trace();
  for (const auto& a : a0) {
    const Vector3d n = a.normalized();
    k.A.push_back(n * n.transpose());
    k.I4bar.push_back(k.g * n.dot(k.Cm * n));
  }
  return k;
}

} // namespace

GohMaterial::GohMaterial(GohParameters parameters)
    : parameters_(std::move(parameters)) {
  if (!(parameters_.mu >= 0.0))
    throw std::invalid_argument("GohMaterial: mu must be >= 0");
  if (!(parameters_.bulk_modulus >= 0.0))
    throw std::invalid_argument("GohMaterial: bulk_modulus must be >= 0");
  for (std::size_t i = 0; i < parameters_.families.size(); ++i) {
    auto& f = parameters_.families[i];
    const std::string id = "GohMaterial: fibre family " + std::to_string(i) + ": ";
    if (!(f.k1 >= 0.0) || !(f.k2 >= 0.0))
      throw std::invalid_argument(id + "k1 and k2 must be >= 0");
    if (!(f.kappa >= 0.0) || f.kappa > 1.0 / 3.0 + 1e-15)
      throw std::invalid_argument(id + "kappa must lie in [0, 1/3]");
    const double n = f.a0.norm();
    if (!(n > 0.0))
      throw std::invalid_argument(id + "zero fibre direction a0");
    f.a0 /= n;
  }
}

std::vector<Vector3d> GohMaterial::directions() const {
  std::vector<Vector3d> out;
  for (const auto& f : parameters_.families)
    out.push_back(f.a0);
  return out;
}

// ----------------------------------------------------------------------------- fibre law

double GohMaterial::guarded_exp(int i, double E) const {
  const double x = parameters_.families[static_cast<std::size_t>(i)].k2 * E * E;
  if (x > max_exponent) {
    std::ostringstream os;
    os << "GohMaterial: fibre family " << i << ": exponent k2 E^2 = " << x << " (E = " << E
       << ") exceeds " << max_exponent << " (fibre strain far beyond the physical range)";
    throw FibreOverflowError(os.str());
  }
  return std::exp(x);
}

double GohMaterial::fibre_energy(int i, double E) const {
  const auto& f = parameters_.families[static_cast<std::size_t>(i)];
  if (!active(E) || f.k1 == 0.0)
    return 0.0;
  const double x = f.k2 * E * E;
  guarded_exp(i, E);
  // k1/(2 k2) (e^x − 1) = k1/2 E² (e^x − 1)/x, finite as k2 → 0.
  const double phi = x > 1e-300 ? std::expm1(x) / x : 1.0;
  return 0.5 * f.k1 * E * E * phi;
}

double GohMaterial::fibre_d1(int i, double E) const {
  if (!active(E) || parameters_.families[static_cast<std::size_t>(i)].k1 == 0.0)
    return 0.0;
  return parameters_.families[static_cast<std::size_t>(i)].k1 * E * guarded_exp(i, E);
}

double GohMaterial::fibre_d2(int i, double E) const {
  const auto& f = parameters_.families[static_cast<std::size_t>(i)];
  if (!active(E) || f.k1 == 0.0)
    return 0.0;
  return f.k1 * (1.0 + 2.0 * f.k2 * E * E) * guarded_exp(i, E);
}

// ----------------------------------------------------------------------------- FE form

namespace {
void check_directions(const std::vector<Vector3d>& a0, std::size_t n) {
  if (a0.size() != n)
    throw std::invalid_argument("GohMaterial: " + std::to_string(a0.size()) +
                                " fibre directions given for " + std::to_string(n) + " families");
}
} // namespace

double GohMaterial::energy(const Matrix3d& F, const std::vector<Vector3d>& a0) const {
  check_directions(a0, parameters_.families.size());
  const Kinematics k = kinematics(F, a0, false);
  double psi = 0.5 * parameters_.mu * (k.I1bar - 3.0);
  for (int i = 0; i < n_families(); ++i) {
    const auto& f = parameters_.families[static_cast<std::size_t>(i)];
    const double E = f.kappa * (k.I1bar - 3.0) + (1.0 - 3.0 * f.kappa) * (k.I4bar[i] - 1.0);
    psi += fibre_energy(i, E);
  }
  const double K = parameters_.bulk_modulus;
  psi += 0.25 * K * (k.J * k.J - 1.0 - 2.0 * std::log(k.J));
  return psi;
}

void GohMaterial::stress_and_tangent(const Matrix3d& F, const std::vector<Vector3d>& a0,
                                     Matrix3d& S, Matrix6d& C) const {
  check_directions(a0, parameters_.families.size());
  const Kinematics k = kinematics(F, a0, true);
  const Matrix3d I = Matrix3d::Identity();
  const double J = k.J, K = parameters_.bulk_modulus;

  // Derivatives of the variables v = (Ī1, Ī4_i, J) with respect to C.
  const double I1 = k.Cm.trace();
  const Matrix3d dI1 = k.g * I + I1 * k.dg;
  const Matrix6d d2I1 = outer(I, k.dg) + outer(k.dg, I) + I1 * k.d2g;
  const Matrix3d dJ = 0.5 * J * k.Ci;
  const Matrix6d d2J = 0.25 * J * outer(k.Ci, k.Ci) - 0.5 * J * odot(k.Ci);

  // Derivatives of W(Ī1, Ī4_i, J).
  double W1 = 0.5 * parameters_.mu, W11 = 0.0;
  const double WJ = 0.5 * K * (J - 1.0 / J), WJJ = 0.5 * K * (1.0 + 1.0 / (J * J));

  S = 2.0 * WJ * dJ;
  C = 4.0 * (WJJ * outer(dJ, dJ) + WJ * d2J);
  Matrix3d sum_14 = Matrix3d::Zero(); // Σ W_14i ∂Ī4i/∂C
  for (int i = 0; i < n_families(); ++i) {
    const auto& f = parameters_.families[static_cast<std::size_t>(i)];
    const double b = 1.0 - 3.0 * f.kappa;
    const double E = f.kappa * (k.I1bar - 3.0) + b * (k.I4bar[i] - 1.0);
    const double d1 = fibre_d1(i, E), d2 = fibre_d2(i, E);
    W1 += f.kappa * d1;
    W11 += f.kappa * f.kappa * d2;
    if (d1 == 0.0 && d2 == 0.0)
      continue;
    const double I4raw = k.Cm.cwiseProduct(k.A[i]).sum();
    const Matrix3d dI4 = k.g * k.A[i] + I4raw * k.dg;
    const Matrix6d d2I4 = outer(k.A[i], k.dg) + outer(k.dg, k.A[i]) + I4raw * k.d2g;
    const double W4 = b * d1, W44 = b * b * d2, W14 = f.kappa * b * d2;
    S += 2.0 * W4 * dI4;
    C += 4.0 * (W44 * outer(dI4, dI4) + W4 * d2I4);
    sum_14 += W14 * dI4;
  }
  S += 2.0 * W1 * dI1;
  C += 4.0 * (W11 * outer(dI1, dI1) + outer(dI1, sum_14) + outer(sum_14, dI1) + W1 * d2I1);
}

Matrix3d GohMaterial::stress(const Matrix3d& F, const std::vector<Vector3d>& a0) const {
  Matrix3d S;
  Matrix6d C;
  stress_and_tangent(F, a0, S, C);
  return S;
}

Matrix3d GohMaterial::cauchy_stress(const Matrix3d& F, const std::vector<Vector3d>& a0) const {
  return F * stress(F, a0) * F.transpose() / F.determinant();
}

// ---------------------------------------------------------------- incompressible principal form

std::vector<double> GohMaterial::fibre_strains_principal(const Vector3d& lambda) const {
  const Vector3d l2 = lambda.cwiseProduct(lambda);
  const double I1 = l2.sum();
  std::vector<double> E;
  for (const auto& f : parameters_.families) {
    const double I4 = f.a0.cwiseProduct(f.a0).dot(l2);
    E.push_back(f.kappa * (I1 - 3.0) + (1.0 - 3.0 * f.kappa) * (I4 - 1.0));
  }
  return E;
}

double GohMaterial::energy_principal(const Vector3d& lambda) const {
  const double I1 = lambda.squaredNorm();
  double W = 0.5 * parameters_.mu * (I1 - 3.0);
  const std::vector<double> E = fibre_strains_principal(lambda);
  for (int i = 0; i < n_families(); ++i)
    W += fibre_energy(i, E[static_cast<std::size_t>(i)]);
  return W;
}

Vector3d GohMaterial::stress_hat(const Vector3d& lambda) const {
  // σ̂_k = 2 λ_k² [μ/2 + Σ_i Ψ_fi'(E_i) (κ_i + (1 − 3κ_i) a_ik²)]
  const Vector3d l2 = lambda.cwiseProduct(lambda);
  const double I1 = l2.sum();
  Vector3d w = Vector3d::Constant(0.5 * parameters_.mu);
  for (int i = 0; i < n_families(); ++i) {
    const auto& f = parameters_.families[static_cast<std::size_t>(i)];
    const Vector3d a2 = f.a0.cwiseProduct(f.a0);
    const double E = f.kappa * (I1 - 3.0) + (1.0 - 3.0 * f.kappa) * (a2.dot(l2) - 1.0);
    const double d1 = fibre_d1(i, E);
    if (d1 == 0.0)
      continue;
    w += d1 * (Vector3d::Constant(f.kappa) + (1.0 - 3.0 * f.kappa) * a2);
  }
  return 2.0 * l2.cwiseProduct(w);
}

} // namespace mesowall::continuum
