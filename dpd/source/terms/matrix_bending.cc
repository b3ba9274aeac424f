#include <mesowall/dpd/terms/matrix_bending.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include "hinge_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

using namespace hinge;

/// The hinge's reduced energy 1 - cos(phi - phi0) = 1 - cos phi cos phi0 - sin phi sin phi0.
template <class T>
T hinge_energy(const V3<T> p[4], double cos0, double sin0) {
  T c, s;
  cos_sin(p, c, s);
  return one_like(c) - cos0 * c - sin0 * s;
}

} // namespace

MatrixBending::MatrixBending(const WallMesh& mesh, double bending_stiffness) {
  if (!(bending_stiffness >= 0.0) || !std::isfinite(bending_stiffness))
    throw std::runtime_error("MatrixBending: bending stiffness must be finite and >= 0, got " +
                             std::to_string(bending_stiffness));
  const Hinges h = find_hinges(mesh, "MatrixBending");
  hinges_ = h.v;
  for (std::size_t e = 0; e < hinges_.size(); ++e) {
    V3<double> p[4];
    seed(mesh.X0, hinges_[e], p);
    const double phi0 = angle(p);
    kappa_.push_back(bending_stiffness * h.edge_length2[e] / h.area_sum[e]);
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
  return degenerate_hinge(x, hinges_, "matrix_bending");
}

} // namespace mesowall::dpd
