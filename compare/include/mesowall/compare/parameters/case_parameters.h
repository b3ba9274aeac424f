#pragma once
/// @file case_parameters.h
/// @brief The case-file entries of every configuration struct a compare::Case holds, one
/// function per struct (name, default, pattern with unit, documentation, the models that read
/// it). The DPD structs are declared here, not in dpd/, which stays free of deal.II.
///
/// File layout of a model case (tube or sheet):
///
///     set name, description, models
///     subsection geometry    kind, radius, length, width, thickness
///     subsection material    fibre layout, mu0, alpha, kappa,
///                            subsections diagonal / circumferential / axial fibres (k1, k2)
///     subsection dpd         the DPD mesh, matrix network, fibre lattice and solver
///     subsection continuum   thick-wall quadrature and the FE discretisation
///     subsection loading     protocol, max load, steps, held pressure or stretch
///     subsection comparison  reference model and tolerances

#include "mesowall/compare/case.h"
#include "mesowall/compare/parameters/entries.h"

namespace mesowall::compare::parameters {

/// geometry/kind, radius, length, width, thickness; dpd/l0, refinement.
void entries_of(Entries& e, dpd::GeometryConfig& g);

/// Where the matrix entries sit: mu0 in `material`, the DPD network's entries in `network`;
/// the stabilising terms only where the scene supports them.
struct MatrixPlacement {
  std::string material = "material";
  std::string network = "dpd";
  bool stabilisers = true;
};
/// material/mu0; the network model, k_a, l_max ratio, pow exponent, stabilisers.
void entries_of(Entries& e, dpd::MatrixConfig& m, const MatrixPlacement& where = {});

/// material/fibre layout, alpha, kappa, the three families' k1, k2; dpd/fibre l0, k_mf, end rows.
void entries_of(Entries& e, dpd::FibreConfig& f);

/// dpd/solver, force tolerance, max iterations, threads and the dynamics entries.
void entries_of(Entries& e, dpd::SolverConfig& s);

/// continuum/thick wall points and the FE discretisation.
void entries_of(Entries& e, ContinuumConfig& c);

/// loading/protocol, max load, steps, fixed pressure, axial stretch, preload steps, closed vessel.
void entries_of(Entries& e, LoadingConfig& l);

/// comparison/reference, relative tolerance, absolute tolerance.
void entries_of(Entries& e, ComparisonConfig& c);

/// Every entry of a model case: name, description, models and the structs above.
void entries_of(Entries& e, Case& c);

/// Sets every field a schema binds to its declared default.
void apply_defaults(const std::function<void(Entries&)>& bound);

} // namespace mesowall::compare::parameters
