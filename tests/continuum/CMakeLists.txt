# One executable per test file: tests/continuum/test_*.cc. Files named test_long_*.cc get the label "long".
file(GLOB MESOWALL_TESTS_continuum CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${MESOWALL_TESTS_continuum})
  get_filename_component(name ${src} NAME_WE)
  add_executable(continuum-${name} ${src})
  target_link_libraries(continuum-${name} PRIVATE mesowall_continuum GTest::gtest_main)
  # One label per test (gtest_discover_tests flattens a list of labels into separate
  # arguments): the part, or "long" for long studies, or "gap" for goals not met yet.
  set(labels continuum)
  if(name MATCHES "^test_long_")
    set(labels long)
  elseif(name MATCHES "^test_gap_")
    set(labels gap)
  endif()
  gtest_discover_tests(continuum-${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(TARGET mesowall_fe)
    target_link_libraries(continuum-${name} PRIVATE mesowall_fe)
    mesowall_use_dealii(continuum-${name})
  endif()
endforeach()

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
