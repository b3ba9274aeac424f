/// @file problems.cc
/// @brief Tube, sheet and Gmsh-mesh drivers of the FE solver: geometry, boundary conditions,
/// load stepping with automatic step cutting, measurements (conventions §3 "Measurement", §6
/// columns).

#include "mesowall/continuum/fe/fe_problem.h"
#include "solid.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mesowall::continuum::fe {

using namespace dealii;
using detail::Solid;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Fibre directions of cylindrical-basis families (e_r, e_θ, e_z) at a reference point.
detail::FibreField cylindrical_fibres(const GohParameters& p) {
  std::vector<Eigen::Vector3d> local;
  for (const auto& f : p.families)
    local.push_back(f.a0.normalized());
  return [local](const Point<3>& X) {
    const double th = std::atan2(X[1], X[0]);
    const Eigen::Vector3d er(std::cos(th), std::sin(th), 0.0), et(-std::sin(th), std::cos(th), 0.0),
        ez(0.0, 0.0, 1.0);
    std::vector<Eigen::Vector3d> a(local.size());
    for (std::size_t i = 0; i < local.size(); ++i)
      a[i] = local[i](0) * er + local[i](1) * et + local[i](2) * ez;
    return a;
  };
}

detail::FibreField cartesian_fibres(const GohParameters& p) {
  std::vector<Eigen::Vector3d> a;
  for (const auto& f : p.families)
    a.push_back(f.a0.normalized());
  return [a](const Point<3>&) { return a; };
}

/// Nodes (vertex or higher-order support points) of a solid: the dofs of the three components.
struct Node {
  Point<3> X;
  std::array<types::global_dof_index, 3> dof{
      {numbers::invalid_dof_index, numbers::invalid_dof_index, numbers::invalid_dof_index}};
};

std::vector<Node> nodes_of(const Solid& solid) {
  std::map<std::array<long long, 3>, Node> map;
  for (const auto& sp : solid.support_points()) {
    std::array<long long, 3> key;
    for (int d = 0; d < 3; ++d)
      key[d] = std::llround(sp.X[d] * 1e9);
    Node& n = map[key];
    n.X = sp.X;
    n.dof[sp.component] = sp.dof;
  }
  std::vector<Node> out;
  for (auto& [k, n] : map)
    if (n.dof[0] != numbers::invalid_dof_index && n.dof[1] != numbers::invalid_dof_index &&
        n.dof[2] != numbers::invalid_dof_index)
      out.push_back(n);
  return out;
}

/// Mean over all ranks of f(node) for the nodes where select(node) holds.
template <class Select, class F>
double mean_over(const Solid& solid, const std::vector<Node>& nodes, Select select, F f) {
  double sum = 0, count = 0;
  for (const auto& n : nodes)
    if (select(n)) {
      sum += f(n);
      count += 1;
    }
  sum = detail::mpi_sum(sum, solid.comm());
  count = detail::mpi_sum(count, solid.comm());
  if (count == 0)
    throw std::runtime_error("FE: no mesh node found for a measurement");
  return sum / count;
}

