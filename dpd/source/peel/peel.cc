#include <mesowall/dpd/peel/peel.h>

#include <mesowall/dpd/io/vtk.h>
#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/terms/dpd_pair_forces.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <time.h>

namespace mesowall::dpd {

std::vector<double> draw_positive_normal(std::size_t n, double mean, double sd,
                                         PeelConfig::Truncation truncation, double clamp_fraction,
                                         std::uint64_t seed, std::uint64_t stream) {
  if (!(mean > 0.0) || !(sd >= 0.0))
    throw std::invalid_argument("draw_positive_normal: need mean > 0 and sd >= 0 (mean " +
                                std::to_string(mean) + ", sd " + std::to_string(sd) + ")");
  std::vector<double> out(n);
  for (std::size_t b = 0; b < n; ++b) {
    double v = mean;
    if (sd > 0.0) {
      for (std::uint64_t attempt = 0;; ++attempt) {
        v = mean + sd * counter_rng::normal(b, stream, attempt, seed);
        if (v > 0.0)
          break;
        if (truncation == PeelConfig::Truncation::clamp) {
          v = clamp_fraction * mean;
          break;
        }
        if (attempt > 1000000)
          throw std::runtime_error("draw_positive_normal: no positive draw (mean/sd too small)");
      }
    }
    out[b] = v;
  }
  return out;
}

namespace {

/// The scene config of one peel layer: a sheet of thickness H/2 with the case's matrix and
/// fibres, no load path (the grips move the layers). build_scene chooses its terms.
SceneConfig layer_config(const PeelConfig& c, const GeometryConfig& g) {
  SceneConfig sc;
  sc.name = "peel";
  sc.geometry = g;
  sc.matrix = c.matrix;
  sc.fibres = c.fibres;
  return sc;
}

} // namespace

namespace {

/// Particle order of the two-layer mesh: layer 0 matrix, layer 1 matrix, layer 0 fibres, layer 1
/// fibres; index of particle i of the one-layer mesh in layer `layer`.
struct LayerMap {
  int nm = 0, nf = 0;
  int operator()(int layer, int i) const {
    return i < nm ? i + layer * nm : 2 * nm + layer * nf + (i - nm);
  }
};

/// The one-layer mesh twice, layer 1 `spacing` above layer 0 (in the reference), with every
/// triangle, edge, fibre bond, binding and group of each layer (groups named layer<L>_<name>).
WallMesh stack_two_layers(const WallMesh& one, const LayerMap& map, double spacing) {
  const int n1 = map.nm + map.nf, n = 2 * n1;
  const int nt = static_cast<int>(one.topology.triangles.size());
  WallMesh m;
  m.X0.setZero(3, n);
  m.kind.assign(static_cast<std::size_t>(n), ParticleKind::matrix);
  m.layer.assign(static_cast<std::size_t>(n), 0);
  m.h0.setZero(n);
  m.triangle_h0.setZero(2 * nt);
  Topology& t = m.topology;
  t.fibre_families.resize(one.topology.fibre_families.size());
  for (int layer = 0; layer < 2; ++layer) {
    for (int i = 0; i < n1; ++i) {
      const int k = map(layer, i);
      m.X0.col(k) = one.X0.col(i);
      m.X0(2, k) += layer * spacing;
      m.kind[static_cast<std::size_t>(k)] = one.kind[static_cast<std::size_t>(i)];
      m.layer[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(layer);
      m.h0[k] = one.h0[i];
    }
    for (int tr = 0; tr < nt; ++tr) {
      const Triangle& tri = one.topology.triangles[static_cast<std::size_t>(tr)];
      t.triangles.push_back({map(layer, tri[0]), map(layer, tri[1]), map(layer, tri[2])});
      m.triangle_h0[layer * nt + tr] = one.triangle_h0[tr];
    }
    for (const Bond& e : one.topology.matrix_edges)
      t.matrix_edges.push_back({map(layer, e[0]), map(layer, e[1])});
    for (std::size_t fi = 0; fi < one.topology.fibre_families.size(); ++fi) {
      const auto& src = one.topology.fibre_families[fi];
      auto& dst = t.fibre_families[fi];
      dst.name = src.name;
      for (std::size_t b = 0; b < src.bonds.size(); ++b) {
        dst.bonds.push_back({map(layer, src.bonds[b][0]), map(layer, src.bonds[b][1])});
        dst.d_f0.push_back(src.d_f0[b]);
      }
    }
    for (const Binding& bd : one.topology.bindings)
      t.bindings.push_back(Binding{map(layer, bd.particle), bd.triangle + layer * nt, bd.bary});
    for (const auto& [name, group] : one.topology.groups) {
      auto& dst = t.groups["layer" + std::to_string(layer) + "_" + name];
      for (int i : group)
        dst.push_back(map(layer, i));
    }
  }
  return m;
}

/// Reference interface area of each matrix particle of one layer: a third of its triangles'.
std::vector<double> interface_areas(const WallMesh& one, int nm) {
  std::vector<double> area(static_cast<std::size_t>(nm), 0.0);
  for (const Triangle& tri : one.topology.triangles) {
    const Eigen::Vector3d a = one.X0.col(tri[1]) - one.X0.col(tri[0]);
    const Eigen::Vector3d b = one.X0.col(tri[2]) - one.X0.col(tri[0]);
    const double A = 0.5 * a.cross(b).norm();
    for (int v : tri)
      if (v < nm)
        area[static_cast<std::size_t>(v)] += A / 3.0;
  }
  return area;
}

/// The pre-crack length snapped to the nearest matrix row (the fold line passes through
/// vertices); 0 stays 0.
double snapped_precrack(const WallMesh& one, int nm, double ymin, double precrack_length) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nm; ++i) {
    const double y = one.X0(1, i) - ymin;
    if (std::abs(y - precrack_length) < std::abs(best - precrack_length))
      best = y;
  }
  return precrack_length > 0.0 ? best : precrack_length;
}

/// The start configuration: the reference, with each flap folded by 90 degrees about the row
/// y = a0 (layer 1 up, layer 0 down; isometric, since no triangle straddles the fold row).
Positions folded_start(const WallMesh& one, const Positions& X0, const LayerMap& map, double ymin,
                       double a0, double spacing) {
  Positions x = X0;
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i < map.nm + map.nf; ++i) {
      const int k = map(layer, i);
      const double y = one.X0(1, i) - ymin;
      if (y < a0) {
        x(1, k) = ymin + a0;
        x(2, k) = layer * spacing + (layer == 1 ? 1.0 : -1.0) * (a0 - y);
      }
    }
  return x;
}

