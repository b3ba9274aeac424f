#include <mesowall/dpd/terms/matrix_bending.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

/// Forward-mode first-order dual number over the 12 hinge coordinates.
struct D1 {
  double v = 0.0;
  Vec12 g = Vec12::Zero();
};
/// Forward-mode second-order (value, gradient, Hessian) number over the 12 hinge coordinates.
struct D2 {
  double v = 0.0;
  Vec12 g = Vec12::Zero();
  Mat12 h = Mat12::Zero();
};

inline D1 operator+(const D1& a, const D1& b) { return {a.v + b.v, a.g + b.g}; }
inline D1 operator-(const D1& a, const D1& b) { return {a.v - b.v, a.g - b.g}; }
inline D1 operator*(const D1& a, const D1& b) { return {a.v * b.v, a.v * b.g + b.v * a.g}; }
inline D1 operator*(double s, const D1& a) { return {s * a.v, s * a.g}; }
inline D1 apply(const D1& a, double f, double df, double /*d2f*/) { return {f, df * a.g}; }

inline D2 operator+(const D2& a, const D2& b) { return {a.v + b.v, a.g + b.g, a.h + b.h}; }
inline D2 operator-(const D2& a, const D2& b) { return {a.v - b.v, a.g - b.g, a.h - b.h}; }
inline D2 operator*(const D2& a, const D2& b) {
  D2 r;
  r.v = a.v * b.v;
  r.g = a.v * b.g + b.v * a.g;
  const Mat12 gg = a.g * b.g.transpose();
  r.h = a.v * b.h + b.v * a.h + gg + gg.transpose();
  return r;
}
inline D2 operator*(double s, const D2& a) { return {s * a.v, s * a.g, s * a.h}; }
inline D2 apply(const D2& a, double f, double df, double d2f) {
  return {f, df * a.g, df * a.h + d2f * a.g * a.g.transpose()};
}

inline double apply(double, double f, double, double) { return f; }
inline double value(double a) { return a; }
inline double value(const D1& a) { return a.v; }
inline double value(const D2& a) { return a.v; }

/// 1 / sqrt(a) with its first and second derivatives (chain rule through apply()).
template <class T>
T rsqrt(const T& a) {
  const double v = value(a), r = 1.0 / std::sqrt(v);
  return apply(a, r, -0.5 * r / v, 0.75 * r / (v * v));
}

template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// The hinge's reduced energy 1 - cos(phi - phi0) = 1 - cos phi cos phi0 - sin phi sin phi0
/// (module doc of MatrixBending for n1, n2).
template <class T>
T hinge_energy(const V3<T> p[4], double cos0, double sin0) {
  const V3<T> e = p[1] - p[0], a = p[2] - p[0], b = p[3] - p[0];
  const V3<T> n1 = cross(e, a), n2 = cross(b, e);
  const T c = dot(n1, n2), s = dot(cross(n1, n2), e);
  const T q = dot(n1, n1) * dot(n2, n2);
  const T inv_n = rsqrt(q);                // 1 / (|n1||n2|)
  const T inv_m = inv_n * rsqrt(dot(e, e)); // 1 / (|n1||n2||e|)
  const T one = apply(q, 1.0, 0.0, 0.0); // the constant 1 (zero derivatives) of type T
  return one - cos0 * (c * inv_n) - sin0 * (s * inv_m);
}

void seed(const Positions& x, const std::array<int, 4>& v, V3<double> p[4]) {
  for (int a = 0; a < 4; ++a)
    p[a] = {x(0, v[a]), x(1, v[a]), x(2, v[a])};
}

template <class T>
void seed_dual(const Positions& x, const std::array<int, 4>& v, V3<T> p[4]) {
  for (int a = 0; a < 4; ++a) {
    T c[3];
    for (int d = 0; d < 3; ++d) {
      c[d].v = x(d, v[a]);
      c[d].g[3 * a + d] = 1.0;
    }
    p[a] = {c[0], c[1], c[2]};
  }
}

/// Signed dihedral angle atan2(sin, cos) of a hinge (doubles).
double angle(const V3<double> p[4]) {
  const V3<double> e = p[1] - p[0], a = p[2] - p[0], b = p[3] - p[0];
  const V3<double> n1 = cross(e, a), n2 = cross(b, e);
  const double c = dot(n1, n2), s = dot(cross(n1, n2), e) / std::sqrt(dot(e, e));
  return std::atan2(s, c);
}

} // namespace

