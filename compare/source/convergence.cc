/// @file convergence.cc
/// @brief Order fits, error norms and convergence tables.

#include "mesowall/compare/convergence.h"

#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/pipeline/outputs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mesowall::compare {

OrderFit fit_order(const std::vector<double>& h, const std::vector<double>& error) {
  if (h.size() != error.size())
    throw std::invalid_argument("fit_order: " + std::to_string(h.size()) + " sizes for " +
                                std::to_string(error.size()) + " errors");
  std::vector<double> x, y;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (std::isfinite(h[i]) && std::isfinite(error[i]) && h[i] > 0.0 && error[i] > 0.0) {
      x.push_back(std::log(h[i]));
      y.push_back(std::log(error[i]));
    }
  if (x.size() < 2)
    throw std::invalid_argument("fit_order: fewer than two positive (h, error) points");
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i] / n;
    my += y[i] / n;
  }
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0.0)
    throw std::invalid_argument("fit_order: all sizes equal");
  OrderFit f;
  f.order = sxy / sxx;
  f.constant = std::exp(my - f.order * mx);
  double ss_res = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (my + f.order * (x[i] - mx));
    ss_res += r * r;
  }
  f.r_squared = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
  f.n_points = static_cast<int>(x.size());
  return f;
}

std::vector<double> pairwise_orders(const std::vector<double>& h,
                                    const std::vector<double>& error) {
  std::vector<double> out(h.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 1; i < h.size() && i < error.size(); ++i)
    if (h[i] > 0 && h[i - 1] > 0 && error[i] > 0 && error[i - 1] > 0 && h[i] != h[i - 1])
      out[i] = std::log(error[i - 1] / error[i]) / std::log(h[i - 1] / h[i]);
  return out;
}

double interpolate_column(const Table& table, const std::string& column, double load) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int c = table.find(column);
  if (c < 0 || table.rows.empty())
    return nan;
  const auto& rows = table.rows;
  const double eps = 1e-12 * std::max(1.0, std::abs(rows.back()[0]));
  if (load < rows.front()[0] - eps || load > rows.back()[0] + eps)
    return nan;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (std::abs(rows[i][0] - load) <= eps)
      return rows[i][static_cast<std::size_t>(c)];
    if (i + 1 < rows.size() && rows[i][0] <= load && load <= rows[i + 1][0]) {
      const double t = (load - rows[i][0]) / (rows[i + 1][0] - rows[i][0]);
      return (1 - t) * rows[i][static_cast<std::size_t>(c)] +
             t * rows[i + 1][static_cast<std::size_t>(c)];
    }
  }
  return nan;
}

double max_error(const Table& model, const Table& reference, const std::string& column,
                 ErrorNorm norm) {
  const int c = model.find(column);
  if (c < 0 || reference.find(column) < 0)
    return std::numeric_limits<double>::quiet_NaN();
  double range = 0.0;
  if (norm == ErrorNorm::range) {
    const auto v = reference.column(column);
    if (!v.empty())
      range = *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  }
  double worst = -1.0;
  for (const auto& r : model.rows) {
    const double ref = interpolate_column(reference, column, r[0]);
    const double val = r[static_cast<std::size_t>(c)];
    if (!std::isfinite(ref))
      continue;
    if (!std::isfinite(val))
      return std::numeric_limits<double>::infinity();
    const double scale = norm == ErrorNorm::relative ? std::abs(ref) : range;
    const double e = scale > 0.0 ? std::abs(val - ref) / scale : std::abs(val - ref);
    worst = std::max(worst, e);
  }
  return worst < 0.0 ? std::numeric_limits<double>::quiet_NaN() : worst;
}

std::vector<std::string> ConvergenceStudy::quantities() const {
  std::vector<std::string> out;
  if (levels.empty())
    return out;
  for (const auto& [q, e] : levels.front().errors) {
    bool everywhere = true;
    for (const auto& l : levels)
      everywhere = everywhere && l.errors.count(q);
    if (everywhere)
      out.push_back(q);
  }
  return out;
}

