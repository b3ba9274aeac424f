# One executable per test file: tests/dpd/test_*.cc (labels: tests/CMakeLists.txt).
mesowall_add_part_tests(dpd mesowall_dpd)
