/// @file membrane.cc
/// @brief Thin-wall references (conventions §4.1): GOH membrane law and the tube / sheet solvers.

#include "mesowall/continuum/membrane.h"

#include "mesowall/continuum/material/root_finding.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::continuum {

namespace {
constexpr double pi = 3.14159265358979323846;

void check_geometry(const char* who, double a, double b, double H) {
  if (!(a > 0.0) || !(b > 0.0) || !(H > 0.0)) {
    std::ostringstream os;
    os << who << ": dimensions must be positive (got " << a << ", " << b << ", H = " << H << ")";
    throw std::invalid_argument(os.str());
  }
}

RootOptions cold_options() {
  return RootOptions();
}
RootOptions warm_options() {
  RootOptions o;
  o.initial_log_step = 1e-3;
  return o;
}
} // namespace

// ------------------------------------------------------------------------------ GOH membrane

GohMembraneLaw::GohMembraneLaw(GohMaterial material, double H, Frame frame)
    : material_(std::move(material))
    , H_(H)
    , frame_(frame) {
  if (!(H > 0.0))
    throw std::invalid_argument("GohMembraneLaw: thickness H must be > 0");
}

Eigen::Vector3d GohMembraneLaw::principal(double l1, double l2) const {
  const double l3 = 1.0 / (l1 * l2);
  return frame_ == Frame::tube ? Eigen::Vector3d(l3, l1, l2) : Eigen::Vector3d(l1, l2, l3);
}

Eigen::Vector2d GohMembraneLaw::tensions(double l1, double l2) const {
  const Eigen::Vector3d s = material_.stress_hat(principal(l1, l2));
  const double h = thickness(l1, l2);
  if (frame_ == Frame::tube)
    return Eigen::Vector2d(s(1) - s(0), s(2) - s(0)) * h;
  return Eigen::Vector2d(s(0) - s(2), s(1) - s(2)) * h;
}

double GohMembraneLaw::thickness(double l1, double l2) const {
  return H_ / (l1 * l2);
}

// ------------------------------------------------------------------------------ tube

TubeState membrane_tube_state(const MembraneLaw& law, double R, double lambda_theta,
                              double lambda_z) {
  TubeState s;
  const Eigen::Vector2d T = law.tensions(lambda_theta, lambda_z);
  s.lambda_theta = lambda_theta;
  s.lambda_z = lambda_z;
  s.thickness = law.thickness(lambda_theta, lambda_z);
  s.r_mid = R * lambda_theta;
  s.r_in = s.r_mid - 0.5 * s.thickness;
  s.r_out = s.r_mid + 0.5 * s.thickness;
  s.outer_diameter = 2.0 * s.r_out;
  s.pressure = T(0) / s.r_in;
  s.axial_force_wall = 2.0 * pi * s.r_mid * T(1);
  s.axial_force_closed = s.axial_force_wall - pi * s.r_in * s.r_in * s.pressure;
  return s;
}

