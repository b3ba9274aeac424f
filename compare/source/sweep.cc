/// @file sweep.cc
/// @brief The verification sweep (sweep.h; parameter space and goals in
/// docs/verification-sweep.md).

#include "mesowall/compare/sweep.h"

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/case_run.h"
#include "mesowall/compare/pipeline/ranks.h"
#include "mesowall/compare/pipeline/scheduler.h"
#include "mesowall/compare/report/report.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/membrane.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

namespace fs = std::filesystem;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

/// splitmix64: a fixed, platform-independent stream (std::uniform_real_distribution is not
/// specified bit for bit across standard libraries).
class Stream {
 public:
  explicit Stream(std::uint64_t seed)
      : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * ((next() >> 11) * 0x1.0p-53); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int pick(int n) { return std::min(n - 1, static_cast<int>(uniform(0.0, n))); }

 private:
  std::uint64_t s_;
};

constexpr double exponent_limit = sweep_exponent_limit;

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

/// The drawn parameters of one case before the load is sized.
struct Draw {
  bool tube = true;
  bool wlc_pow = false;
  bool four_fibre = false;
  double alpha = 30.0;
  double R = 1.0, H = 0.1, L = 3.0, W = 10.0, l0 = 0.3;
  double mu0 = 10.0;
  dpd::FibreLaw diag, circ, axial;
  std::string axial_condition = "open";
  double lambda_z = 1.0; ///< fixed_stretch
  double target = 1.5;
  double kappa = 0.0;                  ///< GOH dispersion of every family
  double x_share = 1.0, y_share = 1.0; ///< sheet: edge force shares (planar biaxial protocol)
};

std::string case_text(const Draw& d, const std::string& name, const std::string& protocol,
                      double max_load, double fixed_pressure, int refinement) {
  std::ostringstream p;
  p << "# Drawn by mesowall sweep (docs/verification-sweep.md); every entry not set is the "
       "default.\n";
  p << "set name = " << name << "\n";
  p << "set models = dpd, membrane" << (d.wlc_pow ? ", cauchy_born" : "")
    << (d.tube ? ", thickwall, fe" : "") << "\n";
  p << "subsection geometry\n";
  p << "  set kind = " << (d.tube ? "tube" : "sheet") << "\n";
  if (d.tube) {
    p << "  set radius = " << num(d.R) << " mm\n";
    p << "  set length = " << num(d.L) << " mm\n";
  } else {
    p << "  set length = " << num(d.L) << " mm\n";
    p << "  set width = " << num(d.W) << " mm\n";
  }
  p << "  set thickness = " << num(d.H) << " mm\nend\n";
  p << "subsection material\n";
  p << "  set fibre layout = " << (d.four_fibre ? "four_fibre" : "two_fibre") << "\n";
  p << "  set mu0 = " << num(d.mu0) << " kPa\n";
  p << "  set alpha = " << num(d.alpha) << " deg\n";
  if (d.kappa > 0.0)
    p << "  set kappa = " << num(d.kappa) << "\n";
  auto family = [&](const char* sub, const dpd::FibreLaw& f) {
    p << "  subsection " << sub << "\n    set k1 = " << num(f.k1)
      << " kPa\n    set k2 = " << num(f.k2) << "\n  end\n";
  };
  family("diagonal fibres", d.diag);
  if (d.four_fibre) {
    family("circumferential fibres", d.circ);
    family("axial fibres", d.axial);
  }
  p << "end\n";
  p << "subsection dpd\n";
  p << "  set matrix model = " << (d.wlc_pow ? "wlc_pow" : "neo_hookean") << "\n";
  p << "  set l0 = " << num(d.l0) << " mm\n";
  p << "  set refinement = " << refinement << "\n";
  p << "  set max iterations = 200\nend\n";
  p << "subsection loading\n";
  p << "  set protocol = " << protocol << "\n";
  p << "  set max load = " << num(max_load) << (protocol == "pressure" ? " kPa" : " mN") << "\n";
  p << "  set steps = 5\n";
  if (!d.tube && (d.x_share != 1.0 || d.y_share != 1.0))
    p << "  set x edge force share = " << num(d.x_share)
      << "\n  set y edge force share = " << num(d.y_share) << "\n";
  if (d.axial_condition == "fixed_stretch")
    p << "  set axial stretch = " << num(d.lambda_z) << "\n";
  if (d.axial_condition == "axial_force")
    p << "  set fixed pressure = " << num(fixed_pressure) << " kPa\n";
  p << "end\n";
  p << "subsection comparison\n  set reference = " << (d.wlc_pow ? "cauchy_born" : "membrane")
    << "\nend\n";
  return p.str();
}

