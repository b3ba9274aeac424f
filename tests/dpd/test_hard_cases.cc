/// Hard cases of the DPD engine: they must stay stable or stop with a clear message.
/// - k_mf = 1e4 mu0 h0 (the default binding): the automatic time/relaxation step follows the
///   stiffest active term, the explicit integrator is stable with it and conserves energy, a fixed
///   step above the stable limit is refused with the term's name;
/// - k2 = 524.6 driven to fibre stretch 1.5: finite energy, forces, Hessian and stiffness bound
///   (guarded exponential), the state is reported (term, bond particles); Newton refuses to start
///   there with that message, FIRE relaxes it to the stress-free reference; a tube stretched
///   towards it stops at the exponent cap naming the bond, without inf;
/// - WLC springs approaching l_max (x -> 1): converged steps stay below the guard; a load that
/// would
///   need x beyond it stops with the term and the spring's particles named;
/// - a load step too large for the current state is cut and reaches the same equilibrium as small
///   steps; an impossible one stops (step, term, particle) and no unconverged row is returned.
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/solvers/equilibrium.h>
#include <mesowall/dpd/solvers/load_stepping.h>
#include <mesowall/dpd/solvers/residual.h>
#include <mesowall/dpd/solvers/velocity_verlet.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCore>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using namespace mesowall::dpd;

