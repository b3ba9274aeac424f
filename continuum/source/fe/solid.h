#pragma once
/// @file solid.h
/// @brief Internal: the 3D finite-strain solid shared by the tube, sheet and mesh drivers
/// (continuum/source/fe only; public interface in fe/fe_problem.h).

#include "mesowall/continuum/fe/fe_problem.h"
#include "mesowall/continuum/material/goh_material.h"

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace mesowall::continuum::fe::detail {

using Tria = dealii::parallel::distributed::Triangulation<3>;
using Vec = dealii::TrilinosWrappers::MPI::Vector;

/// Boundary conditions and loads of a Solid (boundary ids of the triangulation).
struct SolidBoundary {
  std::vector<std::pair<int, unsigned>> zero_component; ///< (boundary id, component) with u_c = 0
  std::vector<int> clamped;                             ///< boundary ids with u = 0
  std::vector<int> pressure;                            ///< follower pressure (against outward N)
  std::vector<std::pair<int, dealii::Tensor<1, 3>>> traction; ///< dead traction per unit load
  /// Optional global mode g = (0, 0, Z / length) with amplitude Δ (u_z = Δ on `axial_top`,
  /// u_z = 0 on `axial_bottom`, both planar); disabled if axial_top < 0.
  int axial_top = -1;
  int axial_bottom = -1;
  double axial_length = 1.0;
  /// Displacement-dependent reference traction on the faces of `surface_id` (a cohesive
  /// interface against a symmetry plane): law(key, X, da, u, t, dt_du) returns the traction t on
  /// the body per reference area at the face quadrature point `key` (surface_key()), reference
  /// point X with area weight da and displacement u, and its derivative. Called concurrently for
  /// distinct keys; the last call per key belongs to the state newton() returns.
  int surface_id = -1;
  std::function<void(std::size_t key, const dealii::Point<3>& X, double da,
                     const dealii::Tensor<1, 3>& u, dealii::Tensor<1, 3>& t,
                     dealii::Tensor<2, 3>& dt_du)>
      surface_law;
};

/// Key of face quadrature point q of face f of the active cell with index `cell` (n_face_q
/// points per face): the index into per-point history arrays of a surface law.
inline std::size_t surface_key(unsigned cell, unsigned f, unsigned q, unsigned n_face_q) {
  return (std::size_t(cell) * 6 + f) * n_face_q + q;
}

/// Fibre directions (Cartesian) at a reference point.
using FibreField = std::function<std::vector<Eigen::Vector3d>(const dealii::Point<3>&)>;

/// Three-field (condensed) Q_k / DG P_{k-1} finite-strain solid with follower pressure, dead
/// tractions and an optional global axial mode, solved by Newton with line search.
class Solid {
 public:
  Solid(MPI_Comm comm, Tria& tria, const GohParameters& material, FibreField fibres,
        SolidBoundary boundary, const FeSolverOptions& options, double force_floor);
  ~Solid();

  /// Loads of the next solve.
  double pressure = 0.0;       ///< kPa on `pressure` boundaries
  double traction_scale = 0.0; ///< multiplies the dead tractions
  /// Axial mode: if `axial_free`, Δ is an unknown with ∫ reaction = axial_target() (quarter
  /// model: the force on the modelled part), else Δ is held at its current value.
  bool axial_free = false;
  std::function<double()> axial_target = [] { return 0.0; };
  /// Optional derivative of axial_target() with respect to the displacement dofs, as (dof,
  /// value) pairs of locally owned dofs (a target containing π r_in² P depends on u; leaving
  /// this empty makes Newton converge only linearly for such targets).
  std::function<void(std::vector<std::pair<dealii::types::global_dof_index, double>>&)>
      axial_target_gradient;

  /// Sets Δ (adds (Δ − Δ_old) g to the displacement).
  void set_axial_delta(double delta);
  double axial_delta() const { return delta_; }

  /// Newton at the current loads from the current state. Returns false (state unspecified) if
  /// it did not converge; `iterations` counts the Newton iterations done.
  bool newton(int& iterations, std::string& reason);

  /// State save / restore for step cutting.
  void save();
  void restore();

  /// Secant predictor along a load path: reset_path() forgets the recorded states,
  /// mark_converged() records the current (converged) state, predict(f) adds
  /// f · (last − previous recorded state) to the state (no-op, returns false, with fewer than
  /// two recorded states).
  void reset_path();
  void mark_converged();
  bool predict(double factor);

  /// Locally owned support points: (dof index, component, reference point).
  struct SupportPoint {
    dealii::types::global_dof_index dof;
    unsigned component;
    dealii::Point<3> X;
  };
  const std::vector<SupportPoint>& support_points() const { return support_points_; }
  /// Displacement value of a locally owned dof.
  double value(dealii::types::global_dof_index dof) const;
  /// Axial reaction (R_full · g) of the last assembly, = force on the modelled part.
  double axial_reaction() const { return axial_reaction_; }

  /// Writes VTU/PVTU (displacement, Cauchy stress, J, fibre stretches) for output index `step`;
  /// returns the .pvtu file name (relative to dir).
  std::string write_output(const std::string& dir, const std::string& name, unsigned step);
  /// Sets the displacement of every locally owned dof from a function of the reference point
  /// (the z component is left to the axial mode if one is active).
  void set_displacement(const std::function<dealii::Tensor<1, 3>(const dealii::Point<3>&)>& u);

  long n_dofs() const;
  long n_cells() const;
  std::string linear_solver_name() const;
  MPI_Comm comm() const { return comm_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  MPI_Comm comm_;
  double delta_ = 0.0, saved_delta_ = 0.0;
  double axial_reaction_ = 0.0;
  std::vector<SupportPoint> support_points_;
};

/// MPI sum of a double.
double mpi_sum(double x, MPI_Comm comm);

} // namespace mesowall::continuum::fe::detail
