/// @file tables.cc
/// @brief CSV reading, the errors of a case against its references and their decomposition.

#include "mesowall/compare/report/report.h"

#include "mesowall/compare/cauchy_born.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace mesowall::compare {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

} // namespace

Table read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  Table t;
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ": empty file");
  t.columns = split_csv_line(line);
  while (std::getline(in, line)) {
    if (line.empty())
      continue;
    const auto cells = split_csv_line(line);
    if (cells.size() != t.columns.size())
      throw std::runtime_error(path + ": row with " + std::to_string(cells.size()) + " cells for " +
                               std::to_string(t.columns.size()) + " columns");
    std::vector<double> r;
    for (const auto& c : cells) {
      char* e = nullptr;
      const double v = std::strtod(c.c_str(), &e);
      r.push_back(e == c.c_str() ? std::numeric_limits<double>::quiet_NaN() : v);
    }
    t.add_row(r);
  }
  return t;
}

double error_goal(const Case& c, const std::string& model, const std::string& reference,
                  const std::string& quantity) {
  if (model == "fe")
    return reference == "thickwall" || (!c.is_tube() && reference == "membrane") ? 0.005 : 0.0;
  if (model != "dpd" || (reference != "membrane" && reference != "cauchy_born"))
    return 0.0;
  // wlc_pow is judged against its own Cauchy-Born membrane; its distance from the GOH membrane is
  // the model-form error, reported but not a goal.
  if (reference == "membrane" && c.matrix.model == dpd::MatrixConfig::Model::wlc_pow)
    return 0.0;
  if (!c.is_tube())
    return quantity == "lambda_x" || quantity == "lambda_y" ? 0.02 : 0.0;
  if (c.fibres.layout == dpd::FibreConfig::Layout::four_fibre)
    return quantity == "outer_diameter_mm" ? 0.02 : quantity == "axial_force_mN" ? 0.05 : 0.0;
  return quantity == "lambda_theta" ? 0.01 : quantity == "lambda_z" ? 0.025 : 0.0;
}

std::vector<ErrorRow> case_errors(const Case& c, const std::map<std::string, Table>& tables) {
  std::vector<ErrorRow> out;
  const auto qs = compared_quantities(c);
  for (const std::string ref : {"membrane", "cauchy_born", "thickwall"}) {
    auto r = tables.find(ref);
    if (r == tables.end())
      continue;
    for (const auto& [model, t] : tables) {
      if (model == ref || (ref == "cauchy_born" && model != "dpd") ||
          (ref == "thickwall" && model != "fe"))
        continue;
      for (const auto& [q, by_range] : qs) {
        const double e =
            max_error(t, r->second, q, by_range ? ErrorNorm::range : ErrorNorm::relative);
        if (std::isfinite(e) || std::isinf(e))
          out.push_back({model, ref, q, e, by_range, error_goal(c, model, ref, q)});
      }
    }
  }
  return out;
}

std::vector<DecompositionRow> decompose_errors(const Case& c, const Table& dpd,
                                               const Table& cauchy_born, const Table& goh,
                                               const std::string& parameters) {
  std::vector<DecompositionRow> out;
  for (const auto& [q, by_range] : compared_quantities(c)) {
    const ErrorNorm n = by_range ? ErrorNorm::range : ErrorNorm::relative;
    DecompositionRow r;
    r.parameters = parameters;
    r.quantity = q;
    r.discretization = max_error(dpd, cauchy_born, q, n);
    r.model_form = max_error(cauchy_born, goh, q, n);
    r.total = max_error(dpd, goh, q, n);
    out.push_back(r);
  }
  return out;
}

} // namespace mesowall::compare