/// Load stepping from `from` to `to` in n_substeps substeps with halving on failure (at most
/// max_step_cuts consecutive halvings; a successful step doubles the step again up to the
/// nominal one). From the second step on, the initial guess is the secant extrapolation of the
/// last two converged states. set_load(x) sets the loads of the solid for load parameter x.
template <class SetLoad>
void march(Solid& solid, SetLoad set_load, double from, double to, const FeSolverOptions& opt,
           const std::string& what, int& iterations, int& cuts) {
  const int n_sub = std::max(1, opt.n_substeps);
  double h0 = (to - from) / n_sub, h = h0, x = from;
  int local_cuts = 0;
  if (to == from) {
    set_load(to);
    std::string reason;
    int it = 0;
    if (!solid.newton(it, reason))
      throw std::runtime_error("FE " + what + ": equilibrium at load " + std::to_string(to) +
                               " failed: " + reason);
    iterations += it;
    return;
  }
  solid.reset_path();
  solid.mark_converged();
  double last_step = 0.0;
  while ((h0 > 0 && x < to) || (h0 < 0 && x > to)) {
    double step = h;
    if ((h0 > 0 && x + step > to) || (h0 < 0 && x + step < to) ||
        std::abs(to - (x + step)) < 1e-12 * std::abs(h0))
      step = to - x;
    solid.save();
    if (last_step != 0.0)
      solid.predict(step / last_step);
    set_load(x + step);
    std::string reason;
    int it = 0;
    const bool ok = solid.newton(it, reason);
    iterations += it;
    if (ok) {
      x += step;
      last_step = step;
      local_cuts = 0;
      solid.mark_converged();
      if (std::abs(h) < std::abs(h0))
        h *= 2; // recover the nominal step after a successful cut step
      continue;
    }
    solid.restore();
    ++cuts;
    if (++local_cuts > opt.max_step_cuts)
      throw std::runtime_error("FE " + what + ": load step " + std::to_string(x) + " -> " +
                               std::to_string(x + step) + " failed after " +
                               std::to_string(opt.max_step_cuts) + " step cuts: " + reason);
    h = step / 2;
  }
}

void fill_run_meta(FeRun& run, const Solid& solid, MPI_Comm comm) {
  run.n_dofs = solid.n_dofs();
  run.n_cells = solid.n_cells();
  run.n_ranks = static_cast<int>(Utilities::MPI::n_mpi_processes(comm));
  run.linear_solver = solid.linear_solver_name();
}

void write_pvd(const std::string& dir, const std::string& name,
               const std::vector<std::pair<double, std::string>>& records, MPI_Comm comm) {
  if (Utilities::MPI::this_mpi_process(comm) != 0)
    return;
  std::ofstream out(dir + "/" + name + ".pvd");
  DataOutBase::write_pvd_record(out, records);
}

} // namespace

// ------------------------------------------------------------------------------------- tube