/// Largest fibre exponent k2 E^2 over the families at in-plane stretches (l1 = circumferential
/// / x, l2 = axial / y; incompressible), E = kappa (I1 - 3) + (1 - 3 kappa)(I4 - 1).
double fibre_exponent(const Draw& d, double l1, double l2) {
  const double a = d.alpha * pi / 180.0;
  const double i1 = l1 * l1 + l2 * l2 + 1.0 / (l1 * l1 * l2 * l2);
  auto s = [&](const dpd::FibreLaw& f, double i4) {
    const double E = d.kappa * (i1 - 3.0) + (1.0 - 3.0 * d.kappa) * (i4 - 1.0);
    return E > 0.0 ? f.k2 * E * E : 0.0;
  };
  double m = s(d.diag, l1 * l1 * std::sin(a) * std::sin(a) + l2 * l2 * std::cos(a) * std::cos(a));
  if (d.four_fibre)
    m = std::max({m, s(d.circ, l1 * l1), s(d.axial, l2 * l2)});
  return m;
}

/// Smallest load in (0, inf) at which progress(load) >= 1 (progress increasing in the load), by
/// doubling from `scale` and bisection; a load at which the membrane solve fails counts as past.
double size_load(double scale, const std::function<double(double)>& progress) {
  auto past = [&](double x) {
    try {
      const double v = progress(x);
      return !std::isfinite(v) || v >= 1.0;
    } catch (const std::exception&) {
      return true;
    }
  };
  double lo = 0.0, hi = scale;
  for (int k = 0; k < 80 && !past(hi); ++k) {
    lo = hi;
    hi *= 2.0;
  }
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (past(mid) ? hi : lo) = mid;
  }
  return lo > 0.0 ? lo : 0.5 * hi;
}

