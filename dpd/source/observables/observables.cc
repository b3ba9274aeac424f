#include <mesowall/dpd/observables/observables.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

/// Reference bounding box in x and y of the matrix particles of a sheet.
struct MatrixBox {
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
};

MatrixBox matrix_box(const WallMesh& mesh) {
  MatrixBox b;
  for (Eigen::Index i = 0; i < mesh.X0.cols(); ++i)
    if (mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix) {
      b.x_lo = std::min(b.x_lo, mesh.X0(0, i));
      b.x_hi = std::max(b.x_hi, mesh.X0(0, i));
      b.y_lo = std::min(b.y_lo, mesh.X0(1, i));
      b.y_hi = std::max(b.y_hi, mesh.X0(1, i));
    }
  return b;
}

/// Mean of coordinate c over the particles g at x.
double mean_coordinate(const std::vector<int>& g, const Positions& x, int c) {
  double s = 0.0;
  for (int i : g)
    s += x(c, i);
  return s / static_cast<double>(g.size());
}

} // namespace

TubeRegions tube_regions(const WallMesh& mesh) {
  TubeRegions r;
  const Eigen::Index n = mesh.X0.cols();
  std::vector<int> matrix;
  for (Eigen::Index i = 0; i < n; ++i)
    if (mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix)
      matrix.push_back(static_cast<int>(i));
  if (matrix.empty())
    throw std::runtime_error("tube_regions: mesh has no matrix particles");
  r.z_min0 = r.z_max0 = mesh.X0(2, matrix.front());
  for (int i : matrix) {
    r.z_min0 = std::min(r.z_min0, mesh.X0(2, i));
    r.z_max0 = std::max(r.z_max0, mesh.X0(2, i));
  }
  const double length = r.z_max0 - r.z_min0;
  const double tol = 1e-9 * std::max(length, 1.0);
  std::sort(matrix.begin(), matrix.end(),
            [&](int a, int b) { return mesh.X0(2, a) < mesh.X0(2, b); });
  for (int i : matrix) {
    const double z = mesh.X0(2, i);
    if (r.rings.empty() || z - r.ring_z0.back() > tol) {
      r.rings.emplace_back();
      r.ring_z0.push_back(z);
    }
    r.rings.back().push_back(i);
  }
  const double lo = r.z_min0 + length / 3.0 - 1e-6 * length;
  const double hi = r.z_max0 - length / 3.0 + 1e-6 * length;
  r.first_middle = -1;
  for (int k = 0; k < static_cast<int>(r.rings.size()); ++k)
    if (r.ring_z0[static_cast<std::size_t>(k)] >= lo &&
        r.ring_z0[static_cast<std::size_t>(k)] <= hi) {
      if (r.first_middle < 0)
        r.first_middle = k;
      r.last_middle = k;
    }
  if (r.first_middle < 0 || r.last_middle <= r.first_middle)
    throw std::runtime_error("tube_regions: fewer than two rings in the middle third of the tube");
  double rsum = 0.0;
  for (int k = r.first_middle; k <= r.last_middle; ++k)
    for (int i : r.rings[static_cast<std::size_t>(k)]) {
      r.middle.push_back(i);
      rsum += std::hypot(mesh.X0(0, i), mesh.X0(1, i));
    }
  r.reference_radius = rsum / static_cast<double>(r.middle.size());
  return r;
}

TubeObservables measure_tube(const TubeRegions& regions, const Positions& x,
                             const Eigen::VectorXd& thickness) {
  TubeObservables o;
  double rsum = 0.0, hsum = 0.0;
  for (int i : regions.middle) {
    rsum += std::hypot(x(0, i), x(1, i));
    hsum += thickness[i];
  }
  const double m = static_cast<double>(regions.middle.size());
  o.r_mid = rsum / m;
  o.thickness = hsum / m;
  o.lambda_theta = o.r_mid / regions.reference_radius;
  auto ring_z = [&](int k) {
    double z = 0.0;
    const auto& ring = regions.rings[static_cast<std::size_t>(k)];
    for (int i : ring)
      z += x(2, i);
    return z / static_cast<double>(ring.size());
  };
  o.lambda_z = (ring_z(regions.last_middle) - ring_z(regions.first_middle)) /
               (regions.ring_z0[static_cast<std::size_t>(regions.last_middle)] -
                regions.ring_z0[static_cast<std::size_t>(regions.first_middle)]);
  o.r_in = o.r_mid - 0.5 * o.thickness;
  o.outer_diameter = 2.0 * (o.r_mid + 0.5 * o.thickness);
  return o;
}

