#include <mesowall/dpd/mesh/sheet.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mesowall::dpd::mesh {

namespace {

constexpr double pi = 3.14159265358979323846;

void check_geometry(const GeometryConfig& g) {
  if (!(g.width > 0.0) || !(g.length > 0.0) || !(g.thickness > 0.0) || !(g.l0 > 0.0))
    throw std::runtime_error(
        "make_sheet: width, length, thickness and l0 must be positive (width " +
        std::to_string(g.width) + ", length " + std::to_string(g.length) + ", H " +
        std::to_string(g.thickness) + ", l0 " + std::to_string(g.l0) + ")");
  if (g.refinement < 0 || g.refinement > 12)
    throw std::runtime_error("make_sheet: refinement must be in [0, 12], got " +
                             std::to_string(g.refinement));
}

/// FibreConfig::EndRows::cut on a sheet: `lat` reaches beyond the side edges x = 0 and x = W and
/// is cut back to them (cut_lattice), so every fibre that reaches a side edge ends on it and takes
/// its share of the edge force there, not through a fibre-free strip of matrix.
void cut_at_side_edges(FibreLattice& lat, std::vector<bool>& keep, double width, double tol) {
  const auto u = [&](int v) { return lat.uv[static_cast<std::size_t>(v)].x(); };
  const auto beyond = [&](int v) { return u(v) < -tol || u(v) > width + tol; };
  const auto on_edge = [&](int v) {
    return std::abs(u(v)) <= tol || std::abs(u(v) - width) <= tol;
  };
  const auto crossing = [&](int in, int out) {
    const Eigen::Vector2d pa = lat.uv[static_cast<std::size_t>(in)];
    const Eigen::Vector2d d = lat.uv[static_cast<std::size_t>(out)] - pa;
    const double edge = u(out) < 0.0 ? 0.0 : width;
    Eigen::Vector2d q = pa + d * ((edge - pa.x()) / d.x());
    q.x() = edge;
    return q;
  };
  cut_lattice(lat, keep, beyond, on_edge, crossing);
}

} // namespace

SheetLattice sheet_lattice(const GeometryConfig& g) {
  check_geometry(g);
  const int f = 1 << g.refinement;
  const int nx0 = std::max(1, static_cast<int>(std::lround(g.width / g.l0)));
  const double a0 = g.l0;
  const double s0 = a0 * std::sqrt(3.0) / 2.0;
  // An even number of row spacings keeps the lattice mirror-symmetric about y = L/2 (rows 0 and
  // n_y of the same kind).
  const int ny0 = 2 * std::max(1, static_cast<int>(std::lround(0.5 * g.length / s0)));
  SheetLattice s;
  s.n_x = nx0 * f;
  s.n_rows = ny0 * f + 1;
  s.a = a0 / f;
  s.s = s0 / f;
  s.width = nx0 * a0;
  s.length = ny0 * s0;
  return s;
}

SheetFibres sheet_fibres(const GeometryConfig& g, const FibreConfig& fc) {
  SheetFibres out;
  if (fc.layout == FibreConfig::Layout::none)
    return out;
  if (!(fc.alpha_deg > 0.0) || !(fc.alpha_deg < 90.0))
    throw std::runtime_error("make_sheet: fibre angle must be in (0, 90) degrees, got " +
                             std::to_string(fc.alpha_deg));
  const SheetLattice s = sheet_lattice(g);
  const double cos_a = std::cos(fc.alpha_deg * pi / 180.0);
  const double requested = fc.l0 > 0.0 ? fc.l0 : g.l0;
  // Whole rows of diamond vertices fill the length exactly, an even number of row spacings (so
  // that the lattice is mirror-symmetric about x = W/2 and y = L/2); side closest to the request.
  const double x = 0.5 * s.length / (requested * cos_a);
  int best = std::max(1, static_cast<int>(std::floor(x)));
  if (std::abs(s.length / (2 * (best + 1) * cos_a) - requested) <
      std::abs(s.length / (2 * best * cos_a) - requested))
    ++best;
  best *= 2;
  const int f = 1 << g.refinement;
  out.n_rows = best * f + 1;
  out.side = s.length / (best * cos_a) / f;
  return out;
}

