#pragma once
/// @file peel_fe.h
/// @brief The FE cohesive-zone reference of a peel case (`mesowall run cases/peel_*.prm --model
/// fe`): the case's strip, material and bond population mapped onto continuum::fe::FePeelProblem,
/// the run written as <out>/<case>/fe.csv, fe_summary.json and fe/ (VTU series, fe.pvd).

#include "mesowall/compare/peel_case.h"
#include "mesowall/continuum/fe/fe_peel.h"

#include <string>

namespace mesowall::compare {

/// The FE problem of a peel case: layer thickness, precrack, fibres at the case's alpha from the
/// peel direction, the bond population with the DPD scene's mean bond area, bonded length =
/// length − precrack (the quick patch's with quick), cells of 0.125 mm (one through the layer),
/// grip steps of 0.02 mm until the front reaches 85 % of the bonded length.
continuum::fe::FePeelProblem fe_peel_problem(const PeelCase& c, bool quick);

/// Runs it and writes the outputs; returns the run.
continuum::fe::FePeelRun run_peel_case_fe(const PeelCase& c, const std::string& out_dir,
                                           bool quick);

} // namespace mesowall::compare
