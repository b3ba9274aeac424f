/// @file goh_parameters.cc
/// @brief Factories of the two- and four-fibre GOH parameter sets (conventions §2, paper tables
/// 1-3).

#include "mesowall/continuum/material/goh_parameters.h"

#include <cmath>

namespace mesowall::continuum {

namespace {
FibreFamilyParameters family(const Eigen::Vector3d& a0, double k1, double k2) {
  FibreFamilyParameters f;
  f.a0 = a0.normalized();
  f.k1 = k1;
  f.k2 = k2;
  f.kappa = 0.0;
  return f;
}
} // namespace

GohParameters GohParameters::two_fibre_tube(double mu, double k1, double k2, double alpha) {
  GohParameters p;
  p.mu = mu;
  const double s = std::sin(alpha), c = std::cos(alpha);
  p.families.push_back(family(Eigen::Vector3d(0.0, s, c), k1, k2));
  p.families.push_back(family(Eigen::Vector3d(0.0, -s, c), k1, k2));
  return p;
}

GohParameters GohParameters::two_fibre_sheet(double mu, double k1, double k2, double alpha) {
  GohParameters p;
  p.mu = mu;
  const double s = std::sin(alpha), c = std::cos(alpha);
  p.families.push_back(family(Eigen::Vector3d(s, c, 0.0), k1, k2));
  p.families.push_back(family(Eigen::Vector3d(-s, c, 0.0), k1, k2));
  return p;
}

GohParameters GohParameters::four_fibre_tube(double mu, double k1_diagonal, double k2_diagonal,
                                             double k1_circumferential, double k2_circumferential,
                                             double k1_axial, double k2_axial, double alpha) {
  GohParameters p = two_fibre_tube(mu, k1_diagonal, k2_diagonal, alpha);
  p.families.push_back(
      family(Eigen::Vector3d(0.0, 1.0, 0.0), k1_circumferential, k2_circumferential));
  p.families.push_back(family(Eigen::Vector3d(0.0, 0.0, 1.0), k1_axial, k2_axial));
  return p;
}

GohParameters GohParameters::four_fibre_tube_table3(double alpha) {
  return four_fibre_tube(21.22, 0.04, 1.16, 7.025, 0.09, 9.25, 0.07, alpha);
}

} // namespace mesowall::continuum
