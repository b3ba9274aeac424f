#pragma once
/// @file outputs.h
/// @brief The output layer: what a case run leaves in DIR/<case>/ (one CSV per model, the VTK
/// series a model staged, summary.json), always written atomically, so that nothing
/// half-written remains and the report never parses text back.

#include "mesowall/compare/pipeline/case_run.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace mesowall::compare {

/// JSON documents keep the order in which their keys are written.
using Json = nlohmann::ordered_json;

/// The summary.json document of a run (per model: status, wall and CPU time, particle or DoF
/// count, steps, iterations; per pair of models: max absolute, relative and relative-to-range
/// difference of each quantity; the tolerance checks of the case). Non-finite numbers become
/// null.
Json summary_json(const CaseRun& run);

/// Where model m of case `name` stages its VTK series during a run until write_case_outputs()
/// moves it into DIR/<case>/<vtk_folder(m)>.
std::filesystem::path vtk_staging(const std::string& out_dir, const std::string& name, Model m);

/// The folder of model m's VTK series inside a case folder ("vtk" for the DPD, "fe" for the FE).
std::string vtk_folder(Model m);

/// Case `to` reuses model m's result of case `from`: gives it a copy (hard links where the file
/// system allows) of the series m staged for `from`. Never throws: on an I/O error `to` has no
/// such series.
void link_staged_outputs(const std::string& out_dir, Model m, const std::string& from,
                         const std::string& to);

/// True on the process that writes case folders and plots: MPI rank 0 of MPI_COMM_WORLD, or a
/// process without MPI. (Under mpirun every rank runs the command; the FE's ranks write their
/// pieces into rank 0's staging folder.)
bool writes_case_folders();

/// Writes run's CSVs, the staged VTK series and summary.json into out_dir/<case>/ atomically
/// (assembled under a temporary name, then renamed into place); returns that folder. Throws
/// std::runtime_error on I/O failures.
std::string write_case_outputs(const CaseRun& run, const std::string& out_dir);

/// Drops what the models of case `name` staged (a run that is not written).
void drop_staged_outputs(const std::string& out_dir, const std::string& name);

/// Writes text to path atomically (path + ".tmp", then rename); throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);

/// Writes a JSON document (indented by 2, newline at the end) atomically.
void write_json_atomically(const std::string& path, const Json& document);

} // namespace mesowall::compare
