/// @file peer_sheet.cc
/// @brief The mesowall side of the LAMMPS peer benchmark (bench/peer_lammps.sh). On the table-2
/// sheet (10 x 10 mm, l0 = 0.206 mm, WLC+POW matrix, mu0 = 7.64 kPa, l_max/l0 = 5, m = 2) it
///  1. writes the matrix-only sheet for LAMMPS: a data file (atoms, bonds by type) and one
///     bond_style table per group of springs with the same law (rest length, kBT/p, k_p), the
///     energy and force tabulated from WlcPowSprings::spring_law itself;
///  2. times, on the same matrix-only sheet and the same stretched start, the springs-only
///     velocity-Verlet step (spring forces, two half kicks and a drift: what LAMMPS's fix nve with
///     bond_style table does) and, on the full table-2 sheet (matrix + two fibre families,
///     binding, area constraint, edge loads, thickness refresh), the full explicit step;
///  3. measures this core's limits: streaming memory bandwidth (a triad on 64 MB) and the rate of
///     the spring law's arithmetic (a dependent chain of one square root, one division and
///     multiply-adds per spring, in cache), and prints the bytes and flops one particle-step needs.
/// Output: `key value` lines on stdout (the script parses them).
///
/// Usage: peer_sheet OUT_DIR STEPS
#include "bench_support.h"

#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

using namespace mesowall::dpd;