MatrixBending::MatrixBending(const WallMesh& mesh, double bending_stiffness) {
  if (!(bending_stiffness >= 0.0) || !std::isfinite(bending_stiffness))
    throw std::runtime_error("MatrixBending: bending stiffness must be finite and >= 0, got " +
                             std::to_string(bending_stiffness));
  const auto& tris = mesh.topology.triangles;
  const Eigen::Index n = mesh.X0.cols();
  // edge (min, max) -> (triangle, opposite vertex) of the first and second triangle
  std::map<std::pair<int, int>, std::vector<std::array<int, 2>>> edges;
  std::vector<double> area(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    for (int a = 0; a < 3; ++a)
      if (v[a] < 0 || v[a] >= n)
        throw std::runtime_error("MatrixBending: triangle " + std::to_string(t) +
                                 " has particle index " + std::to_string(v[a]) + " out of range");
    const Eigen::Vector3d p0 = mesh.X0.col(v[0]), p1 = mesh.X0.col(v[1]), p2 = mesh.X0.col(v[2]);
    area[t] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    if (!(area[t] > 0.0))
      throw std::runtime_error("MatrixBending: triangle " + std::to_string(t) +
                               " has zero reference area");
    for (int k = 0; k < 3; ++k) {
      int i = v[(k + 1) % 3], j = v[(k + 2) % 3];
      if (i > j)
        std::swap(i, j);
      edges[{i, j}].push_back({static_cast<int>(t), v[k]});
    }
  }
  for (const auto& [ij, adj] : edges) {
    if (adj.size() != 2)
      continue; // boundary edge (or a non-manifold one: no hinge)
    const std::array<int, 4> h = {ij.first, ij.second, adj[0][1], adj[1][1]};
    V3<double> p[4];
    seed(mesh.X0, h, p);
    const double phi0 = angle(p);
    const double e2 = (mesh.X0.col(h[1]) - mesh.X0.col(h[0])).squaredNorm();
    hinges_.push_back(h);
    kappa_.push_back(bending_stiffness * e2 /
                     (area[static_cast<std::size_t>(adj[0][0])] +
                      area[static_cast<std::size_t>(adj[1][0])]));
    phi0_.push_back(phi0);
    cos0_.push_back(std::cos(phi0));
    sin0_.push_back(std::sin(phi0));
  }
}

double MatrixBending::dihedral_angle(const Positions& x, std::size_t h) const {
  V3<double> p[4];
  seed(x, hinges_[h], p);
  return angle(p);
}

double MatrixBending::energy(const Positions& x) const {
  double e = 0.0;
  V3<double> p[4];
  for (std::size_t h = 0; h < hinges_.size(); ++h) {
    seed(x, hinges_[h], p);
    e += kappa_[h] * hinge_energy(p, cos0_[h], sin0_[h]);
  }
  return e;
}

void MatrixBending::add_forces(const Positions& x, Positions& f) const {
  V3<D1> p[4];
  for (std::size_t h = 0; h < hinges_.size(); ++h) {
    seed_dual(x, hinges_[h], p);
    const D1 u = hinge_energy(p, cos0_[h], sin0_[h]);
    for (int a = 0; a < 4; ++a)
      f.col(hinges_[h][static_cast<std::size_t>(a)]) -= kappa_[h] * u.g.segment<3>(3 * a);
  }
}

void MatrixBending::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 144 * hinges_.size());
  V3<D2> p[4];
  for (std::size_t h = 0; h < hinges_.size(); ++h) {
    seed_dual(x, hinges_[h], p);
    const D2 u = hinge_energy(p, cos0_[h], sin0_[h]);
    const Mat12 m = kappa_[h] * 0.5 * (u.h + u.h.transpose());
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        terms::push_block(hessian, hinges_[h][static_cast<std::size_t>(a)],
                          hinges_[h][static_cast<std::size_t>(b)], m.block<3, 3>(3 * a, 3 * b));
  }
}

double MatrixBending::stiffness_bound(const Positions& x) const {
  // Sum over hinges of the Frobenius norm of each particle's diagonal 3x3 block: an upper bound of
  // the largest eigenvalue of that particle's summed diagonal block.
  std::vector<double> s(static_cast<std::size_t>(x.cols()), 0.0);
  V3<D2> p[4];
  for (std::size_t h = 0; h < hinges_.size(); ++h) {
    seed_dual(x, hinges_[h], p);
    const D2 u = hinge_energy(p, cos0_[h], sin0_[h]);
    for (int a = 0; a < 4; ++a)
      s[static_cast<std::size_t>(hinges_[h][static_cast<std::size_t>(a)])] +=
          kappa_[h] * u.h.block<3, 3>(3 * a, 3 * a).norm();
  }
  return s.empty() ? 0.0 : *std::max_element(s.begin(), s.end());
}

std::optional<std::string> MatrixBending::check(const Positions& x) const {
  for (std::size_t h = 0; h < hinges_.size(); ++h) {
    const auto& v = hinges_[h];
    const Eigen::Vector3d e = x.col(v[1]) - x.col(v[0]);
    const Eigen::Vector3d n1 = e.cross(x.col(v[2]) - x.col(v[0]));
    const Eigen::Vector3d n2 = (x.col(v[3]) - x.col(v[0])).cross(e);
    const double scale = e.squaredNorm();
    if (!(n1.norm() > 1e-12 * scale) || !(n2.norm() > 1e-12 * scale) || !std::isfinite(scale)) {
      std::ostringstream s;
      s << "matrix_bending: hinge " << h << " (edge " << v[0] << "-" << v[1]
        << ", opposite particles " << v[2] << ", " << v[3]
        << ") has a degenerate triangle: the dihedral angle is undefined";
      return s.str();
    }
  }
  return std::nullopt;
}

} // namespace mesowall::dpd