FeRun solve_tube(const FeTubeProblem& pb, MPI_Comm comm) {
  const auto t0 = Clock::now();
  if (!(pb.R > 0 && pb.H > 0 && pb.H < 2 * pb.R))
    throw std::runtime_error("FE tube: need 0 < H < 2R");
  const double R_in = pb.R - pb.H / 2, R_out = pb.R + pb.H / 2;
  const double L = pb.length > 0 ? pb.length : pb.H;
  const int nr = pb.n_radial > 0 ? pb.n_radial : (1 << std::max(0, pb.refinement));
  const int nc = pb.n_circumferential > 0 ? pb.n_circumferential : 4 * nr;

  // Coarse mesh in (r, θ, z), mapped to Cartesian: ids 0 inner, 1 outer, 2 y = 0 plane,
  // 3 x = 0 plane, 4 z = 0, 5 z = L.
  Triangulation<3> coarse;
  GridGenerator::subdivided_hyper_rectangle(coarse, {unsigned(nr), unsigned(nc), 1u},
                                            Point<3>(R_in, 0, 0), Point<3>(R_out, M_PI / 2, L),
                                            true);
  GridTools::transform(
      [](const Point<3>& p) {
        return Point<3>(p[0] * std::cos(p[1]), p[0] * std::sin(p[1]), p[2]);
      },
      coarse);
  detail::Tria tria(comm);
  tria.copy_triangulation(coarse);
  tria.set_all_manifold_ids(0);
  const CylindricalManifold<3> cylinder(2);
  tria.set_manifold(0, cylinder);

  detail::SolidBoundary bc;
  bc.zero_component = {{2, 1u}, {3, 0u}};
  bc.pressure = {0};
  bc.axial_bottom = 4;
  bc.axial_top = 5;
  bc.axial_length = L;
  const double floor = 1e-13 * pb.material.mu * pb.R * pb.H;
  Solid solid(comm, tria, pb.material, cylindrical_fibres(pb.material), bc, pb.options, floor);
  const std::vector<Node> nodes = nodes_of(solid);

  auto radius_at = [&](double Rref) {
    return mean_over(
        solid, nodes,
        [&](const Node& n) { return std::abs(std::hypot(n.X[0], n.X[1]) - Rref) < 1e-8 * pb.R; },
        [&](const Node& n) {
          return std::hypot(n.X[0] + solid.value(n.dof[0]), n.X[1] + solid.value(n.dof[1]));
        });
  };

  // Initial state: homogeneous isochoric stretch λz.
  const double lz0 = pb.lambda_z;
  if (!(lz0 > 0))
    throw std::runtime_error("FE tube: lambda_z must be > 0");
  solid.set_axial_delta((lz0 - 1) * L);
  solid.set_displacement([lz0](const Point<3>& X) {
    Tensor<1, 3> u;
    u[0] = X[0] * (1 / std::sqrt(lz0) - 1);
    u[1] = X[1] * (1 / std::sqrt(lz0) - 1);
    return u;
  });

  double f_applied = pb.axial_force_mN; // closed-vessel applied force (force mode)
  solid.axial_free = pb.axial_mode != AxialMode::stretch;
  solid.axial_target = [&]() {
    if (pb.axial_mode == AxialMode::open)
      return 0.0;
    const double r_in = radius_at(R_in);
    return (f_applied + M_PI * r_in * r_in * solid.pressure) / 4.0; // quarter model
  };
  // ∂T/∂u of that target: T = (f + π r_in² P)/4 with r_in the mean radius of the n inner nodes,
  // ∂r_in/∂u_i = x_i / (n r_i) (x or y component of the current position over its radius).
  if (pb.axial_mode == AxialMode::force)
    solid.axial_target_gradient = [&](std::vector<std::pair<types::global_dof_index, double>>& dT) {
      dT.clear();
      auto inner = [&](const Node& n) {
        return std::abs(std::hypot(n.X[0], n.X[1]) - R_in) < 1e-8 * pb.R;
      };
      double count = 0;
      for (const auto& n : nodes)
        count += inner(n) ? 1.0 : 0.0;
      count = detail::mpi_sum(count, comm);
      const double r_in = radius_at(R_in);
      const double c = M_PI * 2.0 * r_in * solid.pressure / (4.0 * count);
      for (const auto& n : nodes)
        if (inner(n)) {
          const double x = n.X[0] + solid.value(n.dof[0]), y = n.X[1] + solid.value(n.dof[1]);
          const double r = std::hypot(x, y);
          dT.emplace_back(n.dof[0], c * x / r);
          dT.emplace_back(n.dof[1], c * y / r);
        }
    };

  FeRun run;
  fill_run_meta(run, solid, comm);
  const bool p_sweep = pb.sweep == TubeSweep::pressure;
  if (!p_sweep && pb.axial_mode != AxialMode::force)
    throw std::runtime_error("FE tube: an axial-force sweep needs axial_mode = force");
  run.table.columns = {p_sweep ? "P_kPa" : "F_mN",
                       "lambda_theta",
                       "lambda_z",
                       "outer_diameter_mm",
                       "r_in_mm",
                       "axial_force_mN",
                       "wall_axial_force_mN",
                       "thickness_mm",
                       "newton_iterations",
                       "step_seconds"};
  std::vector<std::pair<double, std::string>> pvd;
  double previous = 0.0;
  if (p_sweep)
    solid.pressure = 0.0;
  else
    solid.pressure = pb.pressure_kPa, f_applied = 0.0;
  // For an axial-force sweep the pressure is applied first (at f = 0, closed vessel).
  if (!p_sweep && pb.pressure_kPa != 0.0) {
    int it = 0, cuts = 0;
    march(
        solid, [&](double P) { solid.pressure = P; }, 0.0, pb.pressure_kPa, pb.options,
        "tube (initial pressure)", it, cuts);
    run.n_step_cuts += cuts;
  }
  for (std::size_t k = 0; k < pb.loads.size(); ++k) {
    const auto ts = Clock::now();
    const double load = pb.loads[k];
    int it = 0, cuts = 0;
    if (p_sweep)
      march(
          solid, [&](double P) { solid.pressure = P; }, previous, load, pb.options, "tube", it,
          cuts);
    else
      march(
          solid, [&](double f) { f_applied = f; }, previous, load, pb.options, "tube", it, cuts);
    previous = load;
    run.n_step_cuts += cuts;
    const double r_in = radius_at(R_in), r_out = radius_at(R_out);
    const double r_mid = 0.5 * (r_in + r_out); // as the thick-wall reference
    const double lz = 1 + solid.axial_delta() / L;
    const double N_wall = 4.0 * solid.axial_reaction();
    const double P = solid.pressure;
    const double dt = seconds_since(ts);
    run.table.add_row({load, r_mid / pb.R, lz, 2 * r_out, r_in, N_wall - M_PI * r_in * r_in * P,
                       N_wall, r_out - r_in, double(it), dt});
    run.newton_iterations.push_back(it);
    run.step_seconds.push_back(dt);
    if (!pb.options.output_dir.empty()) {
      pvd.emplace_back(
          load, solid.write_output(pb.options.output_dir, pb.options.output_name, unsigned(k)));
      write_pvd(pb.options.output_dir, pb.options.output_name, pvd, comm);
    }
  }
  run.wall_seconds = seconds_since(t0);
  return run;
}