OrderFit ConvergenceStudy::fit(const std::string& quantity) const {
  std::vector<double> h, e;
  for (const auto& l : levels) {
    h.push_back(l.h);
    auto it = l.errors.find(quantity);
    e.push_back(it == l.errors.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
  }
  return fit_order(h, e);
}

std::string ConvergenceStudy::text_table() const {
  std::ostringstream s;
  const auto qs = quantities();
  s << "# " << name << '\n';
  s << std::setw(5) << "level" << std::setw(12) << "h" << std::setw(10)
    << (size_label.empty() ? "n" : size_label) << std::setw(10) << "time_s";
  for (const auto& q : qs)
    s << std::setw(std::max<int>(14, static_cast<int>(q.size()) + 2)) << q << std::setw(7)
      << "rate";
  s << '\n';
  std::vector<double> h;
  for (const auto& l : levels)
    h.push_back(l.h);
  std::map<std::string, std::vector<double>> rates;
  for (const auto& q : qs) {
    std::vector<double> e;
    for (const auto& l : levels)
      e.push_back(l.errors.at(q));
    rates[q] = pairwise_orders(h, e);
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const auto& l = levels[i];
    s << std::setw(5) << l.level << std::setw(12) << std::setprecision(4) << std::scientific << l.h
      << std::setw(10) << l.n_unknowns << std::setw(10) << std::fixed << std::setprecision(3)
      << l.wall_seconds;
    for (const auto& q : qs) {
      s << std::setw(std::max<int>(14, static_cast<int>(q.size()) + 2)) << std::scientific
        << std::setprecision(3) << l.errors.at(q);
      const double r = rates[q][i];
      if (std::isfinite(r))
        s << std::setw(7) << std::fixed << std::setprecision(2) << r;
      else
        s << std::setw(7) << "-";
    }
    s << '\n';
  }
  s << "# least-squares order in h:";
  for (const auto& q : qs) {
    try {
      const OrderFit f = fit(q);
      s << ' ' << q << ' ' << std::fixed << std::setprecision(2) << f.order << " (R2 "
        << std::setprecision(3) << f.r_squared << ")";
    } catch (const std::exception&) {
      s << ' ' << q << " n/a";
    }
  }
  s << '\n';
  return s.str();
}

Table ConvergenceStudy::to_table() const {
  Table t;
  const auto qs = quantities();
  t.columns = {"level", "h_mm", size_label.empty() ? "n" : "n_" + size_label, "wall_s"};
  for (const auto& q : qs)
    t.columns.push_back("error_" + q);
  for (const auto& l : levels) {
    std::vector<double> r{static_cast<double>(l.level), l.h, static_cast<double>(l.n_unknowns),
                          l.wall_seconds};
    for (const auto& q : qs)
      r.push_back(l.errors.at(q));
    t.add_row(r);
  }
  return t;
}

void write_work_precision_csv(const std::vector<WorkPoint>& points, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o)
      throw std::runtime_error("cannot write " + tmp);
    o << "series,parameter,value,n,wall_s,cpu_s,error\n" << std::setprecision(10);
    for (const auto& p : points)
      o << p.series << ',' << p.parameter << ',' << p.value << ',' << p.n_unknowns << ','
        << p.wall_seconds << ',' << p.cpu_seconds << ',' << p.error << '\n';
    if (!o)
      throw std::runtime_error("error while writing " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

std::vector<WorkPoint> read_work_precision_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::vector<WorkPoint> out;
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');)
      cells.push_back(cell);
    if (cells.size() != 7)
      continue;
    WorkPoint p;
    p.series = cells[0];
    p.parameter = cells[1];
    p.value = std::strtod(cells[2].c_str(), nullptr);
    p.n_unknowns = std::strtol(cells[3].c_str(), nullptr, 10);
    p.wall_seconds = std::strtod(cells[4].c_str(), nullptr);
    p.cpu_seconds = std::strtod(cells[5].c_str(), nullptr);
    p.error = std::strtod(cells[6].c_str(), nullptr);
    out.push_back(p);
  }
  return out;
}

