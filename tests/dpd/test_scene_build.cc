// build_scene: exactly the terms a config enables; a table-1 tube sweep through run_quasi_static.
#include <mesowall/dpd/observables/observables.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/luminal_pressure.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

using namespace mesowall::dpd;

namespace {

/// The table-1 tube (neo_hookean matrix) loaded 0 ... 20 kPa in 1 kPa steps.
SceneConfig table1_tube() {
  SceneConfig c = test::table1_tube("table1_tube", MatrixConfig::Model::neo_hookean);
  for (int k = 0; k <= 20; ++k) {
    LoadStep s;
    s.pressure_kPa = k;
    c.load_path.push_back(s);
  }
  return c;
}

std::vector<std::string> names(const Scene& s) {
  std::vector<std::string> n;
  for (const auto& t : s.terms)
    n.push_back(t->name());
  return n;
}

} // namespace

TEST(SceneBuild, TubeWithFibresHasMatrixFibresBindingAndPressureOnly) {
  const Scene s = build_scene(table1_tube());
  EXPECT_EQ(names(s), (std::vector<std::string>{"neo_hookean_matrix", "fibre_springs",
                                                 "fibre_matrix_binding", "luminal_pressure"}));
  EXPECT_EQ(s.particles.size(), 520);
  EXPECT_FALSE(s.conservative);
  // update_state filled the thickness with the reference value (reference state).
  EXPECT_NEAR(s.particles.thickness.minCoeff(), 0.43, 1e-12);
  EXPECT_NEAR(s.particles.thickness.maxCoeff(), 0.43, 1e-12);
}

TEST(SceneBuild, DisabledEffectsAreAbsent) {
  SceneConfig c = table1_tube();
  c.fibres.layout = FibreConfig::Layout::none;
  c.matrix.model = MatrixConfig::Model::wlc_pow;
  c.matrix.k_a = 0.0;
  for (auto& s : c.load_path)
    s.pressure_kPa = 0.0;
  EXPECT_EQ(names(build_scene(c)), (std::vector<std::string>{"wlc_pow_springs"}));
  c.matrix.k_a = -1.0; // default mu0
  const TermSelection sel = select_terms(c);
  EXPECT_TRUE(sel.area_constraint);
  EXPECT_DOUBLE_EQ(sel.k_a, c.matrix.mu0);
  c.load_path[3].axial_force_mN = 2.0;
  EXPECT_EQ(names(build_scene(c)),
            (std::vector<std::string>{"wlc_pow_springs", "area_constraint", "edge_forces"}));
  c.fibres.layout = FibreConfig::Layout::two_fibre;
  EXPECT_DOUBLE_EQ(select_terms(c).k_mf, 1e4 * 7.64 * 0.43);
}

TEST(SceneBuild, SheetEdgeLoadsGiveEdgeForces) {
  SceneConfig c;
  c.geometry.kind = GeometryConfig::Kind::sheet;
  c.geometry.width = 4.0;
  c.geometry.length = 4.0;
  c.geometry.thickness = 0.5;
  c.geometry.l0 = 0.4;
  c.fibres.layout = FibreConfig::Layout::none;
  LoadStep s;
  s.edge_force_mN = 1.0;
  s.pressure_kPa = 5.0; // ignored on a sheet: no pressure term
  c.load_path = {s};
  EXPECT_EQ(names(build_scene(c)),
            (std::vector<std::string>{"neo_hookean_matrix", "edge_forces"}));
}

TEST(SceneBuild, ComputeForcesIsSumOfTermsAndEnergyMatches) {
  Scene s = build_scene(table1_tube());
  Eigen::Matrix3Xd d = Eigen::Matrix3Xd::Random(3, s.particles.size()) * 0.01;
  s.particles.x += d;
  s.update_state();
  const double e = s.compute_forces();
  Positions sum = Positions::Zero(3, s.particles.size());
  double es = 0.0;
  for (const auto& t : s.terms) {
    t->add_forces(s.particles.x, sum);
    es += t->energy(s.particles.x);
  }
  EXPECT_LE((sum - s.particles.f).cwiseAbs().maxCoeff(), 1e-12 * sum.cwiseAbs().maxCoeff());
  EXPECT_NEAR(e, es, 1e-12 * std::abs(es));
  EXPECT_NEAR(s.energy(s.particles.x), es, 1e-12 * std::abs(es));
}

