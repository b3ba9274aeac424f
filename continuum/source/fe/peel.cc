/// @file peel.cc
/// @brief FE cohesive-zone T-peel (see fe_peel.h, docs/peel.md): mesh of the folded layer, the
/// interface law on the z = 0 faces with its damage history per face quadrature point, grip
/// displacement stepping with halving, force, front, arm stretch and energy measurements.

#include "mesowall/continuum/fe/fe_peel.h"
#include "solid.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <array>
#include <map>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace mesowall::continuum::fe {

using namespace dealii;
using detail::Solid;

namespace {

using Clock = std::chrono::steady_clock;

enum Boundary : int {
  mid_plane = 0,  ///< x = 0: u_x = 0
  side = 1,       ///< x = width: free
  grip = 2,       ///< top of the flap: u_z = grip displacement (axial mode), free in y
  far_end = 3,    ///< y = bonded_length: u_y = 0
  interface = 4,  ///< z = 0, y > 0: the cohesive law
  free_face = 5,
  none = 99
};

/// The folded layer in (y, z): flap column y in [-h, 0] from z = 0 to z_top, plate y in
/// [0, L] for z in [0, h]; extruded one cell across x.
void make_mesh(const FePeelProblem& pb, Triangulation<3>& out) {
  const double h = pb.thickness / 2, L = pb.bonded_length;
  const double z_top = pb.thickness / 4 + pb.precrack_length;
  // Refinement halves the cells in y and z only: the solution is homogeneous across x.
  const unsigned nt = unsigned(std::max(1, pb.cells_through_layer)) << std::max(0, pb.refinement);
  const double dy = pb.cell_length / double(1 << std::max(0, pb.refinement));
  const unsigned ny = unsigned(std::max(1L, std::lround(L / dy)));
  const double arm = z_top - h;
  const unsigned na = unsigned(std::max(1L, std::lround(arm / (h / nt))));
  Triangulation<2> corner, plate, flap, tmp, all;
  GridGenerator::subdivided_hyper_rectangle(corner, {nt, nt}, Point<2>(-h, 0), Point<2>(0, h));
  GridGenerator::subdivided_hyper_rectangle(plate, {ny, nt}, Point<2>(0, 0), Point<2>(L, h));
  GridGenerator::subdivided_hyper_rectangle(flap, {nt, na}, Point<2>(-h, h), Point<2>(0, z_top));
  GridGenerator::merge_triangulations(corner, plate, tmp);
  GridGenerator::merge_triangulations(tmp, flap, all);
  Triangulation<3> ext;
  GridGenerator::extrude_triangulation(all, 2, pb.width, ext);
  // (a, b, c) -> (x = c, y = a, z = b): a cyclic permutation keeps the orientation.
  GridTools::transform([](const Point<3>& p) { return Point<3>(p[2], p[0], p[1]); }, ext);
  const double tol = 1e-9 * std::max(L, 1.0);
  for (const auto& cell : ext.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary())
        continue;
      const Point<3> c = cell->face(f)->center();
      int id = free_face;
      if (std::abs(c[0]) < tol)
        id = mid_plane;
      else if (std::abs(c[0] - pb.width) < tol)
        id = side;
      else if (std::abs(c[2] - z_top) < tol)
        id = grip;
      else if (std::abs(c[1] - L) < tol)
        id = far_end;
      else if (std::abs(c[2]) < tol && c[1] > 0)
        id = interface;
      cell->face(f)->set_boundary_id(types::boundary_id(id));
    }
  out.copy_triangulation(ext);
}

/// Per face quadrature point of the interface: reference y, area weight, committed history
/// and opening, and the trial values of the last evaluation.
struct InterfacePoints {
  std::vector<double> Y, da, history, opening, trial_history, trial_opening;
  std::vector<char> used;
  void resize(std::size_t n) {
    for (auto* v : {&Y, &da, &history, &opening, &trial_history, &trial_opening})
      v->assign(n, 0.0);
    used.assign(n, 0);
  }
};

} // namespace

