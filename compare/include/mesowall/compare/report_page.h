#pragma once
/// @file report_page.h
/// @brief The report as a page for a browser: DIR/report.html from DIR/report.md and its figures
/// (compare/plots/report_html.py; every figure embedded, so the page is one self-contained file).

#include <string>

namespace mesowall::compare {

/// Writes dir/report.html from dir/report.md. False (with the reason on stderr and in
/// dir/report_html.log) if the script is missing or a figure the report names is missing.
bool make_report_page(const std::string& dir);

} // namespace mesowall::compare
