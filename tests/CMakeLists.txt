# Tests mirror the three parts. Labels: dpd, continuum, compare, long (skipped by default).
add_subdirectory(dpd)
add_subdirectory(continuum)
if(MESOWALL_WITH_DEALII)
  add_subdirectory(compare)
endif()
