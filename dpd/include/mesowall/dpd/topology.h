#pragma once
/// @file topology.h
/// @brief Connectivity of the DPD wall: matrix edges and triangles, fibre bonds by family,
/// fibre-to-triangle bindings, inter-layer bonds and named particle groups (conventions §3).

#include <Eigen/Core>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace mesowall::dpd {

/// A bond between two particles (indices into Particles).
using Bond = std::array<int, 2>;
/// A matrix triangle (three particle indices, counter-clockwise seen from the outward normal).
using Triangle = std::array<int, 3>;

/// One collagen fibre family: its bonds and, per bond, d_f0 = lattice area per bond / rest length
/// (mm), e.g. l0 sin 2α for a diamond family of side l0 (eq. A10, conventions §3 "Fibre springs").
struct FibreFamily {
  std::string name;         ///< "diagonal_plus", "diagonal_minus", "circumferential", "axial", ...
  std::vector<Bond> bonds;  ///< particle pairs
  std::vector<double> d_f0; ///< per bond, mm
};

/// Ties fibre particle `particle` to the point with barycentric coordinates `bary` of matrix
/// triangle `triangle` (reference state, eqs. 2.2-2.3).
struct Binding {
  int particle = -1;
  int triangle = -1;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
};

/// Everything that says who is connected to whom. No positions, no parameters.
struct Topology {
  std::vector<Bond> matrix_edges;          ///< matrix springs
  std::vector<Triangle> triangles;         ///< matrix triangles
  std::vector<FibreFamily> fibre_families; ///< collagen families
  std::vector<Binding> bindings;           ///< fibre -> matrix triangle bindings
  std::vector<Bond> layer_bonds;           ///< inter-layer bonds (peel scene)
  /// Named particle sets used by loads, boundary conditions and observables, e.g.
  /// "x_min", "x_max", "y_min", "y_max" (sheet edges), "z_min", "z_max" (tube end rings).
  std::map<std::string, std::vector<int>> groups;
};

} // namespace mesowall::dpd
