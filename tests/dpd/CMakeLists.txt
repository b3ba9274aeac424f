# One executable per test file: tests/dpd/test_*.cc. Files named test_long_*.cc get the label "long".
file(GLOB MESOWALL_TESTS_dpd CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${MESOWALL_TESTS_dpd})
  get_filename_component(name ${src} NAME_WE)
  add_executable(dpd-${name} ${src})
  target_link_libraries(dpd-${name} PRIVATE mesowall_dpd GTest::gtest_main)
  # One label per test (gtest_discover_tests flattens a list of labels into separate
  # arguments): the part, or "long" for long studies, or "gap" for goals not met yet.
  set(labels dpd)
  if(name MATCHES "^test_long_")
    set(labels long)
  elseif(name MATCHES "^test_gap_")
    set(labels gap)
  endif()
  gtest_discover_tests(dpd-${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

endforeach()