namespace {

/// CPU seconds of this process (the machine may be shared: wall time would count the others).
double now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

SceneConfig sheet_config(FibreConfig::Layout layout) {
  for (const auto& pm : mesh::paper_meshes()) {
    if (pm.name != "table2_alpha30")
      continue;
    SceneConfig c;
    c.name = pm.name;
    c.geometry = pm.geometry;
    c.fibres = pm.fibres;
    c.fibres.layout = layout;
    c.fibres.diagonal = {996.6, 524.6};
    c.matrix.model = MatrixConfig::Model::wlc_pow;
    c.matrix.mu0 = 7.64;
    c.matrix.l_max_ratio = 5.0;
    c.matrix.pow_exponent = 2.0;
    LoadStep s;
    s.edge_force_mN = 50.0;
    c.load_path = {s};
    return c;
  }
  throw std::runtime_error("peer_sheet: no paper mesh table2_alpha30");
}

/// Stretched 5 % in x and 10 % in y with a 1 % of l0 perturbation (springs off their rest
/// length, fibres taut): the same start on both sides.
void stretch(Scene& s) {
  Positions& x = s.particles.x;
  x.row(0) *= 1.05;
  x.row(1) *= 1.10;
  mesowall::bench::jitter(x, 0.01 * s.config.geometry.l0);
  if (auto* e = dynamic_cast<EdgeForces*>(s.find_term("edge_forces")))
    for (std::size_t g = 0; g < 4; ++g)
      e->set_total_force(g,
                         Eigen::Vector3d::Unit(static_cast<int>(g / 2)) * (g % 2 ? 50.0 : -50.0));
  s.update_state();
}

/// LAMMPS data file and bond tables of the springs of `springs` on particles x (masses m).
/// Every spring has its own law (its own rest length and thickness); LAMMPS reads one table per
/// bond type, so springs are grouped by rest length, kBT/p and k_p to 0.5 % (the first spring of
/// a group gives its table). The cost of a tabulated bond does not depend on its law, so this
/// changes the physics slightly and the benchmark not at all. Returns the number of bond types.
int write_lammps(const std::string& dir, const WlcPowSprings& springs, const Positions& x,
                 const Eigen::VectorXd& mass, double dt, int n_table) {
  using Key = std::tuple<long long, long long, long long>;
  auto q = [](double v) { return static_cast<long long>(std::llround(std::log(v) * 200.0)); };
  std::map<Key, int> type_of;
  std::vector<std::size_t> representative;
  std::vector<int> type(springs.n_springs());
  for (std::size_t s = 0; s < springs.n_springs(); ++s) {
    const Key k{q(springs.rest_length(s)), q(springs.kbt_over_p(s)), q(springs.k_p(s))};
    auto it = type_of.find(k);
    if (it == type_of.end()) {
      it = type_of.emplace(k, static_cast<int>(representative.size()) + 1).first;
      representative.push_back(s);
    }
    type[s] = it->second;
  }
  const int n_types = static_cast<int>(representative.size());
  std::ofstream data(dir + "/sheet.data");
  data.precision(17);
  data << "table-2 WLC+POW sheet (matrix only), mm / mN / s\n\n"
       << x.cols() << " atoms\n"
       << springs.n_springs() << " bonds\n1 atom types\n"
       << n_types << " bond types\n\n";
  const Eigen::Vector3d lo = x.rowwise().minCoeff().array() - 1.0;
  const Eigen::Vector3d hi = x.rowwise().maxCoeff().array() + 1.0;
  data << lo.x() << ' ' << hi.x() << " xlo xhi\n"
       << lo.y() << ' ' << hi.y() << " ylo yhi\n"
       << lo.z() << ' ' << hi.z() << " zlo zhi\n\nMasses\n\n1 " << mass.mean() << "\n\nAtoms\n\n";
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    data << i + 1 << " 1 1 " << x(0, i) << ' ' << x(1, i) << ' ' << x(2, i) << '\n';
  data << "\nBonds\n\n";
  for (std::size_t s = 0; s < springs.n_springs(); ++s)
    data << s + 1 << ' ' << type[s] << ' ' << springs.spring(s)[0] + 1 << ' '
         << springs.spring(s)[1] + 1 << '\n';
  std::ofstream table(dir + "/sheet.table");
  table.precision(17);
  std::ofstream coeff(dir + "/bond_coeffs.in");
  for (int t = 0; t < n_types; ++t) {
    const std::size_t s = representative[static_cast<std::size_t>(t)];
    const double l0 = springs.rest_length(s);
    const double r0 = 0.2 * l0, r1 = 4.9 * l0; // up to 0.98 l_max
    table << "WLCPOW_" << t + 1 << "\nN " << n_table << "\n\n";
    for (int k = 0; k < n_table; ++k) {
      const double r = r0 + (r1 - r0) * k / (n_table - 1);
      double u, d1, d2;
      springs.spring_law(s, r, u, d1, d2);
      table << k + 1 << ' ' << r << ' ' << u << ' ' << -d1 << '\n';
    }
    table << '\n';
    coeff << "bond_coeff " << t + 1 << " sheet.table WLCPOW_" << t + 1 << '\n';
  }
  std::ofstream in(dir + "/in.sheet");
  in.precision(17);
  in << "units        si\n" // only the numbers matter: the data are in mm / mN / s, consistently
     << "atom_style   bond\nboundary     f f f\nread_data    sheet.data\n"
     << "bond_style   table linear " << n_table << "\ninclude      bond_coeffs.in\n"
     << "pair_style   none\ncomm_modify  cutoff 1.0\n"
     << "neighbor     0.1 bin\nneigh_modify delay 1000 every 1000 check yes\n"
     << "fix          1 all nve\ntimestep     " << dt << "\nthermo       0\n"
     << "run          ${steps}\n";
  return n_types;
}

/// One velocity-Verlet step of the springs alone (the work of LAMMPS's fix nve + bond forces).
void springs_step(const WlcPowSprings& springs, Particles& p, double dt) {
  const Eigen::Index n = p.size();
  double* v = p.v.data();
  double* x = p.x.data();
  const double* m = p.mass.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double c = 0.5 * dt / m[i];
    for (int a = 0; a < 3; ++a) {
      v[3 * i + a] += c * p.f.data()[3 * i + a];
      x[3 * i + a] += dt * v[3 * i + a];
    }
  }
  p.f.setZero();
  springs.add_forces(p.x, p.f);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double c = 0.5 * dt / m[i];
    for (int a = 0; a < 3; ++a)
      v[3 * i + a] += c * p.f.data()[3 * i + a];
  }
}

/// The full explicit step of bench_dpd's full_step (refresh, all forces, damped update).
void full_step(Scene& s, double dt) {
  Particles& p = s.particles;
  s.update_state();
  p.f.setZero();
  for (const auto& t : s.terms)
    t->add_forces(p.x, p.f);
  double* v = p.v.data();
  double* x = p.x.data();
  const double* f = p.f.data();
  const double* m = p.mass.data();
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double c = dt / m[i];
    for (int a = 0; a < 3; ++a) {
      v[3 * i + a] = 0.999 * v[3 * i + a] + c * f[3 * i + a];
      x[3 * i + a] += dt * v[3 * i + a];
    }
  }
}

/// Streaming triad a = b + s c on 3 x 8M doubles: bytes moved per second (best of 5).
double triad_bandwidth() {
  const std::size_t n = 8u << 20;
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
  double best = 0.0;
  for (int r = 0; r < 5; ++r) {
    const double t0 = now();
    for (std::size_t i = 0; i < n; ++i)
      a[i] = b[i] + 1.0001 * c[i];
    const double t = now() - t0;
    best = std::max(best, 3.0 * 8.0 * n / t);
  }
  volatile double sink = a[n / 2];
  (void)sink;
  return best;
}

