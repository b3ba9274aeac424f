# dpd: the particle engine. Eigen only, no deal.II.
file(GLOB_RECURSE MESOWALL_DPD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(mesowall_dpd STATIC ${MESOWALL_DPD_SOURCES})
target_include_directories(mesowall_dpd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mesowall_dpd PUBLIC mesowall_common Eigen3::Eigen Threads::Threads)
target_compile_options(mesowall_dpd PRIVATE ${MESOWALL_WARNINGS})
