/// Hoop balance of a pressurized two-fibre tube (table 1) at equilibrium, measured from the
/// particle forces: the tension that one half of the wall transmits to the other across an axial
/// cut of the middle third, per current length, must equal P r_in (conventions §3 "Loads") within 1
/// %.
///
/// Method (independent of the solver's observables): every internal term is a sum of elements
/// (neo-Hookean: per triangle, its cotangent springs and its area term; WLC-POW: per spring; area
/// constraint: per triangle; fibres: per bond; binding: per fibre particle). For a cut at angle
/// phi, side A holds the particles with reference angle in (phi, phi + pi); the elements that have
/// particles on both sides, lie near phi (not near phi + pi) and whose reference centroid lies in
/// the axial window (four ring spacings about the middle ring, offset by a quarter spacing so no
/// centroid sits on a window edge) are rebuilt as separate terms; the force they exert on the
/// A particles is the force B transmits to A. Its hoop component per current window length is
/// sigma_thetatheta h. r_in = r_mid - h/2 from the mean radius and thickness of the window's
/// matrix particles. Averaged over 20 cut angles between the particle columns; each cut is checked
/// too. A check with all elements reproduces the scene's internal forces (decomposition exact).
#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

using namespace mesowall::dpd;

namespace {

SceneConfig table1_tube(MatrixConfig::Model model, double p_max, int n_steps, int refinement) {
  SceneConfig c;
  for (const auto& pm : mesh::paper_meshes())
    if (pm.name == "table1_alpha30") {
      c.geometry = pm.geometry;
      c.fibres = pm.fibres;
    }
  c.name = "hoop_table1_alpha30";
  c.geometry.refinement = refinement;
  c.fibres.diagonal = {996.6, 524.6};
  c.matrix.model = model;
  c.matrix.mu0 = 7.64;
  c.solver.method = SolverConfig::Method::newton;
  c.solver.force_tolerance = 1e-9;
  for (int k = 0; k <= n_steps; ++k) {
    LoadStep s;
    s.pressure_kPa = p_max * k / n_steps;
    c.load_path.push_back(s);
  }
  return c;
}

/// An element selector: (particle indices of the element) -> keep it.
using Keep = std::function<bool(const std::vector<int>&)>;

/// The internal terms of the scene rebuilt on the elements `keep` accepts.
std::vector<std::unique_ptr<ForceTerm>> element_terms(const Scene& scene, const Keep& keep) {
  const SceneConfig& c = scene.config;
  const TermSelection sel = select_terms(c);
  const Topology& topo = scene.mesh.topology;
  std::vector<std::unique_ptr<ForceTerm>> terms;
  // triangles (neo-Hookean, area constraint)
  WallMesh tri_mesh = scene.mesh;
  tri_mesh.topology.triangles.clear();
  std::vector<double> th0;
  for (std::size_t t = 0; t < topo.triangles.size(); ++t) {
    const auto& v = topo.triangles[t];
    if (keep({v[0], v[1], v[2]})) {
      tri_mesh.topology.triangles.push_back(v);
      th0.push_back(scene.mesh.triangle_h0[static_cast<Eigen::Index>(t)]);
    }
  }
  tri_mesh.triangle_h0 = Eigen::Map<Eigen::VectorXd>(th0.data(), Eigen::Index(th0.size()));
  if (sel.neo_hookean && !th0.empty())
    terms.push_back(std::make_unique<NeoHookeanMatrix>(tri_mesh, c.matrix.mu0));
  if (sel.area_constraint && !th0.empty())
    terms.push_back(std::make_unique<AreaConstraint>(tri_mesh, sel.k_a));
  // matrix springs
  if (sel.wlc_pow) {
    WallMesh m = scene.mesh;
    m.topology.matrix_edges.clear();
    for (const auto& e : topo.matrix_edges)
      if (keep({e[0], e[1]}))
        m.topology.matrix_edges.push_back(e);
    if (!m.topology.matrix_edges.empty())
      terms.push_back(std::make_unique<WlcPowSprings>(m, c.matrix.mu0, c.matrix.l_max_ratio,
                                                      c.matrix.pow_exponent));
  }
  // fibre bonds
  if (sel.fibre_springs) {
    WallMesh m = scene.mesh;
    for (auto& fam : m.topology.fibre_families) {
      FibreFamily kept = fam;
      kept.bonds.clear();
      kept.d_f0.clear();
      for (std::size_t b = 0; b < fam.bonds.size(); ++b)
        if (keep({fam.bonds[b][0], fam.bonds[b][1]})) {
          kept.bonds.push_back(fam.bonds[b]);
          kept.d_f0.push_back(fam.d_f0[b]);
        }
      fam = kept;
    }
    terms.push_back(std::make_unique<FibreSprings>(m, fibre_laws(scene.mesh, c.fibres)));
  }
  // bindings
  if (sel.binding) {
    WallMesh m = scene.mesh;
    m.topology.bindings.clear();
    for (const auto& b : topo.bindings) {
      const auto& v = topo.triangles[static_cast<std::size_t>(b.triangle)];
      if (keep({b.particle, v[0], v[1], v[2]}))
        m.topology.bindings.push_back(b);
    }
    terms.push_back(std::make_unique<FibreMatrixBinding>(m, sel.k_mf));
  }
  for (auto& t : terms)
    t->update_coefficients(scene.particles);
  return terms;
}

Positions element_forces(const Scene& scene, const Keep& keep) {
  Positions f = Positions::Zero(3, scene.particles.size());
  for (const auto& t : element_terms(scene, keep))
    t->add_forces(scene.particles.x, f);
  return f;
}

struct Hoop {
  double tension_per_length = 0.0; ///< mean over the cuts (mN/mm)
  double min_cut = 1e300, max_cut = -1e300;
  double r_in = 0.0, r_mid = 0.0, h = 0.0;
};

Hoop measure_hoop(const Scene& scene) {
  const Positions& X0 = scene.mesh.X0;
  const Positions& x = scene.particles.x;
  const Eigen::Index n = X0.cols();
  const double pi = std::acos(-1.0);
  // rings of matrix particles by reference z
  std::vector<double> zs;
  for (Eigen::Index i = 0; i < n; ++i)
    if (scene.mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix)
      zs.push_back(X0(2, i));
  std::sort(zs.begin(), zs.end());
  std::vector<double> rings;
  for (double z : zs)
    if (rings.empty() || z - rings.back() > 1e-9)
      rings.push_back(z);
  const int n_rings = static_cast<int>(rings.size());
  const int mid = n_rings / 2;
  const int half = std::max(1, n_rings / 6); // window of 2 half ring spacings: the middle third
  EXPECT_GE(mid - half, 0);
  EXPECT_LT(mid + half, n_rings);
  const double dz = rings[1] - rings[0];
  const double z_lo = rings[mid - half] + 0.25 * dz, z_hi = rings[mid + half] + 0.25 * dz;
  // current window length: mean z of ring (mid + half) minus ring (mid - half)
  auto ring_mean_z = [&](double z0) {
    double s = 0.0;
    int c = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (scene.mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix &&
          std::abs(X0(2, i) - z0) < 1e-9) {
        s += x(2, i);
        ++c;
      }
    return s / c;
  };
  const double length = ring_mean_z(rings[mid + half]) - ring_mean_z(rings[mid - half]);
  // r_mid, h of the window's matrix particles
  Hoop out;
  int count = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (scene.mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix &&
        X0(2, i) >= rings[mid - half] - 1e-9 && X0(2, i) <= rings[mid + half] + 1e-9) {
      out.r_mid += std::hypot(x(0, i), x(1, i));
      out.h += scene.particles.thickness[i];
      ++count;
    }
  out.r_mid /= count;
  out.h /= count;
  out.r_in = out.r_mid - 0.5 * out.h;

  // ring particle count -> cut angles between the particle columns
  int per_ring = 0;
  for (double z : zs)
    per_ring += std::abs(z - rings[mid]) < 1e-9;
  std::vector<double> theta0(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    theta0[static_cast<std::size_t>(i)] = std::atan2(X0(1, i), X0(0, i));
  auto wrap = [pi](double a) { return std::remainder(a, 2.0 * pi); }; // (-pi, pi]

  // the decomposition into elements is exact: all elements give the scene's internal forces
  {
    const Positions fe = element_forces(scene, [](const std::vector<int>&) { return true; });
    Positions fi = Positions::Zero(3, n);
    for (const auto& t : scene.terms)
      if (t->is_internal())
        t->add_forces(x, fi);
    EXPECT_LT((fe - fi).cwiseAbs().maxCoeff(), 1e-10 * fi.cwiseAbs().maxCoeff());
  }

  const int n_cuts = per_ring;
  double sum = 0.0;
  for (int k = 0; k < n_cuts; ++k) {
    const double phi = 2.0 * pi * (k + 0.25) / per_ring;
    auto side_a = [&](int i) {
      const double a = wrap(theta0[static_cast<std::size_t>(i)] - phi);
      return a > 0.0 && a < pi;
    };
    const Keep keep = [&](const std::vector<int>& v) {
      bool a = false, b = false;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i : v) {
        (side_a(i) ? a : b) = true;
        c += X0.col(i);
      }
      c /= static_cast<double>(v.size());
      if (!(a && b) || c.z() < z_lo || c.z() >= z_hi)
        return false;
      return std::abs(wrap(std::atan2(c.y(), c.x()) - phi)) < 0.5 * pi; // at phi, not phi + pi
    };
    const Positions f = element_forces(scene, keep);
    // force of B on A; its hoop component at phi pulls A back towards the cut (tension > 0)
    const Eigen::Vector3d e_theta(-std::sin(phi), std::cos(phi), 0.0);
    double t = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (side_a(static_cast<int>(i)))
        t -= f.col(i).dot(e_theta);
    t /= length;
    sum += t;
    out.min_cut = std::min(out.min_cut, t);
    out.max_cut = std::max(out.max_cut, t);
  }
  out.tension_per_length = sum / n_cuts;
  return out;
}

double hoop_error(MatrixConfig::Model model, double p_max, int n_steps, int refinement) {
  SceneConfig c = table1_tube(model, p_max, n_steps, refinement);
  Scene scene = build_scene(c);
  const DpdRun run = run_quasi_static(scene);
  EXPECT_TRUE(run.completed) << run.failure;
  EXPECT_LE(run.table.column("residual").back(), c.solver.force_tolerance);
  const Hoop h = measure_hoop(scene);
  const double ref = p_max * h.r_in;
  const double err = (h.tension_per_length - ref) / ref;
  std::printf("hoop balance (%s, refinement %d, %ld particles, P = %.1f kPa): sigma_tt h = %.5f "
              "mN/mm (cuts %.5f..%.5f), "
              "P r_in = %.5f mN/mm (r_mid %.4f mm, h %.4f mm), rel. error %.2e; %.2f s\n",
              model == MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean", refinement,
              run.n_particles, p_max, h.tension_per_length, h.min_cut, h.max_cut, ref, h.r_mid, h.h,
              err, run.wall_seconds);
  // every cut gives the same tension (cuts of the whole-diamond lattice are equivalent)
  EXPECT_LT(std::abs(h.max_cut - h.min_cut), 1e-6 * ref);
  return err;
}

} // namespace

