# compare: case files, the DPD <-> continuum judge, and the mesowall program.
file(GLOB_RECURSE MESOWALL_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(mesowall_compare STATIC ${MESOWALL_COMPARE_SOURCES})
target_include_directories(mesowall_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mesowall_compare PUBLIC mesowall_dpd mesowall_continuum)
if(TARGET mesowall_fe)
  target_link_libraries(mesowall_compare PUBLIC mesowall_fe)
endif()
mesowall_use_dealii(mesowall_compare)

add_executable(mesowall ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cc)
target_link_libraries(mesowall PRIVATE mesowall_compare)
mesowall_use_dealii(mesowall)
# The program lives at build/mesowall.
set_target_properties(mesowall PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
