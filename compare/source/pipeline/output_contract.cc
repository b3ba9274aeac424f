/// @file output_contract.cc
/// @brief Load column and axial force of every model's table as the case asks for them.

#include "mesowall/compare/pipeline/output_contract.h"

#include <cmath>

namespace mesowall::compare {

namespace {

/// First column: the load in the case's unit (P_kPa -> P_mmHg for mmHg cases).
void load_in_case_unit(const Case& c, Table& t) {
  const std::string load = c.load_column();
  if (t.columns[0] == "P_kPa" && load == "P_mmHg") {
    t.columns[0] = "P_mmHg";
    for (auto& row : t.rows)
      row[0] /= mmHg_in_kPa;
  } else if (t.columns[0] != load) {
    t.columns[0] = load;
  }
}

void copy_column(Table& t, std::size_t to, int from) {
  if (from >= 0)
    for (auto& row : t.rows)
      row[to] = row[static_cast<std::size_t>(from)];
}

/// The closed-vessel force f = f_open − π r_in² P, from the model's own column if it has one.
void closed_vessel_force(const Case& c, Model m, Table& t, std::size_t a) {
  if (const int closed = t.find("axial_force_closed_mN"); closed >= 0) {
    copy_column(t, a, closed);
    return;
  }
  if (m == Model::fe) // the FE's axial_force_mN already is f
    return;
  const bool mmHg = c.load_column() == "P_mmHg";
  const int rin = t.find("r_in_mm");
  for (auto& row : t.rows) {
    const double P = c.loading.protocol == Protocol::pressure
                         ? (mmHg ? row[0] * mmHg_in_kPa : row[0])
                         : c.loading.fixed_pressure_kPa;
    const double r_in = rin >= 0 ? row[static_cast<std::size_t>(rin)] : std::nan("");
    row[a] -= M_PI * r_in * r_in * P;
  }
}

} // namespace

Table to_output_contract(const Case& c, Model m, Table raw) {
  if (raw.columns.empty())
    return raw;
  load_in_case_unit(c, raw);
  if (!c.is_tube())
    return raw;
  const int af = raw.find("axial_force_mN");
  if (af < 0)
    return raw;
  const auto a = static_cast<std::size_t>(af);
  if (c.loading.closed_vessel_axial_force) {
    closed_vessel_force(c, m, raw, a);
  } else { // open tube: the wall resultant (end-ring force)
    const int wall = raw.find("axial_force_wall_mN");
    copy_column(raw, a, wall >= 0 ? wall : raw.find("wall_axial_force_mN"));
  }
  return raw;
}

} // namespace mesowall::compare
