# Google Benchmark programs: bench/bench_*.cc, each its own executable (not run by ctest).
file(GLOB MESOWALL_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${MESOWALL_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mesowall_dpd mesowall_continuum benchmark::benchmark)
endforeach()
