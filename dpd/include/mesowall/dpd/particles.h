#pragma once
/// @file particles.h
/// @brief Structure-of-arrays particle storage of the DPD wall (conventions §3).

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mesowall::dpd {

/// 3 x n matrix of particle vectors (positions, velocities or forces), column i = particle i.
using Positions = Eigen::Matrix3Xd;

/// What a particle represents: a vertex of the elastin matrix mesh or of a collagen fibre lattice.
enum class ParticleKind : std::uint8_t { matrix = 0, fibre = 1 };

/// Structure of arrays: contiguous storage, no per-particle objects.
/// Units: mm, mm/s, mN, mg (mass is an algorithmic quantity in quasi-static runs).
struct Particles {
  Positions x;                     ///< current positions (mm)
  Positions v;                     ///< velocities (mm/s)
  Positions f;                     ///< total force of the last evaluation (mN)
  Eigen::VectorXd mass;            ///< masses
  Eigen::VectorXd thickness;       ///< current wall thickness at the particle (mm), eqs. 2.4-2.5
  std::vector<ParticleKind> kind;  ///< matrix or fibre
  std::vector<std::uint8_t> layer; ///< wall layer (0, or 0/1 in the two-layer peel scene)

  /// Number of particles.
  Eigen::Index size() const { return x.cols(); }

  /// Resizes every array to n particles (new entries zero, kind matrix, layer 0).
  void resize(Eigen::Index n) {
    x.setZero(3, n);
    v.setZero(3, n);
    f.setZero(3, n);
    mass.setOnes(n);
    thickness.setZero(n);
    kind.assign(static_cast<std::size_t>(n), ParticleKind::matrix);
    layer.assign(static_cast<std::size_t>(n), 0);
  }
};

} // namespace mesowall::dpd
