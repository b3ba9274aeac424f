#pragma once
/// @file constraints.h
/// @brief Fixed degrees of freedom of a quasi-static solve: planar sheets, rigid-body-mode pins,
/// prescribed axial stretch of the tube end rings.

#include <mesowall/dpd/particles.h>

#include <cstdint>
#include <vector>

namespace mesowall::dpd {

/// Per-DOF flags (DOF 3 i + c = component c of particle i). A fixed DOF keeps the value it has in
/// Particles::x when the solve starts (prescribed values are written into x before solving).
struct Constraints {
  std::vector<std::uint8_t> fixed;

  /// All DOFs of n particles free.
  void resize(Eigen::Index n_particles) {
    fixed.assign(3 * static_cast<std::size_t>(n_particles), 0);
  }
  /// Fixes component c (0 x, 1 y, 2 z) of a particle.
  void fix(int particle, int component) {
    fixed[3 * static_cast<std::size_t>(particle) + component] = 1;
  }
  /// True if component c of the particle is fixed.
  bool is_fixed(int particle, int component) const {
    return fixed[3 * static_cast<std::size_t>(particle) + component] != 0;
  }
  /// Number of fixed DOFs.
  int n_fixed() const {
    int n = 0;
    for (auto f : fixed)
      n += f;
    return n;
  }
  /// Sets the fixed components of a 3 x n array (forces, velocities, increments) to zero.
  void zero_fixed(Positions& a) const {
    double* p = a.data();
    for (std::size_t k = 0; k < fixed.size(); ++k)
      if (fixed[k])
        p[k] = 0.0;
  }
};

} // namespace mesowall::dpd
