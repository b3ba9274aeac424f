/// @file test_material_goh.cc
/// @brief GohMaterial: stress and tangent against finite differences of the energy, neo-Hooke
/// limits against an independently coded formula, objectivity, principal form.

#include "mesowall/continuum/material/goh_material.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>

using namespace mesowall::continuum;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Matrix6d = GohMaterial::Matrix6d;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int vi[6] = {0, 1, 2, 1, 0, 0};
constexpr int vj[6] = {0, 1, 2, 2, 2, 1};

/// A generic deformation gradient (shear, stretch, rotation, J != 1).
Matrix3d generic_F(double scale = 1.0) {
  Matrix3d F;
  F << 1.25, 0.12, -0.05, //
      0.08, 0.92, 0.10,   //
      -0.03, 0.06, 1.04;
  return Matrix3d::Identity() + scale * (F - Matrix3d::Identity());
}

/// Symmetric square root of an SPD matrix.
Matrix3d spd_sqrt(const Matrix3d& C) {
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(C);
  return es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

/// A unit direction a with E = κ(Ī1 − 3) + (1 − 3κ)(Ī4 − 1) equal to target at F.
Vector3d direction_with_strain(const Matrix3d& F, double kappa, double target) {
  const Matrix3d Cbar = std::pow(F.determinant(), -2.0 / 3.0) * F.transpose() * F;
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(Cbar);
  const double mmin = es.eigenvalues()(0), mmax = es.eigenvalues()(2);
  const double I4 = 1.0 + (target - kappa * (Cbar.trace() - 3.0)) / (1.0 - 3.0 * kappa);
  const double s2 = (I4 - mmin) / (mmax - mmin);
  EXPECT_GE(s2, 0.0);
  EXPECT_LE(s2, 1.0);
  return std::sqrt(1.0 - s2) * es.eigenvectors().col(0) + std::sqrt(s2) * es.eigenvectors().col(2);
}

double fibre_strain(const Matrix3d& F, const Vector3d& a, double kappa) {
  const Matrix3d Cbar = std::pow(F.determinant(), -2.0 / 3.0) * F.transpose() * F;
  return kappa * (Cbar.trace() - 3.0) + (1.0 - 3.0 * kappa) * (a.dot(Cbar * a) - 1.0);
}

/// A material with families just on, just off, well on (k2 = 524.6) and dispersed, at F.
struct MixedState {
  GohParameters p;
  std::vector<Vector3d> a0;
};

MixedState mixed_setup(const Matrix3d& F, double bulk, double delta) {
  MixedState s;
  s.p.mu = 7.64;
  s.p.bulk_modulus = bulk;
  const double kappas[4] = {0.0, 0.0, 0.0, 0.1};
  const double targets[4] = {delta, -delta, 0.08, 0.05};
  const double k2s[4] = {524.6, 524.6, 524.6, 3.0};
  for (int i = 0; i < 4; ++i) {
    FibreFamilyParameters f;
    f.k1 = 996.6;
    f.k2 = k2s[i];
    f.kappa = kappas[i];
    f.a0 = direction_with_strain(F, kappas[i], targets[i]);
    EXPECT_NEAR(fibre_strain(F, f.a0, kappas[i]), targets[i], 1e-12);
    s.p.families.push_back(f);
    s.a0.push_back(f.a0);
  }
  return s;
}

/// ∂Ψ/∂F by central differences.
Matrix3d fd_first_piola(const GohMaterial& m, const Matrix3d& F, const std::vector<Vector3d>& a0,
                        double h) {
  Matrix3d P;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Matrix3d Fp = F, Fm = F;
      Fp(i, j) += h;
      Fm(i, j) -= h;
      P(i, j) = (m.energy(Fp, a0) - m.energy(Fm, a0)) / (2.0 * h);
    }
  return P;
}

/// ∂S_ij/∂E_kl by central differences of S along symmetric perturbations of E (S depends on C
/// only, so the perturbed state is F = sqrt(C + 2 ΔE)).
Matrix6d fd_tangent(const GohMaterial& m, const Matrix3d& F, const std::vector<Vector3d>& a0,
                    double h) {
  const Matrix3d C = F.transpose() * F;
  Matrix6d T;
  for (int J = 0; J < 6; ++J) {
    Matrix3d dE = Matrix3d::Zero();
    dE(vi[J], vj[J]) += 0.5 * h;
    dE(vj[J], vi[J]) += 0.5 * h;
    const Matrix3d Sp = m.stress(spd_sqrt(C + 2.0 * dE), a0);
    const Matrix3d Sm = m.stress(spd_sqrt(C - 2.0 * dE), a0);
    const Matrix3d dS = (Sp - Sm) / (2.0 * h);
    for (int I = 0; I < 6; ++I)
      T(I, J) = dS(vi[I], vj[I]);
  }
  return T;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

} // namespace