double axial_reaction(const std::vector<int>& group, const Positions& f) {
  double s = 0.0;
  for (int i : group)
    s -= f(2, i);
  return s;
}

double section_axial_force(const Scene& scene, double z_cut) {
  const Positions& x = scene.particles.x;
  Positions f = Positions::Zero(3, x.cols());
  for (const auto& term : scene.terms)
    if (term->is_internal())
      term->add_forces(x, f);
  double s = 0.0;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    if (scene.mesh.X0(2, i) > z_cut)
      s -= f(2, i);
  return s;
}

double middle_section_z(const TubeRegions& r) {
  const double zc = 0.5 * (r.z_min0 + r.z_max0);
  std::size_t best = 0;
  for (std::size_t k = 1; k < r.ring_z0.size(); ++k)
    if (std::abs(r.ring_z0[k] - zc) < std::abs(r.ring_z0[best] - zc))
      best = k;
  if (best + 1 >= r.ring_z0.size())
    throw std::runtime_error("middle_section_z: the tube has no ring above its middle ring");
  return 0.5 * (r.ring_z0[best] + r.ring_z0[best + 1]);
}

SheetRegions sheet_regions(const WallMesh& mesh) {
  SheetRegions r;
  auto group = [&](const char* name) -> const std::vector<int>& {
    const auto it = mesh.topology.groups.find(name);
    if (it == mesh.topology.groups.end() || it->second.empty())
      throw std::runtime_error(std::string("sheet_regions: mesh has no group '") + name + "'");
    return it->second;
  };
  const auto [x_lo, x_hi, y_lo, y_hi] = matrix_box(mesh);
  const double yc = 0.5 * (y_lo + y_hi), xc = 0.5 * (x_lo + x_hi);
  const double qy = 0.25 * (y_hi - y_lo) * (1 + 1e-9), qx = 0.25 * (x_hi - x_lo) * (1 + 1e-9);
  auto middle = [&](const std::vector<int>& g, int along, double c, double q) {
    std::vector<int> out;
    for (int i : g)
      if (mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix &&
          std::abs(mesh.X0(along, i) - c) <= q)
        out.push_back(i);
    if (out.empty())
      throw std::runtime_error("sheet_regions: no matrix particle on the middle half of an edge");
    return out;
  };
  r.x_min = middle(group("x_min"), 1, yc, qy);
  r.x_max = middle(group("x_max"), 1, yc, qy);
  r.y_min = middle(group("y_min"), 0, xc, qx);
  r.y_max = middle(group("y_max"), 0, xc, qx);
  r.width0 = mean_coordinate(r.x_max, mesh.X0, 0) - mean_coordinate(r.x_min, mesh.X0, 0);
  r.length0 = mean_coordinate(r.y_max, mesh.X0, 1) - mean_coordinate(r.y_min, mesh.X0, 1);
  return r;
}

SheetObservables measure_sheet(const SheetRegions& regions, const WallMesh& mesh,
                               const Positions& x, const Eigen::VectorXd& thickness) {
  SheetObservables o;
  auto mean = [&](const std::vector<int>& g, int c) { return mean_coordinate(g, x, c); };
  o.lambda_x = (mean(regions.x_max, 0) - mean(regions.x_min, 0)) / regions.width0;
  o.lambda_y = (mean(regions.y_max, 1) - mean(regions.y_min, 1)) / regions.length0;
  // Thickness: matrix particles of the central region (half the width and half the length).
  const auto [x_lo, x_hi, y_lo, y_hi] = matrix_box(mesh);
  const double xc = 0.5 * (x_lo + x_hi), yc = 0.5 * (y_lo + y_hi);
  double hs = 0.0;
  int nh = 0;
  for (Eigen::Index i = 0; i < mesh.X0.cols(); ++i)
    if (mesh.kind[static_cast<std::size_t>(i)] == ParticleKind::matrix &&
        std::abs(mesh.X0(0, i) - xc) <= 0.25 * (x_hi - x_lo) &&
        std::abs(mesh.X0(1, i) - yc) <= 0.25 * (y_hi - y_lo)) {
      hs += thickness[i];
      ++nh;
    }
  o.thickness = nh ? hs / nh : 0.0;
  return o;
}

} // namespace mesowall::dpd
