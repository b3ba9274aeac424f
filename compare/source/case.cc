/// @file case.cc
/// @brief compare::Case mappings to the DPD scene and the continuum parameters.

#include "mesowall/compare/case.h"

#include "mesowall/compare/parameters/case_parameters.h"
#include "mesowall/continuum/material/goh_material.h"
#include "mesowall/dpd/mesh/sheet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mesowall::compare {

std::string to_string(Model m) {
  switch (m) {
  case Model::dpd:
    return "dpd";
  case Model::membrane:
    return "membrane";
  case Model::thickwall:
    return "thickwall";
  case Model::fe:
    return "fe";
  case Model::cauchy_born:
    return "cauchy_born";
  }
  return "?";
}

Model model_from_string(const std::string& name) {
  for (Model m : {Model::dpd, Model::membrane, Model::thickwall, Model::fe, Model::cauchy_born})
    if (to_string(m) == name)
      return m;
  throw std::invalid_argument("unknown model '" + name +
                              "' (expected dpd, membrane, thickwall, fe or cauchy_born)");
}

Case::Case() {
  parameters::apply_defaults([this](parameters::Entries& e) { parameters::entries_of(e, *this); });
}

std::string Case::load_column() const {
  if (loading.protocol == Protocol::pressure)
    return loading.pressure_in_mmHg ? "P_mmHg" : "P_kPa";
  return "F_mN";
}

std::vector<double> Case::loads() const {
  std::vector<double> out;
  const int n = std::max(loading.n_steps, 1);
  for (int i = 0; i <= n; ++i)
    out.push_back(loading.max_load * static_cast<double>(i) / n);
  return out;
}

double Case::load_in_output_unit(double load) const {
  if (loading.protocol == Protocol::pressure && loading.pressure_in_mmHg)
    return load / mmHg_in_kPa;
  return load;
}

int Case::n_preload_steps() const {
  if (!is_tube())
    return 0;
  if (loading.protocol == Protocol::pressure && loading.axial_stretch > 0.0)
    return std::max(loading.n_preload_steps, 0);
  if (loading.protocol == Protocol::axial_force && loading.fixed_pressure_kPa != 0.0)
    return std::max(loading.n_preload_steps, 0);
  return 0;
}

dpd::SceneConfig Case::to_scene_config() const {
  dpd::SceneConfig s;
  s.name = name;
  s.geometry = geometry;
  s.matrix = matrix;
  s.fibres = fibres;
  s.solver = solver;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int np = n_preload_steps();
  const double lz = loading.axial_stretch > 0.0 ? loading.axial_stretch : nan;
  for (int k = 1; k <= np; ++k) {
    dpd::LoadStep step;
    const double t = static_cast<double>(k) / np;
    if (loading.protocol == Protocol::pressure) {
      step.axial_stretch = 1.0 + (lz - 1.0) * t;
    } else {
      step.pressure_kPa = loading.fixed_pressure_kPa * t;
      step.axial_stretch = lz;
    }
    s.load_path.push_back(step);
  }
  for (double load : loads()) {
    dpd::LoadStep step;
    switch (loading.protocol) {
    case Protocol::pressure:
      step.pressure_kPa = load;
      step.axial_stretch = lz;
      break;
    case Protocol::axial_force:
      step.pressure_kPa = loading.fixed_pressure_kPa;
      step.axial_force_mN = load;
      break;
    case Protocol::edge_force:
      step.edge_force_mN = load;
      break;
    }
    s.load_path.push_back(step);
  }
  s.edge_force_shares = {loading.x_edge_share, loading.y_edge_share};
  return s;
}

double Case::nominal_wall_stress() const {
  const double H = geometry.thickness;
  if (!is_tube()) {
    const auto size = sheet_size();
    const double share = std::max(loading.x_edge_share, loading.y_edge_share);
    return share * loading.max_load / (std::min(size[0], size[1]) * H);
  }
  const double R = geometry.radius;
  double sigma = 0.0;
  if (loading.protocol == Protocol::axial_force) {
    sigma = std::max(loading.fixed_pressure_kPa * R / H,
                     std::abs(loading.max_load) / (2.0 * M_PI * R * H));
  } else {
    sigma = loading.max_load * R / H;
  }
  if (loading.axial_stretch > 0) {
    // the incompressible wall pulled to lambda_z alone: sigma_z - sigma_r
    const double lz = loading.axial_stretch;
    const double lt = 1.0 / std::sqrt(lz);
    const Eigen::Vector3d s = continuum::GohMaterial(goh_parameters_with_bulk(1.0))
                                  .stress_hat(Eigen::Vector3d(lt, lt, lz));
    sigma = std::max(sigma, std::abs(s(2) - s(0)));
  }
  return sigma;
}

double Case::fe_bulk_ratio() const {
  if (continuum.fe_bulk_ratio > 0)
    return continuum.fe_bulk_ratio;
  const double ratio = 1e3 * nominal_wall_stress() / matrix.mu0;
  return std::clamp(ratio, 1e5, 1e8);
}

std::array<double, 2> Case::sheet_size() const {
  if (is_tube())
    throw std::logic_error("Case::sheet_size: case '" + name + "' is a tube");
  const auto lattice = dpd::mesh::sheet_lattice(geometry);
  return {lattice.width, lattice.length};
}

continuum::GohParameters Case::goh_parameters() const {
  return goh_parameters_with_bulk(fe_bulk_ratio() * matrix.mu0);
}

continuum::GohParameters Case::goh_parameters_with_bulk(double bulk_modulus) const {
  const double a = fibres.alpha_deg * M_PI / 180.0;
  const bool tube = is_tube();
  continuum::GohParameters g;
  g.mu = matrix.mu0;
  g.tension_only = true;
  g.bulk_modulus = bulk_modulus;
  auto add = [&](const Eigen::Vector3d& dir, const dpd::FibreLaw& law) {
    continuum::FibreFamilyParameters f;
    f.a0 = dir.normalized();
    f.k1 = law.k1;
    f.k2 = law.k2;
    f.kappa = fibres.kappa;
    g.families.push_back(f);
  };
  if (fibres.layout == dpd::FibreConfig::Layout::none)
    return g;
  // Tube basis (e_r, e_θ, e_z), α from e_z; sheet (x, y, z), α from y.
  if (tube) {
    add(Eigen::Vector3d(0.0, std::sin(a), std::cos(a)), fibres.diagonal);
    add(Eigen::Vector3d(0.0, -std::sin(a), std::cos(a)), fibres.diagonal);
  } else {
    add(Eigen::Vector3d(std::sin(a), std::cos(a), 0.0), fibres.diagonal);
    add(Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0), fibres.diagonal);
  }
  if (fibres.layout == dpd::FibreConfig::Layout::four_fibre) {
    add(tube ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(1, 0, 0), fibres.circumferential);
    add(tube ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0, 1, 0), fibres.axial);
  }
  return g;
}

} // namespace mesowall::compare
