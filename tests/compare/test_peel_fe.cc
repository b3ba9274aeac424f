// `run_peel_case` with Model::fe: the FE cohesive-zone reference of a peel case writes its curve
// (force per width against grip displacement), fe_summary.json and the VTU series into the case
// folder, and its steady force is the extensible-arm energy balance 2 F lambda = G + 2 w(lambda)
// (continuum/peel_balance.h, an independent 1D computation).
#include "mesowall/compare/peel_case.h"
#include "mesowall/compare/pipeline/peel_run.h"
#include "mesowall/continuum/cohesive_law.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {
// A neo-Hookean strip (matrix only, mu0 = 7.64 kPa, H = 0.5 mm) with a tough interface
// (k 1 N/m +- 10 %, l_crit 0.4 mm +- 25 %): the arm stretches to lambda ~ 1.22, so the energy
// balance differs from G/2 by 10 %. The validated mesh of tests/continuum/test_fe_peel.cc (0.125 mm cells, one through
// the layer; at 0.25 mm cells Newton fails at the initiation snap).
const char* strip = "set name = peel_fe_strip\nset label = strip\n"
                    "subsection geometry\n  set width = 1 mm\n  set length = 2.25 mm\n"
                    "  set l0 = 0.2 mm\nend\n"
                    "subsection material\n  set fibres = none\nend\n"
                    "subsection interface\n  set k_mm mean = 1 N/m\n  set k_mm sd = 0.1 N/m\n"
                    "  set l_crit mean = 0.4 mm\n  set l_crit sd = 0.1 mm\nend\n"
                    "subsection fe\n  set cell length = 0.125 mm\nend\n";
} // namespace

TEST(PeelFe, RunWritesTheCurveAndItsSteadyForceIsTheEnergyBalance) {
  const PeelCase c = parse_peel_case_string(strip, "strip.prm");
  const fs::path out = fs::temp_directory_path() / "mesowall_test_peel_fe";
  fs::remove_all(out);
  PeelCaseOptions o;
  o.out_dir = out.string();
  o.models = {Model::fe};
  o.plots = false;
  const PeelCaseRun r = run_peel_case(c, o);
  ASSERT_TRUE(r.ran_fe);
  EXPECT_FALSE(r.ran_dpd);
  const fs::path dir = out / "peel_fe_strip";
  for (const char* f : {"fe.csv", "fe_summary.json", "fe/fe.pvd"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream csv(dir / "fe.csv");
  std::string head;
  std::getline(csv, head);
  EXPECT_EQ(head.rfind("grip_displacement_mm,peel_force_per_width_mN_per_mm", 0), 0u) << head;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "fe_summary.json"));
  EXPECT_DOUBLE_EQ(j["steady_force_mN_per_mm"].get<double>(), r.fe.steady_force);
  EXPECT_DOUBLE_EQ(j["energy_balance_force_mN_per_mm"].get<double>(),
                   r.balance.force_per_width);

  // The balance at the law's toughness; the FE toughness is that law's.
  const mesowall::continuum::CohesiveLaw law(fe_peel_problem(c, false).bonds);
  EXPECT_NEAR(r.fe.toughness, law.toughness(), 1e-12 * law.toughness());
  const double F = r.balance.force_per_width, err = r.fe.steady_force / F - 1;
  std::printf("FE steady %.5f +- %.5f mN/mm vs energy balance %.5f (%+.2f %%), G/2 %.5f, arm "
              "stretch %.4f vs %.4f; %ld dofs, %d steps, %.1f s CPU\n",
              r.fe.steady_force, r.fe.steady_force_sd, F, 100 * err, r.fe.toughness / 2,
              r.fe.steady_arm_stretch, r.balance.lambda, r.fe.n_dofs, r.fe.n_steps,
              r.fe_cpu_seconds);
  // On this mesh the 2 mm strip of tests/continuum/test_fe_peel.cc is +0.16 % off and the SD of
  // the steady rows is 1.4 %: 3 % bounds the mesh error and the row scatter (the front crossing
  // cells), against the 10 % of the inextensible value G/2.
  EXPECT_LT(std::abs(err), 0.03);
  EXPECT_GT(std::abs(r.fe.toughness / 2 / F - 1), 0.05); // the test tells the two apart
  fs::remove_all(out);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
