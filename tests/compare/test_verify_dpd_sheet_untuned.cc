/// @file test_verify_dpd_sheet_untuned.cc
/// @brief Two sheets drawn by the verification sweep (seed 1, docs/verification-sweep.md) that
/// nobody tuned, run with every default: a four-fibre neo_hookean sheet at alpha = 42.97 deg whose
/// fibre lattice does not reach the side edges, and a two-fibre sheet at alpha = 18.99 deg whose
/// requested 10 x 10 mm is not a whole number of lattice rows (the lattice is 10 x 10.392 mm). The
/// DPD stretches are within 1 % of the GOH membrane at the paper's resolution (20 particles
/// across) and the error falls at 4x the particles. Before the fibres were cut at the side edges
/// the four-fibre sheet was 73 % off in lambda_x (its edge force fell on a fibre-free strip of
/// matrix); before the references solved the lattice's own size the two-fibre sheet was 2.7 % off
/// at both resolutions. About 8 s CPU.

#include "verify_support.h"

#include "mesowall/compare/pipeline/case_run.h"
#include "mesowall/dpd/scene.h"

#include <string>

using namespace mesowall;
using namespace mesowall::compare;
using namespace mesowall::compare::verify;

namespace {

const char* const four_fibre_sheet = R"(
set name = sweep_0009
set models = dpd, membrane
subsection geometry
  set kind = sheet
  set length = 10 mm
  set width = 10 mm
  set thickness = 0.814538 mm
end
subsection material
  set fibre layout = four_fibre
  set mu0 = 6.05134 kPa
  set alpha = 42.9707 deg
  subsection diagonal fibres
    set k1 = 298.508 kPa
    set k2 = 0.117357
  end
  subsection circumferential fibres
    set k1 = 787.11 kPa
    set k2 = 32.6173
  end
  subsection axial fibres
    set k1 = 0.909306 kPa
    set k2 = 20.9726
  end
end
subsection dpd
  set matrix model = neo_hookean
  set l0 = 0.5 mm
end
subsection loading
  set protocol = edge_force
  set max load = 3318.75 mN
  set steps = 5
end
)";

const char* const two_fibre_sheet = R"(
set name = sweep_0018
set models = dpd, membrane
subsection geometry
  set kind = sheet
  set length = 10 mm
  set width = 10 mm
  set thickness = 0.121649 mm
end
subsection material
  set fibre layout = two_fibre
  set mu0 = 29.6065 kPa
  set alpha = 18.9909 deg
  subsection diagonal fibres
    set k1 = 96.5579 kPa
    set k2 = 7.38428
  end
end
subsection dpd
  set matrix model = neo_hookean
  set l0 = 0.5 mm
end
subsection loading
  set protocol = edge_force
  set max load = 60.8022 mN
  set steps = 5
end
)";

struct SheetErrors {
  double lambda_x = 0.0, lambda_y = 0.0;
};

SheetErrors errors_at(const char* text, int refinement, double x_share = 1.0,
                      double y_share = 1.0) {
  Case c = parse_case_string(text);
  c.geometry.refinement = refinement;
  c.loading.x_edge_share = x_share;
  c.loading.y_edge_share = y_share;
  const ModelResult dpd = run_ok(c, Model::dpd), ref = run_ok(c, Model::membrane);
  EXPECT_EQ(dpd.table.rows.size(), ref.table.rows.size()) << c.name << ": a load step failed";
  const SheetErrors e{max_relative(dpd.table, ref.table, "lambda_x"),
                      max_relative(dpd.table, ref.table, "lambda_y")};
  report(c.name + " refinement " + std::to_string(refinement) + ", shares " +
             std::to_string(x_share) + ":" + std::to_string(y_share),
         "membrane", dpd, {{"lambda_x", e.lambda_x}, {"lambda_y", e.lambda_y}});
  return e;
}

void check_converges(const char* text) {
  const SheetErrors coarse = errors_at(text, 0), fine = errors_at(text, 1);
  EXPECT_LE(coarse.lambda_x, 0.01);
  EXPECT_LE(coarse.lambda_y, 0.01);
  EXPECT_LT(fine.lambda_x, coarse.lambda_x);
  EXPECT_LT(fine.lambda_y, coarse.lambda_y);
}

} // namespace

TEST(VerifyDpdSheetUntuned, FourFibreSheetWithinOnePercentAndConverging) {
  const Case c = parse_case_string(four_fibre_sheet);
  // the fibres reach both side edges: fibre particles on x = 0 and x = W take edge-force shares
  const dpd::Scene s = dpd::build_scene(c.to_scene_config());
  const auto& x_max = s.mesh.topology.groups.at("x_max");
  int fibre_ends = 0;
  for (int p : x_max)
    fibre_ends += s.mesh.kind[static_cast<std::size_t>(p)] == dpd::ParticleKind::fibre;
  EXPECT_GT(fibre_ends, 0);
  check_converges(four_fibre_sheet);
}

