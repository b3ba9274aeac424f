#pragma once
/// @file binding.h
/// @brief Locating points in a flat (unrolled) triangulation and barycentric coordinates, used
/// to bind fibre particles to the matrix triangle that contains them (eqs. 2.2-2.3).

#include <Eigen/Core>

#include <array>
#include <vector>

namespace mesowall::dpd::mesh {

/// Barycentric coordinates of p in the 2D triangle (a, b, c) (may be negative outside).
Eigen::Vector3d barycentric(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, const Eigen::Vector2d& c);

/// Result of a point location.
struct Location {
  int triangle = -1;                              ///< index into the locator's triangles
  Eigen::Vector3d bary = Eigen::Vector3d::Zero(); ///< in [0, 1], summing to 1
  bool inside = false; ///< false: p was outside and was clamped to the nearest triangle point
  double shift = 0.0;  ///< u shift (0 or ±period) under which p was found
};

/// Bucket-grid point locator over flat triangles given by their own (unwrapped) vertex
/// coordinates; optionally periodic in u with a given period.
class TriangleLocator {
 public:
  /// `corners[t]` are the 2D corners of triangle t; `cell` the bucket size (about an edge length).
  TriangleLocator(std::vector<std::array<Eigen::Vector2d, 3>> corners, double cell,
                  double period = 0.0);

  /// Triangle containing p (the one with the largest smallest barycentric coordinate, so ties on
  /// shared edges and vertices are resolved deterministically). Coordinates within `snap` of 0 or
  /// 1 are snapped exactly and the rest renormalised. Points outside every triangle are clamped to
  /// the nearest point of the nearest triangle (inside = false).
  Location locate(const Eigen::Vector2d& p, double snap = 1e-10) const;

  /// Number of triangles.
  int size() const { return static_cast<int>(corners_.size()); }

 private:
  std::vector<std::array<Eigen::Vector2d, 3>> corners_;
  double cell_;
  double period_;
  Eigen::Vector2d lo_;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_; ///< CSR bucket -> triangles
  std::vector<int> items_;
  void candidates(const Eigen::Vector2d& p, std::vector<int>& out) const;
};

} // namespace mesowall::dpd::mesh