namespace {

/// λθ at λz balancing the hoop equation σθθ h = P r_in.
double hoop_lambda_theta(const MembraneLaw& law, double R, double lambda_z, double P, double guess,
                         bool warm, int* n_eval) {
  auto g = [&](double lt) {
    const Eigen::Vector2d T = law.tensions(lt, lambda_z);
    const double r_in = R * lt - 0.5 * law.thickness(lt, lambda_z);
    return T(0) - P * r_in;
  };
  std::ostringstream what;
  what << "membrane tube hoop equation at prescribed lambda_z = " << lambda_z << " (P = " << P
       << " kPa; no sign change means no equilibrium at this stretch: limit point)";
  return solve_increasing(g, guess, what.str(), warm ? warm_options() : cold_options(), n_eval);
}

/// Which axial resultant a tube mode prescribes.
enum class Axial { wall, closed };

/// State at pressure P with the prescribed axial resultant `value`: for each trial λθ the axial
/// condition is solved for λz (always solvable: the axial tension grows with λz), then λθ is found
/// from the hoop equation. (This order avoids the limit point of the hoop equation at fixed λz,
/// e.g. of a neo-Hookean tube, which the open tube does not have.)
TubeState solve_axial(const MembraneLaw& law, double R, double P, Axial axial, double value,
                      const TubeState* guess, const char* what) {
  int n_eval = 0;
  double lz = guess ? guess->lambda_z : 1.0;
  bool warm = guess != nullptr;
  auto axial_stretch = [&](double lt) {
    auto q = [&](double z) {
      const TubeState s = membrane_tube_state(law, R, lt, z);
      return (axial == Axial::wall ? s.axial_force_wall
                                   : s.axial_force_wall - pi * s.r_in * s.r_in * P) -
             value;
    };
    std::ostringstream os;
    os << "membrane tube, " << what << ", axial balance (P = " << P << " kPa, lambda_theta = " << lt
       << ", target " << value << " mN)";
    lz = solve_increasing(q, lz, os.str(), warm ? warm_options() : cold_options(), &n_eval);
    warm = true;
    return lz;
  };
  auto hoop = [&](double lt) {
    const double z = axial_stretch(lt);
    const Eigen::Vector2d T = law.tensions(lt, z);
    return T(0) - P * (R * lt - 0.5 * law.thickness(lt, z));
  };
  std::ostringstream os;
  os << "membrane tube, " << what << ", hoop balance (P = " << P << " kPa)";
  const double lt = solve_increasing(hoop, guess ? guess->lambda_theta : 1.0, os.str(),
                                     guess ? warm_options() : cold_options(), &n_eval);
  TubeState s = membrane_tube_state(law, R, lt, axial_stretch(lt));
  s.pressure = P;
  s.axial_force_closed = s.axial_force_wall - pi * s.r_in * s.r_in * P;
  s.n_evaluations = n_eval;
  return s;
}

} // namespace

TubeState solve_tube_open(const MembraneLaw& law, double R, double H, double P,
                          const TubeState* guess) {
  check_geometry("solve_tube_open", R, R, H);
  return solve_axial(law, R, P, Axial::wall, 0.0, guess, "open ends");
}

TubeState solve_tube_wall_force(const MembraneLaw& law, double R, double H, double N, double P,
                                const TubeState* guess) {
  check_geometry("solve_tube_wall_force", R, R, H);
  return solve_axial(law, R, P, Axial::wall, N, guess, "prescribed wall axial force");
}

TubeState solve_tube_force(const MembraneLaw& law, double R, double H, double f_closed, double P,
                           const TubeState* guess) {
  check_geometry("solve_tube_force", R, R, H);
  return solve_axial(law, R, P, Axial::closed, f_closed, guess,
                     "prescribed closed-vessel axial force");
}

TubeState solve_tube_stretch(const MembraneLaw& law, double R, double H, double lambda_z, double P,
                             const TubeState* guess) {
  check_geometry("solve_tube_stretch", R, lambda_z, H);
  int n_eval = 0;
  const double lt = hoop_lambda_theta(law, R, lambda_z, P, guess ? guess->lambda_theta : 1.0,
                                      guess != nullptr, &n_eval);
  TubeState s = membrane_tube_state(law, R, lt, lambda_z);
  s.pressure = P;
  s.axial_force_closed = s.axial_force_wall - pi * s.r_in * s.r_in * P;
  s.n_evaluations = n_eval;
  return s;
}

// ------------------------------------------------------------------------------ sheet