namespace {

constexpr double mu0 = test::table1_mu0, k2 = test::table1_k2;

/// A small two-fibre sheet (alpha = 30 deg from y) of the table-2 lattice, with edge loads.
SceneConfig small_sheet(MatrixConfig::Model model, FibreConfig::Layout layout, double size = 2.0) {
  SceneConfig c = test::table2_sheet("hard_sheet", model, size);
  c.fibres.layout = layout;
  LoadStep s;
  s.edge_force_mN = 1.0; // enables edge_forces
  c.load_path = {s};
  return c;
}

/// Positions y-stretched by s about the sheet centre.
void stretch_y(Scene& scene, double s) {
  Positions& x = scene.particles.x;
  const double yc = 0.5 * (x.row(1).minCoeff() + x.row(1).maxCoeff());
  x.row(1) = (x.row(1).array() - yc) * s + yc;
}

const FibreSprings& fibres_of(const Scene& s) {
  return *dynamic_cast<const FibreSprings*>(s.find_term("fibre_springs"));
}

double max_fibre_stretch(const Scene& s) {
  const FibreSprings& f = fibres_of(s);
  double m = 0.0;
  for (std::size_t b = 0; b < f.n_bonds(); ++b)
    m = std::max(m, f.stretch(s.particles.x, b));
  return m;
}

bool hessian_finite(const Scene& s) {
  Triplets t;
  for (const auto& term : s.terms)
    if (term->has_hessian())
      term->add_hessian(s.particles.x, t);
  for (const auto& e : t)
    if (!std::isfinite(e.value()))
      return false;
  return true;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// k_mf = 1e4 mu0 h0

TEST(HardCases, DefaultBindingIsTheStiffestTermAndSetsTheRelaxationStep) {
  Scene s =
      build_scene(small_sheet(MatrixConfig::Model::neo_hookean, FibreConfig::Layout::two_fibre));
  const auto* binding =
      dynamic_cast<const FibreMatrixBinding*>(s.find_term("fibre_matrix_binding"));
  ASSERT_NE(binding, nullptr);
  EXPECT_DOUBLE_EQ(select_terms(s.config).k_mf, 1e4 * mu0 * 0.5);
  EXPECT_EQ(s.stiffest_term(s.particles.x), "fibre_matrix_binding");
  // the binding's stiffness bound is at least k_mf (a fibre particle feels k_mf alone), and the
  // relaxation step is sqrt(m_min / K_max) of it
  const double k = s.stiffness_bound(s.particles.x);
  EXPECT_GE(k, 1e4 * mu0 * 0.5);
  EXPECT_DOUBLE_EQ(relaxation_step(s), std::sqrt(s.particles.mass.minCoeff() / k));
}

namespace {

/// Largest |E(t) - E(0)| / E(0) of an undamped velocity-Verlet run of the small sheet (paper
/// parameters, default k_mf) from a randomly perturbed reference, over the first and the second
/// half of n_steps, with the automatic step at `safety` x the stable limit of the summed bounds.
struct VerletEnergy {
  double first = 0.0, second = 0.0, dt = 0.0, limit = 0.0;
  std::string stiffest;
};

VerletEnergy verlet_energy_error(double safety, int n_steps) {
  Scene s =
      build_scene(small_sheet(MatrixConfig::Model::neo_hookean, FibreConfig::Layout::two_fibre));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (Eigen::Index i = 0; i < s.particles.size(); ++i)
    for (int c = 0; c < 3; ++c)
      s.particles.x(c, i) += u(rng) * s.config.geometry.l0;
  s.update_state();
  VerletOptions o;
  o.safety = safety;
  VelocityVerlet vv(s, nullptr, {}, o);
  vv.initialize();
  VerletEnergy out;
  out.stiffest = vv.stiffest_term();
  out.limit = vv.stable_time_step();
  const double e0 = vv.audit().potential0 + vv.audit().kinetic0;
  for (int k = 0; k < n_steps; ++k) {
    vv.step();
    const double err = std::abs(vv.audit().potential + vv.audit().kinetic - e0) / e0;
    double& worst = k < n_steps / 2 ? out.first : out.second;
    worst = std::max(worst, err);
  }
  out.dt = vv.time_step();
  EXPECT_TRUE(s.particles.x.allFinite());
  EXPECT_TRUE(s.particles.v.allFinite());
  EXPECT_LE(vv.max_step_ratio(), safety + 1e-12);
  return out;
}

} // namespace

TEST(HardCases, VerletWithAutomaticStepIsStableWithStiffBindingAndSecondOrder) {
  // The excited modes are the binding's (stiffest): Verlet's energy error oscillates at
  // O((omega dt)^2) without growth; halving the step quarters it.
  const VerletEnergy a = verlet_energy_error(0.25, 4000);
  const VerletEnergy b = verlet_energy_error(0.125, 8000);
  std::printf("verlet, k_mf = 1e4 mu0 h0 (stiffest: %s): dt %.3g s = 0.25 x limit %.3g s: max "
              "energy error %.2e (1st half) %.2e (2nd half); dt/2: %.2e %.2e\n",
              a.stiffest.c_str(), a.dt, a.limit, a.first, a.second, b.first, b.second);
  EXPECT_EQ(a.stiffest, "fibre_matrix_binding");
  EXPECT_LT(a.second, 1.5 * a.first); // bounded: no drift, no blow-up
  EXPECT_LT(b.second, 1.5 * b.first);
  const double ratio = std::max(a.first, a.second) / std::max(b.first, b.second);
  EXPECT_GT(ratio, 3.0); // second order in dt
  EXPECT_LT(ratio, 5.5);
}

TEST(HardCases, FixedStepAboveTheStableLimitOfTheStiffTermIsRefusedNamingIt) {
  Scene s =
      build_scene(small_sheet(MatrixConfig::Model::neo_hookean, FibreConfig::Layout::two_fibre));
  VerletOptions o;
  VelocityVerlet probe(s, nullptr, {}, o);
  o.time_step = 1.5 * probe.stable_time_step();
  o.check_every = 1;
  VelocityVerlet vv(s, nullptr, {}, o);
  try {
    vv.initialize();
    for (int k = 0; k < 10; ++k)
      vv.step();
    FAIL() << "a step above the stable limit was accepted";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stable limit"), std::string::npos) << m;
    EXPECT_NE(m.find("fibre_matrix_binding"), std::string::npos) << m;
    EXPECT_NE(m.find("step"), std::string::npos) << m;
  }
}

// ---------------------------------------------------------------------------------------------
// k2 = 524.6 at fibre stretch 1.5

TEST(HardCases, FibreStretch15WithK2_5246IsFiniteEverywhereAndReported) {
  Scene s =
      build_scene(small_sheet(MatrixConfig::Model::neo_hookean, FibreConfig::Layout::two_fibre));
  // both +-30 deg families at stretch 1.5: s_y^2 cos^2 30 + sin^2 30 = 1.5^2
  const double sy = std::sqrt((2.25 - 0.25) / 0.75);
  stretch_y(s, sy);
  s.update_state();
  const double lam = max_fibre_stretch(s);
  EXPECT_NEAR(lam, 1.5, 1e-9);
  const double e = s.compute_forces();
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_GT(e, 0.0);
  EXPECT_TRUE(s.particles.f.allFinite());
  EXPECT_TRUE(hessian_finite(s));
  const double k = s.stiffness_bound(s.particles.x);
  EXPECT_TRUE(std::isfinite(k));
  EXPECT_GT(relaxation_step(s), 0.0);
  EXPECT_EQ(s.stiffest_term(s.particles.x), "fibre_springs");
  // k2 E^2 = 524.6 * 1.25^2 = 820 is beyond the cap (300): check() says so, naming the bond's
  // particles
  const std::string c = first_check_failure(s, s.particles.x);
  EXPECT_NE(c.find("fibre_springs"), std::string::npos) << c;
  EXPECT_NE(c.find("particles"), std::string::npos) << c;
  const Diagnosis d = diagnose(s, s.particles.x);
  EXPECT_EQ(d.term, "fibre_springs") << d.str();
  std::printf("fibre stretch %.3f, k2 = %.1f: energy %.3g mJ, max |f| %.3g mN, stiffness bound "
              "%.3g mN/mm; %s\n",
              lam, k2, e, s.particles.f.cwiseAbs().maxCoeff(), k, d.str().c_str());
}

TEST(HardCases, FromFibreStretch15NewtonStopsWithAMessageAndFireRelaxesToTheReference) {
  Scene s =
      build_scene(small_sheet(MatrixConfig::Model::neo_hookean, FibreConfig::Layout::two_fibre));
  stretch_y(s, std::sqrt((2.25 - 0.25) / 0.75));
  s.update_state();
  ASSERT_NEAR(max_fibre_stretch(s), 1.5, 1e-9);
  // no load: equilibrium is the stress-free reference (up to the pinned rigid modes)
  Constraints c;
  c.resize(s.particles.size());
  pin_rigid_modes(s, c);
  for (auto& t : s.terms)
    if (t->name() == "edge_forces")
      for (std::size_t g = 0; g < 4; ++g)
        dynamic_cast<EdgeForces*>(t.get())->set_total_force(g, Eigen::Vector3d::Zero());
  EquilibriumOptions o;
  o.tolerance = 1e-8;
  o.max_iterations = 200;
  NewtonSolver newton(o);
  const SolveReport r = newton.solve(s, c);
  std::printf("newton from fibre stretch 1.5: converged %d, %d iterations, residual %.2e; %s\n",
              r.converged, r.iterations, r.residual, r.failure.c_str());
  // Newton refuses a start outside the exact-exponential range: a clear message, no NaN, no move
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.failure.find("fibre_springs"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("particles"), std::string::npos) << r.failure;
  EXPECT_TRUE(s.particles.x.allFinite());
  // FIRE (force only, step from the stiffness bound) relaxes it back to the stress-free state
  o.max_iterations = 50000;
  FireSolver fire(o);
  const SolveReport rf = fire.solve(s, c);
  std::printf("fire from fibre stretch 1.5: converged %d, %d iterations, residual %.2e, max fibre "
              "stretch after %.9f; %s\n",
              rf.converged, rf.iterations, rf.residual, max_fibre_stretch(s), rf.failure.c_str());
  ASSERT_TRUE(rf.converged) << rf.failure;
  EXPECT_TRUE(s.particles.x.allFinite());
  EXPECT_LT(max_fibre_stretch(s), 1.0 + 1e-6);
  EXPECT_TRUE(first_check_failure(s, s.particles.x).empty());
}

/// The table-1 tube (alpha = 30 deg from the axis) with the neo_hookean matrix.
SceneConfig hard_tube() {
  return test::table1_tube("hard_tube", MatrixConfig::Model::neo_hookean);
}

TEST(HardCases, TubeStretchedTowardsFibreStretch15StopsAtTheExponentCapNamingTheBond) {
  // prescribed axial stretch of the table-1 tube (alpha = 30 deg from the axis): fibre stretch
  // ~1.29 at lambda_z = 1.4; lambda_z = 1.6 needs k2 E^2 beyond the exponent cap (fibre stretch
  // 1.325 at k2 = 524.6)
  SceneConfig c = hard_tube();
  for (double lz : {1.0, 1.2, 1.4, 1.6}) {
    LoadStep s;
    s.axial_stretch = lz;
    c.load_path.push_back(s);
  }
  RunOptions o;
  o.throw_on_failure = false;
  o.max_cuts = 6;
  Scene scene = build_scene(c);
  const DpdRun run = run_quasi_static(scene, o);
  std::printf("tube to lambda_z = 1.6: %zu converged steps, max fibre stretch %.4f; %s\n",
              run.table.rows.size(), max_fibre_stretch(scene), run.failure.c_str());
  EXPECT_FALSE(run.completed);
  EXPECT_TRUE(scene.particles.x.allFinite());
  EXPECT_EQ(run.table.rows.size(), 3u);
  for (double r : run.table.column("residual"))
    EXPECT_LE(r, c.solver.force_tolerance);
  EXPECT_NE(run.failure.find("fibre_springs"), std::string::npos) << run.failure;
  EXPECT_NE(run.failure.find("particle"), std::string::npos) << run.failure;
  EXPECT_EQ(run.failure.find("inf"), std::string::npos) << run.failure; // no overflow
  // the scene holds the last converged sub-step, on the exact exponential
  EXPECT_TRUE(first_check_failure(scene, scene.particles.x).empty());
}

TEST(HardCases, TooLargePressureStepIsCutAndReachesTheSmallStepEquilibrium) {
  SceneConfig one = hard_tube(), many = hard_tube();
  LoadStep s0, s1;
  s1.pressure_kPa = 10.0;
  one.load_path = {s0, s1};
  for (int k = 0; k <= 5; ++k) {
    LoadStep s;
    s.pressure_kPa = 2.0 * k;
    many.load_path.push_back(s);
  }
  const DpdRun a = run_quasi_static(one), b = run_quasi_static(many);
  ASSERT_TRUE(a.completed) << a.failure;
  ASSERT_TRUE(b.completed) << b.failure;
  std::printf("0 -> 10 kPa in one step: %d cuts, %d iterations; in 5 steps: %d iterations\n",
              a.cuts_per_step.back(), a.iterations_per_step.back(), [&] {
                int n = 0;
                for (int i : b.iterations_per_step)
                  n += i;
                return n;
              }());
  for (const char* q : {"lambda_theta", "lambda_z", "outer_diameter_mm"})
    EXPECT_NEAR(a.table.column(q).back(), b.table.column(q).back(),
                1e-6 * std::abs(b.table.column(q).back()))
        << q;
}

// ---------------------------------------------------------------------------------------------
// WLC springs approaching l_max

TEST(HardCases, WlcSpringsApproachLmaxButConvergedStepsStayBelowTheGuard) {
  SceneConfig c = small_sheet(MatrixConfig::Model::wlc_pow, FibreConfig::Layout::none);
  c.matrix.l_max_ratio = 1.3; // x0 = 0.77: the springs lock at 30 % stretch
  c.load_path.clear();
  for (double f : {0.0, 2.0, 5.0, 10.0, 20.0, 40.0}) {
    LoadStep s;
    s.edge_force_mN = f;
    c.load_path.push_back(s);
  }
  Scene s = build_scene(c);
  const DpdRun run = run_quasi_static(s);
  ASSERT_TRUE(run.completed) << run.failure;
  const auto* w = dynamic_cast<const WlcPowSprings*>(s.find_term("wlc_pow_springs"));
  double x_max = 0.0;
  for (std::size_t k = 0; k < w->n_springs(); ++k) {
    const auto& b = w->spring(k);
    x_max = std::max(x_max, (s.particles.x.col(b[0]) - s.particles.x.col(b[1])).norm() /
                                (1.3 * w->rest_length(k)));
  }
  const auto ly = run.table.column("lambda_y");
  std::printf("wlc l_max/l0 = 1.3: lambda_y at 40 mN %.5f, max x = l/l_max %.5f (guard %.2f)\n",
              ly.back(), x_max, WlcPowSprings::guard_x());
  EXPECT_GT(x_max, 0.85);                     // close to l_max...
  EXPECT_LT(x_max, WlcPowSprings::guard_x()); // ...but on the WLC law itself
  EXPECT_LT(ly.back(), 1.3);
  for (std::size_t k = 1; k < ly.size(); ++k)
    EXPECT_GT(ly[k], ly[k - 1]);
  EXPECT_FALSE(first_check_failure(s, s.particles.x).size());
}

TEST(HardCases, WlcLoadBeyondTheGuardStopsNamingTheTermAndTheSpring) {
  SceneConfig c = small_sheet(MatrixConfig::Model::wlc_pow, FibreConfig::Layout::none);
  c.matrix.l_max_ratio = 1.3;
  c.load_path.clear();
  for (double f : {0.0, 20.0, 1e5}) {
    LoadStep s;
    s.edge_force_mN = f;
    c.load_path.push_back(s);
  }
  RunOptions o;
  o.throw_on_failure = false;
  o.max_cuts = 4;
  const DpdRun run = run_quasi_static(c, o);
  std::printf("wlc load beyond the guard: %s\n", run.failure.c_str());
  EXPECT_FALSE(run.completed);
  EXPECT_EQ(run.table.rows.size(), 2u); // only the converged steps
  for (double r : run.table.column("residual"))
    EXPECT_LE(r, c.solver.force_tolerance);
  EXPECT_NE(run.failure.find("load step 2"), std::string::npos) << run.failure;
  EXPECT_NE(run.failure.find("wlc_pow_springs"), std::string::npos) << run.failure;
  EXPECT_NE(run.failure.find("particle"), std::string::npos) << run.failure;
  EXPECT_THROW(
      {
        RunOptions t = o;
        t.throw_on_failure = true;
        run_quasi_static(c, t);
      },
      DivergenceError);
}
