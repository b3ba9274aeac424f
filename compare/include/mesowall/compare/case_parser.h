#pragma once
/// @file case_parser.h
/// @brief Reads a case file (deal.II .prm, dealii::ParameterHandler) into a compare::Case, with
/// the entries of parameters/case_parameters.h.
///
/// Quantities carry an optional unit ("0.43 mm", "150 mmHg", "18 mN"; without a unit the project
/// unit is assumed). The file is checked as a whole BEFORE anything is computed or written: the
/// grammar and every pattern by deal.II's parser, then the physical consistency of the entries
/// and whether the case's models can run it. The first problem throws a CaseError whose message
/// is "<file>:<line>: entry '<name>': <what is wrong> (value '<v>')".

#include "mesowall/compare/case.h"
#include "mesowall/compare/parameters/patterns.h"

#include <string>

namespace mesowall::compare {

/// Fewest matrix particles around a tube the dpd model accepts: a ring of fewer than six chords
/// is not a cylinder (its cross-section area is below 83 % of the circle's).
inline constexpr int min_particles_around = 6;

/// What a case file describes, read from its content (geometry/kind): a model case (tube or
/// sheet, compare::Case) or a peel case (peel_case.h).
enum class CaseKind { model, peel };

/// The kind of the case file text (geometry/kind = peel: peel; anything else: model).
CaseKind case_kind(const std::string& text);
/// The kind of a case file; throws CaseError when it cannot be read.
CaseKind case_file_kind(const std::string& path);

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
