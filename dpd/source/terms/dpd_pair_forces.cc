#include <mesowall/dpd/terms/dpd_pair_forces.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace mesowall::dpd {

namespace counter_rng {

namespace {
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
} // namespace

std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t seed) {
  std::uint64_t h = mix(seed ^ 0x5851f42d4c957f2dULL);
  h = mix(h ^ a);
  h = mix(h ^ (b * 0xd1342543de82ef95ULL));
  h = mix(h ^ (c + 0x2545f4914f6cdd1dULL));
  return h;
}

double uniform(std::uint64_t h) {
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
}

double normal(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t seed) {
  const std::uint64_t h1 = hash(a, b, c, seed);
  const std::uint64_t h2 = mix(h1 ^ 0x632be59bd9b4e019ULL);
  const double u1 = uniform(h1), u2 = uniform(h2);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

} // namespace counter_rng

DpdPairForces::DpdPairForces(std::vector<Bond> pairs, double gamma, double kBT, std::uint64_t seed,
                             int n_threads)
    : pairs_(std::move(pairs))
    , gamma_(gamma)
    , kBT_(kBT)
    , sigma_(std::sqrt(2.0 * std::max(gamma, 0.0) * std::max(kBT, 0.0)))
    , seed_(seed)
    , n_threads_(std::max(1, n_threads)) {
  if (!(gamma >= 0.0) || !(kBT >= 0.0))
    throw std::invalid_argument("DpdPairForces: gamma and kBT must be >= 0");
}

void DpdPairForces::set_pairs(std::vector<Bond> pairs) {
  pairs_ = std::move(pairs);
}

void DpdPairForces::compute(const Positions& x, const Positions& v, long step, double dt,
                            Positions& f_dissipative, Positions& f_random) const {
  const Eigen::Index n = x.cols();
  f_dissipative.setZero(3, n);
  f_random.setZero(3, n);
  const std::size_t np = pairs_.size();
  if (np == 0 || (gamma_ == 0.0 && sigma_ == 0.0))
    return;
  fd_buf_.resize(np);
  fr_buf_.resize(np);
  e_buf_.resize(np);
  const double rscale = (sigma_ > 0.0 && dt > 0.0) ? sigma_ / std::sqrt(dt) : 0.0;
  const std::uint64_t ustep = static_cast<std::uint64_t>(step);

  auto chunk = [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const int i = pairs_[p][0], j = pairs_[p][1];
      const Eigen::Vector3d d = x.col(i) - x.col(j);
      const double l = d.norm();
      if (!(l > 0.0)) {
        e_buf_[p].setZero();
        fd_buf_[p] = fr_buf_[p] = 0.0;
        continue;
      }
      const Eigen::Vector3d e = d / l;
      e_buf_[p] = e;
      fd_buf_[p] = -gamma_ * e.dot(v.col(i) - v.col(j));
      if (rscale > 0.0) {
        const std::uint64_t a = static_cast<std::uint64_t>(std::min(i, j));
        const std::uint64_t b = static_cast<std::uint64_t>(std::max(i, j));
        fr_buf_[p] = rscale * counter_rng::normal(a, b, ustep, seed_);
      } else {
        fr_buf_[p] = 0.0;
      }
    }
  };

  const int nt =
      static_cast<int>(std::min<std::size_t>(n_threads_, std::max<std::size_t>(1, np / 256)));
  if (nt <= 1) {
    chunk(0, np);
  } else {
    std::vector<std::thread> workers;
    const std::size_t per = (np + nt - 1) / nt;
    for (int t = 1; t < nt; ++t) {
      const std::size_t b = std::min(np, t * per), e = std::min(np, (t + 1) * per);
      workers.emplace_back(chunk, b, e);
    }
    chunk(0, std::min(np, per));
    for (auto& w : workers)
      w.join();
  }
  // Fixed-order accumulation (pair order), independent of the thread count.
  for (std::size_t p = 0; p < np; ++p) {
    const int i = pairs_[p][0], j = pairs_[p][1];
    const Eigen::Vector3d fd = fd_buf_[p] * e_buf_[p];
    f_dissipative.col(i) += fd;
    f_dissipative.col(j) -= fd;
    if (rscale > 0.0) {
      const Eigen::Vector3d fr = fr_buf_[p] * e_buf_[p];
      f_random.col(i) += fr;
      f_random.col(j) -= fr;
    }
  }
}

double DpdPairForces::dissipation_rate(const Positions& x, const Positions& v) const {
  double rate = 0.0;
  for (const auto& pr : pairs_) {
    const Eigen::Vector3d d = x.col(pr[0]) - x.col(pr[1]);
    const double l = d.norm();
    if (!(l > 0.0))
      continue;
    const double ev = d.dot(v.col(pr[0]) - v.col(pr[1])) / l;
    rate += gamma_ * ev * ev;
  }
  return rate;
}

double DpdPairForces::damping_bound(Eigen::Index n_particles) const {
  std::vector<int> count(static_cast<std::size_t>(n_particles), 0);
  for (const auto& pr : pairs_) {
    ++count[static_cast<std::size_t>(pr[0])];
    ++count[static_cast<std::size_t>(pr[1])];
  }
  int zmax = 0;
  for (int c : count)
    zmax = std::max(zmax, c);
  return 2.0 * gamma_ * zmax;
}

} // namespace mesowall::dpd