/// The inter-layer bonds between matching matrix particles outside the pre-crack (stiffness and
/// critical length drawn per particle), with their areas and rows recorded in ps and the bond
/// list in `bonds` (the topology's layer bonds).
std::unique_ptr<LayerBonds> draw_layer_bonds(const PeelConfig& c, std::uint64_t seed,
                                             const WallMesh& one, const LayerMap& map, double ymin,
                                             double spacing, PeelScene& ps,
                                             std::vector<Bond>& bonds) {
  const int nm = map.nm;
  const auto area = interface_areas(one, nm);
  const auto kdraw = draw_positive_normal(static_cast<std::size_t>(nm), c.k_mm_mean, c.k_mm_sd,
                                          c.truncation, c.clamp_fraction, seed, 1);
  const auto ldraw = draw_positive_normal(static_cast<std::size_t>(nm), c.l_crit_mean, c.l_crit_sd,
                                          c.truncation, c.clamp_fraction, seed, 2);
  std::vector<double> rest, kk, lc;
  for (int i = 0; i < nm; ++i) {
    const double y = one.X0(1, i) - ymin;
    if (y < ps.precrack_length - 1e-9 * c.l0) {
      ps.precrack_area += area[static_cast<std::size_t>(i)];
      continue;
    }
    bonds.push_back({map(0, i), map(1, i)});
    rest.push_back(spacing);
    kk.push_back(kdraw[static_cast<std::size_t>(i)]);
    lc.push_back(ldraw[static_cast<std::size_t>(i)]);
    ps.bond_area.push_back(area[static_cast<std::size_t>(i)]);
    ps.bond_y.push_back(y);
  }
  return std::make_unique<LayerBonds>(bonds, rest, kk, lc);
}

} // namespace