// ------------------------------------------------------------------------------------ sheet

FeRun solve_sheet(const FeSheetProblem& pb, MPI_Comm comm) {
  const auto t0 = Clock::now();
  if (!(pb.Lx > 0 && pb.Ly > 0 && pb.H > 0))
    throw std::runtime_error("FE sheet: need Lx, Ly, H > 0");
  const int n = std::max(1, pb.n_cells);
  // One eighth: ids 0 x = 0, 1 x = Lx/2, 2 y = 0, 3 y = Ly/2, 4 z = 0 (mid-plane), 5 z = H/2.
  Triangulation<3> coarse;
  GridGenerator::subdivided_hyper_rectangle(coarse, {unsigned(n), unsigned(n), 1u},
                                            Point<3>(0, 0, 0),
                                            Point<3>(pb.Lx / 2, pb.Ly / 2, pb.H / 2), true);
  detail::Tria tria(comm);
  tria.copy_triangulation(coarse);
  detail::SolidBoundary bc;
  bc.zero_component = {{0, 0u}, {2, 1u}, {4, 2u}};
  Tensor<1, 3> tx, ty;
  tx[0] = pb.x_share / (pb.Ly * pb.H); // traction per unit edge force F (reference)
  ty[1] = pb.y_share / (pb.Lx * pb.H);
  bc.traction = {{1, tx}, {3, ty}};
  const double floor = 1e-13 * pb.material.mu * pb.Lx * pb.H;
  Solid solid(comm, tria, pb.material, cartesian_fibres(pb.material), bc, pb.options, floor);
  const std::vector<Node> nodes = nodes_of(solid);
  auto face_mean = [&](int d, double Xd) {
    return mean_over(
        solid, nodes, [&](const Node& nd) { return std::abs(nd.X[d] - Xd) < 1e-9 * pb.Lx; },
        [&](const Node& nd) { return nd.X[d] + solid.value(nd.dof[d]); });
  };
  FeRun run;
  fill_run_meta(run, solid, comm);
  run.table.columns = {"F_mN",         "lambda_x",          "lambda_y",
                       "thickness_mm", "newton_iterations", "step_seconds"};
  std::vector<std::pair<double, std::string>> pvd;
  double previous = 0.0;
  for (std::size_t k = 0; k < pb.forces_mN.size(); ++k) {
    const auto ts = Clock::now();
    int it = 0, cuts = 0;
    march(
        solid, [&](double F) { solid.traction_scale = F; }, previous, pb.forces_mN[k], pb.options,
        "sheet", it, cuts);
    previous = pb.forces_mN[k];
    run.n_step_cuts += cuts;
    const double lx = face_mean(0, pb.Lx / 2) / (pb.Lx / 2);
    const double ly = face_mean(1, pb.Ly / 2) / (pb.Ly / 2);
    const double h = 2 * face_mean(2, pb.H / 2);
    const double dt = seconds_since(ts);
    run.table.add_row({pb.forces_mN[k], lx, ly, h, double(it), dt});
    run.newton_iterations.push_back(it);
    run.step_seconds.push_back(dt);
    if (!pb.options.output_dir.empty()) {
      pvd.emplace_back(pb.forces_mN[k], solid.write_output(pb.options.output_dir,
                                                           pb.options.output_name, unsigned(k)));
      write_pvd(pb.options.output_dir, pb.options.output_name, pvd, comm);
    }
  }
  run.wall_seconds = seconds_since(t0);
  return run;
}