TEST(VerifyDpdSheetUntuned, TwoFibreSheetOffTheLatticeSizeWithinOnePercentAndConverging) {
  const Case c = parse_case_string(two_fibre_sheet);
  // the references solve the sheet the lattice builds: the extent of its matrix particles
  const dpd::Scene s = dpd::build_scene(c.to_scene_config());
  const auto matrix = s.mesh.X0.leftCols(s.mesh.n_matrix_particles());
  const auto size = c.sheet_size();
  EXPECT_NEAR(size[0], matrix.row(0).maxCoeff() - matrix.row(0).minCoeff(), 1e-12);
  EXPECT_NEAR(size[1], matrix.row(1).maxCoeff() - matrix.row(1).minCoeff(), 1e-12);
  EXPECT_GT(size[1], 1.03 * c.geometry.length); // the case this test exists for
  check_converges(two_fibre_sheet);
}

// The planar biaxial protocols 1:0.5 and 0.5:1 (x_edge_share, y_edge_share) on the four-fibre
// sheet: the DPD within 1 % of the membrane under the same unequal edge forces.
TEST(VerifyDpdSheetUntuned, UnequalEdgeForceSharesWithinOnePercent) {
  for (const auto& [sx, sy] : {std::pair{1.0, 0.5}, std::pair{0.5, 1.0}}) {
    const SheetErrors e = errors_at(four_fibre_sheet, 0, sx, sy);
    EXPECT_LE(e.lambda_x, 0.01) << sx << ":" << sy;
    EXPECT_LE(e.lambda_y, 0.01) << sx << ":" << sy;
  }
}

// A case can converge and still not be the homogenised wall: the stiff sweep sheet 0006 (wlc_pow,
// k1 = 735 mu0, k2 = 303, 620 N at 1:0.5, at its fibre limit) with its binding held at the
// default k_mf = 1e4 mu0 H (binding slip target 0) reaches its last load with the fibres slid by
// ~1 mm against the matrix and is 26 % off its Cauchy-Born membrane; the run says so. With the
// defaults the run raises k_mf until the slip is within 1 % of the edge, and the same sheet is
// within 0.1 % in lambda_x and 4 % in lambda_y (the rest is the lattice's: at 4x with a stiff
// binding it is 0.27 %). The untuned four-fibre sheet above (0.05 % off) slides by 0.7 % of the
// edge: neither raised nor flagged.
TEST(VerifyDpdSheetUntuned, BindingSlipIsReportedWhereTheFibresDoNotFollowTheMatrix) {
  const Case stiff =
      parse_case_string(stiff_sweep_sheet(0, "  set binding slip target = 0\n"), "fixed.prm");
  const ModelResult bad = run_model(stiff, Model::dpd);
  ASSERT_TRUE(bad.ok()) << bad.message;
  EXPECT_GT(bad.binding_slip_ratio, 1.0);
  EXPECT_EQ(bad.binding_raises, 0);
  EXPECT_NE(bad.warning.find("k_mf"), std::string::npos) << bad.warning;
  EXPECT_NE(progress_line(stiff, bad).find("warning"), std::string::npos);
  const ModelResult good = run_model(parse_case_string(four_fibre_sheet), Model::dpd);
  ASSERT_TRUE(good.ok()) << good.message;
  EXPECT_LT(good.binding_slip_ratio, 0.01);
  EXPECT_EQ(good.binding_raises, 0);
  EXPECT_TRUE(good.warning.empty()) << good.warning;
}

TEST(VerifyDpdSheetUntuned, TheDefaultBindingStiffensUntilTheFibresFollowTheMatrix) {
  const Case c = parse_case_string(stiff_sweep_sheet(0), "default.prm");
  const ModelResult dpd = run_model(c, Model::dpd);
  const ModelResult ref = run_model(c, Model::cauchy_born);
  ASSERT_TRUE(dpd.ok()) << dpd.message;
  ASSERT_TRUE(ref.ok()) << ref.message;
  const double k_default = 1e4 * 7.97904 * 0.203205;
  const double ex = max_relative(dpd.table, ref.table, "lambda_x");
  const double ey = max_relative(dpd.table, ref.table, "lambda_y");
  std::cout << "[binding] k_mf " << dpd.binding_stiffness / k_default << " x default after "
            << dpd.binding_raises << " raises, slip " << 100 * dpd.binding_slip_ratio
            << " % of the edge; lambda_x " << 100 * ex << " %, lambda_y " << 100 * ey << " %"
            << std::endl;
  EXPECT_GT(dpd.binding_raises, 0);
  EXPECT_GT(dpd.binding_stiffness, 10 * k_default);
  EXPECT_LE(dpd.binding_slip_ratio, 0.01 * (1 + 1e-9));
  EXPECT_TRUE(dpd.warning.empty()) << dpd.warning;
  EXPECT_LT(ex, 1e-3);
  EXPECT_LT(ey, 0.04);
}
