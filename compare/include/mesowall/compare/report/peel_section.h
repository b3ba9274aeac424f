#pragma once
/// @file peel_section.h
/// @brief The peel section of the verification report.

#include "mesowall/compare/peel_case.h"

#include <string>
#include <vector>

namespace mesowall::compare {

/// Markdown body (no heading; the report adds "## Peel tests") of the peel section of the
/// verification report, from the case folders
/// in dir (summary.json written by run_peel_case): per figure and variant the ensemble-mean
/// steady peel force with its seed-to-seed spread, the energy-balance value G/2, the energy-audit
/// error, the wall times, the figures' claims (30 deg above 60 deg; doubled k_mm raises the
/// force) checked on the ensemble means, and the plot files. Cases whose folder is missing are
/// listed as not run. This is the function the report calls.
std::string peel_report_section(const std::string& dir, const std::vector<PeelCase>& cases);

} // namespace mesowall::compare
