// DPD pair forces and velocity-Verlet dynamics: momentum conservation, dissipation sign, the
// counter-based noise, thread-count independence and the fluctuation-dissipation balance.
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/solvers/velocity_verlet.h>
#include <mesowall/dpd/terms/dpd_pair_forces.h>
#include <mesowall/dpd/terms/layer_bonds.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace mesowall::dpd;

namespace {

// n random particles and a random bonded pair list.
void random_system(int n, int n_pairs, unsigned seed, Positions& x, Positions& v,
                   std::vector<Bond>& pairs) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, n - 1);
  x.resize(3, n);
  v.resize(3, n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      x(c, i) = u(gen);
      v(c, i) = u(gen);
    }
  pairs.clear();
  while (static_cast<int>(pairs.size()) < n_pairs) {
    const int i = pick(gen), j = pick(gen);
    if (i != j)
      pairs.push_back({i, j});
  }
}

} // namespace

TEST(DpdPairForces, ConserveMomentumAndDissipativeForcesRemoveEnergy) {
  Positions x, v, fd, fr;
  std::vector<Bond> pairs;
  random_system(60, 200, 3, x, v, pairs);
  DpdPairForces dpd(pairs, 0.7, 0.3, 11);
  dpd.compute(x, v, 5, 1e-3, fd, fr);
  EXPECT_LT(fd.rowwise().sum().norm(), 1e-12);
  EXPECT_LT(fr.rowwise().sum().norm(), 1e-9);
  // power of the dissipative forces = -sum_pairs gamma (e . v_ij)^2, computed independently
  double power = 0.0;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    power += fd.col(i).dot(v.col(i));
  double expected = 0.0;
  for (const auto& p : pairs) {
    const Eigen::Vector3d e = (x.col(p[0]) - x.col(p[1])).normalized();
    const double ev = e.dot(v.col(p[0]) - v.col(p[1]));
    expected -= 0.7 * ev * ev;
  }
  EXPECT_LT(power, 0.0);
  EXPECT_NEAR(power, expected, 1e-12 * std::abs(expected));
  EXPECT_NEAR(dpd.dissipation_rate(x, v), -expected, 1e-12 * std::abs(expected));
}

TEST(DpdPairForces, NoiseDependsOnlyOnUnorderedPairStepAndSeed) {
  Positions x, v, fd1, fr1, fd2, fr2, fd3, fr3;
  std::vector<Bond> pairs;
  random_system(30, 80, 5, x, v, pairs);
  std::vector<Bond> flipped = pairs;
  for (auto& p : flipped)
    std::swap(p[0], p[1]);
  std::reverse(flipped.begin(), flipped.end());
  DpdPairForces a(pairs, 0.0 + 1e-300, 2.0, 9), b(flipped, 1e-300, 2.0, 9),
      c(pairs, 1e-300, 2.0, 10);
  a.compute(x, v, 17, 1e-2, fd1, fr1);
  b.compute(x, v, 17, 1e-2, fd2, fr2);
  c.compute(x, v, 17, 1e-2, fd3, fr3);
  EXPECT_LT((fr1 - fr2).norm(), 1e-12 * fr1.norm()); // order and orientation of pairs irrelevant
  EXPECT_GT((fr1 - fr3).norm(), 0.1 * fr1.norm());   // another seed, other numbers
}

TEST(CounterRng, NormalVariatesHaveZeroMeanUnitVarianceAndNoPairCorrelation) {
  const int n = 200000;
  double s = 0.0, s2 = 0.0, s4 = 0.0, cross = 0.0;
  for (int k = 0; k < n; ++k) {
    const double g = counter_rng::normal(k % 1000, k / 1000, 7, 42);
    const double h = counter_rng::normal(k % 1000, k / 1000, 8, 42); // next step, same pair
    s += g;
    s2 += g * g;
    s4 += g * g * g * g;
    cross += g * h;
  }
  EXPECT_NEAR(s / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n)); // Gaussian kurtosis
  EXPECT_NEAR(cross / n, 0.0, 5.0 / std::sqrt(n));
}

TEST(DpdPairForces, ThreadCountDoesNotChangeABit) {
  Positions x, v, fd1, fr1, fd2, fr2;
  std::vector<Bond> pairs;
  random_system(3000, 20000, 8, x, v, pairs);
  DpdPairForces one(pairs, 0.4, 0.9, 77, 1), two(pairs, 0.4, 0.9, 77, 2);
  one.compute(x, v, 123, 1e-3, fd1, fr1);
  two.compute(x, v, 123, 1e-3, fd2, fr2);
  ASSERT_EQ(fd1.size(), fd2.size());
  EXPECT_EQ(0, std::memcmp(fd1.data(), fd2.data(), sizeof(double) * fd1.size()));
  EXPECT_EQ(0, std::memcmp(fr1.data(), fr2.data(), sizeof(double) * fr1.size()));
}

