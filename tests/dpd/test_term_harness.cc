// One harness for every conservative term: the same finite-difference force and Hessian checks,
// Newton's third law, the virial and the stiffness bound (term_test_support.h), on the same
// perturbed lattice with a bound fibre overlay. Each term's own tests check its physics.
#include "term_test_support.h"

#include <mesowall/dpd/terms/area_constraint.h>
#include <mesowall/dpd/terms/dispersed_fibre_springs.h>
#include <mesowall/dpd/terms/fibre_matrix_binding.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/layer_bonds.h>
#include <mesowall/dpd/terms/matrix_bending.h>
#include <mesowall/dpd/terms/matrix_curvature_difference.h>
#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace mesowall::dpd::test {
namespace {

/// Inter-particle bonds of every third matrix edge, rest length 0.8 of the reference length and
/// stiffness 0.5..1.5 (mN/mm): a LayerBonds term on the lattice (some bonds stretched, some
/// compressed in the perturbed states).
std::unique_ptr<LayerBonds> some_layer_bonds(const WallMesh& m) {
  std::vector<Bond> bonds;
  std::vector<double> rest, k, l_crit;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  for (std::size_t e = 0; e < m.topology.matrix_edges.size(); e += 3) {
    const Bond& b = m.topology.matrix_edges[e];
    bonds.push_back(b);
    rest.push_back(0.8 * (m.X0.col(b[0]) - m.X0.col(b[1])).norm());
    k.push_back(u(rng));
    l_crit.push_back(10.0);
  }
  return std::make_unique<LayerBonds>(bonds, rest, k, l_crit);
}

TEST(TermHarness, EveryConservativeTermPassesTheSameConsistencyChecks) {
  WallMesh m = make_lattice(5, 5, 1.0, 0.4);
  perturb_reference(m, 0.1, 7);
  add_fibre_overlay(m, Eigen::Vector3d(0.5, 0.2, 0.3));
  std::vector<std::unique_ptr<ForceTerm>> terms;
  terms.push_back(std::make_unique<NeoHookeanMatrix>(m, 7.64));
  terms.push_back(std::make_unique<WlcPowSprings>(m, 7.64, 2.0, 2.0));
  terms.push_back(std::make_unique<WlcPowSprings>(m, 7.64, 2.0, 2.7));
  terms.push_back(std::make_unique<AreaConstraint>(m, 7.64));
  terms.push_back(std::make_unique<MatrixBending>(m, 0.3));
  terms.push_back(std::make_unique<MatrixCurvatureDifference>(m, 0.3));
  terms.push_back(std::make_unique<FibreSprings>(m, std::vector<FibreLaw>{FibreLaw{996.6, 5.0}}));
  terms.push_back(std::make_unique<DispersedFibreSprings>(
      m, std::vector<FibreLaw>{FibreLaw{996.6, 5.0}}, 0.1));
  terms.push_back(std::make_unique<DispersedFibreSprings>(
      m, std::vector<FibreLaw>{FibreLaw{996.6, 5.0}}, 1.0 / 3.0));
  terms.push_back(std::make_unique<FibreMatrixBinding>(m, 3e4));
  terms.push_back(some_layer_bonds(m));
  TermChecks c;
  c.force_step = 1e-7;
  c.hessian_step = 1e-7;
  c.net_torque = 1e-12;
  c.bound_slack = 1e-12;
  for (unsigned seed : {1u, 2u}) {
    // stretched by 10 % and perturbed out of plane: fibres mostly taut, the surface curved
    const Positions x = perturbed(1.1 * m.X0, 0.05, seed);
    for (const auto& term : terms)
      expect_consistent_term(*term, x, c, term->name() + ", seed " + std::to_string(seed));
  }
}

} // namespace
} // namespace mesowall::dpd::test
