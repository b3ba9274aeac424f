/// @file convergence.cc
/// @brief Order fits, error norms and convergence tables.

#include "mesowall/compare/convergence.h"

#include <algorithm>
#include <cmath>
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

} // namespace mesowall::compare
