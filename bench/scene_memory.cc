/// @file scene_memory.cc
/// @brief Resident memory of one DPD scene against its particle count: the table-2 sheet
/// (alpha = 30 deg, wlc_pow matrix with area constraints, two fibre families, binding, edge
/// forces) grown in width and length at the paper's l0, built with dpd::build_scene, then
/// explicit steps (refresh + forces + a damped update, what the velocity-Verlet step does per
/// particle). One size per process, so that the figures of one size do not hold the memory of
/// another:
///
///   build/bench/scene_memory SCALE [STEPS]
///
/// prints `particles, bonds, triangles, resident MB after the build and after the steps, peak
/// MB, bytes per particle` (resident = VmRSS, peak = VmHWM of /proc/self/status, less the
/// program's resident size before the build). docs/scaling.md has the measured points.

#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/scene.h>
#include <mesowall/dpd/scene_builder.h>
#include <mesowall/dpd/terms/edge_forces.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

using namespace mesowall::dpd;

namespace {

/// A field of /proc/self/status in MB (VmRSS, VmHWM).
double status_mb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field + ":", 0) == 0)
      return std::stod(line.substr(field.size() + 1)) / 1024.0; // kB
  throw std::runtime_error("no " + field + " in /proc/self/status");
}

/// The table-2 sheet (alpha = 30 deg) scaled by `scale` in width and length, l0 kept.
SceneConfig sheet(double scale) {
  for (const auto& pm : mesh::paper_meshes()) {
    if (pm.name != "table2_alpha30")
      continue;
    SceneConfig c;
    c.name = pm.name;
    c.geometry = pm.geometry;
    c.geometry.width *= scale;
    c.geometry.length *= scale;
    c.fibres = pm.fibres;
    c.fibres.diagonal = {996.6, 524.6};
    c.matrix.model = MatrixConfig::Model::wlc_pow;
    c.matrix.mu0 = 7.64;
    c.matrix.l_max_ratio = 5.0;
    c.matrix.pow_exponent = 2.0;
    LoadStep s;
    s.edge_force_mN = 50.0; // enables edge_forces
    c.load_path = {s};
    return c;
  }
  throw std::runtime_error("scene_memory: no paper mesh table2_alpha30");
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: scene_memory SCALE [STEPS]\n");
    return 2;
  }
  const double scale = std::stod(argv[1]);
  const int steps = argc > 2 ? std::stoi(argv[2]) : 3;
  const double base = status_mb("VmRSS");
  Scene s = build_scene(sheet(scale));
  const double built = status_mb("VmRSS") - base;
  const double dt = 1e-6;
  for (int k = 0; k < steps; ++k) {
    s.update_state();
    s.compute_forces();
    s.particles.x += dt * dt * s.particles.f; // a damped explicit update (positions only)
  }
  const double stepped = status_mb("VmRSS") - base, peak = status_mb("VmHWM") - base;
  const long n = static_cast<long>(s.particles.size());
  std::printf("%ld particles, %zu matrix edges, %zu triangles, %d terms: resident %.1f MB built, "
              "%.1f MB after %d steps, peak %.1f MB, %.0f bytes per particle\n",
              n, s.mesh.topology.matrix_edges.size(), s.mesh.topology.triangles.size(),
              static_cast<int>(s.terms.size()), built, stepped, steps, peak,
              peak * 1048576.0 / static_cast<double>(n));
  return 0;
}
