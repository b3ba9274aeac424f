/// @file test_long_tube_a30_diagnosis.cc
/// @brief Diagnosis of the table-1 tube at alpha = 30 deg (docs/dpd-quasi-static.md, "Accuracy
/// of the table-1 tube at alpha = 30 deg"): separates end effects from the faceting of the
/// 20-sided polygon. Label "long" (prints tables; a few minutes).
///
/// 1. Infinite (axially homogeneous) tube of the DPD lattice: the scene's terms evaluated on the
///    homogeneous map x = diag(lt, lt, lz) X of the reference polygon tube; (lt, lz) solved so
///    that the middle-ring particles are in radial equilibrium with the pressure and the section
///    force through a middle cut is zero (open ends, sigma_zz = 0). This is the DPD lattice's
///    own tube without ends: against the Cauchy-Born membrane (flat patch) it is the faceting
///    error alone; against the DPD run of the finite tube it is the end effect alone.
/// 2. The same infinite tube for three reference polygons of the circle R (vertices on R, equal
///    perimeter, circumscribed): the choice of polygon moves lambda_theta, hardly lambda_z.

#include "mesowall/compare/cauchy_born.h"
#include "mesowall/dpd/observables/observables.h"
#include "mesowall/dpd/scene_builder.h"
#include "mesowall/dpd/terms/area_constraint.h"
#include "mesowall/dpd/terms/fibre_matrix_binding.h"
#include "mesowall/dpd/terms/fibre_springs.h"
#include "mesowall/dpd/terms/luminal_pressure.h"
#include "mesowall/dpd/terms/neo_hookean_matrix.h"
#include "mesowall/dpd/terms/wlc_pow_springs.h"
#include "mesowall/dpd/mesh/tube.h"
#include "mesowall/dpd/thickness.h"
#include "mesowall/continuum/membrane.h"

#include "verify_support.h"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {

/// build_scene with the reference vertices moved radially by `factor` (z, topology and the flat
/// lattice unchanged): other polygons of the same circle (1 inscribed, x/sin x equal perimeter,
/// 1/cos x circumscribed, x = pi/n).
dpd::Scene build_scene_scaled(const dpd::SceneConfig& config, double factor) {
  dpd::WallMesh mesh = dpd::make_tube(config.geometry, config.fibres);
  for (Eigen::Index i = 0; i < mesh.X0.cols(); ++i) {
    mesh.X0(0, i) *= factor;
    mesh.X0(1, i) *= factor;
  }
  dpd::halve_end_row_circumferential_cells(mesh);
  return dpd::build_scene(config, std::move(mesh));
}

struct Homogeneous {
  double hoop_residual = 0.0; ///< mean radial force per middle column (mN), internal + pressure
  double section_force = 0.0; ///< internal axial force through the middle cut (mN)
  double pressure_section = 0.0; ///< axial pressure force on the particles above the cut (mN)
};

/// Scene state at the homogeneous map (lt, lz) about z = middle ring, pressure P.
Homogeneous evaluate(dpd::Scene& scene, const dpd::TubeRegions& reg, double lt, double lz,
                     double P) {
  auto* lp = dynamic_cast<dpd::LuminalPressure*>(scene.find_term("luminal_pressure"));
  if (!lp)
    throw std::runtime_error("no luminal_pressure term");
  lp->set_pressure(P);
  const auto& X0 = scene.mesh.X0;
  const double zc = 0.5 * (reg.z_min0 + reg.z_max0);
  for (Eigen::Index i = 0; i < X0.cols(); ++i) {
    scene.particles.x(0, i) = lt * X0(0, i);
    scene.particles.x(1, i) = lt * X0(1, i);
    scene.particles.x(2, i) = zc + lz * (X0(2, i) - zc);
  }
  scene.update_state();
  scene.compute_forces();
  Homogeneous h;
  // radial force of all particles (matrix + fibre) whose reference z is a middle ring's
  const int mid = (reg.first_middle + reg.last_middle) / 2;
  const double zm = reg.ring_z0[static_cast<std::size_t>(mid)];
  int n_col = 0;
  for (Eigen::Index i = 0; i < X0.cols(); ++i)
    if (std::abs(X0(2, i) - zm) < 1e-9) {
      const double r = std::hypot(scene.particles.x(0, i), scene.particles.x(1, i));
      h.hoop_residual += (scene.particles.f(0, i) * scene.particles.x(0, i) +
                          scene.particles.f(1, i) * scene.particles.x(1, i)) /
                         r;
      if (scene.mesh.kind[static_cast<std::size_t>(i)] == dpd::ParticleKind::matrix)
        ++n_col;
    }
  h.hoop_residual /= n_col;
  const double zcut = dpd::middle_section_z(reg);
  h.section_force = dpd::section_axial_force(scene, zcut);
  dpd::Positions fe;
  scene.external_forces(scene.particles.x, fe);
  for (Eigen::Index i = 0; i < X0.cols(); ++i)
    if (X0(2, i) > zcut)
      h.pressure_section += fe(2, i);
  return h;
}

