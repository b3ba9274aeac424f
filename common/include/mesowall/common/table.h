#pragma once
/// @file table.h
/// @brief A named-column table of doubles: what every model returns along its load path and what
/// is written as CSV (conventions §6: first column the load with its unit in the header).

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mesowall {

/// Rows of doubles under named columns ("P_kPa", "lambda_theta", ...).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  /// Appends a row; throws if its length differs from the number of columns.
  void add_row(std::vector<double> row) {
    if (row.size() != columns.size())
      throw std::invalid_argument("Table::add_row: row of " + std::to_string(row.size()) +
                                  " values for " + std::to_string(columns.size()) + " columns");
    rows.push_back(std::move(row));
  }

  /// Index of a column; -1 if absent.
  int find(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name)
        return static_cast<int>(i);
    return -1;
  }

  /// The values of one column; throws if it does not exist.
  std::vector<double> column(const std::string& name) const {
    const int c = find(name);
    if (c < 0)
      throw std::out_of_range("Table: no column '" + name + "'");
    std::vector<double> out;
    out.reserve(rows.size());
    for (const auto& r : rows)
      out.push_back(r[static_cast<std::size_t>(c)]);
    return out;
  }

  /// Writes CSV atomically (to path + ".tmp", then renamed), so no half-written file remains.
  void write_csv(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp);
      if (!out)
        throw std::runtime_error("cannot write " + tmp);
      for (std::size_t i = 0; i < columns.size(); ++i)
        out << (i ? "," : "") << columns[i];
      out << '\n' << std::setprecision(std::numeric_limits<double>::max_digits10);
      for (const auto& r : rows) {
        for (std::size_t i = 0; i < r.size(); ++i)
          out << (i ? "," : "") << r[i];
        out << '\n';
      }
      if (!out)
        throw std::runtime_error("error while writing " + tmp);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
};

} // namespace mesowall
