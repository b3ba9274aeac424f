#include <mesowall/dpd/mesh/tube.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mesowall::dpd::mesh {

namespace {

constexpr double pi = 3.14159265358979323846;

void check_geometry(const GeometryConfig& g) {
  if (!(g.radius > 0.0) || !(g.length > 0.0) || !(g.thickness > 0.0) || !(g.l0 > 0.0))
    throw std::runtime_error("make_tube: radius, length, thickness and l0 must be positive (R " +
                             std::to_string(g.radius) + ", length " + std::to_string(g.length) +
                             ", H " + std::to_string(g.thickness) + ", l0 " + std::to_string(g.l0) +
                             ")");
  if (g.refinement < 0 || g.refinement > 12)
    throw std::runtime_error("make_tube: refinement must be in [0, 12], got " +
                             std::to_string(g.refinement));
}

/// EndRows::cut: `lat` has one row beyond each end plane (rows 0 and n - 1), cut back to the end
/// planes z = 0, L (cut_lattice).
void cut_at_end_planes(FibreLattice& lat, std::vector<bool>& keep, double length) {
  int last = 0;
  for (int r : lat.row)
    last = std::max(last, r);
  const auto outer = [&](int v) { return lat.row[v] == 0 || lat.row[v] == last; };
  const auto crossing = [&](int in, int out) {
    const Eigen::Vector2d pa = lat.uv[static_cast<std::size_t>(in)];
    Eigen::Vector2d d = lat.uv[static_cast<std::size_t>(out)] - pa;
    if (lat.period > 0.0)
      d.x() -= lat.period * std::round(d.x() / lat.period);
    const double plane = lat.row[out] == 0 ? 0.0 : length;
    Eigen::Vector2d q = pa + d * ((plane - pa.y()) / d.y());
    q.y() = plane;
    if (lat.period > 0.0)
      q.x() -= lat.period * std::floor(q.x() / lat.period);
    return q;
  };
  // the rows beyond are whole lattice rows: no kept vertex lies on an end plane
  cut_lattice(
      lat, keep, outer, [](int) { return false; }, crossing);
}

} // namespace

TubeLattice tube_lattice(const GeometryConfig& g) {
  check_geometry(g);
  const int f = 1 << g.refinement;
  TubeLattice t;
  t.circumference = 2.0 * pi * g.radius;
  const int n0 = std::max(3, static_cast<int>(std::lround(t.circumference / g.l0)));
  const double a0 = t.circumference / n0;
  const double s0 = a0 * std::sqrt(3.0) / 2.0;
  const int nz0 = std::max(1, static_cast<int>(std::lround(g.length / s0)));
  t.n_theta = n0 * f;
  t.n_rings = nz0 * f + 1;
  t.a = a0 / f;
  t.s = s0 / f;
  t.length = nz0 * s0;
  return t;
}

TubeFibres tube_fibres(const GeometryConfig& g, const FibreConfig& fc) {
  TubeFibres out;
  if (fc.layout == FibreConfig::Layout::none)
    return out;
  const TubeLattice t = tube_lattice(g);
  const double alpha = fc.alpha_deg * pi / 180.0;
  if (!(fc.alpha_deg > 0.0) || !(fc.alpha_deg < 90.0))
    throw std::runtime_error("make_tube: fibre angle must be in (0, 90) degrees, got " +
                             std::to_string(fc.alpha_deg));
  const double requested = fc.l0 > 0.0 ? fc.l0 : g.l0;
  int n0 = 0;
  const double side0 = tube_fibre_side(g.radius, alpha, requested, &n0);
  const double sp0 = side0 * std::cos(alpha);
  const int f = 1 << g.refinement;
  // on_end_planes: the level-0 count of whole row spacings (rounded), refined; lattice: as many
  // whole spacings of this level as fit inside the tube (1e-9: exact fits count)
  const int n_sp =
      fc.end_rows == FibreConfig::EndRows::on_end_planes
          ? std::max(1, static_cast<int>(std::lround(t.length / sp0))) * f
          : std::max(1, static_cast<int>(std::floor(t.length / (sp0 / f) * (1.0 + 1e-9))));
  out.n_around = n0 * f;
  out.n_rows = n_sp + 1;
  out.side = side0 / f;
  out.offset = 0.5 * (t.length - n_sp * sp0 / f);
  return out;
}