SweepSample draw_one(Stream& rng, int index) {
  Draw d;
  d.tube = rng.chance(0.8);
  d.wlc_pow = rng.chance(0.5);
  d.four_fibre = rng.chance(0.25);
  d.alpha = rng.uniform(5.0, 85.0);
  d.mu0 = rng.log_uniform(1.0, 50.0);
  auto draw_law = [&]() {
    return dpd::FibreLaw{d.mu0 * rng.log_uniform(0.1, 1000.0), rng.log_uniform(0.01, 600.0)};
  };
  d.diag = draw_law();
  if (d.four_fibre) {
    d.circ = draw_law();
    d.axial = draw_law();
  }
  d.target = rng.uniform(1.2, 1.8);
  if (d.tube) {
    d.R = rng.log_uniform(0.5, 5.0);
    d.H = d.R / rng.log_uniform(5.0, 50.0);
    d.L = 3.0 * d.R;
    d.l0 = 2.0 * pi * d.R / 20.0; // the paper's resolution: 20 particles around
    const int a = rng.pick(3);
    d.axial_condition = a == 0 ? "open" : a == 1 ? "fixed_stretch" : "axial_force";
    d.lambda_z = rng.uniform(1.0, 1.5);
  } else {
    d.W = d.L = 10.0;
    d.H = d.W / rng.log_uniform(10.0, 100.0);
    d.l0 = d.W / 20.0;
    d.axial_condition = "edge_force";
  }
  // last draw of the case's stream, so that the draws above are those of the space without it
  d.kappa = rng.chance(0.25) ? rng.uniform(0.02, 0.25) : 0.0;
  const int biaxial = rng.pick(3); // sheets: 1:1, 1:0.5, 0.5:1
  if (!d.tube && biaxial > 0)
    (biaxial == 1 ? d.y_share : d.x_share) = 0.5;

  SweepSample s;
  s.index = index;
  {
    std::ostringstream n;
    n << "sweep_" << std::setw(4) << std::setfill('0') << index;
    s.name = n.str();
  }
  s.axial = d.axial_condition;
  // A provisional case gives the continuum material exactly as the runner builds it.
  Case base = parse_case_string(
      case_text(d, s.name, d.tube ? "pressure" : "edge_force", 1.0, 0.0, 0), s.name + ".prm");
  const continuum::GohMembraneLaw law(continuum::GohMaterial(base.goh_parameters()), d.H,
                                      d.tube ? continuum::GohMembraneLaw::Frame::tube
                                             : continuum::GohMembraneLaw::Frame::sheet);
  const double scale = d.mu0 * d.H / d.R;
  std::string protocol = "pressure";
  double max_load = 0.0, fixed_pressure = 0.0;
  // Progress towards the case's limit: the largest principal log strain (in-plane or through the
  // thickness, lambda_3 = 1 / (l1 l2)) against ln(target), or the fibre exponent against its limit.
  auto strain = [&](double l1, double l2) {
    const double e1 = std::abs(std::log(l1)), e2 = std::abs(std::log(l2));
    return std::max({e1, e2, std::abs(std::log(l1 * l2))});
  };
  const double ln_target = std::log(d.target);
  auto limit = [&](double l1, double l2) {
    return std::max(strain(l1, l2) / ln_target, fibre_exponent(d, l1, l2) / exponent_limit);
  };
  if (!d.tube) {
    protocol = "edge_force";
    max_load = size_load(d.mu0 * d.H * d.W, [&](double F) {
      const auto st = continuum::solve_sheet(law, d.W, d.L, d.H, F, nullptr, d.x_share, d.y_share);
      return limit(st.lambda_x, st.lambda_y);
    });
  } else if (d.axial_condition == "open") {
    max_load = size_load(scale, [&](double P) {
      const auto st = continuum::solve_tube_open(law, d.R, d.H, P);
      return limit(st.lambda_theta, st.lambda_z);
    });
  } else if (d.axial_condition == "fixed_stretch") {
    // the held stretch itself stays well inside the limits at P = 0 (halved towards 1 until so)
    // (a stretch without a membrane equilibrium at P = 0 is halved as well)
    for (int k = 0; k < 20; ++k) {
      try {
        const auto st = continuum::solve_tube_stretch(law, d.R, d.H, d.lambda_z, 0.0);
        if (limit(st.lambda_theta, d.lambda_z) < 0.6)
          break;
      } catch (const std::exception&) {
      }
      d.lambda_z = 1.0 + 0.5 * (d.lambda_z - 1.0);
    }
    max_load = size_load(scale, [&](double P) {
      const auto st = continuum::solve_tube_stretch(law, d.R, d.H, d.lambda_z, P);
      return limit(st.lambda_theta, st.lambda_z);
    });
  } else {
    protocol = "axial_force";
    fixed_pressure = size_load(scale, [&](double P) {
      const auto st = continuum::solve_tube_open(law, d.R, d.H, P);
      return 2.0 * limit(st.lambda_theta, st.lambda_z);
    });
    const auto st0 = continuum::solve_tube_open(law, d.R, d.H, fixed_pressure);
    max_load = size_load(d.mu0 * d.H * d.R, [&](double F) {
      const auto st = continuum::solve_tube_wall_force(law, d.R, d.H, F, fixed_pressure, &st0);
      return limit(st.lambda_theta, st.lambda_z);
    });
  }
  s.target = d.target;
  s.prm_text = case_text(d, s.name, protocol, max_load, fixed_pressure, 0);
  s.c = parse_case_string(s.prm_text, s.name + ".prm");
  return s;
}

/// "converged", "physical_limit" or "failed" from a DPD model run.
std::string classify(const ModelResult* r) {
  if (!r)
    return "failed";
  if (r->ok())
    return "converged";
  const std::string& m = r->message;
  if (m.find("outside the domain") != std::string::npos ||
      m.find("exponent cap") != std::string::npos || m.find("beyond") != std::string::npos)
    return "physical_limit";
  return "failed";
}