// Fluctuation-dissipation: harmonic dimers thermostatted by DPD pair forces alone reach
// <mu (e . v_rel)^2> = kBT along the bond (equipartition of the one relative DOF they act on).
TEST(VelocityVerletDpd, DimersThermalizeToKbtAlongTheBond) {
  const int n_dimers = 200;
  Scene scene;
  scene.particles.resize(2 * n_dimers);
  std::vector<Bond> bonds;
  for (int d = 0; d < n_dimers; ++d) {
    scene.particles.x.col(2 * d) = Eigen::Vector3d(10.0 * d, 0.0, 0.0);
    scene.particles.x.col(2 * d + 1) = Eigen::Vector3d(10.0 * d, 0.0, 1.0);
    bonds.push_back({2 * d, 2 * d + 1});
  }
  scene.particles.mass.setOnes();
  const std::size_t nb = bonds.size();
  scene.terms.push_back(std::make_unique<LayerBonds>(bonds, std::vector<double>(nb, 1.0),
                                                     std::vector<double>(nb, 1.0),
                                                     std::vector<double>(nb, 1e9)));
  const double kBT = 0.8, gamma = 0.5;
  DpdPairForces dpd(bonds, gamma, kBT, 2024);
  VerletOptions opt;
  opt.time_step = 0.02; // omega = sqrt(2 k / m) = 1.41: 220 steps per period
  VelocityVerlet vv(scene, &dpd, {}, opt);
  vv.initialize();
  for (int s = 0; s < 2000; ++s)
    vv.step(); // equilibrate (relaxation time m / (2 gamma) = 1 = 50 steps)
  double sum = 0.0;
  long count = 0;
  for (int s = 0; s < 20000; ++s) {
    vv.step();
    const Positions& x = scene.particles.x;
    const Positions& v = scene.particles.v;
    for (int d = 0; d < n_dimers; ++d) {
      const Eigen::Vector3d e = (x.col(2 * d + 1) - x.col(2 * d)).normalized();
      const double vr = e.dot(v.col(2 * d + 1) - v.col(2 * d));
      sum += 0.5 * vr * vr; // reduced mass 1/2
      ++count;
    }
  }
  const double measured = sum / count;
  std::printf("dimer <mu v_r^2> = %.4f, kBT = %.4f\n", measured, kBT);
  EXPECT_NEAR(measured, kBT, 0.05 * kBT);
}

// Without noise, a dissipative dimer loses the energy the audit says it dissipated. The audit is
// an exact discrete identity at any step; the trapezoidal dissipation itself is the physical
// one (all of U0) only up to the O((omega dt)^2) shadow term of velocity Verlet: at rest start,
// sum dt^2 |f|^2 / (8 m) = (omega dt)^2 / 4 U0 (omega^2 = k / mu). Reference: U0 = k s0^2 / 2.
TEST(VelocityVerletDpd, EnergyAuditOfADampedOscillatorCloses) {
  const double k = 2.0, s0 = 0.5, e0 = 0.5 * k * s0 * s0, omega = std::sqrt(k / 0.5);
  double error_coarse = 0.0;
  for (double safety : {0.25, 0.025}) {
    Scene scene;
    scene.particles.resize(2);
    scene.particles.x.col(1) = Eigen::Vector3d(0.0, 0.0, 1.0 + s0);
    scene.particles.mass.setOnes();
    std::vector<Bond> bonds = {{0, 1}};
    scene.terms.push_back(std::make_unique<LayerBonds>(
        bonds, std::vector<double>{1.0}, std::vector<double>{k}, std::vector<double>{1e9}));
    DpdPairForces dpd(bonds, 0.3, 0.0, 1);
    VerletOptions opt;
    opt.safety = safety;
    VelocityVerlet vv(scene, &dpd, {}, opt);
    vv.initialize();
    EXPECT_NEAR(vv.audit().potential0, e0, 1e-15);
    while (vv.time() < 30.0)
      vv.step(); // energy decay rate gamma / mu = 0.6 / s: e^-18 left
    const auto& a = vv.audit();
    const double wdt = omega * vv.time_step();
    std::printf("safety %.3f: omega dt %.3f, dissipated %.6f of U0 %.6f (shadow %.2e)\n", safety,
                wdt, a.dissipated, e0, a.shadow);
    EXPECT_LT(a.potential + a.kinetic, 1e-6 * e0); // it has come to rest
    EXPECT_LT(std::abs(a.residual()), 1e-12 * e0); // exact discrete balance
    EXPECT_NEAR(a.dissipated, e0 * (1.0 - wdt * wdt / 4.0), 2e-3 * e0);
    EXPECT_LE(vv.max_step_ratio(), safety + 1e-12); // automatic step: the safety fraction
    if (safety == 0.25)
      error_coarse = std::abs(a.dissipated - e0);
    else {
      EXPECT_NEAR(a.dissipated, e0, 2e-3 * e0); // fine step: all of it dissipated
      EXPECT_LT(std::abs(a.dissipated - e0), 0.05 * error_coarse); // O(dt^2)
    }
  }
}
