#pragma once
/// @file studies.h
/// @brief Which studies the full verify runs: one representative case per family and the
/// options of its refinement and work-precision studies (the studies themselves:
/// convergence.h).

#include "mesowall/compare/convergence.h"

#include <vector>

namespace mesowall::compare {

/// One case per family for the studies of the full verify (tube two-fibre, sheet, four-fibre):
/// the first by name with the neo_hookean matrix (verifiable to discretization error) and a
/// pressure or edge-force load path; else the family's first case. Indices into `cases`.
std::vector<std::size_t> representative_cases(const std::vector<Case>& cases);

/// The studies of a representative case in the full verify: DPD over `dpd_levels` levels, FE Q1
/// on levels 0-2 and Q2 on levels 0-1, force tolerances 1e-2, 1e-4, 1e-6 and the case's own.
StudyOptions full_verify_study_options(const Case& c, int dpd_levels);

} // namespace mesowall::compare