TEST(MaterialGoh, StressIsFiniteDifferenceOfEnergyWithFibresJustOnAndOff) {
  for (double bulk : {0.0, 7640.0})
    for (double delta : {1e-3, 1e-4}) {
      const Matrix3d F = generic_F();
      const MixedState s = mixed_setup(F, bulk, delta);
      const GohMaterial m(s.p);
      const Matrix3d P = F * m.stress(F, s.a0);
      const Matrix3d Pfd = fd_first_piola(m, F, s.a0, 1e-7);
      EXPECT_LT(rel(P, Pfd), 1e-6) << "bulk " << bulk << " delta " << delta;
    }
}

TEST(MaterialGoh, TangentIsFiniteDifferenceOfStressWithFibresJustOnAndOff) {
  for (double bulk : {0.0, 7640.0})
    for (double delta : {1e-3, 1e-4}) {
      const Matrix3d F = generic_F();
      const MixedState s = mixed_setup(F, bulk, delta);
      const GohMaterial m(s.p);
      Matrix3d S;
      Matrix6d C;
      m.stress_and_tangent(F, s.a0, S, C);
      const Matrix6d Cfd = fd_tangent(m, F, s.a0, 1e-7);
      EXPECT_LT(rel(C, Cfd), 1e-6) << "bulk " << bulk << " delta " << delta;
      EXPECT_LT((C - C.transpose()).norm(), 1e-10 * C.norm()); // hyperelastic: major symmetry
    }
}

TEST(MaterialGoh, FibreJustOffContributesNothingAndJustOnContributesK1Tangent) {
  const Matrix3d F = generic_F();
  for (double delta : {1e-3, -1e-3}) {
    GohParameters p;
    p.mu = 7.64;
    FibreFamilyParameters f;
    f.k1 = 996.6;
    f.k2 = 524.6;
    f.a0 = direction_with_strain(F, 0.0, delta);
    p.families = {f};
    GohParameters p0 = p;
    p0.families.clear();
    const GohMaterial m(p), m0(p0);
    Matrix3d S, S0;
    Matrix6d C, C0;
    m.stress_and_tangent(F, {f.a0}, S, C);
    m0.stress_and_tangent(F, {}, S0, C0);
    if (delta < 0) {
      EXPECT_EQ((S - S0).norm(), 0.0);
      EXPECT_EQ((C - C0).norm(), 0.0);
    } else {
      // ΔS = 2 k1 E e^{k2E²} ∂Ī4/∂C, ΔC ≈ 4 k1 ∂Ī4/∂C ⊗ ∂Ī4/∂C at E → 0.
      EXPECT_GT((C - C0).norm(), 0.5 * 4 * 996.6 * 0.5);
    }
  }
}

TEST(MaterialGoh, ZeroK1ReducesToIndependentNeoHooke) {
  const double mu = 7.64, K = 500.0;
  GohParameters p = GohParameters::two_fibre_tube(mu, 0.0, 524.6, 30.0 * pi / 180.0);
  p.bulk_modulus = K;
  const GohMaterial m(p);
  const Matrix3d F = generic_F(1.5);
  const double J = F.determinant();
  const Matrix3d C = F.transpose() * F, Ci = C.inverse();
  // Independent compressible neo-Hooke: Ψ = μ/2 (J^{-2/3} I1 − 3) + K/4 (J² − 1 − 2 ln J).
  const double psi = 0.5 * mu * (std::pow(J, -2.0 / 3.0) * C.trace() - 3.0) +
                     0.25 * K * (J * J - 1.0 - 2.0 * std::log(J));
  const Matrix3d S_ref =
      mu * std::pow(J, -2.0 / 3.0) * (Matrix3d::Identity() - C.trace() / 3.0 * Ci) +
      0.5 * K * (J * J - 1.0) * Ci;
  EXPECT_NEAR(m.energy(F, m.directions()), psi, 1e-12 * std::abs(psi));
  EXPECT_LT(rel(m.stress(F, m.directions()), S_ref), 1e-12);
  // Principal form: σ̂ = μ λ².
  const Vector3d l(1.3, 1.1, 1.0 / 1.43);
  EXPECT_LT(rel(m.stress_hat(l), mu * l.cwiseProduct(l)), 1e-14);
}