PeelScene build_peel_scene(const PeelConfig& c, std::uint64_t seed) {
  if (!(c.thickness > 0.0) || !(c.width > 0.0) || !(c.length > 0.0))
    throw std::invalid_argument("build_peel_scene: width, length and thickness must be > 0");
  const bool wlc_pow = c.matrix.model == MatrixConfig::Model::wlc_pow;
  if (wlc_pow && (!(c.matrix.l_max_ratio > 1.0) || !(c.matrix.pow_exponent > 0.0)))
    throw std::invalid_argument("build_peel_scene: wlc_pow matrix needs l_max / l0 > 1 and a "
                                "POW exponent m > 0 (got l_max ratio " +
                                std::to_string(c.matrix.l_max_ratio) + ", m " +
                                std::to_string(c.matrix.pow_exponent) + ")");
  GeometryConfig g;
  g.kind = GeometryConfig::Kind::sheet;
  g.width = c.width;
  g.length = c.length;
  g.thickness = 0.5 * c.thickness;
  g.l0 = c.l0;
  g.refinement = c.refinement;
  const WallMesh one = make_sheet(g, c.fibres);
  const LayerMap map{one.n_matrix_particles(), one.n_fibre_particles()};
  for (int i = 0; i < map.nm; ++i)
    if (one.kind[static_cast<std::size_t>(i)] != ParticleKind::matrix)
      throw std::runtime_error("build_peel_scene: make_sheet did not put matrix particles first");
  const double spacing = 0.5 * c.thickness; // mid-surfaces H/2 apart

  PeelScene ps;
  ps.n_matrix_per_layer = map.nm;
  ps.n_particles_per_layer = map.nm + map.nf;
  const auto matrix_x = one.X0.leftCols(map.nm);
  const double ymin = matrix_x.row(1).minCoeff(), xmin = matrix_x.row(0).minCoeff();
  ps.width = matrix_x.row(0).maxCoeff() - xmin;
  ps.length = matrix_x.row(1).maxCoeff() - ymin;
  WallMesh m = stack_two_layers(one, map, spacing);
  ps.grip[0] = m.topology.groups.at("layer0_y_min");
  ps.grip[1] = m.topology.groups.at("layer1_y_min");
  ps.precrack_length = snapped_precrack(one, map.nm, ymin, c.precrack_length);
  const double a0 = ps.precrack_length;
  // the reference stays flat; the start configuration is folded
  const Positions x_init = c.fold_precrack && a0 > 0.0
                               ? folded_start(one, m.X0, map, ymin, a0, spacing)
                               : Positions(m.X0);
  auto bonds = draw_layer_bonds(c, seed, one, map, ymin, spacing, ps, m.topology.layer_bonds);

  // The terms of both layers are those build_scene chooses for one layer's config (each term
  // runs over both layers); the peel adds the layer bonds. The matrix is the case's model
  // (conventions §3): the exact neo-Hookean network, or the paper's WLC+POW springs
  // (eqs. 2.7-2.9) with the area constraint of eq. 2.10, whose coefficients follow the current
  // thickness (eqs. 2.4-2.5).
  ps.scene = build_scene(layer_config(c, g), std::move(m));
  Particles& p = ps.scene.particles;
  if (!wlc_pow) {
    // the neo-Hookean network has no state-dependent coefficient and the peel reports no
    // thickness: the thickness stays the reference one (no thickness pass)
    ps.scene.thickness_model = nullptr;
    p.thickness = ps.scene.mesh.h0;
    ps.scene.triangle_thickness = ps.scene.mesh.triangle_h0;
  }
  p.x = x_init;
  ps.bonds = bonds.get();
  ps.scene.terms.push_back(std::move(bonds));
  ps.scene.force_unit = c.matrix.mu0 * c.thickness * c.l0;

  ps.scene.update_state(); // thickness and frozen coefficients at the (isometric) start state
  // DPD pairs of the layers: matrix edges and fibre bonds
  const Topology& topology = ps.scene.mesh.topology;
  ps.base_pairs = topology.matrix_edges;
  for (const auto& fam : topology.fibre_families)
    ps.base_pairs.insert(ps.base_pairs.end(), fam.bonds.begin(), fam.bonds.end());
  return ps;
}

namespace {

std::vector<Bond> all_pairs(const PeelScene& ps) {
  std::vector<Bond> pairs = ps.base_pairs;
  const auto intact = ps.bonds->intact_pairs();
  pairs.insert(pairs.end(), intact.begin(), intact.end());
  return pairs;
}

void write_positions(const std::string& path, const Particles& p) {
  std::ofstream out(path);
  if (!out)
    throw std::runtime_error("cannot write " + path);
  out << "x,y,z,layer,kind\n" << std::setprecision(9);
  for (Eigen::Index i = 0; i < p.size(); ++i)
    out << p.x(0, i) << ',' << p.x(1, i) << ',' << p.x(2, i) << ',' << int(p.layer[i]) << ','
        << int(p.kind[i]) << '\n';
}

} // namespace

