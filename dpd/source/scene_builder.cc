#include <mesowall/dpd/scene_builder.h>

#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/mesh/tube.h>
#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/edge_forces.h>
#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/dispersed_fibre_springs.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/luminal_pressure.h>
#include <mesowall/dpd/terms/matrix_bending.h>
#include <mesowall/dpd/terms/matrix_curvature_difference.h>
#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>
#include <mesowall/dpd/thickness.h>

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

namespace mesowall::dpd {

double default_curvature_difference_stiffness(const SceneConfig& c) {
  if (c.fibres.layout == FibreConfig::Layout::none || c.geometry.kind != GeometryConfig::Kind::tube)
    return 0.0;
  return curvature_difference_ratio * c.matrix.mu0 * c.geometry.thickness * c.geometry.l0 *
         c.geometry.l0;
}

bool fibres_between_matrix_nodes(const WallMesh& mesh) {
  if (mesh.X0.cols() == 0)
    return false;
  const double z_min = mesh.X0.row(2).minCoeff(), z_max = mesh.X0.row(2).maxCoeff();
  const double tol = 1e-9 * std::max(1.0, z_max - z_min);
  for (const Binding& b : mesh.topology.bindings) {
    const double z = mesh.X0(2, b.particle);
    if (z - z_min <= tol || z_max - z <= tol)
      continue; // end-plane particles of cut fibres: held by the end conditions
    if (b.bary.maxCoeff() < 1.0 - 1e-9)
      return true;
  }
  return false;
}

TermSelection select_terms(const SceneConfig& c) {
  TermSelection s;
  const bool tube = c.geometry.kind == GeometryConfig::Kind::tube;
  s.neo_hookean = c.matrix.model == MatrixConfig::Model::neo_hookean;
  s.wlc_pow = !s.neo_hookean;
  s.k_a = c.matrix.k_a < 0.0 ? c.matrix.mu0 : c.matrix.k_a;
  s.area_constraint = s.wlc_pow && s.k_a != 0.0;
  s.fibre_springs = c.fibres.layout != FibreConfig::Layout::none;
  s.matrix_bending = c.matrix.bending_stiffness > 0.0;
  s.curvature_difference_stiffness = c.matrix.curvature_difference_stiffness < 0.0
                                         ? default_curvature_difference_stiffness(c)
                                         : c.matrix.curvature_difference_stiffness;
  s.matrix_curvature_difference = s.curvature_difference_stiffness > 0.0;
  s.k_mf = c.fibres.k_mf < 0.0 ? 1e4 * c.matrix.mu0 * c.geometry.thickness : c.fibres.k_mf;
  s.binding = s.fibre_springs && s.k_mf > 0.0; // a binding of zero stiffness binds nothing
  for (const auto& step : c.load_path) {
    if (tube && step.pressure_kPa != 0.0)
      s.luminal_pressure = true;
    if (!tube && step.edge_force_mN != 0.0)
      s.edge_forces = true;
    if (tube && step.axial_force_mN != 0.0 && !std::isfinite(step.axial_stretch))
      s.edge_forces = true;
  }
  return s;
}

std::vector<FibreLaw> fibre_laws(const WallMesh& mesh, const FibreConfig& config) {
  std::vector<FibreLaw> laws;
  for (const auto& family : mesh.topology.fibre_families) {
    if (family.name.rfind("diagonal", 0) == 0)
      laws.push_back(config.diagonal);
    else if (family.name == "circumferential")
      laws.push_back(config.circumferential);
    else if (family.name == "axial")
      laws.push_back(config.axial);
    else
      throw std::runtime_error("fibre_laws: no law for fibre family '" + family.name + "'");
  }
  return laws;
}

std::unique_ptr<ForceTerm> make_fibre_springs(const WallMesh& mesh, const FibreConfig& config) {
  if (config.kappa == 0.0)
    return std::make_unique<FibreSprings>(mesh, fibre_laws(mesh, config));
  return std::make_unique<DispersedFibreSprings>(mesh, fibre_laws(mesh, config), config.kappa);
}

int halve_end_row_circumferential_cells(WallMesh& mesh) {
  const auto& groups = mesh.topology.groups;
  int n = 0;
  for (const char* name : {"z_min", "z_max"}) {
    const auto it = groups.find(name);
    if (it == groups.end())
      continue;
    std::vector<char> in(static_cast<std::size_t>(mesh.X0.cols()), 0);
    for (int i : it->second)
      in[static_cast<std::size_t>(i)] = 1;
    for (auto& family : mesh.topology.fibre_families) {
      if (family.name != "circumferential")
        continue;
      for (std::size_t b = 0; b < family.bonds.size(); ++b)
        if (in[static_cast<std::size_t>(family.bonds[b][0])] &&
            in[static_cast<std::size_t>(family.bonds[b][1])]) {
          family.d_f0[b] *= 0.5;
          ++n;
        }
    }
  }
  return n;
}

Scene build_scene(const SceneConfig& config) {
  const bool tube = config.geometry.kind == GeometryConfig::Kind::tube;
  WallMesh mesh =
      tube ? make_tube(config.geometry, config.fibres) : make_sheet(config.geometry, config.fibres);
  if (tube)
    halve_end_row_circumferential_cells(mesh);
  return build_scene(config, std::move(mesh));
}

Scene build_scene(const SceneConfig& config, WallMesh wall_mesh) {
  Scene scene;
  scene.config = config;
  const bool tube = config.geometry.kind == GeometryConfig::Kind::tube;
  scene.mesh = std::move(wall_mesh);
  const WallMesh& mesh = scene.mesh;
  const Eigen::Index n = mesh.X0.cols();
  Particles& p = scene.particles;
  p.resize(n);
  p.x = mesh.X0;
  p.kind = mesh.kind;
  p.layer = mesh.layer;
  p.thickness = mesh.h0;
  scene.triangle_thickness = mesh.triangle_h0;
  auto field = std::make_shared<ThicknessField>(mesh);
  scene.thickness_model = [field](const Positions& x, Eigen::VectorXd& hp, Eigen::VectorXd& ht) {
    field->compute(x, hp, ht);
  };
  scene.force_unit = config.matrix.mu0 * config.geometry.thickness * config.geometry.l0 /
                     std::pow(2.0, config.geometry.refinement);
  if (!(scene.force_unit > 0.0))
    scene.force_unit = 1.0;

  const TermSelection s = select_terms(config);
  if (s.neo_hookean)
    scene.terms.push_back(std::make_unique<NeoHookeanMatrix>(mesh, config.matrix.mu0));
  if (s.wlc_pow)
    scene.terms.push_back(std::make_unique<WlcPowSprings>(
        mesh, config.matrix.mu0, config.matrix.l_max_ratio, config.matrix.pow_exponent));
  if (s.area_constraint)
    scene.terms.push_back(std::make_unique<AreaConstraint>(mesh, s.k_a));
  if (s.matrix_bending)
    scene.terms.push_back(std::make_unique<MatrixBending>(mesh, config.matrix.bending_stiffness));
  const bool stabilise =
      s.matrix_curvature_difference &&
      (config.matrix.curvature_difference_stiffness > 0.0 || fibres_between_matrix_nodes(mesh) ||
       config.fibres.kappa > 0.0);
  if (stabilise)
    scene.terms.push_back(
        std::make_unique<MatrixCurvatureDifference>(mesh, s.curvature_difference_stiffness));
  if (s.fibre_springs)
    scene.terms.push_back(make_fibre_springs(mesh, config.fibres));
  if (s.binding && !mesh.topology.bindings.empty())
    scene.terms.push_back(std::make_unique<FibreMatrixBinding>(mesh, s.k_mf));
  if (s.luminal_pressure) {
    scene.terms.push_back(std::make_unique<LuminalPressure>(mesh, 0.0));
    scene.conservative = false;
  }
  if (s.edge_forces) {
    if (tube)
      scene.terms.push_back(
          std::make_unique<EdgeForces>(mesh, std::vector<std::string>{"z_min", "z_max"}));
    else
      scene.terms.push_back(std::make_unique<EdgeForces>(
          mesh, std::vector<std::string>{"x_min", "x_max", "y_min", "y_max"}));
  }
  scene.update_state();
  if (config.solver.verbose)
    std::cerr << "scene '" << config.name << "': " << (tube ? "tube" : "sheet") << ", "
              << mesh.summary() << "\n  terms: " << scene.term_list() << "\n";
  return scene;
}

} // namespace mesowall::dpd
