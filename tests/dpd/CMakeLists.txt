# One executable per test file: tests/dpd/test_*.cc (labels: tests/CMakeLists.txt).
mesowall_add_part_tests(dpd mesowall_dpd)
foreach(target ${MESOWALL_PART_TESTS})
  # The source root, for tests that run tests/tools/ scripts on what they write.
  target_compile_definitions(${target} PRIVATE MESOWALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