namespace {

/// The continuum limit the DPD converges to: Cauchy-Born membrane of its own lattice (wlc_pow),
/// the GOH membrane (neo_hookean, whose Cauchy-Born limit it is exactly).
Model dpd_reference(const Case& c) {
  return c.matrix.model == dpd::MatrixConfig::Model::wlc_pow ? Model::cauchy_born
                                                                 : Model::membrane;
}

Model fe_reference(const Case& c) {
  return c.is_tube() ? Model::thickwall : Model::membrane;
}

/// Matrix particles of the case's mesh, estimated from its area and l0 (equilateral lattice).
double estimated_matrix_particles(const Case& c) {
  const double area = c.is_tube() ? 2.0 * M_PI * c.geometry.radius * c.geometry.length
                                  : c.geometry.width * c.geometry.length;
  const double l = c.geometry.l0 / std::ldexp(1.0, c.geometry.refinement);
  return area / (l * l * std::sqrt(3.0) / 2.0);
}

std::string tol_label(double t) {
  std::ostringstream o;
  o << std::scientific << std::setprecision(0) << t;
  return o.str();
}

} // namespace

int dpd_coarsening_shift(const Case& c) {
  int s = 0;
  for (double n = estimated_matrix_particles(c); n > 150.0 && s < 4; n /= 4.0)
    ++s;
  return s;
}

StudyPlan plan_study(const Case& c, const StudyOptions& options) {
  StudyPlan plan;
  plan.base = c;
  plan.options = options;
  const Model dref = dpd_reference(c), fref = fe_reference(c);
  if (options.dpd) {
    const int shift = dpd_coarsening_shift(c);
    for (int k = 0; k < options.dpd_levels; ++k) {
      Case v = c;
      v.name = c.name + "-dpd-l" + std::to_string(k);
      v.models = {Model::dpd, dref};
      v.comparison.reference = to_string(dref);
      const double scale = k < shift ? std::ldexp(1.0, shift - k) : 1.0;
      v.geometry.l0 = c.geometry.l0 * scale;
      if (v.fibres.l0 > 0)
        v.fibres.l0 = c.fibres.l0 * scale;
      v.geometry.refinement = c.geometry.refinement + std::max(0, k - shift);
      StudyPlan::Entry e{"dpd_level", 0, static_cast<double>(k), k,
                         v.geometry.l0 / std::ldexp(1.0, v.geometry.refinement)};
      plan.variants.push_back(v);
      plan.entries.push_back(e);
    }
    for (double tol : options.dpd_tolerances) {
      Case v = c;
      v.name = c.name + "-dpd-tol" + tol_label(tol);
      v.models = {Model::dpd, dref};
      v.comparison.reference = to_string(dref);
      v.solver.force_tolerance = tol;
      plan.variants.push_back(v);
      plan.entries.push_back({"dpd_tol", 0, tol, 0, c.geometry.l0 / std::ldexp(1.0, c.geometry.refinement)});
    }
  }
  if (options.fe)
    for (int d : options.fe_degrees)
      for (int r = 0;
           r < (d >= 2 && options.fe_levels_high_degree >= 0 ? options.fe_levels_high_degree
                                                             : options.fe_levels);
           ++r) {
        Case v = c;
        v.name = c.name + "-fe-q" + std::to_string(d) + "-l" + std::to_string(r);
        v.models = {Model::fe, fref};
        v.comparison.reference = to_string(fref);
        v.continuum.fe_degree = d;
        v.continuum.fe_refinement = c.continuum.fe_refinement + r;
        const double n = std::ldexp(1.0, v.continuum.fe_refinement);
        const double h = c.is_tube() ? c.geometry.thickness / (c.continuum.fe_n_radial_cells * n)
                                     : 0.5 * c.geometry.width / (c.continuum.fe_n_axial_cells * n);
        plan.variants.push_back(v);
        plan.entries.push_back({"fe_level", d, static_cast<double>(r), r, h});
      }
  return plan;
}

