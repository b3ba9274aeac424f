#pragma once
/// @file hinge_geometry.h
/// @brief Private to dpd/source/terms: the hinges (interior edges with their two triangles) of a
/// matrix mesh, the cosine and sine of their signed dihedral angle, and forward-mode dual numbers
/// (first and second order over the 12 coordinates of a hinge) to differentiate them exactly.
/// Used by MatrixBending and MatrixCurvatureDifference.

#include <mesowall/dpd/force_term.h>
#include <mesowall/dpd/wall_mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace mesowall::dpd::hinge {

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

/// Cosine and sine of the signed dihedral angle of hinge p = (x_i, x_j, x_k, x_l): edge (i, j), k
/// opposite in the first triangle, l in the second; \f$e = x_j - x_i\f$, \f$n_1 = e\times(x_k -
/// x_i)\f$, \f$n_2 = (x_l - x_i)\times e\f$, \f$\cos\varphi = n_1\cdot n_2/(|n_1||n_2|)\f$,
/// \f$\sin\varphi = (n_1\times n_2)\cdot e/(|n_1||n_2||e|)\f$. When the first triangle holds the
/// directed edge i -> j in its cyclic order (find_hinges), the sign of \f$\varphi\f$ depends on the
/// surface's orientation only, not on which of the two triangles is called first.
template <class T>
void cos_sin(const V3<T> p[4], T& c, T& s) {
  const V3<T> e = p[1] - p[0], a = p[2] - p[0], b = p[3] - p[0];
  const V3<T> n1 = cross(e, a), n2 = cross(b, e);
  const T q = dot(n1, n1) * dot(n2, n2);
  const T inv_n = rsqrt(q);                // 1 / (|n1||n2|)
  const T inv_m = inv_n * rsqrt(dot(e, e)); // 1 / (|n1||n2||e|)
  c = dot(n1, n2) * inv_n;
  s = dot(cross(n1, n2), e) * inv_m;
}

/// The constant 1 (zero derivatives) with the type of t.
template <class T>
T one_like(const T& t) {
  return apply(t, 1.0, 0.0, 0.0);
}

inline void seed(const Positions& x, const std::array<int, 4>& v, V3<double> p[4]) {
  for (int a = 0; a < 4; ++a)
    p[a] = {x(0, v[a]), x(1, v[a]), x(2, v[a])};
}

/// The hinge's 12 coordinates as independent variables of a dual number type.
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
inline double angle(const V3<double> p[4]) {
  double c, s;
  cos_sin(p, c, s);
  return std::atan2(s, c);
}

/// The interior edges of a matrix mesh with their reference data.
struct Hinges {
  /// (i, j, k, l): edge (i, j), k opposite in the triangle that holds i -> j in its cyclic order,
  /// l opposite in the other one.
  std::vector<std::array<int, 4>> v;
  std::vector<double> edge_length2; ///< reference |e|^2 (mm^2)
  std::vector<double> area_sum;     ///< reference A_1 + A_2 of the two triangles (mm^2)
};

/// Finds the edges of mesh.topology.triangles shared by exactly two triangles. Throws (naming
/// `term` and the triangle) if an index is out of range, a reference triangle is degenerate, or
/// the two triangles of an edge are not consistently oriented (the edge must appear once in each
/// direction), since the sign of the dihedral angle would then be arbitrary.
Hinges find_hinges(const WallMesh& mesh, const std::string& term);

/// A message naming the first hinge with a degenerate triangle at x, or nothing.
std::optional<std::string> degenerate_hinge(const Positions& x,
                                            const std::vector<std::array<int, 4>>& hinges,
                                            const std::string& term);

} // namespace mesowall::dpd::hinge
