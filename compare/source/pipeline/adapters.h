#pragma once
/// @file adapters.h
/// @brief The model adapters behind run_model(): each runs one model along the case's load path
/// and returns its table in the output contract with the model's size and iteration counts
/// (times are measured by run_model()). Internal to the pipeline.

#include "mesowall/compare/pipeline/model_run.h"

#include <string>

namespace mesowall::compare::adapters {

/// The GOH membrane (the exact membrane solution of the continuum law).
ModelResult membrane(const Case& c);
/// The thick-walled GOH tube ("not_applicable" for sheets).
ModelResult thick_wall(const Case& c);
/// The Cauchy-Born membrane of the DPD lattice.
ModelResult cauchy_born(const Case& c);
/// The quasi-static DPD run; `vtk_directory` (empty: none) receives its VTK series.
ModelResult dpd(const Case& c, const std::string& vtk_directory);
/// The deal.II FE ("unavailable" unless MPI is initialised); `vtk_directory` (empty: none; rank
/// 0's is used on every rank) receives its VTU series, one piece per MPI rank; `alone`: the solve
/// on this rank only (MPI_COMM_SELF), else across MPI_COMM_WORLD.
ModelResult fe(const Case& c, const std::string& vtk_directory, bool alone = false);

} // namespace mesowall::compare::adapters