namespace {

/// Axial stretch of the peeled arms: the area-weighted mean of |dx/dY| (Y the reference
/// pulling direction) over the matrix triangles of both layers that lie wholly behind the
/// crack front (reference y <= front - margin) and do not touch the grip row. A free arm under
/// the peel tension T is in uniaxial tension along Y, so this is its stretch lambda = 1 + eps.
class ArmStretch {
 public:
  ArmStretch(const PeelScene& ps, double margin)
      : margin_(margin) {
    const WallMesh& m = ps.scene.mesh;
    ymin_ = std::numeric_limits<double>::infinity();
    for (const Triangle& t : m.topology.triangles)
      for (int v : t)
        ymin_ = std::min(ymin_, m.X0(1, v));
    for (const Triangle& t : m.topology.triangles) {
      Eigen::Matrix2d D;
      D.col(0) = (m.X0.col(t[1]) - m.X0.col(t[0])).head<2>();
      D.col(1) = (m.X0.col(t[2]) - m.X0.col(t[0])).head<2>();
      const double a = 0.5 * std::abs(D.determinant());
      if (!(a > 0.0))
        continue;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int v : t) {
        lo = std::min(lo, m.X0(1, v) - ymin_);
        hi = std::max(hi, m.X0(1, v) - ymin_);
      }
      tri_.push_back(t);
      inv_.push_back(D.inverse());
      area_.push_back(a);
      ylo_.push_back(lo);
      yhi_.push_back(hi);
    }
  }
  /// Mean stretch for a front at delamination length `front` (mm from y_min); 0 if no
  /// triangle qualifies yet (a marker: a stretch is > 0).
  double operator()(const Positions& x, double front) const {
    double s = 0.0, w = 0.0;
    for (std::size_t k = 0; k < tri_.size(); ++k) {
      if (ylo_[k] < 1e-9 || yhi_[k] > front - margin_)
        continue;
      const Triangle& t = tri_[k];
      Eigen::Matrix<double, 3, 2> E;
      E.col(0) = x.col(t[1]) - x.col(t[0]);
      E.col(1) = x.col(t[2]) - x.col(t[0]);
      const Eigen::Vector3d dxdY = E * inv_[k].col(1);
      s += area_[k] * dxdY.norm();
      w += area_[k];
    }
    return w > 0.0 ? s / w : 0.0;
  }

 private:
  double margin_, ymin_ = 0.0;
  std::vector<Triangle> tri_;
  std::vector<Eigen::Matrix2d> inv_;
  std::vector<double> area_, ylo_, yhi_;
};

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// One peel run (one seed), in the steps run() calls: the scene and its masses, the rates (time
/// step, dissipation, drag, pull velocity), the integrator with its grips and bond breaking, then
/// the pull with its output rows and snapshots, and the summary.
class PeelSeed {
 public:
  PeelSeed(const PeelConfig& c, std::uint64_t seed, const PeelRunOptions& options)
      : c_(c)
      , seed_(seed)
      , options_(options)
      , ps_(build_peel_scene(c, seed))
      , p_(ps_.scene.particles)
      , bonds_(*ps_.bonds) {}

  PeelRun run(std::chrono::steady_clock::time_point t0, double cpu0) {
    run_.seed = seed_;
    run_.n_particles = p_.size();
    run_.n_bonds = static_cast<long>(bonds_.n_bonds());
    set_masses();
    choose_rates();
    make_integrator();
    set_output();
    pull();
    summarise();
    run_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run_.cpu_seconds = thread_cpu_seconds() - cpu0;
    if (!options_.output_dir.empty())
      run_.table.write_csv(options_.output_dir + "/peel_seed" + std::to_string(seed_) + ".csv");
    return run_;
  }

 private:
  void set_masses() {
    mass_ = c_.particle_mass > 0.0 ? c_.particle_mass
                                   : c_.density * 0.5 * c_.thickness * ps_.width * ps_.length /
                                         ps_.n_particles_per_layer;
    p_.mass.setConstant(mass_);
    run_.particle_mass = mass_;
  }

