# One executable per test file: tests/compare/test_*.cc (labels: tests/CMakeLists.txt).
mesowall_add_part_tests(compare mesowall_compare)
foreach(target ${MESOWALL_PART_TESTS})
  # The source root, for tests that read the shipped cases/ (__FILE__ is relative under ccache).
  target_compile_definitions(${target} PRIVATE MESOWALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mesowall_use_dealii(${target})
endforeach()

# `mesowall run --model fe` as a process (test_run_fe_vtk.cc): the program, and mpirun for the
# two-rank run.
if(TARGET compare-test_run_fe_vtk)
  add_dependencies(compare-test_run_fe_vtk mesowall)
  target_compile_definitions(compare-test_run_fe_vtk PRIVATE MESOWALL_EXE="$<TARGET_FILE:mesowall>")
  find_program(MESOWALL_MPIRUN NAMES mpirun mpiexec)
  if(MESOWALL_MPIRUN)
    target_compile_definitions(compare-test_run_fe_vtk PRIVATE MESOWALL_MPIRUN="${MESOWALL_MPIRUN}")
  endif()
endif()
