#pragma once
/// @file goh_parameters.h
/// @brief Parameters of the GOH/HGO law (conventions §2), shared by every continuum model.

#include <Eigen/Core>

#include <vector>

namespace mesowall::continuum {

/// One fibre family: unit reference direction a0 and its law
/// Ψ_f = k1/(2 k2) [exp(k2 E²) − 1], E = κ(Ī1 − 3) + (1 − 3κ)(Ī4 − 1), active only where E > 0
/// (if tension_only). For tubes a0 is given in the local cylindrical basis (e_r, e_θ, e_z);
/// for sheets in Cartesian (x, y, z).
struct FibreFamilyParameters {
  Eigen::Vector3d a0 = Eigen::Vector3d::UnitZ();
  double k1 = 0.0;    ///< kPa
  double k2 = 0.0;    ///< dimensionless
  double kappa = 0.0; ///< dispersion, 0 ... 1/3
};

/// GOH material: neo-Hookean matrix plus fibre families, with a volumetric penalty for the FE.
struct GohParameters {
  double mu = 7.64;                            ///< kPa
  std::vector<FibreFamilyParameters> families; ///< any number
  bool tension_only = true;                    ///< fibres carry no compression
  double bulk_modulus = 0.0;                   ///< K of U(J) = K/4 (J² − 1 − 2 ln J) (FE only)

  /// Two symmetric families at ±alpha (radians) from the tube axis: a0 = (0, ±sin α, cos α).
  static GohParameters two_fibre_tube(double mu, double k1, double k2, double alpha);
  /// Two families at ±alpha from the sheet's y axis: a0 = (±sin α, cos α, 0).
  static GohParameters two_fibre_sheet(double mu, double k1, double k2, double alpha);
  /// Four families of a tube, in this order: +alpha, −alpha (diagonal, radians from the axis),
  /// circumferential (0, 1, 0), axial (0, 0, 1); each pair (k1, k2) is that family's law.
  static GohParameters four_fibre_tube(double mu, double k1_diagonal, double k2_diagonal,
                                       double k1_circumferential, double k2_circumferential,
                                       double k1_axial, double k2_axial, double alpha);
  /// The four-fibre murine CCA of paper table 3: μ = 21.22 kPa, diagonal k1 = 0.04, k2 = 1.16;
  /// circumferential 7.025 / 0.09; axial 9.25 / 0.07; diagonal angle alpha (default 30°).
  static GohParameters four_fibre_tube_table3(double alpha = 30.0 * 3.14159265358979323846 / 180.0);
};

} // namespace mesowall::continuum