  /// The time step from the stiffest terms (sum of bounds), then gamma, then the drags (from
  /// the arms' transverse wave speed at the energy-balance tension) and the pull velocity.
  void choose_rates() {
    double kbound = 0.0;
    for (const auto& term : ps_.scene.terms)
      kbound += term->stiffness_bound(p_.x);
    const double dt0 =
        c_.time_step > 0.0 ? c_.time_step : c_.time_step_safety * 2.0 * std::sqrt(mass_ / kbound);
    pairs_ = std::make_unique<DpdPairForces>(all_pairs(ps_), 0.0, 0.0, seed_, c_.n_pair_threads);
    double gamma = c_.dissipation_gamma;
    if (gamma < 0.0) {
      DpdPairForces probe(all_pairs(ps_), 1.0, 0.0, seed_);
      const double zmax = 0.5 * probe.damping_bound(p_.size()); // largest pair count
      gamma = c_.gamma_fraction * mass_ / (dt0 * std::max(1.0, zmax));
    }
    *pairs_ = DpdPairForces(all_pairs(ps_), gamma, c_.temperature_kBT, seed_, c_.n_pair_threads);
    run_.gamma = gamma;
    double mean_area = 0.0;
    for (double a : ps_.bond_area)
      mean_area += a / std::max<std::size_t>(1, ps_.bond_area.size());
    const double g_est =
        mean_area > 0.0 ? 0.5 * c_.k_mm_mean * c_.l_crit_mean * c_.l_crit_mean / mean_area : 0.0;
    const double rho_a = mass_ * ps_.n_particles_per_layer / (ps_.width * ps_.length);
    const double c_t = std::sqrt(0.5 * g_est / rho_a);
    run_.wave_speed_estimate = c_t;
    drag_ = c_.drag >= 0.0 ? c_.drag : c_.drag_factor * c_t / ps_.length;
    grip_drag_ = c_.grip_drag >= 0.0 ? c_.grip_drag : c_.grip_drag_factor * c_t / ps_.length;
    run_.drag = drag_;
    v_ = c_.pull_velocity;
    if (!(v_ > 0.0) && c_.quasi_static_ratio > 0.0)
      v_ = c_.quasi_static_ratio * c_t;
    if (!(v_ > 0.0)) {
      const double travel = c_.travel_per_step > 0.0 ? c_.travel_per_step : c_.l_crit_mean / 50.0;
      v_ = travel / dt0;
    }
    run_.pull_velocity = v_;
  }

  /// The grips (moving apart at v along z, optionally free to slide in y), the tails held in y
  /// if asked, and the integrator, whose steps break the overstretched layer bonds.
  void make_integrator() {
    std::vector<RigidDrive> drives(2);
    drives[0].particles = ps_.grip[0];
    drives[0].velocity = Eigen::Vector3d(0.0, 0.0, -v_);
    drives[1].particles = ps_.grip[1];
    drives[1].velocity = Eigen::Vector3d(0.0, 0.0, v_);
    if (c_.grips_slide_in_y)
      drives[0].prescribed = drives[1].prescribed = {true, false, true};
    if (c_.hold_tail_in_y) {
      for (int layer = 0; layer < 2; ++layer) {
        RigidDrive tail;
        tail.particles =
            ps_.scene.mesh.topology.groups.at("layer" + std::to_string(layer) + "_y_max");
        tail.prescribed = {false, true, false};
        drives.push_back(tail);
      }
    }
    VerletOptions vo;
    vo.time_step = c_.time_step;
    vo.safety = c_.time_step_safety;
    vo.drag = drag_;
    vo.drive_drag = grip_drag_;
    // wlc_pow: kBT/p, k_p and h_t follow the current thickness (conventions §3: updated each
    // step, frozen within a force evaluation; the audit books the jumps as coefficient work). The
    // neo-Hookean network has no state-dependent coefficient.
    if (c_.matrix.model == MatrixConfig::Model::wlc_pow)
      vo.update_state_every = std::max(1, c_.update_state_every);
    vv_ = std::make_unique<VelocityVerlet>(ps_.scene, pairs_.get(), drives, vo);
    vv_->after_step = [this](long step) { return break_bonds(step); };
    vv_->initialize();
  }

