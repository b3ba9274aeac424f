/// @file model_input_key.cc
/// @brief The key under which a model's result is reused by run_cases().

#include "mesowall/compare/pipeline/scheduler.h"

#include <iomanip>
#include <sstream>

namespace mesowall::compare {

std::string model_input_key(const Case& c, Model m) {
  std::ostringstream k;
  k << std::setprecision(17) << to_string(m) << '|';
  const auto& g = c.geometry;
  k << static_cast<int>(g.kind) << ' ' << g.radius << ' ' << g.length << ' ' << g.width << ' '
    << g.thickness << '|';
  const auto& mt = c.material;
  k << static_cast<int>(mt.layout) << ' ' << mt.mu0 << ' ' << mt.alpha_deg << ' ' << mt.diagonal.k1
    << ' ' << mt.diagonal.k2 << ' ' << mt.circumferential.k1 << ' ' << mt.circumferential.k2 << ' '
    << mt.axial.k1 << ' ' << mt.axial.k2 << ' ' << mt.kappa << '|';
  const auto& l = c.loading;
  k << static_cast<int>(l.protocol) << ' ' << l.pressure_in_mmHg << ' ' << l.max_load << ' '
    << l.n_steps << ' ' << l.fixed_pressure_kPa << ' ' << l.axial_stretch << ' '
    << l.n_preload_steps << ' ' << l.closed_vessel_axial_force << '|';
  if (m == Model::thickwall || m == Model::fe) {
    const auto& n = c.continuum;
    k << n.thick_wall_points << ' ' << n.fe_bulk_ratio << '|';
    if (m == Model::fe)
      k << n.fe_refinement << ' ' << n.fe_degree << ' ' << n.fe_n_axial_cells << ' '
        << n.fe_n_radial_cells << ' ' << n.fe_n_circumferential_cells << '|';
  }
  if (m == Model::cauchy_born || m == Model::dpd) { // the lattice of the DPD side
    const auto& d = c.dpd;
    k << static_cast<int>(d.matrix_model) << ' ' << d.l0 << ' ' << d.fibre_l0 << ' ' << static_cast<int>(d.fibre_end_rows) << ' ' << d.refinement
      << ' ' << d.k_a << ' ' << d.l_max_ratio << ' ' << d.pow_exponent << ' ' << d.k_mf << '|';
  }
  if (m == Model::dpd) // the particle run itself (deterministic: equal inputs, equal result)
    k << c.dpd.bending_stiffness << ' ' << c.dpd.curvature_difference_stiffness << ' ' << static_cast<int>(c.dpd.method) << ' ' << c.dpd.force_tolerance << ' '
      << c.dpd.max_iterations << ' ' << c.dpd.n_threads << '|';
  return k.str();
}

} // namespace mesowall::compare