/// Relative error of column q of `a` against `ref` at each row of `a` (NaN where the reference
/// has no value).
std::vector<double> errors_at_rows(const Table& a, const Table& ref, const std::string& q) {
  std::vector<double> out;
  const int ca = a.find(q), cr = ref.find(q);
  if (ca < 0 || cr < 0 || a.columns.empty())
    return out;
  const auto xr = ref.column(ref.columns[0]);
  const auto yr = ref.column(q);
  for (const auto& row : a.rows) {
    const double yref = interpolate(xr, yr, row[0]);
    const double y = row[static_cast<std::size_t>(ca)];
    out.push_back(std::isfinite(yref) && yref != 0.0 ? std::abs(y - yref) / std::abs(yref)
                                                     : nan_value);
  }
  return out;
}

double max_finite(const std::vector<double>& v) {
  double m = nan_value;
  for (double x : v)
    if (std::isfinite(x))
      m = std::isfinite(m) ? std::max(m, x) : x;
  return m;
}

SweepStatistic statistic(const std::vector<double>& v) {
  SweepStatistic s;
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x))
      f.push_back(x);
  s.n = static_cast<int>(f.size());
  if (f.empty())
    return s;
  s.median = percentile(f, 0.5);
  s.p95 = percentile(f, 0.95);
  s.max = *std::max_element(f.begin(), f.end());
  return s;
}

std::string pct(double v) {
  if (!std::isfinite(v))
    return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(v < 0.0001 ? 4 : 2) << 100.0 * v << " %";
  return s.str();
}

std::string csv_escape(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n' || ch == '"')
      ch = ';';
  return s;
}

} // namespace

double percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty())
    return nan_value;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

std::vector<SweepSample> draw_sweep_cases(const SweepOptions& o) {
  Stream rng(o.seed);
  std::vector<SweepSample> out;
  out.reserve(static_cast<std::size_t>(std::max(0, o.n_cases)));
  for (int k = 1; k <= o.n_cases; ++k) {
    // Each case draws from its own sub-stream, so case k does not depend on how many draws the
    // cases before it needed.
    Stream sub(rng.next());
    out.push_back(draw_one(sub, k));
  }
  return out;
}

void summarise_sweep(SweepResult& r) {
  r.n_converged = r.n_physical_limit = r.n_failed = r.n_not_falling = r.n_fe_over = 0;
  std::vector<double> e[2], ef[2], od, lz;
  for (const auto& c : r.cases) {
    if (c.status == "converged")
      ++r.n_converged;
    else if (c.status == "physical_limit")
      ++r.n_physical_limit;
    else
      ++r.n_failed;
    if (c.status == "converged") {
      for (int q = 0; q < 2; ++q)
        e[q].push_back(c.err[q]);
      if (c.status_fine == "converged") {
        for (int q = 0; q < 2; ++q)
          ef[q].push_back(c.err_fine[q]);
        if (!c.error_falls)
          ++r.n_not_falling;
      }
    }
    if (c.fe_status == "ok") {
      od.push_back(c.fe_err_od);
      lz.push_back(c.fe_err_lz);
      if (std::max(c.fe_err_od, c.fe_err_lz) > SweepGoals{}.fe)
        ++r.n_fe_over;
    }
  }
  for (int q = 0; q < 2; ++q) {
    r.err[q] = statistic(e[q]);
    r.err_fine[q] = statistic(ef[q]);
  }
  r.fe_od = statistic(od);
  r.fe_lz = statistic(lz);
}

