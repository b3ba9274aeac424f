#pragma once
/// @file peel_parameters.h
/// @brief The case-file entries of a peel case (compare::PeelCase, dpd::PeelConfig), declared
/// once, with the machinery of entries.h. File layout:
///
///     set name, description, figures, label
///     subsection geometry   kind = peel, width, length, thickness, l0, refinement,
///                           precrack length, fold precrack
///     subsection material   matrix model, mu0, k_a, l_max ratio, pow exponent (the matrix
///                           entries of a model case), fibres, alpha, k1, k2, k_mf
///     subsection interface  k_mm mean, k_mm sd, l_crit mean, l_crit sd, truncation
///     subsection drive      travel per step, pull velocity, drag factor, grip drag factor,
///                           release travel, end displacement, time step safety, max steps,
///                           gamma fraction, temperature
///     subsection ensemble   seeds, threads, output rows, snapshots

#include "mesowall/compare/parameters/entries.h"

namespace mesowall::compare {
struct PeelCase;
}

namespace mesowall::compare::parameters {

/// Every entry of a peel case.
void entries_of(Entries& e, PeelCase& c);

} // namespace mesowall::compare::parameters