TEST(MaterialGoh, KappaOneThirdIsIsotropicNeoHookeType) {
  // κ = 1/3: E = (Ī1 − 3)/3 for every direction, so S = μ_eff J^{-2/3}(I − I1/3 C⁻¹) with
  // μ_eff = μ + 2/3 Σ k1 E exp(k2 E²), independent of a0; at small strain it is neo-Hooke.
  const double mu = 7.64, k1 = 50.0, k2 = 2.0;
  GohParameters p;
  p.mu = mu;
  for (const Vector3d& a : {Vector3d(1, 0, 0), Vector3d(0.3, 0.4, 0.5)}) {
    FibreFamilyParameters f;
    f.a0 = a;
    f.k1 = k1;
    f.k2 = k2;
    f.kappa = 1.0 / 3.0;
    p.families.push_back(f);
  }
  const GohMaterial m(p);
  const Matrix3d F = generic_F();
  const double J = F.determinant();
  const Matrix3d C = F.transpose() * F, Ci = C.inverse();
  const double E = (std::pow(J, -2.0 / 3.0) * C.trace() - 3.0) / 3.0;
  const double mu_eff = mu + 2.0 / 3.0 * 2.0 * k1 * E * std::exp(k2 * E * E);
  const Matrix3d S_ref =
      mu_eff * std::pow(J, -2.0 / 3.0) * (Matrix3d::Identity() - C.trace() / 3.0 * Ci);
  EXPECT_LT(rel(m.stress(F, m.directions()), S_ref), 1e-12);
  // Rotating the fibre directions changes nothing.
  const Matrix3d Q = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vector3d> rotated;
  for (const auto& a : m.directions())
    rotated.push_back(Q * a);
  EXPECT_LT(rel(m.stress(F, rotated), S_ref), 1e-12);
}

TEST(MaterialGoh, ObjectivityUnderRotationOfF) {
  const Matrix3d F = generic_F();
  const MixedState s = mixed_setup(F, 7640.0, 1e-3);
  const GohMaterial m(s.p);
  const Matrix3d Q = Eigen::AngleAxisd(1.1, Vector3d(-1, 2, 0.5).normalized()).toRotationMatrix();
  Matrix3d S, SQ;
  Matrix6d C, CQ;
  m.stress_and_tangent(F, s.a0, S, C);
  m.stress_and_tangent(Q * F, s.a0, SQ, CQ);
  EXPECT_NEAR(m.energy(Q * F, s.a0), m.energy(F, s.a0), 1e-12 * m.energy(F, s.a0));
  EXPECT_LT(rel(SQ, S), 1e-12);
  EXPECT_LT(rel(CQ, C), 1e-12);
  // Cauchy stress rotates: σ(QF) = Q σ(F) Qᵀ.
  EXPECT_LT(rel(m.cauchy_stress(Q * F, s.a0), Q * m.cauchy_stress(F, s.a0) * Q.transpose()), 1e-12);
}

TEST(MaterialGoh, StressFreeReferenceAndIsochoricStateAgreesWithPrincipalForm) {
  const GohMaterial m([] {
    auto p = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 30.0 * pi / 180.0);
    p.bulk_modulus = 7640.0;
    return p;
  }());
  const auto a0 = m.directions();
  // Reference state: zero energy, zero stress.
  EXPECT_EQ(m.energy(Matrix3d::Identity(), a0), 0.0);
  EXPECT_LT(m.stress(Matrix3d::Identity(), a0).norm(), 1e-12);
  // J = 1 diagonal state in (r, θ, z): the volumetric part vanishes, the energies agree and the
  // Cauchy stress differs from σ̂ by a pressure only.
  const Vector3d l(1.0 / (1.08 * 1.04), 1.08, 1.04);
  const Matrix3d F = l.asDiagonal();
  EXPECT_NEAR(F.determinant(), 1.0, 1e-15);
  EXPECT_NEAR(m.energy(F, a0), m.energy_principal(l), 1e-12 * m.energy_principal(l));
  const Matrix3d sigma = m.cauchy_stress(F, a0);
  const Vector3d sh = m.stress_hat(l);
  const double scale = sh.cwiseAbs().maxCoeff();
  EXPECT_NEAR(sigma(1, 1) - sigma(0, 0), sh(1) - sh(0), 1e-11 * scale);
  EXPECT_NEAR(sigma(2, 2) - sigma(0, 0), sh(2) - sh(0), 1e-11 * scale);
  EXPECT_NEAR(sigma(0, 1), 0.0, 1e-11 * scale);
}