FePeelRun solve_peel(const FePeelProblem& pb, MPI_Comm comm) {
  const auto t0 = Clock::now();
  const double h = pb.thickness / 2, L = pb.bonded_length, a0 = pb.precrack_length;
  if (!(pb.thickness > 0 && L > 0 && pb.width > 0 && a0 > pb.thickness / 4 && pb.step > 0 &&
        pb.grip_travel > 0))
    throw std::runtime_error("FE peel: need thickness, bonded length, width, step, grip travel "
                             "> 0 and precrack length > thickness/4");
  const CohesiveLaw law(pb.bonds);
  const double z_top = pb.thickness / 4 + a0;

  Triangulation<3> coarse;
  make_mesh(pb, coarse);
  detail::Tria tria(comm);
  tria.copy_triangulation(coarse);

  // Fibres along the strip in the plate and the corner, along the flap (z) in the flap.
  std::vector<Eigen::Vector3d> a_plate, a_flap;
  for (const auto& f : pb.material.families) {
    const Eigen::Vector3d a = f.a0.normalized();
    a_plate.push_back(a);
    a_flap.push_back(Eigen::Vector3d(a(0), 0.0, a(1)).normalized());
  }
  detail::FibreField fibres = [&, h](const Point<3>& X) { return X[2] > h ? a_flap : a_plate; };

  const unsigned nqf = unsigned((pb.options.degree + 1) * (pb.options.degree + 1));
  InterfacePoints ip;
  ip.resize(std::size_t(tria.n_active_cells()) * 6 * nqf);
  double ds = pb.step; // current grip increment (viscous term)
  const double eta = pb.viscosity;

  detail::SolidBoundary bc;
  bc.zero_component = {{mid_plane, 0u}, {far_end, 1u}};
  bc.axial_top = grip;
  bc.axial_bottom = none;
  bc.axial_length = z_top;
  bc.surface_id = interface;
  bc.surface_law = [&](std::size_t key, const Point<3>& X, double da, const Tensor<1, 3>& u,
                       Tensor<1, 3>& t, Tensor<2, 3>& dt) {
    const double delta = 2.0 * u[2];
    const CohesiveLaw::Value v = law.evaluate(delta, ip.history[key]);
    double T = v.traction, K = v.tangent;
    if (eta > 0) {
      T += eta * (delta - ip.opening[key]) / ds;
      K += eta / ds;
    }
    t = 0;
    dt = 0;
    t[2] = -T;           // on the upper layer: pulled down while open
    dt[2][2] = -2.0 * K; // d t_z / d u_z
    ip.Y[key] = X[1];
    ip.da[key] = da;
    ip.trial_history[key] = v.history;
    ip.trial_opening[key] = delta;
    ip.used[key] = 1;
  };
  const double floor = 1e-12 * pb.material.mu * pb.width * h;
  Solid solid(comm, tria, pb.material, fibres, bc, pb.options, floor);

  // Mid-surface nodes at x = 0 (arm stretch): reference y, z and dofs.
  struct MidNode {
    double Y;
    types::global_dof_index dy, dz;
  };
  std::vector<MidNode> mid;
  {
    std::map<long long, std::pair<types::global_dof_index, types::global_dof_index>> m;
    std::map<long long, double> ys;
    for (const auto& sp : solid.support_points())
      if (std::abs(sp.X[0]) < 1e-9 && std::abs(sp.X[2] - h / 2) < 1e-9 && sp.X[1] >= 0) {
        const long long k = std::llround(sp.X[1] * 1e9);
        ys[k] = sp.X[1];
        auto& e = m.try_emplace(k, numbers::invalid_dof_index, numbers::invalid_dof_index)
                      .first->second;
        if (sp.component == 1)
          e.first = sp.dof;
        if (sp.component == 2)
          e.second = sp.dof;
      }
    for (const auto& [k, e] : m)
      if (e.first != numbers::invalid_dof_index && e.second != numbers::invalid_dof_index)
        mid.push_back({ys[k], e.first, e.second});
  }

  FePeelRun run;
  run.n_dofs = solid.n_dofs();
  run.n_cells = solid.n_cells();
  run.linear_solver = solid.linear_solver_name();
  run.toughness = law.toughness();
  run.table.columns = {"grip_displacement_mm", "peel_force_per_width_mN_per_mm",
                       "delamination_length_mm", "arm_stretch", "drive_work_mJ_per_mm",
                       "dissipated_mJ_per_mm", "viscous_mJ_per_mm", "newton_iterations"};

  double broken_energy = 0, viscous = 0, work = 0, F_old = 0, d_old = 0;
  // Commit of an accepted state: bonds broken between the old and the new history (midpoint
  // energy K0 l²/2 per bond), viscous dissipation, then the new history.
  auto commit = [&]() {
    double e = 0, ev = 0;
    for (std::size_t k = 0; k < ip.used.size(); ++k) {
      if (!ip.used[k])
        continue;
      const double a = ip.history[k], b = ip.trial_history[k];
      if (b > a) {
        const double l = 0.5 * (a + b);
        e += ip.da[k] * (law.survival(a) - law.survival(b)) * 0.5 * law.initial_stiffness() * l * l;
      }
      if (eta > 0) {
        const double r = ip.trial_opening[k] - ip.opening[k];
        ev += ip.da[k] * eta * r * r / ds;
      }
      ip.history[k] = b;
      ip.opening[k] = ip.trial_opening[k];
    }
    broken_energy += detail::mpi_sum(e, comm) / pb.width;
    viscous += detail::mpi_sum(ev, comm) / pb.width;
  };
  auto front = [&]() {
    double broken = 0;
    for (std::size_t k = 0; k < ip.used.size(); ++k)
      if (ip.used[k])
        broken += ip.da[k] * (1.0 - law.survival(ip.history[k]));
    return a0 + detail::mpi_sum(broken, comm) / pb.width;
  };
  // Arm stretch: current length / reference length of the mid-surface line over the middle
  // half of the peeled part, between the fold (bent) and the front (bending and opening); 0
  // while less than 0.5 mm is peeled.
  auto arm_stretch = [&](double delam) {
    const double peeled = delam - a0;
    if (peeled < 0.5)
      return 0.0;
    const double y_lo = 0.25 * peeled, y_hi = 0.75 * peeled;
    std::vector<double> loc;
    for (const auto& n : mid)
      if (n.Y >= y_lo && n.Y <= y_hi) {
        loc.push_back(n.Y);
        loc.push_back(n.Y + solid.value(n.dy));
        loc.push_back(h / 2 + solid.value(n.dz));
      }
    const std::vector<std::vector<double>> all = Utilities::MPI::all_gather(comm, loc);
    std::vector<std::array<double, 3>> pts;
    for (const auto& v : all)
      for (std::size_t i = 0; i + 2 < v.size(); i += 3)
        pts.push_back({v[i], v[i + 1], v[i + 2]});
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end(),
                          [](const auto& p, const auto& q) { return std::abs(p[0] - q[0]) < 1e-12; }),
              pts.end());
    if (pts.size() < 2)
      return 0.0;
    double s = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      s += std::hypot(pts[i][1] - pts[i - 1][1], pts[i][2] - pts[i - 1][2]);
    return s / (pts.back()[0] - pts.front()[0]);
  };

  const bool write = !pb.options.output_dir.empty();
  const int n_nominal = int(std::ceil(pb.grip_travel / pb.step - 1e-9));
  const int every = pb.output_every > 0 ? pb.output_every : std::max(1, n_nominal / 10);
  std::vector<std::pair<double, std::string>> pvd;
  const bool verbose = pb.options.verbose || std::getenv("MESOWALL_FE_VERBOSE");
  double s = 0, step = pb.step;
  int local_cuts = 0, n_out = 0, accepted = 0;
  solid.reset_path();
  solid.mark_converged();
  double last_step = 0;
  while (s < pb.grip_travel - 1e-12 * pb.grip_travel) {
    const double st = std::min(step, pb.grip_travel - s);
    solid.save();
    if (last_step > 0)
      solid.predict(st / last_step);
    ds = st;
    solid.set_axial_delta(s + st);
    int it = 0;
    std::string reason;
    const bool ok = solid.newton(it, reason);
    run.newton_iterations += it;
    if (!ok) {
      solid.restore();
      ++run.n_step_cuts;
      if (++local_cuts > pb.options.max_step_cuts)
        throw std::runtime_error("FE peel: grip step " + std::to_string(s) + " -> " +
                                 std::to_string(s + st) + " mm failed after " +
                                 std::to_string(pb.options.max_step_cuts) +
                                 " step cuts: " + reason);
      step = st / 2;
      if (step < 1e-6 * pb.step)
        throw std::runtime_error("FE peel: grip step below 1e-6 of the nominal one at " +
                                 std::to_string(s) + " mm: " + reason);
      continue;
    }
    commit();
    const double F = solid.axial_reaction() / pb.width;
    work += 0.5 * (F + F_old) * (s + st - d_old);
    F_old = F;
    d_old = s + st;
    s += st;
    last_step = st;
    local_cuts = 0;
    solid.mark_converged();
    if (step < pb.step)
      step = std::min(pb.step, 2 * step);
    ++accepted;
    const double delam = front();
    run.table.add_row({s, F, delam, arm_stretch(delam), work, broken_energy, viscous, double(it)});
    if (verbose && Utilities::MPI::this_mpi_process(comm) == 0)
      std::printf("  peel s = %.4f  F = %.5g  front = %.4f  it %d\n", s, F, delam, it);
    if (write && (accepted % every == 0 || s >= pb.grip_travel - 1e-12)) {
      pvd.emplace_back(s, solid.write_output(pb.options.output_dir, pb.options.output_name,
                                             unsigned(n_out++)));
      if (Utilities::MPI::this_mpi_process(comm) == 0) {
        std::ofstream o(pb.options.output_dir + "/" + pb.options.output_name + ".pvd");
        DataOutBase::write_pvd_record(o, pvd);
      }
    }
    // The last ligament snaps unstably under displacement control: stop before it.
    if (delam >= a0 + pb.stop_fraction * L)
      break;
  }
  run.n_steps = accepted;

  // Steady part and initiation peak.
  const auto& rows = run.table.rows;
  double sum = 0, sum2 = 0, n = 0, broken_area = 0, n_arm = 0;
  for (const auto& r : rows) {
    const double d = r[2];
    if (d >= a0 + pb.steady_from * L && d <= a0 + pb.steady_to * L) {
      sum += r[1];
      sum2 += r[1] * r[1];
      n += 1;
      if (r[3] > 0) {
        run.steady_arm_stretch += r[3];
        n_arm += 1;
      }
    }
    if (d <= a0 + 0.5)
      run.peak_force = std::max(run.peak_force, r[1]);
  }
  if (n > 0) {
    run.steady_force = sum / n;
    run.steady_force_sd = std::sqrt(std::max(0.0, sum2 / n - run.steady_force * run.steady_force));
    run.steady_arm_stretch = n_arm > 0 ? run.steady_arm_stretch / n_arm : 0.0;
  }
  if (!rows.empty())
    broken_area = rows.back()[2] - a0;
  run.apparent_toughness = broken_area > 0 ? broken_energy / broken_area : 0.0;
  run.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return run;
}

} // namespace mesowall::continuum::fe