// Scene::update_state computes the triangle areas once (thickness pass) and hands h_t to the area
// constraint and the luminal pressure (ForceTerm::update_coefficients_with): the frozen
// coefficients are h_t0 A_t0 / A_t (closed form from the positions) and bitwise those of each
// term's own area pass (update_coefficients), so the forces are bitwise the same.
TEST(SceneBuild, FusedRefreshGivesTheTermsOwnTriangleThicknessBitwise) {
  SceneConfig c = table1_tube();
  c.matrix.model = MatrixConfig::Model::wlc_pow;
  Scene s = build_scene(c);
  Scene own = build_scene(c);
  Eigen::Matrix3Xd d = Eigen::Matrix3Xd::Random(3, s.particles.size()) * 0.05;
  s.particles.x.topRows(2) *= 1.3;
  s.particles.x += d;
  own.particles.x = s.particles.x;
  s.update_state();
  own.update_state(); // fills own.particles.thickness; the terms are refreshed again below
  for (auto& t : own.terms)
    t->update_coefficients(own.particles);
  const auto* area = dynamic_cast<const AreaConstraint*>(s.find_term("area_constraint"));
  const auto* area_own = dynamic_cast<const AreaConstraint*>(own.find_term("area_constraint"));
  const auto* pres = dynamic_cast<const LuminalPressure*>(s.find_term("luminal_pressure"));
  const auto* pres_own = dynamic_cast<const LuminalPressure*>(own.find_term("luminal_pressure"));
  ASSERT_TRUE(area && area_own && pres && pres_own);
  const auto& tris = s.mesh.topology.triangles;
  const Positions& x = s.particles.x;
  const Positions& X = s.mesh.X0;
  double worst = 0.0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    const double a0 = 0.5 * (X.col(v[1]) - X.col(v[0])).cross(X.col(v[2]) - X.col(v[0])).norm();
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    const double h = s.mesh.triangle_h0[static_cast<Eigen::Index>(t)] * a0 / a;
    worst = std::max(worst, std::abs(area->thickness(t) - h) / h);
    EXPECT_EQ(area->thickness(t), area_own->thickness(t)) << "triangle " << t;
    EXPECT_EQ(pres->ratio(t), pres_own->ratio(t)) << "triangle " << t;
  }
  EXPECT_LE(worst, 1e-14);
  s.particles.f.setZero();
  own.particles.f.setZero();
  for (auto* sc : {&s, &own})
    for (const auto& t : sc->terms)
      t->add_forces(sc->particles.x, sc->particles.f);
  EXPECT_EQ((s.particles.f - own.particles.f).cwiseAbs().maxCoeff(), 0.0);
  // a triangle thickness vector of another mesh is refused with the term's name
  auto* area_mut = dynamic_cast<AreaConstraint*>(s.find_term("area_constraint"));
  try {
    area_mut->update_coefficients_with(s.particles, Eigen::VectorXd::Ones(3));
    FAIL() << "expected a size error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("AreaConstraint"), std::string::npos) << e.what();
  }
}

TEST(SceneRun, Table1TubeSweepConvergesAtEveryStep) {
  const SceneConfig c = table1_tube();
  const DpdRun run = run_quasi_static(c);
  ASSERT_TRUE(run.completed) << run.failure;
  ASSERT_EQ(run.table.rows.size(), 21u);
  const auto res = run.table.column("residual");
  for (double r : res)
    EXPECT_LE(r, c.solver.force_tolerance);
  const auto lt = run.table.column("lambda_theta");
  EXPECT_NEAR(lt.front(), 1.0, 1e-9);
  for (std::size_t k = 1; k < lt.size(); ++k)
    EXPECT_GT(lt[k], lt[k - 1]); // inflation grows with pressure
  int total = 0;
  for (int it : run.iterations_per_step)
    total += it;
  std::printf("table-1 tube sweep (%ld particles, %s): %.3f s, %d iterations; at 20 kPa "
              "lambda_theta %.5f lambda_z %.5f OD %.4f mm\n",
              run.n_particles, run.method.c_str(), run.wall_seconds, total, lt.back(),
              run.table.column("lambda_z").back(), run.table.column("outer_diameter_mm").back());
}