TEST(MaterialGoh, StressHatIsFiniteDifferenceOfPrincipalEnergy) {
  const GohMaterial two(GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 40.0 * pi / 180.0));
  const GohMaterial four(GohParameters::four_fibre_tube_table3());
  for (const GohMaterial* m : {&two, &four})
    for (const Vector3d& l :
         {Vector3d(1.0 / (1.05 * 1.02), 1.05, 1.02), Vector3d(1.0 / (1.25 * 0.98), 1.25, 0.98),
          Vector3d(1.0 / (1.6 * 1.7), 1.6, 1.7), Vector3d(1.0 / (0.97 * 0.99), 0.97, 0.99)}) {
      if (m == &two && l(2) > 1.5)
        continue; // k2 = 524.6 fibres at E ≈ 1.75 are beyond the exponent guard

      Vector3d fd;
      const double h = 1e-6;
      for (int k = 0; k < 3; ++k) {
        Vector3d lp = l, lm = l;
        lp(k) += h;
        lm(k) -= h;
        fd(k) = l(k) * (m->energy_principal(lp) - m->energy_principal(lm)) / (2.0 * h);
      }
      EXPECT_LT((m->stress_hat(l) - fd).norm(), 1e-6 * m->stress_hat(l).norm() + 1e-9)
          << l.transpose();
    }
}

TEST(MaterialGoh, SmallK2LimitIsQuadraticFibre) {
  GohParameters p = GohParameters::two_fibre_sheet(7.64, 100.0, 0.0, 0.3);
  p.mu = 0.0;
  GohParameters q = p;
  for (auto& f : q.families)
    f.k2 = 1e-14;
  const GohMaterial m0(p), m1(q);
  const Vector3d l(1.2, 1.1, 1.0 / 1.32);
  double ref = 0.0;
  for (double E : m0.fibre_strains_principal(l))
    ref += E > 0 ? 0.5 * 100.0 * E * E : 0.0;
  EXPECT_GT(ref, 0.0);
  EXPECT_NEAR(m0.energy_principal(l), ref, 1e-13 * ref);
  EXPECT_NEAR(m1.energy_principal(l), ref, 1e-10 * ref);
  EXPECT_LT((m0.stress_hat(l) - m1.stress_hat(l)).norm(), 1e-10 * m0.stress_hat(l).norm());
}

TEST(MaterialGoh, FibreExponentOverflowIsAClearError) {
  const GohMaterial m(GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 0.0));
  // Axial fibres: λz = 1.3 gives k2 E² = 524.6 · 0.69² = 250 (finite), λz = 1.5 gives 820.
  const Vector3d ok = m.stress_hat(Vector3d(1.0 / 1.3, 1.0, 1.3));
  EXPECT_TRUE(std::isfinite(ok(2)));
  EXPECT_NEAR(ok(2), 2 * 1.69 * (3.82 + 2 * 996.6 * 0.69 * std::exp(524.6 * 0.69 * 0.69)),
              1e-12 * ok(2));
  EXPECT_THROW(m.stress_hat(Vector3d(1.0 / 1.5, 1.0, 1.5)), FibreOverflowError);
  EXPECT_THROW(m.energy(Vector3d(1.0 / 1.5, 1.0, 1.5).asDiagonal().toDenseMatrix(), m.directions()),
               FibreOverflowError);
}

TEST(MaterialGoh, FactoriesGiveTheTableDirectionsAndLaws) {
  const double a = 30.0 * pi / 180.0;
  const auto t = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, a);
  ASSERT_EQ(t.families.size(), 2u);
  EXPECT_NEAR(t.families[0].a0(1), 0.5, 1e-15);
  EXPECT_NEAR(t.families[1].a0(1), -0.5, 1e-15);
  EXPECT_NEAR(t.families[0].a0(2), std::sqrt(3.0) / 2, 1e-15);
  const auto s = GohParameters::two_fibre_sheet(7.64, 996.6, 524.6, a);
  EXPECT_NEAR(s.families[0].a0(0), 0.5, 1e-15);
  EXPECT_NEAR(s.families[0].a0(1), std::sqrt(3.0) / 2, 1e-15);
  const auto f = GohParameters::four_fibre_tube_table3();
  ASSERT_EQ(f.families.size(), 4u);
  EXPECT_EQ(f.mu, 21.22);
  EXPECT_EQ(f.families[0].k1, 0.04);
  EXPECT_EQ(f.families[1].k2, 1.16);
  EXPECT_EQ(f.families[2].k1, 7.025);
  EXPECT_EQ(f.families[2].a0, Vector3d(0, 1, 0));
  EXPECT_EQ(f.families[3].k2, 0.07);
  EXPECT_EQ(f.families[3].a0, Vector3d(0, 0, 1));
}