namespace {

/// Writes each drawn case as a case file and returns the cases to run: every draw at the paper's
/// resolution, then (with o.refine) its DPD alone at 4x the particles, named <case>_r1.
std::vector<Case> sweep_case_list(const std::vector<SweepSample>& samples, const SweepOptions& o,
                                  const fs::path& dir) {
  std::vector<Case> cases;
  for (const auto& s : samples) {
    if (world_rank() == 0) // under mpirun every rank draws the same cases; rank 0 writes them
      std::ofstream(dir / "cases" / (s.name + ".prm")) << s.prm_text;
    Case c = s.c;
    if (!o.fe)
      c.models.erase(std::remove(c.models.begin(), c.models.end(), Model::fe), c.models.end());
    cases.push_back(c);
  }
  if (o.refine)
    for (const auto& s : samples) {
      Case f = s.c;
      f.name = s.name + "_r1";
      f.geometry.refinement = 1;
      f.models = {Model::dpd};
      cases.push_back(f);
    }
  return cases;
}

/// Status, cause, cost and the errors of one DPD run against the reference (max over the path
/// and per reported load) for the two stretches q.
void judge_dpd(const ModelResult* d, const ModelResult* ref, const std::string (&q)[2],
               std::string& status, std::string& cause, double& cpu, long& n_particles,
               int& iterations, double (&err)[2], std::vector<double> (&at)[2]) {
  status = classify(d);
  cause = d && !d->ok() ? d->message : (d ? "" : "DPD not run");
  if (d && d->ok() && !d->warning.empty())
    cause = "warning: " + d->warning;
  if (d) {
    cpu = d->cpu_seconds;
    n_particles = d->n_particles;
    for (int it : d->iterations)
      iterations += it;
  }
  for (int i = 0; i < 2; ++i) {
    err[i] = nan_value;
    if (d && ref && ref->ok() && !d->table.rows.empty()) {
      at[i] = errors_at_rows(d->table, ref->table, q[i]);
      err[i] = max_finite(at[i]);
    }
  }
}

/// The FE against the thick wall (tubes): outer diameter and lambda_z, max over the path.
void judge_fe(const CaseRun& run, SweepCaseResult& c) {
  const ModelResult* fe = run.find(Model::fe);
  const ModelResult* tw = run.find(Model::thickwall);
  c.fe_status = fe ? fe->status : "not run";
  if (fe) {
    c.cpu_fe = fe->cpu_seconds;
    if (!fe->ok())
      c.cause += (c.cause.empty() ? "" : "; ") + std::string("FE: ") + fe->message;
  }
  if (fe && fe->ok() && tw && tw->ok()) {
    c.fe_err_od = max_finite(errors_at_rows(fe->table, tw->table, "outer_diameter_mm"));
    c.fe_err_lz = max_finite(errors_at_rows(fe->table, tw->table, "lambda_z"));
  }
}

/// One drawn case's result from its run and (if any) its 4x DPD run.
SweepCaseResult judge_case(const SweepSample& sample, const CaseRun& run, const CaseRun* fine) {
  SweepCaseResult c;
  c.sample = sample;
  const bool tube = sample.c.is_tube();
  const std::string q[2] = {tube ? "lambda_theta" : "lambda_x", tube ? "lambda_z" : "lambda_y"};
  const Model ref_model = sample.c.matrix.model == dpd::MatrixConfig::Model::wlc_pow
                              ? Model::cauchy_born
                              : Model::membrane;
  c.reference = to_string(ref_model);
  const ModelResult* d = run.find(Model::dpd);
  const ModelResult* ref = run.find(ref_model);
  judge_dpd(d, ref, q, c.status, c.cause, c.cpu_dpd, c.n_particles, c.newton_iterations, c.err,
            c.err_at_load);
  if (d) {
    const double maxl = sample.c.loads().back();
    for (const auto& row : d->table.rows)
      c.load_fraction.push_back(maxl > 0.0 ? row[0] / sample.c.load_in_output_unit(maxl) : 0.0);
  }
  if (fine) {
    judge_dpd(fine->find(Model::dpd), ref, q, c.status_fine, c.cause_fine, c.cpu_dpd_fine,
              c.n_particles_fine, c.newton_iterations_fine, c.err_fine, c.err_fine_at_load);
    if (!fine->find(Model::dpd))
      c.cause_fine.clear();
    if (c.status == "converged" && c.status_fine == "converged")
      for (int i = 0; i < 2; ++i)
        if (!(c.err_fine[i] < c.err[i]) && std::max(c.err[i], c.err_fine[i]) > 1e-4)
          c.error_falls = false;
  }
  if (tube)
    judge_fe(run, c);
  return c;
}

/// sweep.csv: one row per case (the draw, the outcome, the errors, the cost, the cause).
void write_sweep_table(const SweepResult& result, const fs::path& file) {
  std::ofstream f(file);
  f << "case,kind,matrix,layout,axial,alpha_deg,R_mm,H_mm,R_over_H,mu0_kPa,k1_kPa,k2,kappa,x_share,"
       "y_share,"
       "max_load,load_unit,target_stretch,reference,status,err_1,err_2,status_4x,err_1_4x,"
       "err_2_4x,error_falls,fe_status,fe_err_od,fe_err_lz,n_particles,n_particles_4x,"
       "newton_iterations,newton_iterations_4x,cpu_dpd_s,cpu_dpd_4x_s,cpu_fe_s,cause\n";
  f << std::setprecision(8);
  for (const auto& c : result.cases) {
    const Case& cs = c.sample.c;
    const bool tube = cs.is_tube();
    f << c.sample.name << ',' << (tube ? "tube" : "sheet") << ','
      << (cs.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? "wlc_pow" : "neo_hookean") << ','
      << (cs.fibres.layout == dpd::FibreConfig::Layout::four_fibre ? "four_fibre" : "two_fibre")
      << ',' << c.sample.axial << ',' << cs.fibres.alpha_deg << ',' << cs.geometry.radius << ','
      << cs.geometry.thickness << ','
      << (tube ? cs.geometry.radius / cs.geometry.thickness : nan_value) << ',' << cs.matrix.mu0
      << ',' << cs.fibres.diagonal.k1 << ',' << cs.fibres.diagonal.k2 << ',' << cs.fibres.kappa
      << ',' << cs.loading.x_edge_share << ',' << cs.loading.y_edge_share << ','
      << cs.load_in_output_unit(cs.loads().back()) << ',' << cs.load_column() << ','
      << c.sample.target << ',' << c.reference << ',' << c.status << ',' << c.err[0] << ','
      << c.err[1] << ',' << c.status_fine << ',' << c.err_fine[0] << ',' << c.err_fine[1] << ','
      << (c.error_falls ? 1 : 0) << ',' << c.fe_status << ',' << c.fe_err_od << ',' << c.fe_err_lz
      << ',' << c.n_particles << ',' << c.n_particles_fine << ',' << c.newton_iterations << ','
      << c.newton_iterations_fine << ',' << c.cpu_dpd << ',' << c.cpu_dpd_fine << ',' << c.cpu_fe
      << ',' << csv_escape(c.cause + (c.cause_fine.empty() ? "" : " | 4x: " + c.cause_fine))
      << '\n';
  }
}

/// sweep_loads.csv: the errors at every reported load (plots against load and fibre angle).
void write_sweep_loads(const SweepResult& result, const fs::path& file) {
  std::ofstream f(file);
  f << "case,kind,alpha_deg,load_fraction,err_1,err_2,err_1_4x,err_2_4x\n" << std::setprecision(8);
  for (const auto& c : result.cases)
    for (std::size_t i = 0; i < c.load_fraction.size(); ++i) {
      auto at = [&](const std::vector<double>& v) { return i < v.size() ? v[i] : nan_value; };
      f << c.sample.name << ',' << (c.sample.c.is_tube() ? "tube" : "sheet") << ','
        << c.sample.c.fibres.alpha_deg << ',' << c.load_fraction[i] << ',' << at(c.err_at_load[0])
        << ',' << at(c.err_at_load[1]) << ',' << at(c.err_fine_at_load[0]) << ','
        << at(c.err_fine_at_load[1]) << '\n';
    }
}

/// sweep_errors.png from the two CSVs (compare/plots/plot_sweep.py); a note if it fails.
void plot_sweep(const fs::path& dir, const std::function<void(const std::string&)>& progress) {
  const int rc =
      run_plot_script("plot_sweep.py", {dir.string()}, (dir / "plot_sweep.log").string());
  if (rc != 0 && progress)
    progress("note: no sweep_errors.png (plot_sweep.py: see " + (dir / "plot_sweep.log").string() +
             ")");
}

} // namespace

