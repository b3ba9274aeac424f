# Tests mirror the three parts. Labels: dpd, continuum, compare, long (skipped by default).

# mesowall_add_part_tests(<part> <library>): one executable <part>-test_X per test_X.cc of the
# calling directory, linked with <library> and GTest::gtest_main, its tests discovered with one
# label each (gtest_discover_tests flattens a list of labels into separate arguments): <part>, or
# "long" for test_long_*.cc (long studies), or "gap" for test_gap_*.cc (goals not met yet). Sets
# MESOWALL_PART_TESTS in the caller to the executables' target names.
function(mesowall_add_part_tests part library)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
  set(targets)
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    set(target ${part}-${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${library} GTest::gtest_main)
    set(labels ${part})
    if(name MATCHES "^test_long_")
      set(labels long)
    elseif(name MATCHES "^test_gap_")
      set(labels gap)
    endif()
    gtest_discover_tests(${target} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 120
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    list(APPEND targets ${target})
  endforeach()
  set(MESOWALL_PART_TESTS ${targets} PARENT_SCOPE)
endfunction()

add_subdirectory(dpd)
add_subdirectory(continuum)
if(MESOWALL_WITH_DEALII)
  add_subdirectory(compare)
endif()

# The report page of a cheap verify in headless Chromium (tests/tools/test_report_page.py: the
# report.html verify writes, every image decoded; a missing figure stops the page).
if(TARGET mesowall)
  add_test(NAME compare-report-page-in-chromium
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/test_report_page.py
                   $<TARGET_FILE:mesowall>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(compare-report-page-in-chromium PROPERTIES LABELS compare TIMEOUT 300)
endif()

# `mpirun -np 2 mesowall verify` against one rank: every output file the same once the times are
# taken out (tests/tools/test_verify_ranks.py).
if(TARGET mesowall AND MESOWALL_MPIRUN)
  add_test(NAME compare-verify-across-ranks
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/test_verify_ranks.py
                   $<TARGET_FILE:mesowall> ${MESOWALL_MPIRUN}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(compare-verify-across-ranks PROPERTIES LABELS "compare;mpi" TIMEOUT 600
                       PROCESSORS 2)
endif()
