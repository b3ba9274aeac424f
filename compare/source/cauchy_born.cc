/// @file cauchy_born.cc
/// @brief Cauchy-Born membrane of the DPD lattice: affine patch + windowed
/// virial (conventions §4.3).

#include "mesowall/compare/cauchy_born.h"
#include "mesowall/dpd/mesh/sheet.h"
#include "mesowall/dpd/terms/area_constraint.h"
#include "mesowall/dpd/terms/fibre_matrix_binding.h"
#include "mesowall/dpd/scene_builder.h"
#include "mesowall/dpd/terms/neo_hookean_matrix.h"
#include "mesowall/dpd/terms/wlc_pow_springs.h"
#include "mesowall/dpd/thickness.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

namespace {

/// Trapezoid of integral L (flat top L − R, ramps of width R), centred at 0: a
/// box of width L convolved with a box of width R, divided by R.
double trapezoid(double s, double L, double R) {
  const double a = std::abs(s);
  const double inner = 0.5 * (L - R), outer = 0.5 * (L + R);
  if (a <= inner)
    return 1.0;
  if (a >= outer)
    return 0.0;
  return (outer - a) / R;
}

/// Periods (p_x, p_y) of a rectangular lattice (with a basis of two points) that contains every
/// element slot of a triangular or diamond lattice as one of its translates.
struct Periods {
  double px = 0.0, py = 0.0;
};

} // namespace

/// The internal terms of a wall (the same constructors and defaults as dpd::build_scene:
/// conventions §3, k_a < 0 means k_a = mu0, k_mf < 0 means 1e4 mu0 H).
struct Lattice {
  dpd::WallMesh mesh;
  dpd::Particles particles;
  std::vector<std::unique_ptr<dpd::ForceTerm>> terms;
  std::unique_ptr<dpd::ThicknessField> thickness;
  Eigen::VectorXd triangle_thickness;

  void update_state() {
    thickness->compute(particles.x, particles.thickness, triangle_thickness);
    for (auto& t : terms)
      t->update_coefficients(particles);
  }
};

Lattice build_lattice(const dpd::SceneConfig& cfg) {
  Lattice L;
  L.mesh = dpd::make_sheet(cfg.geometry, cfg.fibres);
  const auto n = L.mesh.X0.cols();
  L.particles.resize(n);
  L.particles.x = L.mesh.X0;
  L.particles.thickness = L.mesh.h0;
  L.particles.kind = L.mesh.kind;
  L.particles.layer = L.mesh.layer;
  L.thickness = std::make_unique<dpd::ThicknessField>(L.mesh);
  const auto& m = cfg.matrix;
  if (m.model == dpd::MatrixConfig::Model::neo_hookean) {
    L.terms.push_back(std::make_unique<dpd::NeoHookeanMatrix>(L.mesh, m.mu0));
  } else {
    L.terms.push_back(
        std::make_unique<dpd::WlcPowSprings>(L.mesh, m.mu0, m.l_max_ratio, m.pow_exponent));
    const double k_a = m.k_a < 0.0 ? m.mu0 : m.k_a;
    if (k_a != 0.0)
      L.terms.push_back(std::make_unique<dpd::AreaConstraint>(L.mesh, k_a));
  }
  if (cfg.fibres.layout != dpd::FibreConfig::Layout::none &&
      !L.mesh.topology.fibre_families.empty()) {
    L.terms.push_back(dpd::make_fibre_springs(L.mesh, cfg.fibres));
    const double k_mf =
        cfg.fibres.k_mf < 0.0 ? 1e4 * m.mu0 * cfg.geometry.thickness : cfg.fibres.k_mf;
    L.terms.push_back(std::make_unique<dpd::FibreMatrixBinding>(L.mesh, k_mf));
  }
  L.update_state();
  return L;
}

struct CauchyBornMembrane::Impl {
  Lattice scene;
  dpd::Positions X0;
  Eigen::VectorXd w_matrix, w_fibre;
  std::vector<int> term_class; ///< per term: 0 matrix weights, 1 fibre weights, -1 skipped
  double area = 0.0;           ///< reference window area Lx Ly
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};

CauchyBornMembrane::CauchyBornMembrane(const Case& c, const CauchyBornOptions& options)
    : CauchyBornMembrane(c.to_scene_config(), options) {}

CauchyBornMembrane::~CauchyBornMembrane() = default;