StudyResult assemble_study(const StudyPlan& plan, const std::vector<CaseRun>& runs) {
  if (runs.size() != plan.variants.size())
    throw std::invalid_argument("assemble_study: " + std::to_string(runs.size()) + " runs for " +
                                std::to_string(plan.variants.size()) + " variants");
  const Case& c = plan.base;
  const auto quantities = compared_quantities(c);
  StudyResult out;
  std::map<std::string, ConvergenceStudy> studies;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& e = plan.entries[i];
    const bool is_dpd = e.kind != "fe_level";
    const Model m = is_dpd ? Model::dpd : Model::fe;
    const Model ref = is_dpd ? dpd_reference(c) : fe_reference(c);
    const ModelResult* r = runs[i].find(m);
    const ModelResult* rr = runs[i].find(ref);
    if (!r || !rr || !r->ok() || !rr->ok()) {
      const ModelResult* bad = (!r || !r->ok()) ? r : rr;
      out.failures.push_back(plan.variants[i].name + ": " +
                             (bad ? bad->status + " " + bad->message : "not run"));
      continue;
    }
    ConvergenceLevel lv;
    lv.level = e.level;
    lv.h = e.h;
    lv.n_unknowns = is_dpd ? r->n_particles : r->n_dofs;
    lv.wall_seconds = r->wall_seconds;
    double worst = 0.0;
    for (const auto& [q, by_range] : quantities) {
      const double err =
          max_error(r->table, rr->table, q, by_range ? ErrorNorm::range : ErrorNorm::relative);
      lv.errors[q] = err;
      if (std::isfinite(err))
        worst = std::max(worst, err);
      else if (std::isinf(err))
        worst = err;
    }
    WorkPoint wp;
    wp.n_unknowns = lv.n_unknowns;
    wp.wall_seconds = lv.wall_seconds;
    wp.cpu_seconds = r->cpu_seconds;
    wp.error = worst;
    wp.value = e.value;
    if (e.kind == "dpd_tol") {
      wp.series = "DPD tolerance (level 0)";
      wp.parameter = "tol";
    } else {
      wp.series = is_dpd ? "DPD particles" : "FE Q" + std::to_string(e.degree) + " refinement";
      wp.parameter = "level";
      const std::string key = is_dpd ? "dpd" : "fe_q" + std::to_string(e.degree);
      if (!studies.count(key)) {
        order.push_back(key);
        ConvergenceStudy& st = studies[key];
        st.name = c.name + " " + (is_dpd ? std::string("dpd") : "fe Q" + std::to_string(e.degree)) +
                  " vs " + to_string(ref);
        st.size_label = is_dpd ? "particles" : "dofs";
      }
      studies[key].levels.push_back(lv);
    }
    out.work_precision.push_back(wp);
  }
  for (const auto& k : order) {
    out.study_keys.push_back(k);
    out.studies.push_back(studies[k]);
  }
  return out;
}

std::vector<std::string> write_study(const std::string& dir, const Case& c, const StudyResult& r) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::vector<std::string> written;
  for (std::size_t i = 0; i < r.studies.size(); ++i) {
    if (r.studies[i].levels.empty())
      continue;
    const fs::path p = fs::path(dir) / ("convergence_" + c.name + "_" + r.study_keys[i] + ".csv");
    r.studies[i].to_table().write_csv(p.string());
    written.push_back(p.string());
  }
  // The runs left out of the fits, one per line (the report lists them); none: no file.
  const fs::path failed = fs::path(dir) / ("convergence_" + c.name + "_failed.txt");
  if (r.failures.empty()) {
    fs::remove(failed);
  } else {
    std::string text;
    for (const auto& f : r.failures)
      text += f + "\n";
    write_file_atomically(failed.string(), text);
    written.push_back(failed.string());
  }
  if (!r.work_precision.empty()) {
    const fs::path p = fs::path(dir) / ("work_precision_" + c.name + ".csv");
    write_work_precision_csv(r.work_precision, p.string());
    written.push_back(p.string());
  }
  return written;
}

} // namespace mesowall::compare
