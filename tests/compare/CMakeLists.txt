# One executable per test file: tests/compare/test_*.cc. Files named test_long_*.cc get the label "long".
file(GLOB MESOWALL_TESTS_compare CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${MESOWALL_TESTS_compare})
  get_filename_component(name ${src} NAME_WE)
  add_executable(compare-${name} ${src})
  target_link_libraries(compare-${name} PRIVATE mesowall_compare GTest::gtest_main)
  # The source root, for tests that read the shipped cases/ (__FILE__ is relative under ccache).
  target_compile_definitions(compare-${name} PRIVATE MESOWALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One label per test (gtest_discover_tests flattens a list of labels into separate
  # arguments): the part, or "long" for long studies, or "gap" for goals not met yet.
  set(labels compare)
  if(name MATCHES "^test_long_")
    set(labels long)
  elseif(name MATCHES "^test_gap_")
    set(labels gap)
  endif()
  gtest_discover_tests(compare-${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  mesowall_use_dealii(compare-${name})
endforeach()