SweepResult run_sweep(const SweepOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepResult result;
  result.options = o;
  const fs::path dir = fs::path(o.out_dir) / "sweep";
  fs::create_directories(dir / "cases");
  const auto samples = draw_sweep_cases(o);
  RunOptions ro;
  ro.out_dir = (dir / "runs").string();
  ro.n_threads = o.n_threads;
  ro.progress = o.progress;
  ro.across_ranks = true; // under mpirun: the cases split across the ranks (ranks.h)
  const auto runs = run_cases(sweep_case_list(samples, o, dir), ro);
  for (std::size_t k = 0; k < samples.size(); ++k)
    result.cases.push_back(
        judge_case(samples[k], runs[k], o.refine ? &runs[samples.size() + k] : nullptr));
  summarise_sweep(result);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (world_rank() != 0) // every rank has every run; rank 0 writes the tables
    return result;
  write_sweep_table(result, dir / "sweep.csv");
  write_sweep_loads(result, dir / "sweep_loads.csv");
  std::ofstream(dir / "sweep.md") << sweep_report(result);
  plot_sweep(dir, o.progress);
  return result;
}

std::string sweep_report(const SweepResult& r, const SweepGoals& g) {
  std::ostringstream s;
  const int n = static_cast<int>(r.cases.size());
  s << "## Verification sweep\n\n";
  s << n << " cases drawn with seed " << r.options.seed
    << " (parameter space: docs/verification-sweep.md), every entry not drawn at its default; "
    << "DPD at 20 particles around (sheets: across)" << (r.options.refine ? " and at 4x" : "")
    << ". Wall time " << std::fixed << std::setprecision(1) << r.wall_seconds << " s with "
    << r.options.n_threads << " threads.\n\n";
  s << "| outcome | cases |\n|---|---|\n";
  s << "| converged to the last load | " << r.n_converged << " (" << std::setprecision(1)
    << (n ? 100.0 * r.n_converged / n : 0.0) << " %) |\n";
  s << "| stopped at a named physical limit | " << r.n_physical_limit << " |\n";
  s << "| failed | " << r.n_failed << " |\n";
  if (r.options.refine)
    s << "| DPD error not falling under refinement | " << r.n_not_falling << " |\n";
  s << "\n| error (max over the load path) | n | median | 95th percentile | max | goal (95th) |\n";
  s << "|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const SweepStatistic& st, double goal) {
    s << "| " << name << " | " << st.n << " | " << pct(st.median) << " | " << pct(st.p95) << " | "
      << pct(st.max) << " | " << (goal > 0 ? pct(goal) : std::string("")) << " |\n";
  };
  row("DPD lambda_theta / lambda_x, paper resolution", r.err[0], g.err_theta);
  row("DPD lambda_z / lambda_y, paper resolution", r.err[1], g.err_z);
  if (r.options.refine) {
    row("DPD lambda_theta / lambda_x, 4x", r.err_fine[0], g.err_fine);
    row("DPD lambda_z / lambda_y, 4x", r.err_fine[1], g.err_fine);
  }
  row("FE outer diameter vs thick wall", r.fe_od, g.fe);
  row("FE lambda_z vs thick wall", r.fe_lz, g.fe);
  s << "\nTubes with the FE above " << pct(g.fe) << " of the thick wall: " << r.n_fe_over
    << ".\n\n";
  s << "Reference of the DPD: the GOH membrane (neo_hookean matrix) or the Cauchy-Born membrane "
       "of the lattice (wlc_pow). Table: `sweep/sweep.csv`; errors per load: "
       "`sweep/sweep_loads.csv`; case files: `sweep/cases/`.\n\n";
  bool any = false;
  for (const auto& c : r.cases) {
    const bool bad = c.status != "converged" ||
                     (r.options.refine && c.status_fine != "converged") || !c.error_falls ||
                     (c.fe_status != "" && c.fe_status != "ok") || !c.cause.empty();
    if (!bad)
      continue;
    if (!any)
      s << "| case | outcome | cause |\n|---|---|---|\n";
    any = true;
    std::string what = c.status;
    if (r.options.refine && c.status_fine != "converged")
      what += ", 4x " + c.status_fine;
    if (!c.error_falls)
      what += ", error not falling (" + pct(c.err[0]) + " / " + pct(c.err[1]) + " -> " +
              pct(c.err_fine[0]) + " / " + pct(c.err_fine[1]) + ")";
    if (c.fe_status != "" && c.fe_status != "ok")
      what += ", FE " + c.fe_status;
    std::string cause = c.cause + (c.cause_fine.empty() ? "" : " | 4x: " + c.cause_fine);
    if (cause.size() > 300)
      cause = cause.substr(0, 300) + " ...";
    s << "| " << c.sample.name << " | " << what << " | " << csv_escape(cause) << " |\n";
  }
  if (!any)
    s << "Every case converged at both resolutions, every error fell under refinement.\n";
  s << "\n![DPD errors against fibre angle and load](sweep_errors.png)\n\n";
  return s.str();
}

} // namespace mesowall::compare
