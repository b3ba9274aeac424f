#include <mesowall/dpd/solvers/velocity_verlet.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mesowall::dpd {

VelocityVerlet::VelocityVerlet(Scene& scene, DpdPairForces* pairs, std::vector<RigidDrive> drives,
                               VerletOptions options)
    : scene_(scene)
    , pairs_(pairs)
    , drives_(std::move(drives))
    , opt_(options) {
  const Eigen::Index n = scene_.particles.size();
  driven_.assign(static_cast<std::size_t>(n), 0);
  drive_of_.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t g = 0; g < drives_.size(); ++g)
    for (int i : drives_[g].particles) {
      if (i < 0 || i >= n)
        throw std::invalid_argument("VelocityVerlet: drive particle index out of range");
      if (driven_[static_cast<std::size_t>(i)])
        throw std::invalid_argument("VelocityVerlet: particle " + std::to_string(i) +
                                    " belongs to two drives");
      driven_[static_cast<std::size_t>(i)] = 1;
      drive_of_[static_cast<std::size_t>(i)] = static_cast<int>(g);
    }
  if (n > 0)
    m_min_ = scene_.particles.mass.minCoeff();
  vel_.assign(drives_.size(), Eigen::Vector3d::Zero());
  disp_.assign(drives_.size(), Eigen::Vector3d::Zero());
  mass_.assign(drives_.size(), 0.0);
  for (std::size_t g = 0; g < drives_.size(); ++g)
    for (int i : drives_[g].particles)
      mass_[g] += scene_.particles.mass[i];
  if (!(m_min_ > 0.0))
    throw std::invalid_argument("VelocityVerlet: particle masses must be positive");
}

double VelocityVerlet::stable_time_step() const {
  const Positions& x = scene_.particles.x;
  double k = 0.0;
  for (const auto& t : scene_.terms)
    k += t->stiffness_bound(x);
  double dt = std::numeric_limits<double>::infinity();
  if (k > 0.0)
    dt = 2.0 * std::sqrt(m_min_ / k);
  if (pairs_) {
    const double g = pairs_->damping_bound(x.cols());
    if (g > 0.0)
      dt = std::min(dt, 2.0 * m_min_ / g);
  }
  if (opt_.drag > 0.0)
    dt = std::min(dt, 2.0 / opt_.drag);
  if (opt_.drive_drag > 0.0)
    dt = std::min(dt, 2.0 / opt_.drive_drag);
  return dt;
}

double VelocityVerlet::kinetic_energy() const {
  const Particles& p = scene_.particles;
  double k = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i)
    k += 0.5 * p.mass[i] * p.v.col(i).squaredNorm();
  return k;
}

double VelocityVerlet::shadow_term() const {
  // -dt^2/(8m) |f|^2 over free particles: with it, K~ = K - sum dt^2 |f|^2/(8 m) changes exactly
  // by sum (f_n + f_{n+1})/2 . dx per step (constant dt).
  const Particles& p = scene_.particles;
  double s = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i)
    if (!driven_[static_cast<std::size_t>(i)])
      s += ftot_.col(i).squaredNorm() / (8.0 * p.mass[i]);
  for (std::size_t g = 0; g < drives_.size(); ++g) {
    Eigen::Vector3d fg = Eigen::Vector3d::Zero();
    for (int i : drives_[g].particles)
      fg += ftot_.col(i);
    for (int c = 0; c < 3; ++c)
      if (!drives_[g].prescribed[static_cast<std::size_t>(c)])
        s += fg[c] * fg[c] / (8.0 * mass_[g]);
  }
  return -dt_ * dt_ * s;
}

void VelocityVerlet::drag_forces(const Positions& v) {
  const Particles& p = scene_.particles;
  fg_.setZero(3, p.size());
  if (!(opt_.drag > 0.0) && !(opt_.drive_drag > 0.0))
    return;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const int g = drive_of_[static_cast<std::size_t>(i)];
    if (g < 0) {
      fg_.col(i) = -opt_.drag * p.mass[i] * v.col(i);
    } else {
      for (int c = 0; c < 3; ++c)
        if (!drives_[static_cast<std::size_t>(g)].prescribed[static_cast<std::size_t>(c)])
          fg_(c, i) = -opt_.drive_drag * p.mass[i] * v(c, i);
    }
  }
}

void VelocityVerlet::conservative_forces() {
  // forces only: the energies are state functions, evaluated when the audit is read
  Particles& p = scene_.particles;
  scene_.forces(p.x, p.f);
  stale_ = true;
}

const EnergyAudit& VelocityVerlet::audit() const {
  if (stale_) {
    audit_.potential = scene_.energy(scene_.particles.x);
    audit_.kinetic = kinetic_energy();
    audit_.shadow = shadow_term() - shadow0_;
    stale_ = false;
  }
  return audit_;
}

