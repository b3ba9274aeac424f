#pragma once
/// @file simd.h
/// @brief Two builds of the DPD engine's blocked kernels, SSE2 (the x86-64 baseline) and AVX2,
/// chosen at run time (docs/dpd-engine.md "Speed").
///
/// A kernel body is written once, marked `MESOWALL_SIMD_BODY` (always inlined), and wrapped twice:
/// a baseline function and a `MESOWALL_SIMD_AVX2` one (GCC/Clang `target("avx2")`); the caller
/// dispatches on `simd::use_avx2()`. Both compute the same values to the bit: the AVX2 target
/// does not include FMA (no contraction), the compiler may not reassociate (no -ffast-math), and
/// IEEE square roots, divisions, additions and multiplications are correctly rounded at any
/// vector width; only the width of the vectorized square-root/division loops changes (4 lanes
/// instead of 2). The binary runs on any x86-64 (no -march): the AVX2 code runs only where the
/// CPU and OS support it. Kernels take raw pointers only (Eigen's alignment choices depend on
/// the target). CMake option `MESOWALL_DPD_AVX2_KERNELS` (ON by default) builds the AVX2 code;
/// OFF, or on other compilers/architectures, only the baseline exists.
#if defined(MESOWALL_DPD_AVX2_KERNELS) && defined(__GNUC__) && defined(__x86_64__)
#define MESOWALL_SIMD_HAVE_AVX2 1
#define MESOWALL_SIMD_AVX2 __attribute__((target("avx2")))
#else
#define MESOWALL_SIMD_HAVE_AVX2 0
#define MESOWALL_SIMD_AVX2
#endif
#if defined(__GNUC__)
#define MESOWALL_SIMD_BODY inline __attribute__((always_inline))
#else
#define MESOWALL_SIMD_BODY inline
#endif

/// Defines `void name params` that runs `body args` (a MESOWALL_SIMD_BODY function) built for
/// AVX2 if simd::use_avx2(), else built for the baseline. Example:
/// `MESOWALL_SIMD_KERNEL(scale, scale_body, (std::size_t n, double* v), (n, v))`.
#if MESOWALL_SIMD_HAVE_AVX2
#define MESOWALL_SIMD_KERNEL(name, body, params, args)                                             \
  MESOWALL_SIMD_AVX2 void name##_avx2 params {                                                     \
    body args;                                                                                     \
  }                                                                                                \
  void name##_baseline params {                                                                    \
    body args;                                                                                     \
  }                                                                                                \
  void name params {                                                                               \
    if (::mesowall::dpd::simd::use_avx2())                                                         \
      name##_avx2 args;                                                                            \
    else                                                                                           \
      name##_baseline args;                                                                        \
  }
#else
#define MESOWALL_SIMD_KERNEL(name, body, params, args)                                             \
  void name params {                                                                               \
    body args;                                                                                     \
  }
#endif

namespace mesowall::dpd::simd {

/// Which build of the kernels runs.
enum class Level { baseline, avx2 };

/// True if this build has the AVX2 kernels and the CPU/OS support AVX2.
bool avx2_available();
/// The level in use: avx2 if available, else baseline, unless set_level() chose otherwise.
Level level();
/// Selects the kernels (tests compare the two builds bitwise; benchmarks time both). Throws
/// std::runtime_error for avx2 if !avx2_available(). Not thread-safe: call before computing.
void set_level(Level l);
/// The name of a level ("baseline (SSE2)", "avx2").
const char* name(Level l);

namespace detail {
extern bool use_avx2_flag;
}
/// Fast check used by the kernel dispatch.
inline bool use_avx2() {
#if MESOWALL_SIMD_HAVE_AVX2
  return detail::use_avx2_flag;
#else
  return false;
#endif
}

} // namespace mesowall::dpd::simd
