# Google Benchmark programs: bench/bench_*.cc, each its own executable (not run by ctest).
file(GLOB MESOWALL_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${MESOWALL_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mesowall_dpd mesowall_continuum benchmark::benchmark)
endforeach()

# The linear-solver study of Newton's tangent (bench/study_newton_linear.cc): SuiteSparse
# (UMFPACK, CHOLMOD) through Eigen's support modules.
find_path(MESOWALL_SUITESPARSE_INCLUDE umfpack.h PATH_SUFFIXES suitesparse)
find_library(MESOWALL_UMFPACK_LIB umfpack)
find_library(MESOWALL_CHOLMOD_LIB cholmod)
find_library(MESOWALL_SSCONFIG_LIB suitesparseconfig)
if(MESOWALL_SUITESPARSE_INCLUDE AND MESOWALL_UMFPACK_LIB AND MESOWALL_CHOLMOD_LIB)
  add_executable(study_newton_linear study_newton_linear.cc)
  target_include_directories(study_newton_linear PRIVATE ${MESOWALL_SUITESPARSE_INCLUDE})
  target_link_libraries(study_newton_linear PRIVATE mesowall_compare ${MESOWALL_UMFPACK_LIB}
                        ${MESOWALL_CHOLMOD_LIB} ${MESOWALL_SSCONFIG_LIB})
  mesowall_use_dealii(study_newton_linear)
endif()

# The mesowall side of the LAMMPS peer benchmark (bench/peer_lammps.sh).
add_executable(peer_sheet peer_sheet.cc)
target_link_libraries(peer_sheet PRIVATE mesowall_dpd)

# Resident memory of a DPD scene against its size (bench/scene_memory.cc, docs/scaling.md).
add_executable(scene_memory scene_memory.cc)
target_link_libraries(scene_memory PRIVATE mesowall_dpd)
