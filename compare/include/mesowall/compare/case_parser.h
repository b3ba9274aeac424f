#pragma once
/// @file case_parser.h
/// @brief Reads a case file (deal.II .prm, dealii::ParameterHandler) into a compare::Case.
///
/// Every entry is declared with a pattern; quantities carry an optional unit ("0.43 mm",
/// "150 mmHg", "18 mN"; without a unit the conventions §1 unit is assumed). The file is checked as
/// a whole BEFORE anything is computed or written; the first problem throws a CaseError whose
/// message is "<file>:<line>: entry '<name>': <what is wrong> (value '<v>')".

#include "mesowall/compare/case.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace mesowall::compare {

/// A malformed case file: file, line (1-based; 0 if unknown), entry and offending value.
class CaseError : public std::runtime_error {
 public:
  CaseError(const std::string& file, int line, const std::string& entry, const std::string& what,
            const std::string& value);
  std::string file;
  int line;
  std::string entry; ///< qualified entry name, e.g. "geometry/thickness"
  std::string problem;
  std::string value;
};

/// A physical quantity with an optional unit, converted to the conventions §1 unit of its kind.
class QuantityPattern : public dealii::Patterns::PatternBase {
 public:
  enum class Dimension {
    none,
    length,
    pressure,
    force,
    pressure_or_force,
    stiffness,
    angle,
    energy
  };
  /// Accepts values in [min, max] (min excluded if !min_inclusive), in units of dimension d; a
  /// non-empty keyword (e.g. "default") is accepted as well.
  QuantityPattern(Dimension d, double min, double max, bool min_inclusive = true,
                  std::string keyword = "");
  bool match(const std::string& value) const override;
  std::string description(const OutputStyle style = Machine) const override;
  std::unique_ptr<dealii::Patterns::PatternBase> clone() const override;
  /// Empty if the value is acceptable, else what is wrong with it (for the error message).
  std::string explain(const std::string& value) const;
  /// The value in the conventions §1 unit (mm, kPa, mN, mN/mm, deg); optionally the unit as
  /// written. Throws std::invalid_argument if explain() is not empty.
  double convert(const std::string& value, std::string* unit = nullptr) const;
  const std::string& keyword() const { return keyword_; }

 private:
  Dimension dim_;
  double min_, max_;
  bool min_inclusive_;
  std::string keyword_;
};

/// Converts "<number> [unit]" to the conventions §1 unit; throws std::invalid_argument.
double parse_quantity(const std::string& value, QuantityPattern::Dimension d,
                      std::string* unit = nullptr);

/// Declares every case entry (with its pattern and documentation) in prm.
void declare_case_parameters(dealii::ParameterHandler& prm);

/// The whole text of a case file (model or peel case); throws CaseError (line 0, entry "-")
/// naming the file when it cannot be opened or read.
std::string read_case_text(const std::string& path);

/// Parses and validates a case file; throws CaseError (nothing is computed or written).
Case parse_case_file(const std::string& path);
/// Same from text; file_name is used in the messages only.
Case parse_case_string(const std::string& text, const std::string& file_name = "<string>");

/// A documented .prm with every entry at its default (for docs and `mesowall template`).
std::string case_template();

} // namespace mesowall::compare