void VelocityVerlet::evaluate(double& potential) {
  Particles& p = scene_.particles;
  potential = scene_.compute_forces();
  drag_forces(v_pred_);
  if (pairs_) {
    pairs_->compute(p.x, v_pred_, step_, dt_, fd_, fr_);
    ftot_ = p.f + fd_ + fr_ + fg_;
  } else {
    fd_.setZero(3, p.size());
    fr_.setZero(3, p.size());
    ftot_ = p.f + fg_;
  }
}

void VelocityVerlet::check_state() {
  Particles& p = scene_.particles;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (!p.x.col(i).allFinite() || !ftot_.col(i).allFinite()) {
      std::ostringstream s;
      s << "velocity_verlet: non-finite position or force at step " << step_ << ", particle " << i;
      for (const auto& t : scene_.terms) {
        Positions f1 = Positions::Zero(3, p.size());
        t->add_forces(p.x, f1);
        if (!f1.col(i).allFinite()) {
          s << ", term " << t->name();
          break;
        }
      }
      for (const auto& t : scene_.terms)
        if (auto msg = t->check(p.x)) {
          s << "; " << *msg;
          break;
        }
      throw std::runtime_error(s.str());
    }
  }
  const double limit = stable_time_step();
  double kmax = -1.0;
  for (const auto& t : scene_.terms) {
    const double k = t->stiffness_bound(p.x);
    if (k > kmax) {
      kmax = k;
      stiffest_ = t->name();
    }
  }
  if (opt_.time_step > 0.0) {
    if (dt_ > limit) {
      std::ostringstream s;
      s << "velocity_verlet: fixed time step " << dt_ << " s exceeds the stable limit " << limit
        << " s at step " << step_ << " (stiffest term " << stiffest_ << ")";
      throw std::runtime_error(s.str());
    }
  } else if (dt_ > opt_.safety * limit) {
    dt_ = opt_.safety * limit; // lower, never raise
  }
  max_ratio_ = std::max(max_ratio_, dt_ / limit);
}

void VelocityVerlet::initialize() {
  Particles& p = scene_.particles;
  for (std::size_t g = 0; g < drives_.size(); ++g) {
    for (int c = 0; c < 3; ++c)
      vel_[g][c] =
          drives_[g].prescribed[static_cast<std::size_t>(c)] ? drives_[g].velocity[c] : 0.0;
    disp_[g].setZero();
    for (int i : drives_[g].particles)
      p.v.col(i) = vel_[g];
  }
  step_ = 0;
  time_ = 0.0;
  x_start_ = p.x;
  if (opt_.update_state_every > 0)
    scene_.update_state();
  const double limit = stable_time_step();
  dt_ = opt_.time_step > 0.0 ? opt_.time_step : opt_.safety * limit;
  if (!std::isfinite(dt_))
    throw std::runtime_error("velocity_verlet: no stiffness and no time step given");
  v_pred_ = p.v;
  double u = 0.0;
  evaluate(u);
  check_state();
  audit_ = EnergyAudit{};
  audit_.potential0 = audit_.potential = u;
  audit_.kinetic0 = audit_.kinetic = kinetic_energy();
  stale_ = false;
  shadow0_ = shadow_term();
  removal_mismatch_ = 0.0;
}

