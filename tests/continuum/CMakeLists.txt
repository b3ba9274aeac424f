# One executable per test file: tests/continuum/test_*.cc (labels: tests/CMakeLists.txt).
mesowall_add_part_tests(continuum mesowall_continuum)
foreach(target ${MESOWALL_PART_TESTS})
  # The source root, for tests that run tests/tools/ scripts on what they write.
  target_compile_definitions(${target} PRIVATE MESOWALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
if(TARGET mesowall_fe)
  foreach(target ${MESOWALL_PART_TESTS})
    target_link_libraries(${target} PRIVATE mesowall_fe)
    mesowall_use_dealii(${target})
  endforeach()
endif()

# FE: two MPI ranks give the same answer as one (test_fe_mpi.cc compares MPI_COMM_WORLD against
# MPI_COMM_SELF on every rank); run under mpirun -np 2.
if(TARGET mesowall_fe AND TARGET continuum-test_fe_mpi)
  find_program(MESOWALL_MPIRUN NAMES mpirun mpiexec)
  if(MESOWALL_MPIRUN)
    add_test(NAME continuum-fe-mpi-2-ranks
             COMMAND ${MESOWALL_MPIRUN} -np 2 --oversubscribe $<TARGET_FILE:continuum-test_fe_mpi>
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(continuum-fe-mpi-2-ranks PROPERTIES LABELS "continuum;mpi" TIMEOUT 600
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endif()
endif()
