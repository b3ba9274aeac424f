# One executable per test file: tests/dpd/test_*.cc (labels: tests/CMakeLists.txt).
mesowall_add_part_tests(dpd mesowall_dpd)
foreach(target ${MESOWALL_PART_TESTS})
  # The source root, for tests that run tests/tools/ scripts on what they write.
  target_compile_definitions(${target} PRIVATE MESOWALL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The threaded-step test runs its passes in tbb::task_arena's of 1, 2 and 3 threads.
find_package(TBB REQUIRED)
target_link_libraries(dpd-test_threaded_step PRIVATE TBB::tbb)