FlatWall make_sheet_flat(const GeometryConfig& g, const FibreConfig& fc) {
  const SheetLattice s = sheet_lattice(g);
  FlatMatrix m;
  m.period = 0.0;
  m.edge = s.a;
  const double half_w = 0.5 * s.width;
  // Row j: x = W/2 + k a/2 with k ≡ j (mod 2), |k| <= n_x, plus the two edge points x = 0, W
  // where the row's parity misses them (straight edges, half triangles at the borders).
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(s.n_rows));
  for (int j = 0; j < s.n_rows; ++j) {
    const double y = (j == s.n_rows - 1) ? s.length : j * s.s;
    const bool edges_on_lattice = ((s.n_x - j) % 2) == 0;
    auto add = [&](double x) {
      rows[static_cast<std::size_t>(j)].push_back(static_cast<int>(m.uv.size()));
      m.uv.emplace_back(x, y);
      m.X.emplace_back(x, y, 0.0);
    };
    if (!edges_on_lattice)
      add(0.0);
    for (int k = -s.n_x; k <= s.n_x; ++k) {
      if (((k - j) % 2) != 0)
        continue;
      const double x = (k == -s.n_x) ? 0.0 : (k == s.n_x) ? s.width : half_w + 0.5 * k * s.a;
      add(x);
    }
    if (!edges_on_lattice)
      add(s.width);
  }
  // Zipper triangulation of each strip; counter-clockwise seen from +z.
  for (int j = 0; j + 1 < s.n_rows; ++j) {
    const auto& bot = rows[static_cast<std::size_t>(j)];
    const auto& top = rows[static_cast<std::size_t>(j) + 1];
    std::size_t i = 0, k = 0;
    while (i + 1 < bot.size() || k + 1 < top.size()) {
      bool advance_bottom;
      if (k + 1 >= top.size())
        advance_bottom = true;
      else if (i + 1 >= bot.size())
        advance_bottom = false;
      else {
        // Shorter new diagonal (Delaunay on this lattice); ties by the smaller next x.
        auto at = [&](int q) { return m.uv[static_cast<std::size_t>(q)]; };
        const double db = (at(bot[i + 1]) - at(top[k])).squaredNorm();
        const double dt = (at(top[k + 1]) - at(bot[i])).squaredNorm();
        if (std::abs(db - dt) > 1e-12 * s.a * s.a)
          advance_bottom = db < dt;
        else
          advance_bottom = at(bot[i + 1]).x() < at(top[k + 1]).x();
      }
      if (advance_bottom) {
        m.triangles.push_back({bot[i], bot[i + 1], top[k]});
        ++i;
      } else {
        m.triangles.push_back({bot[i], top[k + 1], top[k]});
        ++k;
      }
    }
  }

  FibreLattice lat;
  std::vector<bool> keep;
  std::vector<Eigen::Vector2d> fuv;
  if (fc.layout != FibreConfig::Layout::none) {
    const SheetFibres sf = sheet_fibres(g, fc);
    FibreLatticeParams p;
    p.side = sf.side;
    p.alpha = fc.alpha_deg * pi / 180.0;
    p.n_rows = sf.n_rows;
    p.v0 = 0.0;
    p.periodic = false;
    p.u_centre = half_w;
    p.four_fibre = fc.layout == FibreConfig::Layout::four_fibre;
    const bool cut = fc.end_rows == FibreConfig::EndRows::cut;
    // cut: one circumferential diagonal beyond each side edge, so that every bond crossing it
    // is there to be cut back
    p.half_width = half_w + (cut ? 2.0 * sf.side * std::sin(p.alpha) : 0.0);
    lat = make_fibre_lattice(p);
    keep.assign(lat.uv.size(), true);
    if (cut)
      cut_at_side_edges(lat, keep, s.width, 1e-9 * s.a);
    fuv = lat.uv;
    // Remove round-off at the borders so that border particles lie exactly on the edges.
    const double tol = 1e-9 * s.a;
    for (auto& q : fuv) {
      if (std::abs(q.y() - s.length) <= tol)
        q.y() = s.length;
      if (std::abs(q.x()) <= tol)
        q.x() = 0.0;
      if (std::abs(q.x() - s.width) <= tol)
        q.x() = s.width;
    }
  }
  FlatWall w = assemble_flat_wall(std::move(m), std::move(lat), keep, fuv, g.thickness);

  const double tol = 1e-9 * s.a;
  auto& groups = w.mesh.topology.groups;
  auto& xmin = groups["x_min"];
  auto& xmax = groups["x_max"];
  auto& ymin = groups["y_min"];
  auto& ymax = groups["y_max"];
  for (int p = 0; p < static_cast<int>(w.mesh.X0.cols()); ++p) {
    const double x = w.mesh.X0(0, p), y = w.mesh.X0(1, p);
    if (std::abs(x) <= tol)
      xmin.push_back(p);
    if (std::abs(x - s.width) <= tol)
      xmax.push_back(p);
    if (std::abs(y) <= tol)
      ymin.push_back(p);
    if (std::abs(y - s.length) <= tol)
      ymax.push_back(p);
  }
  return w;
}

WallMesh make_sheet(const GeometryConfig& g, const FibreConfig& f) {
  return make_sheet_flat(g, f).mesh;
}

} // namespace mesowall::dpd::mesh
