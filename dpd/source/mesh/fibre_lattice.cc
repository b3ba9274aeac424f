#include <mesowall/dpd/mesh/fibre_lattice.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace mesowall::dpd::mesh {

namespace {

constexpr double pi = 3.14159265358979323846;

std::int64_t key(int j, int m) {
  return (static_cast<std::int64_t>(j) << 32) ^ static_cast<std::uint32_t>(m);
}

} // namespace

FibreLattice make_fibre_lattice(const FibreLatticeParams& p) {
  if (!(p.side > 0.0) || !(p.alpha > 0.0) || !(p.alpha < 0.5 * pi) || p.n_rows < 1)
    throw std::runtime_error("make_fibre_lattice: need side > 0, 0 < alpha < 90 deg, n_rows >= 1"
                             " (side " +
                             std::to_string(p.side) + ", alpha " + std::to_string(p.alpha) +
                             ", n_rows " + std::to_string(p.n_rows) + ")");
  if (p.periodic && p.n_around < 1)
    throw std::runtime_error("make_fibre_lattice: periodic lattice needs n_around >= 1");

  FibreLattice lat;
  lat.side = p.side;
  lat.alpha = p.alpha;
  lat.h = 2.0 * p.side * std::sin(p.alpha);
  lat.row_spacing = p.side * std::cos(p.alpha);
  lat.period = p.periodic ? p.n_around * lat.h : 0.0;
  const double half_h = 0.5 * lat.h;

  // Vertices (j, m): u = u_centre + m h/2, m ≡ j (mod 2).
  std::unordered_map<std::int64_t, int> index;
  const int n_half = 2 * p.n_around; // periodic: half-steps around
  std::vector<int> m_of;             // m of each vertex
  int m_max = 0;
  if (!p.periodic)
    m_max = static_cast<int>(std::floor(p.half_width / half_h * (1.0 + 1e-12) + 1e-9));
  for (int j = 0; j < p.n_rows; ++j) {
    const double v = p.v0 + j * lat.row_spacing;
    if (p.periodic) {
      for (int m = (j % 2); m < n_half; m += 2) {
        index[key(j, m)] = lat.size();
        lat.uv.emplace_back(p.u_centre + m * half_h, v);
        lat.row.push_back(j);
        m_of.push_back(m);
      }
    } else {
      int m0 = -m_max;
      if (((m0 - j) % 2) != 0)
        ++m0;
      for (int m = m0; m <= m_max; m += 2) {
        index[key(j, m)] = lat.size();
        lat.uv.emplace_back(p.u_centre + m * half_h, v);
        lat.row.push_back(j);
        m_of.push_back(m);
      }
    }
  }

  auto find = [&](int j, int m) -> int {
    if (j < 0 || j >= p.n_rows)
      return -1;
    if (p.periodic)
      m = ((m % n_half) + n_half) % n_half;
    auto it = index.find(key(j, m));
    return it == index.end() ? -1 : it->second;
  };

  struct FamilyDef {
    const char* name;
    int dj, dm;
    double d_f0;
  };
  std::vector<FamilyDef> defs = {{"diagonal_plus", 1, 1, p.side * std::sin(2.0 * p.alpha)},
                                 {"diagonal_minus", 1, -1, p.side * std::sin(2.0 * p.alpha)}};
  if (p.four_fibre) {
    defs.push_back({"circumferential", 0, 2, p.side * std::cos(p.alpha)});
    defs.push_back({"axial", 2, 0, p.side * std::sin(p.alpha)});
  }
  for (const auto& d : defs) {
    FibreFamily fam;
    fam.name = d.name;
    // A periodic ring of a single diamond would bond a vertex to itself around the seam.
    const bool degenerate = p.periodic && d.dj == 0 && n_half <= 2;
    for (int a = 0; a < lat.size() && !degenerate; ++a) {
      const int j = lat.row[a];
      const int m = m_of[a];
      const int b = find(j + d.dj, m + d.dm);
      if (b < 0 || b == a)
        continue;
      fam.bonds.push_back({a, b});
      fam.d_f0.push_back(d.d_f0);
    }
    lat.families.push_back(std::move(fam));
  }
  return lat;
}

double tube_fibre_side(double radius, double alpha, double requested, int* n_around) {
  if (!(radius > 0.0) || !(requested > 0.0) || !(alpha > 0.0) || !(alpha < 0.5 * pi))
    throw std::runtime_error("tube_fibre_side: need radius > 0, requested side > 0, 0 < alpha < 90"
                             " deg");
  const double c = 2.0 * pi * radius / (2.0 * std::sin(alpha)); // side = c / N
  const double x = c / requested;
  int best = 1;
  double best_err = std::abs(c - requested);
  for (int n : {static_cast<int>(std::floor(x)), static_cast<int>(std::ceil(x))}) {
    if (n < 1)
      continue;
    const double err = std::abs(c / n - requested);
    if (err < best_err) {
      best = n;
      best_err = err;
    }
  }
  if (n_around)
    *n_around = best;
  return c / best;
}

void cut_lattice(FibreLattice& lat, std::vector<bool>& keep, const std::function<bool(int)>& beyond,
                 const std::function<bool(int)>& on_boundary,
                 const std::function<Eigen::Vector2d(int in, int out)>& crossing) {
  const int n0 = lat.size();
  std::vector<char> out_of(static_cast<std::size_t>(n0));
  for (int v = 0; v < n0; ++v) {
    out_of[static_cast<std::size_t>(v)] = beyond(v);
    if (out_of[static_cast<std::size_t>(v)])
      keep[static_cast<std::size_t>(v)] = false;
  }
  for (auto& fam : lat.families) {
    std::vector<Bond> bonds;
    std::vector<double> d_f0;
    for (std::size_t b = 0; b < fam.bonds.size(); ++b) {
      int a = fam.bonds[b][0], c = fam.bonds[b][1];
      const bool out_a = out_of[static_cast<std::size_t>(a)],
                 out_c = out_of[static_cast<std::size_t>(c)];
      if (out_a && out_c)
        continue;
      if (out_a || out_c) {
        const int in = out_a ? c : a, out = out_a ? a : c;
        if (on_boundary(in))
          continue;
        const Eigen::Vector2d q = crossing(in, out);
        const int v = lat.size();
        lat.uv.push_back(q);
        lat.row.push_back(lat.row[static_cast<std::size_t>(out)]);
        keep.push_back(true);
        (out_a ? a : c) = v;
      }
      bonds.push_back({a, c});
      d_f0.push_back(fam.d_f0[b]);
    }
    fam.bonds = std::move(bonds);
    fam.d_f0 = std::move(d_f0);
  }
}

} // namespace mesowall::dpd::mesh
