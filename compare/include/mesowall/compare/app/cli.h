#pragma once
/// @file cli.h
/// @brief The `mesowall` program's command line (run, verify, convergence, calibrate, template),
/// parsed and handed to the sub-commands (pipeline/commands.h), as a function so that tests can
/// call it without a process. MPI must be initialised by the
/// caller for the FE model (compare/app/main.cc does it); without MPI the FE is "unavailable".

#include <iosfwd>
#include <string>
#include <vector>

namespace mesowall::compare {

/// The usage text of `mesowall --help`.
std::string usage();

/// Runs `mesowall <args...>` (args excludes the program name). Progress and results go to out,
/// errors and usage to err. Returns the exit code: 0 success, 1 a model or input failed,
/// 2 bad command-line arguments.
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

} // namespace mesowall::compare