/// Springs per second of the WLC law's arithmetic alone (per spring: difference, length with one
/// square root, x = l/l_max, one division for w(x), POW term l^-2, force along the bond: ~40
/// flops, one sqrt, two divisions), 4 independent chains in cache.
double law_rate() {
  const long n = 20'000'000;
  double l[4] = {1.0, 1.1, 1.2, 1.3}, acc[4] = {0, 0, 0, 0};
  const double t0 = now();
  for (long k = 0; k < n; ++k)
    for (int c = 0; c < 4; ++c) {
      const double dx = l[c] * 0.6, dy = l[c] * 0.7, dz = l[c] * 0.1;
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double xx = len * 0.2;
      const double om = 1.0 - xx;
      const double inv = 1.0 / (om * om * len);
      const double fm = 0.25 * inv * len - 0.25 + xx - 0.1 * inv * inv * om * om * len;
      acc[c] += fm * dx + fm * dy + fm * dz;
      l[c] = 1.0 + 1e-9 * acc[c];
    }
  const double t = now() - t0;
  volatile double sink = acc[0] + acc[1] + acc[2] + acc[3];
  (void)sink;
  return 4.0 * n / t;
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: peer_sheet OUT_DIR STEPS\n";
    return 2;
  }
  const std::string dir = argv[1];
  const long steps = std::stol(argv[2]);

  Scene matrix = build_scene(sheet_config(FibreConfig::Layout::none));
  stretch(matrix);
  const auto* springs = dynamic_cast<const WlcPowSprings*>(matrix.find_term("wlc_pow_springs"));
  if (!springs)
    throw std::runtime_error("peer_sheet: no wlc_pow_springs term");
  Particles& p = matrix.particles;
  const double dt = 0.05 * std::sqrt(p.mass.minCoeff() / springs->stiffness_bound(p.x));
  const int n_types = write_lammps(dir, *springs, p.x, p.mass, dt, 2000);
  std::printf("particles_springs %ld\nsprings %zu\nbond_types %d\ntime_step %.6g\n",
              static_cast<long>(p.size()), springs->n_springs(), n_types, dt);

  p.v.setZero();
  p.f.setZero();
  springs->add_forces(p.x, p.f);
  const Positions x0 = p.x;
  springs_step(*springs, p, dt); // warm-up
  double t0 = now();
  for (long k = 0; k < steps; ++k)
    springs_step(*springs, p, dt);
  const double t_springs = now() - t0;
  const double drift = (p.x - x0).cwiseAbs().maxCoeff();
  std::printf("mesowall_springs_seconds %.6f\nmesowall_springs_rate %.6g\n"
              "mesowall_springs_max_displacement_mm %.3g\n",
              t_springs, static_cast<double>(p.size()) * steps / t_springs, drift);

  Scene full = build_scene(sheet_config(FibreConfig::Layout::two_fibre));
  stretch(full);
  full.particles.v.setZero();
  const double dt_full =
      0.1 * std::sqrt(full.particles.mass.minCoeff() / full.stiffness_bound(full.particles.x));
  const Positions xf0 = full.particles.x;
  const long full_steps = std::max(1L, steps / 4);
  full_step(full, dt_full);
  t0 = now();
  for (long k = 0; k < full_steps; ++k) {
    full_step(full, dt_full);
    if ((k + 1) % 2000 == 0) { // stay near the loaded state (as bench_dpd's full_step)
      full.particles.x = xf0;
      full.particles.v.setZero();
    }
  }
  const double t_full = now() - t0;
  std::printf("particles_full %ld\nterms_full %s\nmesowall_full_seconds %.6f\n"
              "mesowall_full_rate %.6g\n",
              static_cast<long>(full.particles.size()), full.term_list().c_str(), t_full,
              static_cast<double>(full.particles.size()) * full_steps / t_full);

  // Limits. Springs-only per particle-step: 3 springs per particle (6 neighbours, each spring
  // shared), each reading its two particle indices (8 B) and coefficients (l0, 1/l_max, kBT/p,
  // k_p, area share: 40 B) and the two positions, writing two forces; plus x, v, f, m of the
  // particle in the two half kicks and the drift (24 + 24 + 24 + 8 B, each read and written).
  const double bytes_springs = 3.0 * (8 + 40) + 2.0 * (24 + 24 + 24) + 8 + 2.0 * 24;
  const double bw = triad_bandwidth();
  const double laws = law_rate();
  std::printf("triad_bandwidth_GBps %.3f\nbytes_per_particle_step_springs %.0f\n"
              "bandwidth_limit_rate %.6g\nspring_law_rate_per_s %.6g\n"
              "arithmetic_limit_rate %.6g\n",
              bw / 1e9, bytes_springs, bw / bytes_springs, laws, laws / 3.0);
  return 0;
}
