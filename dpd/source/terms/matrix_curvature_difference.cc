#include <mesowall/dpd/terms/matrix_curvature_difference.h>
#include <mesowall/dpd/terms/term_geometry.h>

#include "hinge_geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

using namespace hinge;

/// cos and sin of every hinge's dihedral angle as dual numbers of type T.
template <class T>
void hinge_cos_sin(const Positions& x, const std::vector<std::array<int, 4>>& hinges,
                   std::vector<T>& c, std::vector<T>& s) {
  c.resize(hinges.size());
  s.resize(hinges.size());
  V3<T> p[4];
  for (std::size_t h = 0; h < hinges.size(); ++h) {
    seed_dual(x, hinges[h], p);
    cos_sin(p, c[h], s[h]);
  }
}

} // namespace

MatrixCurvatureDifference::MatrixCurvatureDifference(const WallMesh& mesh, double stiffness) {
  if (!(stiffness >= 0.0) || !std::isfinite(stiffness))
    throw std::runtime_error(
        "MatrixCurvatureDifference: stiffness must be finite and >= 0, got " +
        std::to_string(stiffness));
  const Hinges h = find_hinges(mesh, "MatrixCurvatureDifference");
  hinges_ = h.v;
  std::map<std::pair<int, int>, int> hinge_of_edge;
  for (std::size_t e = 0; e < hinges_.size(); ++e)
    hinge_of_edge[{hinges_[e][0], hinges_[e][1]}] = static_cast<int>(e);
  auto hinge_index = [&](int u, int v) {
    const auto it = hinge_of_edge.find({std::min(u, v), std::max(u, v)});
    return it == hinge_of_edge.end() ? -1 : it->second; // -1: a boundary edge (no angle)
  };
  // The two triangles of hinge (i, j, k, l) form the rhombus i -> k -> j -> l of the lattice;
  // its opposite sides are translates of each other: (i, k) with (l, j), (k, j) with (i, l).
  for (const auto& v : hinges_) {
    const int sides[2][4] = {{v[0], v[2], v[3], v[1]}, {v[2], v[1], v[0], v[3]}};
    for (const auto& sd : sides) {
      const int a = hinge_index(sd[0], sd[1]), b = hinge_index(sd[2], sd[3]);
      if (a < 0 || b < 0)
        continue;
      const auto ea = static_cast<std::size_t>(a), eb = static_cast<std::size_t>(b);
      pairs_.push_back({a, b});
      kappa_.push_back(0.5 * stiffness *
                       (h.edge_length2[ea] / h.area_sum[ea] + h.edge_length2[eb] / h.area_sum[eb]));
    }
  }
}

double MatrixCurvatureDifference::dihedral_angle(const Positions& x, std::size_t h) const {
  V3<double> p[4];
  seed(x, hinges_[h], p);
  return angle(p);
}

double MatrixCurvatureDifference::energy(const Positions& x) const {
  std::vector<double> c(hinges_.size()), s(hinges_.size());
  V3<double> p[4];
  for (std::size_t h = 0; h < hinges_.size(); ++h) {
    seed(x, hinges_[h], p);
    cos_sin(p, c[h], s[h]);
  }
  double e = 0.0;
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const auto a = static_cast<std::size_t>(pairs_[q][0]), b = static_cast<std::size_t>(pairs_[q][1]);
    e += kappa_[q] * (1.0 - c[a] * c[b] - s[a] * s[b]);
  }
  return e;
}

void MatrixCurvatureDifference::add_forces(const Positions& x, Positions& f) const {
  std::vector<D1> c, s;
  hinge_cos_sin(x, hinges_, c, s);
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const auto a = static_cast<std::size_t>(pairs_[q][0]), b = static_cast<std::size_t>(pairs_[q][1]);
    // U = kappa (1 - ca cb - sa sb): dU/dx_a = -kappa (cb grad ca + sb grad sa), same for b
    const Vec12 ga = -kappa_[q] * (c[b].v * c[a].g + s[b].v * s[a].g);
    const Vec12 gb = -kappa_[q] * (c[a].v * c[b].g + s[a].v * s[b].g);
    for (int v = 0; v < 4; ++v) {
      f.col(hinges_[a][static_cast<std::size_t>(v)]) -= ga.segment<3>(3 * v);
      f.col(hinges_[b][static_cast<std::size_t>(v)]) -= gb.segment<3>(3 * v);
    }
  }
}

