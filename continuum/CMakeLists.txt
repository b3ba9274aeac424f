# continuum: exact references (material, membrane, thick wall: Eigen only) and the deal.II FE solver.
file(GLOB MESOWALL_CONTINUUM_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/source/material/*.cc)
add_library(mesowall_continuum STATIC ${MESOWALL_CONTINUUM_CORE_SOURCES})
target_include_directories(mesowall_continuum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mesowall_continuum PUBLIC mesowall_common Eigen3::Eigen)
target_compile_options(mesowall_continuum PRIVATE ${MESOWALL_WARNINGS})

if(MESOWALL_WITH_DEALII)
  file(GLOB MESOWALL_FE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/fe/*.cc)
  if(MESOWALL_FE_SOURCES)
    add_library(mesowall_fe STATIC ${MESOWALL_FE_SOURCES})
    target_include_directories(mesowall_fe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(mesowall_fe PUBLIC mesowall_continuum)
    mesowall_use_dealii(mesowall_fe)
  endif()
endif()
