# dpd: the particle engine. Eigen only, no deal.II.
file(GLOB_RECURSE MESOWALL_DPD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(mesowall_dpd STATIC ${MESOWALL_DPD_SOURCES})
target_include_directories(mesowall_dpd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mesowall_dpd PUBLIC mesowall_common Eigen3::Eigen Threads::Threads)
# oneTBB (deal.II's dependency, also found without it): the parallel passes of the scene's forces,
# energies and Hessian triplets (threads.h). Private: no TBB header is in dpd's public headers.
find_package(TBB REQUIRED)
target_link_libraries(mesowall_dpd PRIVATE TBB::tbb)
# SuiteSparse CHOLMOD and UMFPACK (Debian libsuitesparse-dev; METIS through them): the sparse
# factorizations of Newton's tangent (solvers/sparse_direct.h). Private: no SuiteSparse header is
# in dpd's public headers.
find_path(MESOWALL_SUITESPARSE_INCLUDE umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(MESOWALL_UMFPACK_LIB umfpack REQUIRED)
find_library(MESOWALL_CHOLMOD_LIB cholmod REQUIRED)
find_library(MESOWALL_SSCONFIG_LIB suitesparseconfig REQUIRED)
target_include_directories(mesowall_dpd PRIVATE ${MESOWALL_SUITESPARSE_INCLUDE})
target_link_libraries(mesowall_dpd PRIVATE ${MESOWALL_UMFPACK_LIB} ${MESOWALL_CHOLMOD_LIB}
                      ${MESOWALL_SSCONFIG_LIB})
# Floating-point semantics of the force loops (docs/dpd-engine.md "Speed"): -fno-math-errno (std::sqrt
# sets no errno) and -fno-trapping-math (no code here reads FP exception flags; clang's default)
# let the compiler vectorize the square roots, divisions and selects of the per-bond loops (SSE2,
# the x86-64 baseline; no -march). Neither changes a value: IEEE operations are correctly rounded
# either way, and neither allows reassociation or contraction.
target_compile_options(mesowall_dpd PRIVATE ${MESOWALL_WARNINGS} -fno-math-errno -fno-trapping-math)
# The blocked force/thickness kernels built twice, SSE2 and AVX2 (target attribute, no -march),
# chosen at run time (dpd/include/mesowall/dpd/simd.h); bitwise the same values (no FMA, no
# reassociation; tests/dpd/test_simd_kernels.cc). OFF: the SSE2 code only.
option(MESOWALL_DPD_AVX2_KERNELS "AVX2 builds (run-time dispatch) of the DPD kernels" ON)
if(MESOWALL_DPD_AVX2_KERNELS)
  target_compile_definitions(mesowall_dpd PUBLIC MESOWALL_DPD_AVX2_KERNELS)
endif()
