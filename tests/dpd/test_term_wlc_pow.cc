/// Tests of the paper's matrix (WlcPowSprings, eqs. 2.7-2.9, and AreaConstraint, eq. 2.10):
/// stress-free rest state, eq. 2.9, FD force/Hessian, third law, virial, x -> 1 guard, and the
/// small-strain shear and area moduli of a regular sheet measured from the virial.
#include "term_test_support.h"

#include <mesowall/dpd/mesh/tube.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>

using namespace mesowall::dpd;
using namespace mesowall::dpd::test;

namespace {
constexpr double mu0 = 7.64, h0 = 0.5, l0 = 0.206;

/// FD steps and tolerances of the consistency checks of the matrix terms (wlc_pow, area) here.
TermChecks matrix_term_checks() {
  TermChecks c;
  c.force_step = 1e-7;
  c.hessian_step = 1e-8;
  c.net_torque = 1e-12;
  return c;
}

Particles particles_with_thickness(const Positions& x, const Eigen::VectorXd& h) {
  Particles p;
  p.resize(x.cols());
  p.x = x;
  p.thickness = h;
  return p;
}

/// Membrane stress tensor (force per current length, 2x2) of the terms on the interior window
/// of a regular lattice under x = F X: -virial / (N_w sqrt3 a^2/2 det F).
Eigen::Matrix2d window_stress(const WallMesh& m, const std::vector<const ForceTerm*>& terms,
                              const Eigen::Matrix2d& f2) {
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f.topLeftCorner<2, 2>() = f2;
  const Positions x = f * m.X0;
  int n_w = 0;
  const Eigen::VectorXd w = interior_window(m, n_w);
  Eigen::Matrix3d v = Eigen::Matrix3d::Zero();
  for (const auto* t : terms)
    t->add_virial(x, w, v);
  const double area = n_w * std::sqrt(3.0) / 2.0 * l0 * l0 * f2.determinant();
  return -v.topLeftCorner<2, 2>() / area;
}
} // namespace