CauchyBornMembrane::CauchyBornMembrane(const dpd::SceneConfig& config,
                                       const CauchyBornOptions& options)
    : impl_(std::make_unique<Impl>())
    , h0_(config.geometry.thickness) {
  const double pi = std::acos(-1.0);
  const double l0m = config.geometry.l0;
  const double l0f = config.fibres.l0 > 0.0 ? config.fibres.l0 : l0m;
  const bool fibres = config.fibres.layout != dpd::FibreConfig::Layout::none;
  const double alpha = config.fibres.alpha_deg * pi / 180.0;
  if (!(l0m > 0.0) || !(h0_ > 0.0))
    throw std::invalid_argument("CauchyBornMembrane: l0 and thickness must be positive");

  // Periods of the two lattices as the generator resolves them for the patch (docs/meshes.md):
  // matrix rows of spacing a at row spacing s = a √3/2, staggered (periods a, 2 s); diamond
  // vertices in rows at spacing side cos α, staggered by half the horizontal diagonal (periods
  // 2 side sin α, 2 side cos α). They are taken from the generator's resolution, not measured on
  // the patch: its rows end in edge points (half steps) that are not lattice points.
  auto periods_of = [&](const dpd::GeometryConfig& g, Periods& pm, Periods& pf, double& sidef) {
    const auto sl = dpd::mesh::sheet_lattice(g);
    pm = {sl.a, 2.0 * sl.s};
    pf = pm;
    sidef = 0.0;
    if (fibres) {
      sidef = dpd::mesh::sheet_fibres(g, config.fibres).side;
      pf = {2.0 * sidef * std::sin(alpha), 2.0 * sidef * std::cos(alpha)};
    }
  };
  const int k = std::max(1, options.window_periods);
  const double reach = std::max(l0m, l0f);
  // Nominal sizes from the requested lengths; the generated patch is checked below.
  const double pxn = std::max(l0m, fibres ? 2.0 * l0f * std::sin(alpha) : 0.0);
  const double pyn = std::max(std::sqrt(3.0) * l0m, fibres ? 2.0 * l0f * std::cos(alpha) : 0.0);
  // Window support (L + R) plus a margin: every element touching the support (extent at most one
  // axial fibre diagonal, 2 side cos α < 2 side) must lie in the regular part of the patch,
  // which ends about one edge length before the patch boundary (edge points, trimmed diamonds).
  const double margin = 3.5 * reach;

  dpd::SceneConfig patch = config;
  patch.name = config.name + "_cauchy_born_patch";
  patch.geometry.kind = dpd::GeometryConfig::Kind::sheet;
  patch.geometry.refinement = 0;
  patch.geometry.width = (k + 1) * pxn + 2.0 * margin;
  patch.geometry.length = (k + 1) * pyn + 2.0 * margin;
  patch.load_path.clear();
  patch.solver.verbose = false;
  Periods pm, pf;
  double sidef = 0.0;
  auto& I = *impl_;
  double Lx = 0.0, Ly = 0.0;
  // The generated lattice's periods differ from the nominal ones (whole diamonds, even rows), so
  // a patch that comes out short is enlarged by its shortfall and built again.
  for (int attempt = 0;; ++attempt) {
    periods_of(patch.geometry, pm, pf, sidef);
    I.scene = build_lattice(patch);
    I.X0 = I.scene.mesh.X0;
    // Window: integral lengths a whole number of periods of the coarser lattice,
    // ramps one period of each lattice, centred on the patch.
    Lx = k * std::max(pm.px, pf.px);
    Ly = k * std::max(pm.py, pf.py);
    const Eigen::Vector2d lo = I.X0.topRows<2>().rowwise().minCoeff(),
                          hi = I.X0.topRows<2>().rowwise().maxCoeff();
    I.centre = 0.5 * (lo + hi);
    const double reach_g = std::max(pm.px, 2.0 * sidef);
    const double need_x = 0.5 * (Lx + std::max(pm.px, pf.px)) + reach_g + pm.px;
    const double need_y = 0.5 * (Ly + std::max(pm.py, pf.py)) + reach_g + pm.px;
    const double short_x = need_x - 0.5 * (hi.x() - lo.x());
    const double short_y = need_y - 0.5 * (hi.y() - lo.y());
    if (short_x <= 0.0 && short_y <= 0.0)
      break;
    if (attempt == 3) {
      std::ostringstream m;
      m << "CauchyBornMembrane: generated patch " << hi.x() - lo.x() << " x " << hi.y() - lo.y()
        << " mm too small for its window " << Lx << " x " << Ly << " mm (needs " << 2.0 * need_x
        << " x " << 2.0 * need_y << ")";
      throw std::runtime_error(m.str());
    }
    if (short_x > 0.0)
      patch.geometry.width += 2.0 * short_x + std::max(pm.px, pf.px);
    if (short_y > 0.0)
      patch.geometry.length += 2.0 * short_y + std::max(pm.py, pf.py);
  }
  const auto& X = I.X0;
  const long n = X.cols();

  std::vector<int> matrix_ids, fibre_ids;
  for (long i = 0; i < n; ++i)
    (I.scene.mesh.kind[static_cast<std::size_t>(i)] == dpd::ParticleKind::matrix ? matrix_ids
                                                                                 : fibre_ids)
        .push_back(static_cast<int>(i));

  I.area = Lx * Ly;
  I.w_matrix.setZero(n);
  I.w_fibre.setZero(n);
  for (long i = 0; i < n; ++i) {
    const double sx = X(0, i) - I.centre.x(), sy = X(1, i) - I.centre.y();
    I.w_matrix[i] = trapezoid(sx, Lx, pm.px) * trapezoid(sy, Ly, pm.py);
    I.w_fibre[i] = trapezoid(sx, Lx, pf.px) * trapezoid(sy, Ly, pf.py);
  }
  // Check the lattice sums: one matrix particle per cell px py / 2, one fibre
  // vertex per cell px py / 2 of its lattice (a regular lattice is what makes
  // the window exact).
  auto check_sum = [&](const std::vector<int>& ids, const Eigen::VectorXd& w, const Periods& p,
                       const char* what) {
    double s = 0.0;
    for (int i : ids)
      s += w[i];
    const double expect = I.area / (0.5 * p.px * p.py);
    if (std::abs(s - expect) > 1e-8 * expect) {
      std::ostringstream m;
      m << "CauchyBornMembrane: " << what << " lattice of the patch is not regular (window sum "
        << s << ", expected " << expect << ")";
      throw std::runtime_error(m.str());
    }
  };
  check_sum(matrix_ids, I.w_matrix, pm, "matrix");
  if (fibres && !fibre_ids.empty())
    check_sum(fibre_ids, I.w_fibre, pf, "fibre");

  for (const auto& t : I.scene.terms) {
    if (!t->is_internal()) {
      I.term_class.push_back(-1);
      continue;
    }
    if (!t->has_virial())
      throw std::runtime_error("CauchyBornMembrane: internal term '" + t->name() +
                               "' has no virial");
    I.term_class.push_back(t->name().find("fibre") != std::string::npos ? 1 : 0);
  }
}

