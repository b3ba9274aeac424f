# compare: case files, the DPD <-> continuum judge, and the mesowall program.
#   source/            case files, metrics, convergence fits, Cauchy-Born, calibration
#   source/pipeline/   model adapters, the scheduler, the output layer, run / verify / studies
#   source/report/     tables, the report page, plots, the peel section
#   app/               the program: argument parsing (cli.cc, in the library for the tests) and main
find_package(nlohmann_json 3.10 REQUIRED)
file(GLOB_RECURSE MESOWALL_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(mesowall_compare STATIC ${MESOWALL_COMPARE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/app/cli.cc)
target_include_directories(mesowall_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mesowall_compare PUBLIC mesowall_dpd mesowall_continuum nlohmann_json::nlohmann_json)
if(TARGET mesowall_fe)
  target_link_libraries(mesowall_compare PUBLIC mesowall_fe)
endif()
mesowall_use_dealii(mesowall_compare)

add_executable(mesowall ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cc
                        ${CMAKE_CURRENT_SOURCE_DIR}/app/thread_rand.cc)
target_link_libraries(mesowall PRIVATE mesowall_compare)
# rand()/srand() of thread_rand.cc replace glibc's in the libraries the program loads (METIS,
# Epetra): exported so that the dynamic linker binds their calls to them.
target_link_options(mesowall PRIVATE "LINKER:--export-dynamic-symbol=rand"
                    "LINKER:--export-dynamic-symbol=srand")
mesowall_use_dealii(mesowall)
# The program lives at build/mesowall.
set_target_properties(mesowall PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