void MatrixCurvatureDifference::add_hessian(const Positions& x, Triplets& hessian) const {
  hessian.reserve(hessian.size() + 4 * 144 * pairs_.size());
  std::vector<D2> c, s;
  hinge_cos_sin(x, hinges_, c, s);
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const auto a = static_cast<std::size_t>(pairs_[q][0]), b = static_cast<std::size_t>(pairs_[q][1]);
    const double k = kappa_[q];
    const Mat12 haa = -k * (c[b].v * c[a].h + s[b].v * s[a].h);
    const Mat12 hbb = -k * (c[a].v * c[b].h + s[a].v * s[b].h);
    const Mat12 hab = -k * (c[a].g * c[b].g.transpose() + s[a].g * s[b].g.transpose());
    const Mat12 saa = 0.5 * (haa + haa.transpose()), sbb = 0.5 * (hbb + hbb.transpose());
    for (int u = 0; u < 4; ++u)
      for (int v = 0; v < 4; ++v) {
        const int au = hinges_[a][static_cast<std::size_t>(u)], av = hinges_[a][static_cast<std::size_t>(v)];
        const int bu = hinges_[b][static_cast<std::size_t>(u)], bv = hinges_[b][static_cast<std::size_t>(v)];
        terms::push_block(hessian, au, av, saa.block<3, 3>(3 * u, 3 * v));
        terms::push_block(hessian, bu, bv, sbb.block<3, 3>(3 * u, 3 * v));
        terms::push_block(hessian, au, bv, hab.block<3, 3>(3 * u, 3 * v));
        terms::push_block(hessian, bv, au, hab.block<3, 3>(3 * u, 3 * v).transpose());
      }
  }
}

double MatrixCurvatureDifference::stiffness_bound(const Positions& x) const {
  // Per particle, the sum over pairs of the Frobenius norms of the pieces of its diagonal 3x3
  // block (|cos|, |sin| <= 1): an upper bound of the largest eigenvalue of its summed block.
  std::vector<D2> c, s;
  hinge_cos_sin(x, hinges_, c, s);
  std::vector<double> bound(static_cast<std::size_t>(x.cols()), 0.0);
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const auto a = static_cast<std::size_t>(pairs_[q][0]), b = static_cast<std::size_t>(pairs_[q][1]);
    for (std::size_t e : {a, b})
      for (int v = 0; v < 4; ++v)
        bound[static_cast<std::size_t>(hinges_[e][static_cast<std::size_t>(v)])] +=
            kappa_[q] * (c[e].h.block<3, 3>(3 * v, 3 * v).norm() +
                         s[e].h.block<3, 3>(3 * v, 3 * v).norm());
    for (int u = 0; u < 4; ++u)
      for (int v = 0; v < 4; ++v)
        if (hinges_[a][static_cast<std::size_t>(u)] == hinges_[b][static_cast<std::size_t>(v)])
          bound[static_cast<std::size_t>(hinges_[a][static_cast<std::size_t>(u)])] +=
              2.0 * kappa_[q] *
              (c[a].g.segment<3>(3 * u).norm() * c[b].g.segment<3>(3 * v).norm() +
               s[a].g.segment<3>(3 * u).norm() * s[b].g.segment<3>(3 * v).norm());
  }
  return bound.empty() ? 0.0 : *std::max_element(bound.begin(), bound.end());
}

std::optional<std::string> MatrixCurvatureDifference::check(const Positions& x) const {
  return degenerate_hinge(x, hinges_, "matrix_curvature_difference");
}

} // namespace mesowall::dpd