SheetState solve_sheet(const MembraneLaw& law, double Lx, double Ly, double H, double F,
                       const SheetState* guess, double x_share, double y_share) {
  if (!(x_share >= 0.0) || !(y_share >= 0.0))
    throw std::invalid_argument("solve_sheet: edge force shares must be >= 0");
  const double Fx = x_share * F, Fy = y_share * F;
  check_geometry("solve_sheet", Lx, Ly, H);
  int n_eval = 0;
  double ly = guess ? guess->lambda_y : 1.0;
  bool warm = guess != nullptr;
  auto inner = [&](double lx) {
    auto g = [&](double y) { return law.tensions(lx, y)(1) * Lx * lx - Fy; };
    std::ostringstream what;
    what << "membrane sheet, y balance (F = " << F << " mN, lambda_x = " << lx << ")";
    ly = solve_increasing(g, ly, what.str(), warm ? warm_options() : cold_options(), &n_eval);
    warm = true;
    return ly;
  };
  auto h = [&](double lx) {
    const double y = inner(lx);
    return law.tensions(lx, y)(0) * Ly * y - Fx;
  };
  std::ostringstream what;
  what << "membrane sheet, x balance (F = " << F << " mN)";
  const double lx = solve_increasing(h, guess ? guess->lambda_x : 1.0, what.str(),
                                     guess ? warm_options() : cold_options(), &n_eval);
  SheetState s;
  s.force = F;
  s.lambda_x = lx;
  s.lambda_y = inner(lx);
  s.thickness = law.thickness(s.lambda_x, s.lambda_y);
  const Eigen::Vector2d T = law.tensions(s.lambda_x, s.lambda_y);
  s.tension_x = T(0);
  s.tension_y = T(1);
  s.n_evaluations = n_eval;
  return s;
}

// ------------------------------------------------------------------------------ tables

std::vector<std::string> tube_table_columns(const std::string& load_column) {
  return {load_column, "lambda_theta", "lambda_z", "outer_diameter_mm",   "axial_force_mN",
          "r_in_mm",   "thickness_mm", "r_out_mm", "axial_force_wall_mN", "axial_force_closed_mN"};
}

std::vector<double> tube_table_row(double load, const TubeState& s, bool closed_vessel_force) {
  return {load,
          s.lambda_theta,
          s.lambda_z,
          s.outer_diameter,
          closed_vessel_force ? s.axial_force_closed : s.axial_force_wall,
          s.r_in,
          s.thickness,
          s.r_out,
          s.axial_force_wall,
          s.axial_force_closed};
}

Table sweep_tube_pressure(const MembraneLaw& law, double R, double H,
                          const std::vector<double>& pressures, double lambda_z,
                          bool closed_vessel_force) {
  Table t;
  t.columns = tube_table_columns("P_kPa");
  TubeState last;
  bool have = false;
  for (double P : pressures) {
    const TubeState s = lambda_z > 0.0
                            ? solve_tube_stretch(law, R, H, lambda_z, P, have ? &last : nullptr)
                            : solve_tube_open(law, R, H, P, have ? &last : nullptr);
    t.add_row(tube_table_row(P, s, closed_vessel_force));
    last = s;
    have = true;
  }
  return t;
}

Table sweep_tube_axial_force(const MembraneLaw& law, double R, double H, double P,
                             const std::vector<double>& forces, bool closed_vessel_force) {
  Table t;
  t.columns = tube_table_columns("F_mN");
  TubeState last;
  bool have = false;
  for (double f : forces) {
    const TubeState s = closed_vessel_force
                            ? solve_tube_force(law, R, H, f, P, have ? &last : nullptr)
                            : solve_tube_wall_force(law, R, H, f, P, have ? &last : nullptr);
    t.add_row(tube_table_row(f, s, closed_vessel_force));
    last = s;
    have = true;
  }
  return t;
}

Table sweep_sheet(const MembraneLaw& law, double Lx, double Ly, double H,
                  const std::vector<double>& forces, double x_share, double y_share) {
  Table t;
  t.columns = {"F_mN", "lambda_x", "lambda_y", "thickness_mm"};
  SheetState last;
  bool have = false;
  for (double F : forces) {
    const SheetState s = solve_sheet(law, Lx, Ly, H, F, have ? &last : nullptr, x_share, y_share);
    t.add_row({F, s.lambda_x, s.lambda_y, s.thickness});
    last = s;
    have = true;
  }
  return t;
}

} // namespace mesowall::continuum
