/// @file cauchy_born_case.cc
/// @brief The membrane equations of a case with any membrane law (GOH or Cauchy-Born).

#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/pipeline/output_contract.h"

#include <stdexcept>

namespace mesowall::compare {

continuum::GohMembraneLaw goh_membrane_law(const Case& c) {
  return continuum::GohMembraneLaw(continuum::GohMaterial(c.goh_parameters()), c.geometry.thickness,
                                   c.is_tube() ? continuum::GohMembraneLaw::Frame::tube
                                               : continuum::GohMembraneLaw::Frame::sheet);
}

Table case_membrane_table(const Case& c, const continuum::MembraneLaw& law) {
  // The same sweeps and the same output contract as the runner's membrane and cauchy_born models
  // (pipeline/reference_adapters.cc): axial-force loads are end-ring forces of the open tube, as in the DPD run; the
  // reported axial force is made the closed-vessel one by to_output_contract() when the case asks.
  const double H = c.geometry.thickness;
  Table t;
  const auto loads = c.loads();
  if (!c.is_tube()) {
    const auto size = c.sheet_size();
    t = continuum::sweep_sheet(law, size[0], size[1], H, loads, c.loading.x_edge_share,
                               c.loading.y_edge_share);
  } else if (c.loading.protocol == Protocol::pressure) {
    t = continuum::sweep_tube_pressure(
        law, c.geometry.radius, H, loads,
        c.loading.axial_stretch > 0.0 ? c.loading.axial_stretch : 0.0, false);
  } else if (c.loading.protocol == Protocol::axial_force) {
    t = continuum::sweep_tube_axial_force(law, c.geometry.radius, H, c.loading.fixed_pressure_kPa,
                                          loads, false);
  } else {
    throw std::invalid_argument("case_membrane_table: case '" + c.name +
                                "': edge-force protocol on a tube");
  }
  return to_output_contract(c, Model::membrane, std::move(t));
}

std::vector<std::pair<std::string, bool>> compared_quantities(const Case& c) {
  if (!c.is_tube())
    return {{"lambda_x", false}, {"lambda_y", false}};
  if (c.loading.protocol == Protocol::pressure && c.loading.axial_stretch > 0.0)
    return {{"lambda_theta", false}, {"outer_diameter_mm", false}, {"axial_force_mN", true}};
  if (c.loading.protocol == Protocol::axial_force)
    return {{"lambda_theta", false}, {"lambda_z", false}, {"outer_diameter_mm", false}};
  return {{"lambda_theta", false}, {"lambda_z", false}};
}

} // namespace mesowall::compare