/// (lt, lz) of the infinite tube at P, from a guess, by Newton with finite differences.
std::pair<double, double> solve_homogeneous(dpd::Scene& scene, const dpd::TubeRegions& reg,
                                            double P, double lt, double lz) {
  for (int it = 0; it < 40; ++it) {
    const auto g = [&](double a, double b) {
      const Homogeneous h = evaluate(scene, reg, a, b, P);
      return Eigen::Vector2d(h.hoop_residual, h.section_force);
    };
    const Eigen::Vector2d r = g(lt, lz);
    const double e = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (g(lt + e, lz) - g(lt - e, lz)) / (2 * e);
    J.col(1) = (g(lt, lz + e) - g(lt, lz - e)) / (2 * e);
    const Eigen::Vector2d d = J.fullPivLu().solve(-r);
    lt += d[0];
    lz += d[1];
    if (d.cwiseAbs().maxCoeff() < 1e-12)
      break;
  }
  return {lt, lz};
}

/// Prints the table; returns the infinite tube's lambda_z error against CB at the last load.
double diagnose(const std::string& name, int refinement) {
  Case c = load_case(name);
  c.geometry.refinement = refinement;
  dpd::SceneConfig cfg = c.to_scene_config();
  dpd::Scene scene = dpd::build_scene(cfg);
  const dpd::TubeRegions reg = dpd::tube_regions(scene.mesh);
  CauchyBornMembrane cb(cfg);
  continuum::GohMembraneLaw goh(continuum::GohMaterial(c.goh_parameters()), c.geometry.thickness,
                                continuum::GohMembraneLaw::Frame::tube);
  const double R = c.geometry.radius, H = c.geometry.thickness;
  const ModelResult dpd = run_ok(c, Model::dpd);
  const auto P = column(dpd.table, "P_kPa"), lt_d = column(dpd.table, "lambda_theta"),
             lz_d = column(dpd.table, "lambda_z"), fz = column(dpd.table, "axial_force_mN");
  std::printf("\n%s refinement %d (%ld particles, reference radius of the middle rings %.6f)\n",
              name.c_str(), refinement, dpd.n_particles, reg.reference_radius);
  std::printf("  P     | CB membrane lt lz | infinite DPD tube lt lz (err vs CB %%) | finite DPD "
              "lt lz (err vs inf %%) | axial force mN\n");
  continuum::TubeState guess{};
  bool have = false;
  double last = 0.0;
  for (std::size_t k = 1; k < P.size(); ++k) {
    const continuum::TubeState s =
        continuum::solve_tube_open(cb, R, H, P[k], have ? &guess : nullptr);
    guess = s;
    have = true;
    const auto [lt, lz] = solve_homogeneous(scene, reg, P[k], s.lambda_theta, s.lambda_z);
    std::printf("  %5.1f | %.5f %.5f | %.5f %.5f (%+.3f %+.3f) | %.5f %.5f (%+.3f %+.3f) | %.3f\n",
                P[k], s.lambda_theta, s.lambda_z, lt, lz, 100 * (lt / s.lambda_theta - 1),
                100 * (lz / s.lambda_z - 1), lt_d[k], lz_d[k], 100 * (lt_d[k] / lt - 1),
                100 * (lz_d[k] / lz - 1), fz[k]);
    last = lz / s.lambda_z - 1;
  }
  (void)goh;
  return last;
}

} // namespace

/// Infinite tube at 20 kPa for three reference polygons of the circle R.
void polygons(const std::string& name, int refinement) {
  Case c = load_case(name);
  c.geometry.refinement = refinement;
  dpd::SceneConfig cfg = c.to_scene_config();
  CauchyBornMembrane cb(cfg);
  const double R = c.geometry.radius, H = c.geometry.thickness;
  const int n = dpd::mesh::tube_lattice(cfg.geometry).n_theta;
  const double x = std::acos(-1.0) / n;
  continuum::TubeState s{};
  for (double P = 2; P <= 20.0 + 1e-9; P += 2)
    s = continuum::solve_tube_open(cb, R, H, P, P > 2 ? &s : nullptr);
  for (double f : {1.0, x / std::sin(x), 1.0 / std::cos(x)}) {
    dpd::Scene scene = build_scene_scaled(cfg, f);
    const dpd::TubeRegions reg = dpd::tube_regions(scene.mesh);
    const auto [lt, lz] = solve_homogeneous(scene, reg, 20.0, s.lambda_theta, s.lambda_z);
    std::printf("%s ref %d vertex radius x %.6f: infinite tube lt %.5f lz %.5f, CB %.5f %.5f: "
                "err %+.3f %+.3f %%\n",
                name.c_str(), refinement, f, lt, lz, s.lambda_theta, s.lambda_z,
                100 * (lt / s.lambda_theta - 1), 100 * (lz / s.lambda_z - 1));
  }
}

TEST(TubeA30Diagnosis, Polygons) {
  for (int r : {0, 1}) {
    polygons("tube_a30_neo_hookean", r);
    polygons("tube_a30_wlc_pow", r);
  }
}


// The faceting error of the ends-free tube is second order in pi/n: halving l0 divides it by 4.
TEST(TubeA30Diagnosis, InfiniteTubeNeoHookean) {
  const double e0 = diagnose("tube_a30_neo_hookean", 0), e1 = diagnose("tube_a30_neo_hookean", 1);
  EXPECT_GT(e0 / e1, 3.5);
  EXPECT_LT(e0 / e1, 4.5);
}

TEST(TubeA30Diagnosis, InfiniteTubeWlcPow) {
  const double e0 = diagnose("tube_a30_wlc_pow", 0), e1 = diagnose("tube_a30_wlc_pow", 1);
  EXPECT_GT(e0 / e1, 3.5);
  EXPECT_LT(e0 / e1, 4.5);
}
