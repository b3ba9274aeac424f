#pragma once
/// @file dpd_pair_forces.h
/// @brief DPD dissipative and random pair forces on bonded pairs (conventions §3 "Dynamics").
/// Velocity dependent, so not a ForceTerm: the velocity-Verlet integrator calls it directly.

#include <mesowall/dpd/particles.h>
#include <mesowall/dpd/topology.h>

#include <cstdint>
#include <vector>

namespace mesowall::dpd {

/// Counter-based random numbers: a pure function of (a, b, c, seed), so that a run is
/// reproducible bit for bit whatever the order or the thread in which the pairs are visited.
namespace counter_rng {
/// 64-bit hash of four counters (splitmix64 finalizer chain).
std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t seed);
/// Uniform double in (0, 1) from a hash value.
double uniform(std::uint64_t h);
/// Standard normal variate from four counters (Box-Muller on two hashed uniforms).
double normal(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t seed);
} // namespace counter_rng

/// For every bonded pair (i, j), with \f$ e_{ij} = (x_i - x_j)/|x_i - x_j| \f$ and
/// \f$ v_{ij} = v_i - v_j \f$ (Groot & Warren 1997, with weight w = 1 on bonded pairs):
/// \f[ F^D_{ij} = -\gamma\, (e_{ij}\cdot v_{ij})\, e_{ij}, \qquad
///     F^R_{ij} = \sigma\, \theta_{ij}\, \Delta t^{-1/2}\, e_{ij}, \qquad \sigma^2 = 2\gamma k_BT, \f]
/// \f$ F_{ji} = -F_{ij} \f$ (momentum conserved), \f$ \theta_{ij} \f$ a standard normal drawn from
/// (min(i,j), max(i,j), step, seed). The dissipative force removes energy at the rate
/// \f$ \gamma (e\cdot v_{ij})^2 \ge 0 \f$ per pair.
///
/// Threads: per-pair forces are computed in parallel chunks into a per-pair buffer, then summed per
/// particle in pair order by one thread, so the result is bitwise independent of n_threads.
class DpdPairForces {
 public:
  /// gamma in mN s/mm, kBT in mJ (0: no random force).
  DpdPairForces(std::vector<Bond> pairs, double gamma, double kBT, std::uint64_t seed,
                int n_threads = 1);

  /// Replaces the pair list (e.g. after inter-layer bonds broke).
  void set_pairs(std::vector<Bond> pairs);
  /// Current pairs.
  const std::vector<Bond>& pairs() const { return pairs_; }

  /// Sets f_dissipative and f_random (3 x n, overwritten) at positions x and velocities v for time
  /// step `step` of length dt (dt only scales the random force).
  void compute(const Positions& x, const Positions& v, long step, double dt,
               Positions& f_dissipative, Positions& f_random) const;

  /// Rate at which the dissipative forces remove energy at (x, v): sum gamma (e . v_ij)^2 (mW).
  double dissipation_rate(const Positions& x, const Positions& v) const;

  /// Gershgorin bound of the damping matrix: largest over particles of 2 gamma n_pairs(i)
  /// (mN s/mm). Explicit integration needs dt < 2 m / bound.
  double damping_bound(Eigen::Index n_particles) const;

  double gamma() const { return gamma_; }
  double kBT() const { return kBT_; }
  std::uint64_t seed() const { return seed_; }
  int n_threads() const { return n_threads_; }

 private:
  std::vector<Bond> pairs_;
  double gamma_, kBT_, sigma_;
  std::uint64_t seed_;
  int n_threads_;
  mutable std::vector<double> fd_buf_, fr_buf_; ///< per-pair force magnitudes along e
  mutable std::vector<Eigen::Vector3d> e_buf_;  ///< per-pair unit vectors
};

} // namespace mesowall::dpd
