#pragma once
/// @file patterns.h
/// @brief The error every case-file problem raises (file:line:entry) and the unit-aware quantity
/// pattern of the case-file entries ("0.43 mm", "150 mmHg", "18 mN"; without a unit the project
/// unit of docs/conventions is assumed: mm, kPa, mN, mN/mm, deg, mN*mm).

#include <deal.II/base/patterns.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace mesowall::compare {

/// 1 mmHg in kPa.
constexpr double mmHg_in_kPa = 0.133322;

/// A malformed case file: file, line (1-based; 0 if unknown), entry and offending value. The
/// message is "<file>:<line>: entry '<entry>': <problem> (value '<value>')".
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

/// A physical quantity with an optional unit, converted to the project unit of its dimension.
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
  /// The value in the project unit (mm, kPa, mN, mN/mm, deg, mN*mm); optionally the unit as
  /// written. Throws std::invalid_argument (with explain()'s text) if the value is not acceptable.
  double convert(const std::string& value, std::string* unit = nullptr) const;
  const std::string& keyword() const { return keyword_; }
  Dimension dimension() const { return dim_; }

 private:
  Dimension dim_;
  double min_, max_;
  bool min_inclusive_;
  std::string keyword_;
};

/// Converts "<number> [unit]" of one dimension to the project unit; throws std::invalid_argument.
double parse_quantity(const std::string& value, QuantityPattern::Dimension d,
                      std::string* unit = nullptr);

/// The project unit of a dimension ("mm", "kPa", ...; "" for none).
std::string project_unit(QuantityPattern::Dimension d);

/// True for the force units ("mN", "N", "uN", "µN").
bool is_force_unit(const std::string& unit);

} // namespace mesowall::compare