  /// Breaks the bonds beyond l_crit after a step; returns the energy they held, if any broke.
  std::optional<double> break_bonds(long step) {
    const double before = bonds_.total_broken_energy();
    const int nb = bonds_.break_bonds(p_.x, step);
    if (nb == 0)
      return std::nullopt;
    max_broken_ = std::max(max_broken_, nb);
    for (std::size_t b = 0; b < bonds_.n_bonds(); ++b)
      if (bonds_.broken_step(b) == step)
        broken_area_ += ps_.bond_area[b];
    pairs_->set_pairs(all_pairs(ps_));
    return bonds_.total_broken_energy() - before;
  }

  /// The table's columns, the travel of a row, the snapshot writer; the first row and snapshot.
  void set_output() {
    const double full_travel_estimate =
        std::max(ps_.length - ps_.precrack_length, c_.l0) + c_.release_travel;
    end_travel_ = c_.end_displacement > 0.0 ? c_.end_displacement : full_travel_estimate;
    row_travel_ = end_travel_ / std::max(2, c_.n_output_rows);
    run_.table.columns = {"delamination_length_mm",
                          "peel_force_per_width_mN_per_mm",
                          "broken_bonds",
                          "grip_displacement_mm",
                          "time_s",
                          "drive_work_mJ",
                          "elastic_energy_mJ",
                          "broken_energy_mJ",
                          "dissipated_mJ",
                          "kinetic_mJ",
                          "audit_residual_mJ",
                          "arm_stretch"};
    // arm stretch: triangles at least two rows behind the front (the kink at the front is not
    // arm)
    arm_stretch_ = std::make_unique<ArmStretch>(ps_, 2.0 * c_.l0 / std::pow(2.0, c_.refinement));
    add_row(force_per_width());
    snap_dir_ = options_.snapshot_dir.empty() ? options_.output_dir : options_.snapshot_dir;
    snapshots_ = c_.n_snapshots > 0 && !snap_dir_.empty() &&
                 (options_.snapshot_seed == 0 || options_.snapshot_seed == seed_);
    if (snapshots_)
      vtk_ = std::make_unique<VtkSeriesWriter>(snap_dir_ + "/seed" + std::to_string(seed_));
    maybe_snapshot(false);
  }

  double force_per_width() const {
    return 0.5 * (vv_->drive_force(1).z() - vv_->drive_force(0).z()) / ps_.width;
  }

  void add_row(double mean_force) {
    const EnergyAudit& a = vv_->audit();
    const double travel = v_ * vv_->time();
    const double front = (ps_.precrack_area + broken_area_) / ps_.width;
    run_.table.add_row({front, mean_force, static_cast<double>(bonds_.n_broken()), travel,
                        vv_->time(), a.drive_work, a.potential, a.broken, a.dissipated,
                        a.kinetic - a.kinetic0, a.residual(), (*arm_stretch_)(p_.x, front)});
    if (travel > 0.1 * end_travel_ && a.drive_work > 0.0)
      run_.max_kinetic_fraction =
          std::max(run_.max_kinetic_fraction, (a.kinetic - a.kinetic0) / a.drive_work);
  }

  void maybe_snapshot(bool force) {
    if (!snapshots_)
      return;
    const double travel = v_ * vv_->time();
    const double next = c_.n_snapshots == 1 ? 0.0 : snapshot_ * end_travel_ / (c_.n_snapshots - 1);
    if (snapshot_ < c_.n_snapshots && (travel >= next - 1e-12 || force)) {
      std::ostringstream name;
      name << snap_dir_ << "/peel_seed" << seed_ << "_snapshot" << std::setw(3) << std::setfill('0')
           << snapshot_ << ".csv";
      write_positions(name.str(), p_);
      vtk_->write(ps_.scene, travel);
      run_.snapshot_files.push_back(name.str());
      ++snapshot_;
    }
  }

  /// Steps until the end displacement, or until every bond is broken and the grips travelled
  /// release_travel further; a row per row_travel (the force averaged over its steps).
  void pull() {
    double fsum = 0.0;
    long fcount = 0;
    double next_row = row_travel_;
    double release_at = -1.0;
    try {
      while (vv_->n_steps() < c_.max_steps) {
        vv_->step();
        fsum += force_per_width();
        ++fcount;
        const double travel = v_ * vv_->time();
        if (release_at < 0.0 && bonds_.n_broken() == bonds_.n_bonds())
          release_at = travel;
        const bool done = c_.end_displacement > 0.0
                              ? travel >= c_.end_displacement
                              : (release_at >= 0.0 && travel >= release_at + c_.release_travel);
        if (travel >= next_row || done) {
          add_row(fsum / std::max<long>(1, fcount));
          fsum = 0.0;
          fcount = 0;
          next_row += row_travel_;
        }
        maybe_snapshot(done && snapshot_ == c_.n_snapshots - 1);
        if (options_.verbose && vv_->n_steps() % 10000 == 0)
          std::cerr << "peel seed " << seed_ << ": step " << vv_->n_steps() << ", travel " << travel
                    << " mm, broken " << bonds_.n_broken() << "/" << bonds_.n_bonds() << "\n";
        if (done)
          break;
      }
    } catch (const std::exception& e) {
      throw std::runtime_error("peel seed " + std::to_string(seed_) + ": " + e.what());
    }
  }

