#pragma once
/// @file output_contract.h
/// @brief The output contract of every model's table (docs/pipeline.md, "Outputs"): first
/// column the load with its unit, closed-vessel or wall axial force as the case asks.

#include "mesowall/common/table.h"
#include "mesowall/compare/case.h"

namespace mesowall::compare {

/// Brings a model's raw table to the case's output contract: first column renamed/scaled to
/// c.load_column() (P_kPa -> P_mmHg for mmHg cases), and, for closed-vessel cases, the column
/// axial_force_mN replaced by the closed-vessel force f = f_open − π r_in² P computed from
/// axial_force_closed_mN if present, else from axial_force_mN and r_in_mm; for open tubes by
/// the wall resultant (axial_force_wall_mN) if present.
Table to_output_contract(const Case& c, Model m, Table raw);

} // namespace mesowall::compare
