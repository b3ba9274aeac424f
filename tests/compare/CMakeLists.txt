# One executable per test file: tests/compare/test_*.cc (labels: tests/CMakeLists.txt).
mesowall_add_part_tests(compare mesowall_compare)
foreach(target ${MESOWALL_PART_TESTS})
  # The source root, for tests that read the shipped cases/ (__FILE__ is relative under ccache).
  target_compile_definitions(${target} PRIVATE MESOWALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mesowall_use_dealii(${target})
endforeach()
