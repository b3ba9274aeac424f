#include <mesowall/dpd/simd.h>

#include <stdexcept>

namespace mesowall::dpd::simd {

bool avx2_available() {
#if MESOWALL_SIMD_HAVE_AVX2
  // __builtin_cpu_init: this may run during static initialization (detail::use_avx2_flag),
  // possibly before libgcc's own constructor has filled the CPU model
  static const bool ok = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return ok;
#else
  return false;
#endif
}

namespace detail {
bool use_avx2_flag = avx2_available();
}

Level level() {
  return use_avx2() ? Level::avx2 : Level::baseline;
}

void set_level(Level l) {
  if (l == Level::avx2 && !avx2_available())
    throw std::runtime_error(
        "simd::set_level: the AVX2 kernels are not available (CPU without AVX2, or built "
        "with MESOWALL_DPD_AVX2_KERNELS=OFF)");
  detail::use_avx2_flag = l == Level::avx2;
}

const char* name(Level l) {
  return l == Level::avx2 ? "avx2" : "baseline (SSE2)";
}

} // namespace mesowall::dpd::simd