FlatWall make_tube_flat(const GeometryConfig& g, const FibreConfig& fc) {
  const TubeLattice t = tube_lattice(g);
  const int n = t.n_theta;
  FlatMatrix m;
  m.period = t.circumference;
  m.edge = t.a;
  m.uv.reserve(static_cast<std::size_t>(n) * t.n_rings);
  m.X.reserve(m.uv.capacity());
  for (int j = 0; j < t.n_rings; ++j) {
    const double shift = 0.5 * (j % 2);
    const double z = (j == t.n_rings - 1) ? t.length : j * t.s;
    for (int i = 0; i < n; ++i) {
      const double theta = 2.0 * pi * (i + shift) / n;
      m.uv.emplace_back(g.radius * theta, z);
      m.X.emplace_back(g.radius * std::cos(theta), g.radius * std::sin(theta), z);
    }
  }
  // Strip between ring j (bottom) and ring j+1 (top); counter-clockwise in (u = Rθ, z), which is
  // counter-clockwise seen from the outward normal e_r = e_θ x e_z.
  m.triangles.reserve(2 * static_cast<std::size_t>(n) * (t.n_rings - 1));
  for (int j = 0; j + 1 < t.n_rings; ++j) {
    auto b = [&](int i) { return j * n + (i % n); };
    auto u = [&](int i) { return (j + 1) * n + (i % n); };
    for (int i = 0; i < n; ++i) {
      if (j % 2 == 0) { // bottom at i, top at i + 1/2
        m.triangles.push_back({b(i), b(i + 1), u(i)});
        m.triangles.push_back({u(i), b(i + 1), u(i + 1)});
      } else { // bottom at i + 1/2, top at i
        m.triangles.push_back({b(i), b(i + 1), u(i + 1)});
        m.triangles.push_back({u(i), b(i), u(i + 1)});
      }
    }
  }

  FibreLattice lat;
  std::vector<bool> keep;
  std::vector<Eigen::Vector2d> fuv;
  if (fc.layout != FibreConfig::Layout::none) {
    const TubeFibres tf = tube_fibres(g, fc);
    FibreLatticeParams p;
    p.side = tf.side;
    p.alpha = fc.alpha_deg * pi / 180.0;
    p.n_rows = tf.n_rows;
    p.v0 = tf.offset;
    p.periodic = true;
    p.n_around = tf.n_around;
    p.u_centre = 0.0;
    p.four_fibre = fc.layout == FibreConfig::Layout::four_fibre;
    const bool cut = fc.end_rows == FibreConfig::EndRows::cut && tf.offset > 1e-9 * t.s;
    if (cut) { // one row beyond each end, cut back to the end planes below
      p.n_rows += 2;
      p.v0 -= tf.side * std::cos(p.alpha);
    }
    lat = make_fibre_lattice(p);
    keep.assign(lat.uv.size(), true);
    if (cut)
      cut_at_end_planes(lat, keep, t.length);
    fuv = lat.uv;
    // End rows onto the end planes: the fibre lattice spans the tube exactly.
    for (std::size_t k = 0; k < fuv.size() && fc.end_rows == FibreConfig::EndRows::on_end_planes;
         ++k) {
      if (lat.row[k] == 0)
        fuv[k].y() = 0.0;
      else if (lat.row[k] == tf.n_rows - 1)
        fuv[k].y() = t.length;
    }
  }
  FlatWall w = assemble_flat_wall(std::move(m), std::move(lat), keep, fuv, g.thickness);

  // Groups: all particles on the end planes.
  const double tol = 1e-9 * t.s;
  auto& zmin = w.mesh.topology.groups["z_min"];
  auto& zmax = w.mesh.topology.groups["z_max"];
  for (int p = 0; p < static_cast<int>(w.mesh.X0.cols()); ++p) {
    const double z = w.mesh.X0(2, p);
    if (std::abs(z) <= tol)
      zmin.push_back(p);
    else if (std::abs(z - t.length) <= tol)
      zmax.push_back(p);
  }
  return w;
}

WallMesh make_tube(const GeometryConfig& g, const FibreConfig& f) {
  return make_tube_flat(g, f).mesh;
}

} // namespace mesowall::dpd::mesh
