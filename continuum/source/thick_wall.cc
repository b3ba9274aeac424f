/// @file thick_wall.cc
/// @brief Exact axisymmetric incompressible thick-wall tube (conventions §4.2).

#include "mesowall/continuum/thick_wall.h"

#include "mesowall/continuum/material/root_finding.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::continuum {

namespace {
constexpr double pi = 3.14159265358979323846;

RootOptions options(bool warm, double scale) {
  RootOptions o;
  o.initial_log_step = warm ? 1e-3 : 0.02;
  o.x_min = 1e-6 * scale;
  o.x_max = 1e3 * scale;
  return o;
}

/// Legendre P_n(x) and its derivative P_n'(x) (|x| < 1) by the three-term recurrence.
void legendre(int n, double x, double& pn, double& dpn) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  pn = n == 1 ? x : p1;
  const double pm = n == 1 ? 1.0 : p0;
  dpn = n * (x * pn - pm) / (x * x - 1.0);
}
} // namespace

void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  if (n < 1)
    throw std::invalid_argument("gauss_legendre: n must be >= 1");
  nodes.assign(static_cast<std::size_t>(n), 0.0);
  weights.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(pi * (i + 0.75) / (n + 0.5)), pn = 0.0, dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      legendre(n, x, pn, dp);
      const double dx = pn / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16)
        break;
    }
    // Recompute the derivative at the converged node.
    legendre(n, x, pn, dp);
    nodes[static_cast<std::size_t>(i)] = -x;
    weights[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

ThickWallTube::ThickWallTube(GohMaterial material, double R, double H, int n_points)
    : material_(std::move(material))
    , R_(R)
    , H_(H)
    , R_in_(R - 0.5 * H)
    , R_out_(R + 0.5 * H) {
  if (!(R > 0.0) || !(H > 0.0) || !(H < 2.0 * R))
    throw std::invalid_argument("ThickWallTube: need R > 0 and 0 < H < 2R");
  if (n_points < 1)
    throw std::invalid_argument("ThickWallTube: n_points must be >= 1");
  gauss_legendre(n_points, nodes_, weights_);
  for (std::size_t q = 0; q < nodes_.size(); ++q) {
    nodes_[q] = 0.5 * (R_in_ + R_out_) + 0.5 * H_ * nodes_[q];
    weights_[q] *= 0.5 * H_;
  }
}

TubeState ThickWallTube::state(double r_in, double lambda_z) const {
  if (!(r_in > 0.0) || !(lambda_z > 0.0)) {
    std::ostringstream os;
    os << "ThickWallTube::state: need r_in > 0 and lambda_z > 0 (got " << r_in << ", " << lambda_z
       << ")";
    throw std::invalid_argument(os.str());
  }
  double P = 0.0, f = 0.0;
  const double r_in2 = r_in * r_in, Rin2 = R_in_ * R_in_;
  for (std::size_t q = 0; q < nodes_.size(); ++q) {
    const double rho = nodes_[q];
    const double r2 = r_in2 + (rho * rho - Rin2) / lambda_z;
    const double lt = std::sqrt(r2) / rho;
    const Eigen::Vector3d s =
        material_.stress_hat(Eigen::Vector3d(1.0 / (lt * lambda_z), lt, lambda_z));
    // dr = ρ dρ / (λz r): P = ∫ (σ̂θ − σ̂r) ρ/(λz r²) dρ, f = π ∫ (2σ̂z − σ̂θ − σ̂r) ρ/λz dρ.
    const double jac = weights_[q] * rho / lambda_z;
    P += jac * (s(1) - s(0)) / r2;
    f += jac * (2.0 * s(2) - s(1) - s(0));
  }
  TubeState st;
  st.pressure = P;
  st.lambda_z = lambda_z;
  st.r_in = r_in;
  st.r_out = std::sqrt(r_in2 + (R_out_ * R_out_ - Rin2) / lambda_z);
  st.r_mid = 0.5 * (st.r_in + st.r_out);
  st.thickness = st.r_out - st.r_in;
  st.lambda_theta = st.r_mid / R_;
  st.outer_diameter = 2.0 * st.r_out;
  st.axial_force_closed = pi * f;
  st.axial_force_wall = st.axial_force_closed + pi * r_in2 * P;
  return st;
}

double ThickWallTube::inner_radius(double lambda_z, double P, double r_in_guess,
                                   int* n_eval) const {
  const bool warm = r_in_guess > 0.0;
  auto g = [&](double r_in) { return state(r_in, lambda_z).pressure - P; };
  std::ostringstream what;
  what << "thick-wall tube, pressure balance (P = " << P << " kPa, lambda_z = " << lambda_z << ")";
  return solve_increasing(g, warm ? r_in_guess : R_in_, what.str(), options(warm, R_), n_eval);
}

TubeState ThickWallTube::solve_axial(double P, double (*quantity)(const TubeState&), double value,
                                     const TubeState* guess, const char* what) const {
  // For each trial r_in the axial condition is solved for λz, then r_in from the pressure
  // (avoids the limit point of the inflation at fixed λz that open tubes do not have).
  int n_eval = 0;
  double lz = guess ? guess->lambda_z : 1.0;
  bool warm = guess != nullptr;
  auto axial_stretch = [&](double r_in) {
    auto q = [&](double z) { return quantity(state(r_in, z)) - value; };
    std::ostringstream os;
    os << "thick-wall tube, " << what << ", axial balance (r_in = " << r_in << " mm, target "
       << value << " mN)";
    lz = solve_increasing(q, lz, os.str(), options(warm, 1.0), &n_eval);
    warm = true;
    return lz;
  };
  auto pressure = [&](double r_in) { return state(r_in, axial_stretch(r_in)).pressure - P; };
  std::ostringstream os;
  os << "thick-wall tube, " << what << ", pressure balance (P = " << P << " kPa)";
  const double r_in = solve_increasing(pressure, guess ? guess->r_in : R_in_, os.str(),
                                       options(guess != nullptr, R_), &n_eval);
  TubeState s = state(r_in, axial_stretch(r_in));
  s.n_evaluations = n_eval;
  return s;
}

namespace {
double wall_force(const TubeState& s) {
  return s.axial_force_wall;
}
double closed_force(const TubeState& s) {
  return s.axial_force_closed;
}
} // namespace

TubeState ThickWallTube::solve_open(double P, const TubeState* guess) const {
  return solve_axial(P, wall_force, 0.0, guess, "open ends");
}

TubeState ThickWallTube::solve_wall_force(double N, double P, const TubeState* guess) const {
  return solve_axial(P, wall_force, N, guess, "prescribed wall axial force");
}

TubeState ThickWallTube::solve_force(double f_closed, double P, const TubeState* guess) const {
  return solve_axial(P, closed_force, f_closed, guess, "prescribed closed-vessel axial force");
}

TubeState ThickWallTube::solve_stretch(double lambda_z, double P, const TubeState* guess) const {
  int n_eval = 0;
  const double r_in = inner_radius(lambda_z, P, guess ? guess->r_in : -1.0, &n_eval);
  TubeState s = state(r_in, lambda_z);
  s.n_evaluations = n_eval;
  return s;
}

Table ThickWallTube::sweep_pressure(const std::vector<double>& pressures, double lambda_z,
                                    bool closed_vessel_force) const {
  Table t;
  t.columns = tube_table_columns("P_kPa");
  TubeState last;
  bool have = false;
  for (double P : pressures) {
    const TubeState s = lambda_z > 0.0 ? solve_stretch(lambda_z, P, have ? &last : nullptr)
                                       : solve_open(P, have ? &last : nullptr);
    t.add_row(tube_table_row(P, s, closed_vessel_force));
    last = s;
    have = true;
  }
  return t;
}

Table ThickWallTube::sweep_axial_force(double P, const std::vector<double>& forces,
                                       bool closed_vessel_force) const {
  Table t;
  t.columns = tube_table_columns("F_mN");
  TubeState last;
  bool have = false;
  for (double f : forces) {
    const TubeState s = closed_vessel_force ? solve_force(f, P, have ? &last : nullptr)
                                            : solve_wall_force(f, P, have ? &last : nullptr);
    t.add_row(tube_table_row(f, s, closed_vessel_force));
    last = s;
    have = true;
  }
  return t;
}

} // namespace mesowall::continuum
