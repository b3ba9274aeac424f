#include <mesowall/dpd/mesh/binding.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mesowall::dpd::mesh {

Eigen::Vector3d barycentric(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d e1 = b - a, e2 = c - a, d = p - a;
  const double det = e1.x() * e2.y() - e1.y() * e2.x();
  if (det == 0.0)
    throw std::runtime_error("barycentric: degenerate triangle");
  const double l1 = (d.x() * e2.y() - d.y() * e2.x()) / det;
  const double l2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
  return {1.0 - l1 - l2, l1, l2};
}

namespace {

// Closest point of triangle (a, b, c) to p, as barycentric coordinates.
Eigen::Vector3d closest_bary(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                             const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  Eigen::Vector3d l = barycentric(p, a, b, c);
  if (l.minCoeff() >= 0.0)
    return l;
  // Closest point on each edge.
  const std::array<Eigen::Vector2d, 3> v = {a, b, c};
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int e = 0; e < 3; ++e) {
    const int i = e, j = (e + 1) % 3;
    const Eigen::Vector2d d = v[j] - v[i];
    double t = (p - v[i]).dot(d) / d.squaredNorm();
    t = std::clamp(t, 0.0, 1.0);
    const double dist = (v[i] + t * d - p).squaredNorm();
    if (dist < best) {
      best = dist;
      out.setZero();
      out[i] = 1.0 - t;
      out[j] = t;
    }
  }
  return out;
}

} // namespace

TriangleLocator::TriangleLocator(std::vector<std::array<Eigen::Vector2d, 3>> corners, double cell,
                                 double period)
    : corners_(std::move(corners))
    , cell_(cell)
    , period_(period) {
  if (corners_.empty())
    throw std::runtime_error("TriangleLocator: no triangles");
  if (!(cell_ > 0.0))
    throw std::runtime_error("TriangleLocator: cell size must be positive");
  Eigen::Vector2d lo = corners_[0][0], hi = lo;
  for (const auto& t : corners_)
    for (const auto& c : t) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  lo_ = lo - Eigen::Vector2d::Constant(cell_);
  nx_ = static_cast<int>(std::ceil((hi.x() - lo_.x()) / cell_)) + 2;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo_.y()) / cell_)) + 2;
  std::vector<std::vector<int>> buckets(static_cast<std::size_t>(nx_) * ny_);
  for (int t = 0; t < size(); ++t) {
    Eigen::Vector2d a = corners_[t][0], b = a;
    for (const auto& c : corners_[t]) {
      a = a.cwiseMin(c);
      b = b.cwiseMax(c);
    }
    const int i0 = static_cast<int>(std::floor((a.x() - lo_.x()) / cell_));
    const int i1 = static_cast<int>(std::floor((b.x() - lo_.x()) / cell_));
    const int j0 = static_cast<int>(std::floor((a.y() - lo_.y()) / cell_));
    const int j1 = static_cast<int>(std::floor((b.y() - lo_.y()) / cell_));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        buckets[static_cast<std::size_t>(j) * nx_ + i].push_back(t);
  }
  start_.assign(buckets.size() + 1, 0);
  for (std::size_t k = 0; k < buckets.size(); ++k)
    start_[k + 1] = start_[k] + static_cast<int>(buckets[k].size());
  items_.reserve(start_.back());
  for (const auto& b : buckets)
    items_.insert(items_.end(), b.begin(), b.end());
}

void TriangleLocator::candidates(const Eigen::Vector2d& p, std::vector<int>& out) const {
  const int i = static_cast<int>(std::floor((p.x() - lo_.x()) / cell_));
  const int j = static_cast<int>(std::floor((p.y() - lo_.y()) / cell_));
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj) {
      const int ii = i + di, jj = j + dj;
      if (ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_)
        continue;
      const std::size_t k = static_cast<std::size_t>(jj) * nx_ + ii;
      out.insert(out.end(), items_.begin() + start_[k], items_.begin() + start_[k + 1]);
    }
}

Location TriangleLocator::locate(const Eigen::Vector2d& p, double snap) const {
  Location best;
  double best_min = -std::numeric_limits<double>::infinity();
  std::vector<int> cand;
  std::vector<double> shifts = {0.0};
  if (period_ > 0.0)
    shifts = {0.0, period_, -period_};
  for (double s : shifts) {
    const Eigen::Vector2d q(p.x() + s, p.y());
    cand.clear();
    candidates(q, cand);
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    for (int t : cand) {
      const auto& c = corners_[t];
      const Eigen::Vector3d l = barycentric(q, c[0], c[1], c[2]);
      if (l.minCoeff() > best_min + 1e-14) {
        best_min = l.minCoeff();
        best.triangle = t;
        best.bary = l;
        best.shift = s;
      }
    }
  }
  if (best.triangle >= 0 && best_min >= -snap) {
    best.inside = true;
  } else {
    // Outside: nearest triangle point over all triangles (rare; a linear scan is fine).
    double best_d = std::numeric_limits<double>::infinity();
    for (double s : shifts) {
      const Eigen::Vector2d q(p.x() + s, p.y());
      for (int t = 0; t < size(); ++t) {
        const auto& c = corners_[t];
        const Eigen::Vector3d l = closest_bary(q, c[0], c[1], c[2]);
        const Eigen::Vector2d x = l[0] * c[0] + l[1] * c[1] + l[2] * c[2];
        const double d = (x - q).squaredNorm();
        if (d < best_d - 1e-24) {
          best_d = d;
          best.triangle = t;
          best.bary = l;
          best.shift = s;
        }
      }
    }
    best.inside = false;
  }
  // Snap near-0 / near-1 coordinates exactly and renormalise.
  Eigen::Vector3d& l = best.bary;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(l[k]) <= snap)
      l[k] = 0.0;
    else if (std::abs(l[k] - 1.0) <= snap)
      l[k] = 1.0;
  }
  l = l.cwiseMax(0.0);
  const double sum = l.sum();
  if (l.maxCoeff() == 1.0) {
    for (int k = 0; k < 3; ++k)
      l[k] = (l[k] == 1.0) ? 1.0 : 0.0;
  } else {
    l /= sum;
  }
  return best;
}

} // namespace mesowall::dpd::mesh