TEST(TermWlcPow, StressFreeAtRestAndEq29Holds) {
  WallMesh m = make_lattice(6, 6, l0, h0);
  perturb_reference(m, 0.1 * l0, 3);
  for (double mm : {1.0, 2.0, 3.5}) {
    WlcPowSprings term(m, mu0, 5.0, mm);
    Eigen::VectorXd h = Eigen::VectorXd::Random(m.X0.cols()).array() * 0.2 + h0;
    term.update_coefficients(particles_with_thickness(m.X0, h));
    EXPECT_LT(forces(term, m.X0).cwiseAbs().maxCoeff(), 1e-12 * mu0 * h0 * l0) << mm;
    EXPECT_NEAR(term.energy(m.X0), 0.0, 1e-14);
    // triangles per edge: a spring on the free boundary (one triangle) represents half the area
    // of an interior one, so eq. 2.9 holds there with half the modulus
    std::map<std::pair<int, int>, int> n_tri;
    for (const auto& t : m.topology.triangles)
      for (int k = 0; k < 3; ++k)
        ++n_tri[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    int n_boundary = 0;
    for (std::size_t s = 0; s < term.n_springs(); ++s) {
      const double L0 = term.rest_length(s), lmax = 5.0 * L0, x0 = 0.2;
      const auto& e = term.spring(s);
      const double share = n_tri.at({std::min(e[0], e[1]), std::max(e[0], e[1])}) == 1 ? 0.5 : 1.0;
      n_boundary += share < 1.0;
      EXPECT_EQ(term.area_share(s), share) << "spring " << s;
      const double a = term.kbt_over_p(s), kp = term.k_p(s);
      const double rhs =
          std::sqrt(3.0) * a / (4.0 * lmax * x0) *
              (x0 / (2.0 * std::pow(1.0 - x0, 3)) - 1.0 / (4.0 * std::pow(1.0 - x0, 2)) + 0.25) +
          std::sqrt(3.0) * kp * (mm + 1.0) / (4.0 * std::pow(L0, mm + 1.0));
      const auto& sp = term.spring(s);
      const double hs = 0.5 * (h[sp[0]] + h[sp[1]]);
      ASSERT_NEAR(rhs, share * hs * mu0, 1e-12 * hs * mu0) << "spring " << s << " m " << mm;
      // small-strain spring stiffness: mu = sqrt3/4 U''(l0) (triangular network, no pre-tension)
      double u, d1, d2;
      term.spring_law(s, L0, u, d1, d2);
      ASSERT_NEAR(std::sqrt(3.0) / 4.0 * d2, share * hs * mu0, 1e-10 * hs * mu0);
    }
    EXPECT_GT(n_boundary, 0); // the lattice has a free boundary
  }
}

TEST(TermWlcPow, ForceIsMinusEnergyGradientHessianThirdLawVirial) {
  WallMesh m = make_lattice(6, 5, l0, h0);
  perturb_reference(m, 0.12 * l0, 5);
  for (double mm : {1.0, 2.0, 2.7}) {
    WlcPowSprings term(m, mu0, 2.0, mm);
    const Positions x = perturbed(1.15 * m.X0, 0.12 * l0, 7);
    Eigen::VectorXd h = Eigen::VectorXd::Random(m.X0.cols()).array() * 0.1 + h0;
    term.update_coefficients(particles_with_thickness(x, h)); // then frozen
    expect_consistent_term(term, x, matrix_term_checks(), "m = " + std::to_string(mm));
  }
}

TEST(TermAreaConstraint, ForceIsMinusEnergyGradientHessianThirdLawVirial) {
  WallMesh m = make_lattice(6, 5, l0, h0);
  perturb_reference(m, 0.12 * l0, 6);
  randomize_thickness(m, 0.2, 1);
  AreaConstraint term(m, mu0);
  const Positions x = perturbed(1.1 * m.X0, 0.15 * l0, 8);
  Particles p;
  p.resize(x.cols());
  p.x = perturbed(x, 0.02 * l0, 2);
  term.update_coefficients(p); // h_t = h_t0 A0/A at p.x, frozen
  expect_consistent_term(term, x, matrix_term_checks());
}

TEST(TermAreaConstraint, FrozenThicknessIsH0A0OverA) {
  WallMesh m = make_lattice(3, 3, l0, h0);
  AreaConstraint term(m, mu0);
  Particles p;
  p.resize(m.X0.cols());
  p.x = 1.2 * m.X0;
  term.update_coefficients(p);
  EXPECT_NEAR(term.thickness(0), h0 / 1.44, 1e-14);
  // energy of one triangle k_a h_t (A - A0)^2 / (2 A0), A = 1.44 A0
  const double a0 = std::sqrt(3.0) / 4.0 * l0 * l0;
  const double n_t = static_cast<double>(m.topology.triangles.size());
  EXPECT_NEAR(term.energy(p.x), n_t * mu0 * h0 / 1.44 * std::pow(0.44 * a0, 2) / (2 * a0), 1e-14);
}

TEST(TermWlcPow, SmallStrainShearModulusFromVirialIsMu0) {
  WallMesh m = make_lattice(24, 24, l0, h0);
  WlcPowSprings springs(m, mu0, 5.0, 2.0);
  AreaConstraint area(m, mu0);
  const std::vector<const ForceTerm*> terms = {&springs, &area};
  const double g = 1e-4;
  Eigen::Matrix2d f;
  f << 1.0, g, 0.0, 1.0; // simple shear
  const Eigen::Matrix2d s = window_stress(m, terms, f);
  const double mu_simple = s(0, 1) / g;
  EXPECT_NEAR(mu_simple, mu0 * h0, 0.02 * mu0 * h0);
  const double e = 1e-4;
  f << 1.0 + e, 0.0, 0.0, 1.0 / (1.0 + e); // pure shear
  const Eigen::Matrix2d s2 = window_stress(m, terms, f);
  const double mu_pure = (s2(0, 0) - s2(1, 1)) / (4.0 * e);
  EXPECT_NEAR(mu_pure, mu0 * h0, 0.02 * mu0 * h0);
  std::printf("wlc_pow shear modulus / (mu0 h0): simple shear %.6f, pure shear %.6f\n",
              mu_simple / (mu0 * h0), mu_pure / (mu0 * h0));
}

TEST(TermWlcPow, SmallStrainAreaModulusFromVirialIs2Mu0PlusKa) {
  WallMesh m = make_lattice(24, 24, l0, h0);
  for (double k_a : {mu0, 0.0, 3.0 * mu0}) {
    WlcPowSprings springs(m, mu0, 5.0, 2.0);
    AreaConstraint area(m, k_a);
    const std::vector<const ForceTerm*> terms = {&springs, &area};
    const double e = 1e-4;
    const Eigen::Matrix2d f = (1.0 + e) * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d s = window_stress(m, terms, f);
    const double k = 0.5 * (s(0, 0) + s(1, 1)) / ((1.0 + e) * (1.0 + e) - 1.0);
    const double ref = (2.0 * mu0 + k_a) * h0;
    EXPECT_NEAR(k, ref, 0.02 * ref) << "k_a " << k_a;
    EXPECT_NEAR(s(0, 1), 0.0, 1e-9 * ref);
    std::printf("wlc_pow area modulus / ((2 mu0 + k_a) h0) at k_a = %.2f: %.6f\n", k_a, k / ref);
  }
}

TEST(TermWlcPow, CheckReportsSpringNearLmaxAndForcesStayFinite) {
  WallMesh m = make_lattice(2, 2, l0, h0); // 4 particles, 2 triangles, 5 springs
  WlcPowSprings term(m, mu0, 2.0, 2.0);
  Positions x = m.X0;
  EXPECT_FALSE(term.check(x).has_value());
  // pull the second particle of spring 0 out along the spring: it reaches and passes l_max
  const auto& sp = term.spring(0);
  const Eigen::Vector3d dir = (x.col(sp[1]) - x.col(sp[0])).normalized();
  for (double lam : {1.97, 1.985, 1.995, 2.0, 2.5, 4.0}) {
    Positions y = x;
    y.col(sp[1]) = y.col(sp[0]) + lam * l0 * dir;
    const auto msg = term.check(y);
    if (lam / 2.0 >= WlcPowSprings::guard_x()) {
      ASSERT_TRUE(msg.has_value()) << lam;
      std::ostringstream want;
      want << "particles " << sp[0] << ", " << sp[1];
      EXPECT_NE(msg->find(want.str()), std::string::npos) << *msg;
    }
    EXPECT_TRUE(forces(term, y).allFinite()) << lam;
    EXPECT_TRUE(std::isfinite(term.energy(y))) << lam;
    EXPECT_TRUE(dense_hessian(term, y).allFinite());
    if (lam >= 1.995 && lam <= 2.5) // conservative across the continuation
      EXPECT_LT(force_gradient_error(term, y, 1e-9), 1e-6) << lam;
  }
}

TEST(TermWlcPow, CoefficientsFollowThicknessOnlyThroughUpdate) {
  WallMesh m = make_lattice(4, 4, l0, h0);
  WlcPowSprings term(m, mu0, 5.0, 2.0);
  const Positions x = perturbed(m.X0, 0.1 * l0, 3);
  const Positions f1 = forces(term, x);
  term.update_coefficients(particles_with_thickness(x, Eigen::VectorXd::Constant(16, 2 * h0)));
  const Positions f2 = forces(term, x);
  EXPECT_LT((f2 - 2.0 * f1).cwiseAbs().maxCoeff(), 1e-12 * f1.cwiseAbs().maxCoeff());
  Particles bad;
  bad.resize(3);
  EXPECT_THROW(term.update_coefficients(bad), std::runtime_error);
}

// Extensivity of the network energy: on the table-1 tube lattice (periodic around, free end
// rings) under a homogeneous map x = diag(lt, lt, lz) X, every strip between two rings is the
// same, so the energy of a tube of n_s strips must be n_s times the energy of one strip: E(12
// strips) / 12 = E(6 strips) / 6 (= E(2 strips) / 2). This holds only if each spring carries its
// area share (half on the free end rings); with the interior coefficient on the end-ring springs
// the two tubes differ by the end rings' extra energy (printed: that extra energy per strip of
// the 12-strip tube, relative).
TEST(TermWlcPow, NetworkEnergyIsExtensiveOnAnOpenTube) {
  auto energy_per_strip = [](int n_strips, double lt, double lz) {
    GeometryConfig g;
    g.kind = GeometryConfig::Kind::tube;
    g.radius = 4.745;
    g.l0 = 1.485;
    g.thickness = 0.43;
    const double s = 2.0 * std::acos(-1.0) * g.radius / 20.0 * std::sqrt(3.0) / 2.0;
    g.length = n_strips * s;
    FibreConfig none;
    none.layout = FibreConfig::Layout::none;
    const WallMesh m = mesh::make_tube(g, none);
    WlcPowSprings term(m, mu0, 5.0, 2.0); // coefficients from h0 (frozen)
    Positions x = m.X0;
    x.row(0) *= lt;
    x.row(1) *= lt;
    x.row(2) *= lz;
    // the energy the end-ring springs would add with the full interior coefficient
    double extra = 0.0, u, d1, d2, u0;
    for (std::size_t k = 0; k < term.n_springs(); ++k)
      if (term.area_share(k) < 1.0) {
        const auto& e = term.spring(k);
        term.spring_law(k, (x.col(e[0]) - x.col(e[1])).norm(), u, d1, d2);
        term.spring_law(k, term.rest_length(k), u0, d1, d2);
        extra += u - u0;
      }
    const double e = term.energy(x);
    if (n_strips == 12)
      std::printf("lt %.2f lz %.2f: end-ring springs with the interior coefficient would add "
                  "%.2f %% to the 12-strip energy\n",
                  lt, lz, 100.0 * extra / e);
    return e / n_strips;
  };
  for (const auto& [lt, lz] : {std::pair{1.9, 0.5}, std::pair{1.2, 1.1}, std::pair{0.9, 1.4}}) {
    const double e12 = energy_per_strip(12, lt, lz), e6 = energy_per_strip(6, lt, lz),
                 e2 = energy_per_strip(2, lt, lz);
    EXPECT_GT(e12, 0.0);
    EXPECT_NEAR(e6, e12, 1e-12 * e12) << lt << " " << lz;
    EXPECT_NEAR(e2, e12, 1e-12 * e12) << lt << " " << lz;
  }
}
