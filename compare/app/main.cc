/// @file main.cc
/// @brief The mesowall program: MPI (for the deal.II FE), then the sub-commands of cli.h.

#include "mesowall/compare/app/cli.h"

#include <deal.II/base/mpi.h>

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::vector<std::string> args(argv + 1, argv + argc);
  return mesowall::compare::run_cli(args, std::cout, std::cerr);
}
