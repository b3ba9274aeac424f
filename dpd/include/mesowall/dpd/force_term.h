#pragma once
/// @file force_term.h
/// @brief The interface every DPD effect implements (one header and source per term, terms/).

#include <mesowall/dpd/partition.h>
#include <mesowall/dpd/particles.h>

#include <Eigen/SparseCore>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// Triplets of a sparse 3n x 3n matrix (row = 3 i + component).
using Triplets = std::vector<Eigen::Triplet<double>>;

/// Receives one element's virial: its particles (n of them) and W_e (ForceTerm).
using ElementVirialSink = std::function<void(const int* particles, int n, const Eigen::Matrix3d&)>;

/// One effect of the wall model: its energy, its force (= minus the gradient of the energy, for
/// conservative terms) and the per-bond data it precomputed at construction. A term loops over its
/// own index arrays only; a scene holds exactly the terms its case enables.
class ForceTerm {
 public:
  virtual ~ForceTerm() = default;

  /// Short identifier used in logs and error messages ("fibre_springs", "binding", ...).
  virtual std::string name() const = 0;

  /// Refreshes state-dependent coefficients (e.g. WLC kBT/p from the current thickness, eq. 2.9)
  /// from the particles' current positions and thickness. They stay frozen until the next call,
  /// so energy() and add_forces() are exactly consistent between calls.
  virtual void update_coefficients(const Particles& particles) {}

  /// The same refresh given the current thickness h_t = h_t0 A_t0 / A_t of every triangle of the
  /// scene's mesh (mesh.topology.triangles order), as the scene's thickness pass computed it
  /// (Scene::update_state): a term on those triangles takes h_t from it instead of recomputing
  /// every triangle's area (one area pass per refresh instead of one per term; same values to the
  /// bit). Default: update_coefficients(particles).
  virtual void update_coefficients_with(const Particles& particles,
                                        const Eigen::VectorXd& triangle_thickness) {
    update_coefficients(particles);
  }

  /// Energy of the term at positions x (mJ = mN mm). For a follower load, the work potential
  /// where one exists (documented per term).
  virtual double energy(const Positions& x) const = 0;

  /// Adds the term's forces at positions x to f (mN).
  virtual void add_forces(const Positions& x, Positions& f) const = 0;

  /// Upper bound of the largest stiffness (mN/mm) that any one particle feels from this term at
  /// x; the integrators choose their step from the stiffest active term with it.
  virtual double stiffness_bound(const Positions& x) const = 0;

  /// True if add_hessian() is implemented.
  virtual bool has_hessian() const { return false; }

  /// Adds the second derivative of energy() (3n x 3n, symmetric) at x as triplets.
  virtual void add_hessian(const Positions& x, Triplets& hessian) const {}

  /// True if add_full_tangent() is implemented: the term is a follower load whose stiffness is
  /// not symmetric.
  virtual bool has_full_tangent() const { return false; }

  /// Adds the full tangent -df/dx at x as triplets (not symmetric), including the derivative of
  /// the coefficients the term freezes in update_coefficients(): Newton takes it instead of
  /// add_hessian() (which then gives only its symmetric part at frozen coefficients) and leaves
  /// the term out of its matrix-free coefficient coupling.
  virtual void add_full_tangent(const Positions& x, Triplets& tangent) const {}

  /// True if add_virial() is implemented (internal terms).
  virtual bool has_virial() const { return false; }

  /// Adds the virial of the term's internal forces, sum over elements e of
  /// w_e * sum_{i in e} (x_i - c_e) (x) f_i^e (c_e the element centroid, f_i^e the element's force
  /// on particle i), with w_e the mean of weight[i] over the element's particles. Divided by an
  /// area it is the membrane stress (force per length) of the Cauchy-Born law (conventions §4.3).
  virtual void add_virial(const Positions& x, const Eigen::VectorXd& weight,
                          Eigen::Matrix3d& virial) const {}

  /// True if for_each_element_virial() is implemented.
  virtual bool has_element_virials() const { return false; }

  /// Calls sink(particles, n, W_e) once per element of the term: its n particles and its virial
  /// W_e = sum_{k in e} (x_k - c_e) (x) f_k^e (add_virial() with unit weights is their sum). The
  /// wall output (io/vtk.h) moves each W_e into the tangent plane of the particles that share it.
  virtual void for_each_element_virial(const Positions& x, const ElementVirialSink& sink) const {}

  /// Adds each particle's share of the virial to virials[i] (size n): the sum over the term's
  /// elements e that contain particle i of W_e / n_e (the per-atom virial of LAMMPS' compute
  /// stress/atom); the shares sum to add_virial() with unit weights. From the element virials
  /// where the term has them, else add_particle_virials_from_weights().
  void add_particle_virials(const Positions& x, std::vector<Eigen::Matrix3d>& virials) const {
    if (!has_element_virials()) {
      add_particle_virials_from_weights(x, virials);
      return;
    }
    for_each_element_virial(x, [&](const int* p, int n, const Eigen::Matrix3d& w) {
      for (int k = 0; k < n; ++k)
        virials[static_cast<std::size_t>(p[k])] += w / n;
    });
  }

  /// The same shares by their definition: add_virial() with a unit weight on particle i alone
  /// (the element weight is the mean over its particles, so 1/n_e on the elements of i), once per
  /// particle; n times the cost of one virial.
  void add_particle_virials_from_weights(const Positions& x,
                                         std::vector<Eigen::Matrix3d>& virials) const {
    if (!has_virial())
      return;
    Eigen::VectorXd weight = Eigen::VectorXd::Zero(x.cols());
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      weight[i] = 1.0;
      add_virial(x, weight, virials[static_cast<std::size_t>(i)]);
      weight[i] = 0.0;
    }
  }

  /// Groups the term's elements by the blocks of p (ElementGroups) for the scene's parallel
  /// passes and returns true; then the *_group() functions below run group g of
  /// [0, p.n_groups()) alone, and the groups together are the whole term. Default: false (the
  /// scene calls energy(), add_forces() and add_hessian() on the whole term, serially).
  virtual bool partition(const BlockPartition& p) { return false; }
  /// energy() of the elements of group g (after partition() returned true).
  virtual double energy_group(const Positions& x, std::size_t g) const { return 0.0; }
  /// add_forces() of the elements of group g: writes only the particles of their blocks.
  virtual void add_forces_group(const Positions& x, Positions& f, std::size_t g) const {}
  /// add_hessian() of the elements of group g, in element order.
  virtual void add_hessian_group(const Positions& x, Triplets& hessian, std::size_t g) const {}

  /// False for external loads (pressure, edge forces): their total force is not zero.
  virtual bool is_internal() const { return true; }

  /// Returns a message naming the offending element and particles if x is outside the term's
  /// domain (e.g. a WLC spring at or beyond l_max, a non-finite exponential), else nothing.
  virtual std::optional<std::string> check(const Positions& x) const { return std::nullopt; }
};

} // namespace mesowall::dpd
