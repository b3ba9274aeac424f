# mesowall: DPD arterial-wall engine (dpd/), continuum reference (continuum/), verification (compare/).
cmake_minimum_required(VERSION 3.16)

# deal.II must be found before project() so that its compiler and flags are cached first.
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
if(deal.II_FOUND)
  deal_ii_initialize_cached_variables()
endif()

project(mesowall LANGUAGES CXX)

# Optional compiler cache (speeds up rebuilds and parallel build trees; not required).
find_program(MESOWALL_CCACHE ccache)
if(MESOWALL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MESOWALL_CCACHE})
endif()

# LLVM's linker when present: the deal.II link line names hundreds of Trilinos libraries, which
# GNU ld takes ~20 s of CPU per executable to resolve and lld well under 1 s (same executables).
find_program(MESOWALL_LLD ld.lld)
option(MESOWALL_USE_LLD "Link with lld when it is installed" ON)
if(MESOWALL_USE_LLD AND MESOWALL_LLD)
  add_link_options(-fuse-ld=lld)
endif()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# deal.II's cached variables leave the release flags empty: set ours.
add_compile_options($<$<CONFIG:Release>:-O3> $<$<CONFIG:Release>:-DNDEBUG>)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MESOWALL_WITH_DEALII "Build the deal.II parts (continuum FE, case parser, program)" ON)
option(MESOWALL_BUILD_TESTS "Build the tests" ON)
option(MESOWALL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(MESOWALL_WITH_DEALII AND NOT deal.II_FOUND)
  message(FATAL_ERROR "deal.II 9.4 not found: install libdeal.ii-dev (scripts/install-deps.sh)")
endif()

# Import deal.II's target (its interface carries Trilinos, p4est, ... that its headers need).
if(deal.II_FOUND AND NOT TARGET ${DEAL_II_TARGET_RELEASE} AND EXISTS "${DEAL_II_TARGET_CONFIG}")
  include(${DEAL_II_TARGET_CONFIG})
endif()

# Links a target against the release deal.II library with keyword signatures (deal.II's own
# deal_ii_setup_target() uses the plain signature, which cannot be mixed with ours), without -g.
function(mesowall_use_dealii target)
  target_include_directories(${target} SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(${target} PUBLIC ${DEAL_II_USER_DEFINITIONS}
                             ${DEAL_II_USER_DEFINITIONS_RELEASE})
  target_compile_options(${target} PUBLIC -fPIC -Wno-psabi -Wno-class-memaccess
                         -Wno-unused-local-typedefs)
  target_link_libraries(${target} PUBLIC ${DEAL_II_TARGET_RELEASE})
endfunction()

# Warnings for our own code only.
set(MESOWALL_WARNINGS -Wall -Wextra -Wno-unused-parameter)

add_library(mesowall_common INTERFACE)
target_include_directories(mesowall_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)

add_subdirectory(dpd)
add_subdirectory(continuum)
if(MESOWALL_WITH_DEALII)
  add_subdirectory(compare)
endif()

if(MESOWALL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(MESOWALL_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
