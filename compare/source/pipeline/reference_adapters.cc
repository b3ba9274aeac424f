/// @file reference_adapters.cc
/// @brief The algebraic references: GOH membrane, thick wall, Cauchy-Born membrane.

#include "adapters.h"

#include "mesowall/compare/cauchy_born.h"
#include "mesowall/compare/pipeline/output_contract.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/continuum/thick_wall.h"

namespace mesowall::compare::adapters {

namespace {

/// A result of model m with its table (already in the output contract).
ModelResult result_with(Model m, Table t) {
  ModelResult r;
  r.model = m;
  r.table = std::move(t);
  r.n_steps = static_cast<int>(r.table.rows.size());
  return r;
}

} // namespace

ModelResult membrane(const Case& c) {
  return result_with(Model::membrane, case_membrane_table(c, goh_membrane_law(c)));
}

ModelResult thick_wall(const Case& c) {
  if (!c.is_tube()) {
    ModelResult r;
    r.model = Model::thickwall;
    r.status = "not_applicable";
    r.message = "thick-wall reference exists for tubes only";
    return r;
  }
  continuum::ThickWallTube tw(continuum::GohMaterial(c.goh_parameters()), c.geometry.radius,
                              c.geometry.thickness, c.continuum.thick_wall_points);
  Table t = c.loading.protocol == Protocol::axial_force
                ? tw.sweep_axial_force(c.loading.fixed_pressure_kPa, c.loads(), false)
                : tw.sweep_pressure(c.loads(), c.loading.axial_stretch, false);
  ModelResult r =
      result_with(Model::thickwall, to_output_contract(c, Model::thickwall, std::move(t)));
  r.n_quadrature_points = tw.n_points();
  return r;
}

ModelResult cauchy_born(const Case& c) {
  CauchyBornMembrane law(c);
  ModelResult r = result_with(Model::cauchy_born, case_membrane_table(c, law));
  r.n_particles = law.n_particles();
  return r;
}

} // namespace mesowall::compare::adapters