// ------------------------------------------------------------------------------------- mesh

FeRun solve_mesh(const FeMeshProblem& pb, MPI_Comm comm) {
  const auto t0 = Clock::now();
  Triangulation<3> coarse;
  {
    GridIn<3> in;
    in.attach_triangulation(coarse);
    std::ifstream file(pb.msh_file);
    if (!file)
      throw std::runtime_error("FE mesh: cannot open " + pb.msh_file);
    try {
      in.read_msh(file);
    } catch (const std::exception& e) {
      throw std::runtime_error("FE mesh: cannot read " + pb.msh_file + ": " + e.what());
    }
  }
  detail::Tria tria(comm);
  tria.copy_triangulation(coarse);
  const CylindricalManifold<3> cylinder(2);
  if (pb.cylindrical_manifold) {
    tria.set_all_manifold_ids(0);
    tria.set_manifold(0, cylinder);
  }
  if (pb.global_refinements > 0)
    tria.refine_global(unsigned(pb.global_refinements));
  detail::SolidBoundary bc;
  const auto ids = tria.get_boundary_ids();
  auto has = [&](int id) {
    for (auto b : ids)
      if (int(b) == id)
        return true;
    return false;
  };
  if (has(pb.symmetry_x_id))
    bc.zero_component.push_back({pb.symmetry_x_id, 0u});
  if (has(pb.symmetry_y_id))
    bc.zero_component.push_back({pb.symmetry_y_id, 1u});
  if (has(pb.symmetry_z_id))
    bc.zero_component.push_back({pb.symmetry_z_id, 2u});
  if (has(pb.fixed_id))
    bc.clamped.push_back(pb.fixed_id);
  if (has(pb.pressure_id))
    bc.pressure.push_back(pb.pressure_id);
  const double scale = GridTools::diameter(tria);
  Solid solid(comm, tria, pb.material,
              pb.cylindrical_fibres ? cylindrical_fibres(pb.material)
                                    : cartesian_fibres(pb.material),
              bc, pb.options, 1e-13 * pb.material.mu * scale * scale);
  const std::vector<Node> nodes = nodes_of(solid);
  FeRun run;
  fill_run_meta(run, solid, comm);
  run.table.columns = {"P_kPa", "max_displacement_mm", "newton_iterations", "step_seconds"};
  std::vector<std::pair<double, std::string>> pvd;
  double previous = 0.0;
  for (std::size_t k = 0; k < pb.pressures_kPa.size(); ++k) {
    const auto ts = Clock::now();
    int it = 0, cuts = 0;
    march(
        solid, [&](double P) { solid.pressure = P; }, previous, pb.pressures_kPa[k], pb.options,
        "mesh", it, cuts);
    previous = pb.pressures_kPa[k];
    run.n_step_cuts += cuts;
    double umax = 0;
    for (const auto& nd : nodes)
      umax = std::max(umax, std::sqrt(std::pow(solid.value(nd.dof[0]), 2) +
                                      std::pow(solid.value(nd.dof[1]), 2) +
                                      std::pow(solid.value(nd.dof[2]), 2)));
    umax = Utilities::MPI::max(umax, comm);
    const double dt = seconds_since(ts);
    run.table.add_row({pb.pressures_kPa[k], umax, double(it), dt});
    run.newton_iterations.push_back(it);
    run.step_seconds.push_back(dt);
    if (!pb.options.output_dir.empty()) {
      pvd.emplace_back(
          pb.pressures_kPa[k],
          solid.write_output(pb.options.output_dir, pb.options.output_name, unsigned(k)));
      write_pvd(pb.options.output_dir, pb.options.output_name, pvd, comm);
    }
  }
  run.wall_seconds = seconds_since(t0);
  return run;
}

} // namespace mesowall::continuum::fe