void VelocityVerlet::step() {
  Particles& p = scene_.particles;
  const Eigen::Index n = p.size();
  const double dt = dt_;
  x_old_ = p.x;
  fd_old_ = fd_;
  fr_old_ = fr_;
  fg_old_ = fg_;
  ftot_old_ = ftot_;
  // half kick + drift
  kick_drives(0.5 * dt, ftot_);
  for (std::size_t g = 0; g < drives_.size(); ++g)
    disp_[g] += dt * vel_[g];
  for (Eigen::Index i = 0; i < n; ++i) {
    if (driven_[static_cast<std::size_t>(i)]) {
      p.x.col(i) += dt * p.v.col(i);
    } else {
      p.v.col(i) += (0.5 * dt / p.mass[i]) * ftot_.col(i);
      p.x.col(i) += dt * p.v.col(i);
    }
  }
  ++step_;
  time_ += dt;
  if (opt_.update_state_every > 0 && step_ % opt_.update_state_every == 0) {
    const double e1 = scene_.energy(p.x);
    scene_.update_state();
    audit_.coefficient_work += scene_.energy(p.x) - e1;
  }
  // conservative forces at x_{n+1}
  conservative_forces();
  // predicted velocity for the dissipative forces
  v_pred_ = p.v;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!driven_[static_cast<std::size_t>(i)])
      v_pred_.col(i) +=
          (0.5 * dt / p.mass[i]) * (p.f.col(i) + fd_old_.col(i) + fr_old_.col(i) + fg_old_.col(i));
  for (std::size_t g = 0; g < drives_.size(); ++g) {
    Eigen::Vector3d fg = Eigen::Vector3d::Zero();
    for (int i : drives_[g].particles)
      fg += p.f.col(i) + fd_old_.col(i) + fr_old_.col(i) + fg_old_.col(i);
    Eigen::Vector3d vg = vel_[g];
    for (int c = 0; c < 3; ++c)
      if (!drives_[g].prescribed[static_cast<std::size_t>(c)])
        vg[c] += 0.5 * dt * fg[c] / mass_[g];
    for (int i : drives_[g].particles)
      v_pred_.col(i) = vg;
  }
  drag_forces(v_pred_);
  if (pairs_) {
    pairs_->compute(p.x, v_pred_, step_, dt, fd_, fr_);
    ftot_ = p.f + fd_ + fr_ + fg_;
  } else {
    ftot_ = p.f + fg_;
  }
  // second half kick
  for (Eigen::Index i = 0; i < n; ++i)
    if (!driven_[static_cast<std::size_t>(i)])
      p.v.col(i) += (0.5 * dt / p.mass[i]) * ftot_.col(i);
  kick_drives(0.5 * dt, ftot_);
  // audit: trapezoidal works over the displacement of the step
  double wd = 0.0, wr = 0.0, wdrive = 0.0, wg = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d dx = p.x.col(i) - x_old_.col(i);
    wd += 0.5 * (fd_old_.col(i) + fd_.col(i)).dot(dx);
    wr += 0.5 * (fr_old_.col(i) + fr_.col(i)).dot(dx);
    wg += 0.5 * (fg_old_.col(i) + fg_.col(i)).dot(dx);
    if (driven_[static_cast<std::size_t>(i)]) {
      const RigidDrive& d =
          drives_[static_cast<std::size_t>(drive_of_[static_cast<std::size_t>(i)])];
      for (int c = 0; c < 3; ++c)
        if (d.prescribed[static_cast<std::size_t>(c)])
          wdrive -= 0.5 * (ftot_old_(c, i) + ftot_(c, i)) * dx[c];
    }
  }
  audit_.dissipated -= wd;
  audit_.drag_dissipated -= wg;
  audit_.random_work += wr;
  audit_.drive_work += wdrive;
  stale_ = true; // potential, kinetic and shadow terms: see audit()
  if (opt_.check_every > 0 && step_ % opt_.check_every == 0)
    check_state();
  if (after_step) {
    if (auto removed = after_step(step_))
      terms_changed(*removed);
  }
}

void VelocityVerlet::terms_changed(double removed) {
  // With an up-to-date audit the jump of U is compared with `removed` (removal_mismatch()); in the
  // usual case (energies not evaluated during the run) only `removed` is charged.
  const bool fresh = !stale_;
  const double u_before = audit_.potential;
  const double shadow_before = shadow_term();
  // v_pred_ of this step: same DPD forces for unchanged pairs, same noise
  conservative_forces();
  drag_forces(v_pred_);
  const Particles& p = scene_.particles;
  if (pairs_) {
    pairs_->compute(p.x, v_pred_, step_, dt_, fd_, fr_);
    ftot_ = p.f + fd_ + fr_ + fg_;
  } else {
    ftot_ = p.f + fg_;
  }
  audit_.broken += removed;
  if (fresh)
    removal_mismatch_ += std::abs((u_before - scene_.energy(p.x)) - removed);
  // the force jump changes the shadow term without any motion: rebase it
  shadow0_ += shadow_term() - shadow_before;
  stale_ = true;
}

void VelocityVerlet::kick_drives(double half_dt, const Positions& f) {
  Particles& p = scene_.particles;
  for (std::size_t g = 0; g < drives_.size(); ++g) {
    const RigidDrive& d = drives_[g];
    if (d.prescribed[0] && d.prescribed[1] && d.prescribed[2])
      continue;
    Eigen::Vector3d fg = Eigen::Vector3d::Zero();
    for (int i : d.particles)
      fg += f.col(i);
    for (int c = 0; c < 3; ++c)
      if (!d.prescribed[static_cast<std::size_t>(c)])
        vel_[g][c] += half_dt * fg[c] / mass_[g];
    for (int i : d.particles)
      p.v.col(i) = vel_[g];
  }
}

Eigen::Vector3d VelocityVerlet::drive_force(std::size_t drive) const {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i : drives_[drive].particles)
    f -= ftot_.col(i);
  return f;
}

} // namespace mesowall::dpd