// The table-1 mesh has 20 particles per ring: the faceted wall (chords instead of the circle)
// carries the pressure at a slightly smaller effective radius than the mean particle radius in
// r_in, a second-order error ~ (pi/N)^2. Measured: -1.15 % at N = 20 (refinement 0), -0.29 % at
// N = 40 (refinement 1): the refined mesh meets 1 %, and the Richardson extrapolation of the two
// (the continuum limit of the faceting) meets it to 0.1 %.
TEST(HoopBalance, NeoHookeanTable1TubeAt10kPaWithin1PercentAndSecondOrderInTheFaceting) {
  const double e0 = hoop_error(MatrixConfig::Model::neo_hookean, 10.0, 5, 0);
  const double e1 = hoop_error(MatrixConfig::Model::neo_hookean, 10.0, 5, 1);
  EXPECT_LT(std::abs(e0), 0.015);
  EXPECT_LT(std::abs(e1), 0.01);
  EXPECT_GT(e0 / e1, 3.0); // second order: ratio 4
  EXPECT_LT(e0 / e1, 5.0);
  const double extrapolated = (4.0 * e1 - e0) / 3.0;
  std::printf("faceting error ratio %.3f, extrapolated hoop error %.2e\n", e0 / e1, extrapolated);
  EXPECT_LT(std::abs(extrapolated), 1e-3);
}

TEST(HoopBalance, WlcPowTable1TubeAt10kPaWithinTheFacetingError) {
  const double e0 = hoop_error(MatrixConfig::Model::wlc_pow, 10.0, 5, 0);
  EXPECT_LT(std::abs(e0), 0.015);
}
