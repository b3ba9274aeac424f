#pragma once
/// @file bench_support.h
/// @brief The start state the benchmarks share: positions perturbed by a reproducible uniform
/// jitter (the same stream on every run and in every program).

#include <mesowall/dpd/particles.h>

#include <random>

namespace mesowall::bench {

/// Adds a uniform perturbation in [-amplitude, amplitude] to every coordinate (seed 1).
inline void jitter(dpd::Positions& x, double amplitude) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (int c = 0; c < 3; ++c)
      x(c, i) += u(rng);
}

} // namespace mesowall::bench