Eigen::Matrix2d CauchyBornMembrane::membrane_stress(const Eigen::Matrix2d& F) const {
  auto& I = *impl_;
  Eigen::Matrix3d F3 = Eigen::Matrix3d::Identity();
  F3.topLeftCorner<2, 2>() = F;
  // Map about the window centre (the virial does not depend on the origin; this
  // keeps the positions well scaled).
  Eigen::Vector3d c(I.centre.x(), I.centre.y(), 0.0);
  I.scene.particles.x = (F3 * (I.X0.colwise() - c)).colwise() + c;
  I.scene.update_state();
  Eigen::Matrix3d V = Eigen::Matrix3d::Zero();
  const auto& x = I.scene.particles.x;
  for (std::size_t k = 0; k < I.scene.terms.size(); ++k) {
    if (I.term_class[k] < 0)
      continue;
    I.scene.terms[k]->add_virial(x, I.term_class[k] == 1 ? I.w_fibre : I.w_matrix, V);
  }
  const double J = F.determinant();
  Eigen::Matrix2d N = -V.topLeftCorner<2, 2>() / (J * I.area);
  return 0.5 * (N + N.transpose());
}

Eigen::Vector2d CauchyBornMembrane::tensions(double l1, double l2) const {
  const Eigen::Matrix2d N = membrane_stress(Eigen::Vector2d(l1, l2).asDiagonal());
  return {N(0, 0), N(1, 1)};
}

double CauchyBornMembrane::thickness(double l1, double l2) const {
  return h0_ / (l1 * l2);
}

long CauchyBornMembrane::n_particles() const {
  return impl_->X0.cols();
}

double CauchyBornMembrane::window_area() const {
  return impl_->area;
}

} // namespace mesowall::compare