  void summarise() {
    run_.audit = vv_->audit();
    run_.n_broken = static_cast<long>(bonds_.n_broken());
    run_.broken_area = broken_area_;
    run_.interface_toughness =
        broken_area_ > 0.0 ? bonds_.total_broken_energy() / broken_area_ : 0.0;
    run_.n_steps = vv_->n_steps();
    run_.max_broken_in_one_step = max_broken_;
    run_.time_step = vv_->time_step();
    run_.max_step_ratio = vv_->max_step_ratio();
    run_.fully_released = bonds_.n_broken() == bonds_.n_bonds();
  }

  const PeelConfig& c_;
  const std::uint64_t seed_;
  const PeelRunOptions& options_;
  PeelScene ps_;
  Particles& p_;
  LayerBonds& bonds_;
  PeelRun run_;
  double mass_ = 0.0, drag_ = 0.0, grip_drag_ = 0.0, v_ = 0.0;
  std::unique_ptr<DpdPairForces> pairs_;
  std::unique_ptr<VelocityVerlet> vv_;
  double broken_area_ = 0.0;
  int max_broken_ = 0;
  double end_travel_ = 0.0, row_travel_ = 0.0;
  std::unique_ptr<ArmStretch> arm_stretch_;
  std::string snap_dir_;
  bool snapshots_ = false;
  int snapshot_ = 0;
  std::unique_ptr<VtkSeriesWriter> vtk_;
};

} // namespace

PeelRun run_peel_seed(const PeelConfig& c, std::uint64_t seed, const PeelRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  return PeelSeed(c, seed, options).run(t0, cpu0);
}

PeelResult run_peel(const PeelConfig& c, const PeelRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PeelResult result;
  const std::size_t ns = c.seeds.size();
  result.runs.resize(ns);
  std::vector<std::string> errors(ns);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k = next++; k < ns; k = next++) {
      try {
        result.runs[k] = run_peel_seed(c, c.seeds[k], options);
      } catch (const std::exception& e) {
        errors[k] = e.what();
      }
    }
  };
  const int nt = std::max(1, std::min<int>(c.n_threads, static_cast<int>(ns)));
  std::vector<std::thread> threads;
  for (int i = 1; i < nt; ++i)
    threads.emplace_back(worker);
  worker();
  for (auto& th : threads)
    th.join();
  for (const auto& e : errors)
    if (!e.empty())
      throw std::runtime_error(e);
  if (ns > 0) {
    result.mean.columns = result.runs[0].table.columns;
    std::size_t rows = result.runs[0].table.rows.size();
    for (const auto& r : result.runs)
      rows = std::min(rows, r.table.rows.size());
    for (std::size_t i = 0; i < rows; ++i) {
      std::vector<double> row(result.mean.columns.size(), 0.0);
      for (const auto& r : result.runs)
        for (std::size_t j = 0; j < row.size(); ++j)
          row[j] += r.table.rows[i][j] / static_cast<double>(ns);
      result.mean.add_row(row);
    }
    if (!options.output_dir.empty())
      result.mean.write_csv(options.output_dir + "/peel_mean.csv");
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

double mean_peel_force(const Table& table, double a_lo, double a_hi) {
  const auto a = table.column("delamination_length_mm");
  const auto f = table.column("peel_force_per_width_mN_per_mm");
  double s = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] >= a_lo && a[i] <= a_hi) {
      s += f[i];
      ++n;
    }
  if (n == 0)
    throw std::runtime_error("mean_peel_force: no row with delamination length in [" +
                             std::to_string(a_lo) + ", " + std::to_string(a_hi) + "] mm");
  return s / n;
}

} // namespace mesowall::dpd
