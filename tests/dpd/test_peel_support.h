#pragma once
// Small peel configurations shared by the peel tests (reduced patch, fast).
#include <mesowall/dpd/peel/peel.h>

namespace peel_test {

/// 1 x 2 mm strip, l0 0.2, matrix-only layers (neo-Hookean, table-4 mu0), a stiffer and longer
/// interface than table 4 (k_mm 0.04 N/m, l_crit 0.02 mm, SD 10% / 25%) so that a run takes a
/// fraction of a second; pre-crack 0.25 mm folded into a T.
inline mesowall::dpd::PeelConfig small_matrix_strip() {
  mesowall::dpd::PeelConfig c;
  c.width = 1.0;
  c.length = 2.0;
  c.l0 = 0.2;
  c.fibres.layout = mesowall::dpd::FibreConfig::Layout::none;
  c.k_mm_mean = 0.04;
  c.k_mm_sd = 0.004;
  c.l_crit_mean = 0.02;
  c.l_crit_sd = 0.005;
  c.precrack_length = 0.25;
  c.n_output_rows = 100;
  return c;
}

/// The same strip with table-4 fibres at alpha from the pulling direction (y).
inline mesowall::dpd::PeelConfig small_fibre_strip(double alpha_deg) {
  auto c = small_matrix_strip();
  c.fibres = mesowall::dpd::peel_table4_fibres();
  c.fibres.alpha_deg = alpha_deg;
  return c;
}

} // namespace peel_test
