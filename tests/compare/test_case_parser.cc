/// Case files: every file in cases/ parses; each malformed-case kind is rejected with the file,
/// the line and the entry in the message; unit conversions (mmHg -> kPa, um -> mm).

#include "mesowall/compare/case_parser.h"
#include "mesowall/compare/pipeline/cache_key.h"
#include "mesowall/dpd/scene_builder.h"
#include "mesowall/dpd/terms/dispersed_fibre_springs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using namespace mesowall;
using namespace mesowall::compare;
namespace fs = std::filesystem;

namespace {

const std::string kMinimalTube = R"(set name = small
subsection geometry
  set kind = tube
  set radius = 4.745 mm
  set thickness = 0.43 mm
end
subsection material
  set alpha = 30 deg
end
subsection loading
  set max load = 20 kPa
end
)";

/// Replaces the first occurrence of `from` by `to`.
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto k = text.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return text.replace(k, from.size(), to);
}

/// Parses and returns the CaseError (fails the test if nothing is thrown).
CaseError expect_error(const std::string& text) {
  try {
    parse_case_string(text, "bad.prm");
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "no CaseError for:\n" << text;
  return CaseError("", 0, "", "", "");
}

void expect_message(const CaseError& e, int line, const std::string& entry,
                    const std::string& value) {
  const std::string msg = e.what();
  EXPECT_EQ(e.file, "bad.prm") << msg;
  EXPECT_EQ(e.line, line) << msg;
  EXPECT_EQ(e.entry, entry) << msg;
  EXPECT_EQ(e.value, value) << msg;
  const std::string head = "bad.prm:" + std::to_string(line) + ": entry '" + entry + "': ";
  EXPECT_EQ(msg.rfind(head, 0), 0u) << msg;
  EXPECT_NE(msg.find("(value '" + value + "')"), std::string::npos) << msg;
}

fs::path cases_dir() {
  for (fs::path p :
       {fs::path("cases"), fs::path("../cases"), fs::path(__FILE__).parent_path() / "../../cases"})
    if (fs::is_directory(p))
      return p;
  return "cases";
}

} // namespace

TEST(CaseParser, MinimalTubeParsesWithDefaults) {
  const Case c = parse_case_string(kMinimalTube, "small.prm");
  EXPECT_EQ(c.name, "small");
  EXPECT_TRUE(c.is_tube());
  EXPECT_DOUBLE_EQ(c.geometry.thickness, 0.43);
  EXPECT_EQ(c.load_column(), "P_kPa");
  ASSERT_EQ(c.loads().size(), 11u);
  EXPECT_DOUBLE_EQ(c.loads().back(), 20.0);
  EXPECT_EQ(c.models.size(), 2u);
}

TEST(CaseParser, MmHgAndMicrometresConvertToKpaAndMm) {
  std::string t = with(kMinimalTube, "set max load = 20 kPa", "set max load = 150 mmHg");
  t = with(t, "set thickness = 0.43 mm", "set thickness = 65 um");
  const Case c = parse_case_string(t, "small.prm");
  // Independent figures: 1 mmHg = 101.325 kPa / 760 = 0.1333224 kPa.
  EXPECT_NEAR(c.loading.max_load, 150.0 * 101.325 / 760.0, 150.0 * 1e-6);
  EXPECT_TRUE(c.loading.pressure_in_mmHg);
  EXPECT_EQ(c.load_column(), "P_mmHg");
  EXPECT_NEAR(c.load_in_output_unit(c.loading.max_load), 150.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.geometry.thickness, 0.065);
  const auto scene = c.to_scene_config();
  EXPECT_NEAR(scene.load_path.back().pressure_kPa, 19.9983, 1e-4);
}

TEST(CaseParser, MatrixStabiliserStiffnessesAreEnergies) {
  struct Entry {
    std::string name;
    double (*in_case)(const Case&);
    double (*in_scene)(const Case&);
  };
  const std::vector<Entry> entries = {
      {"matrix bending stiffness", [](const Case& c) { return c.matrix.bending_stiffness; },
       [](const Case& c) { return c.to_scene_config().matrix.bending_stiffness; }},
      {"matrix curvature difference stiffness",
       [](const Case& c) { return c.matrix.curvature_difference_stiffness; },
       [](const Case& c) { return c.to_scene_config().matrix.curvature_difference_stiffness; }}};
  for (const Entry& e : entries) {
    // 1 mJ = 1000 mN mm; 1 uJ = 1 mN mm
    for (const auto& [value, expected] : std::vector<std::pair<std::string, double>>{
             {"2.5 mN*mm", 2.5}, {"0.003 mJ", 3.0}, {"4 uJ", 4.0}, {"7", 7.0}}) {
      const std::string t =
          kMinimalTube + "subsection dpd\n  set " + e.name + " = " + value + "\nend\n";
      const Case c = parse_case_string(t, "small.prm");
      EXPECT_NEAR(e.in_case(c), expected, 1e-12 * expected) << e.name << " = " << value;
      EXPECT_NEAR(e.in_scene(c), expected, 1e-12 * expected) << e.name << " = " << value;
    }
    const std::string bad = kMinimalTube + "subsection dpd\n  set " + e.name + " = -1 mN*mm\nend\n";
    EXPECT_THROW(parse_case_string(bad, "small.prm"), CaseError) << e.name;
    const std::string unit = kMinimalTube + "subsection dpd\n  set " + e.name + " = 1 kPa\nend\n";
    EXPECT_THROW(parse_case_string(unit, "small.prm"), CaseError) << e.name;
  }
}

TEST(CaseParser, BendingIsAbsentAndTheCurvatureStabiliserIsSizedFromTheCaseByDefault) {
  const Case c = parse_case_string(kMinimalTube, "small.prm");
  EXPECT_EQ(c.matrix.bending_stiffness, 0.0);
  EXPECT_LT(c.matrix.curvature_difference_stiffness, 0.0); // "default"
  const auto s = dpd::select_terms(c.to_scene_config());
  // D = 250 mu0 H l0^2 from the case's numbers
  const double expected =
      250.0 * c.matrix.mu0 * c.geometry.thickness * c.geometry.l0 * c.geometry.l0;
  EXPECT_NEAR(s.curvature_difference_stiffness, expected, 1e-12 * expected);
  EXPECT_TRUE(s.matrix_curvature_difference);
  EXPECT_FALSE(s.matrix_bending);
  // an explicit 0 removes the term
  const Case off = parse_case_string(
      kMinimalTube + "subsection dpd\n  set matrix curvature difference stiffness = 0\nend\n",
      "small.prm");
  EXPECT_FALSE(dpd::select_terms(off.to_scene_config()).matrix_curvature_difference);
  EXPECT_EQ(c.fibres.end_rows, dpd::FibreConfig::EndRows::cut);
  EXPECT_DOUBLE_EQ(c.continuum.fe_bulk_ratio, -1.0); // "default"
}

TEST(CaseParser, AngleInRadiansConvertsToDegrees) {
  const Case c =
      parse_case_string(with(kMinimalTube, "set alpha = 30 deg", "set alpha = 0.5 rad"), "x.prm");
  EXPECT_NEAR(c.fibres.alpha_deg, 28.64788975654116, 1e-10);
}

TEST(CaseParser, UnknownEntryNamesFileLineEntry) {
  const auto e =
      expect_error(with(kMinimalTube, "  set radius = 4.745 mm", "  set radious = 4.745 mm"));
  expect_message(e, 4, "geometry/radious", "4.745 mm");
}

TEST(CaseParser, UnknownSubsectionIsRejected) {
  const auto e = expect_error(with(kMinimalTube, "subsection material", "subsection materials"));
  expect_message(e, 7, "materials", "materials");
}

TEST(CaseParser, MissingValueIsRejected) {
  const auto e = expect_error(with(kMinimalTube, "set thickness = 0.43 mm", "set thickness ="));
  expect_message(e, 5, "geometry/thickness", "");
  EXPECT_NE(std::string(e.what()).find("missing value"), std::string::npos);
}

TEST(CaseParser, MissingEqualsIsRejected) {
  const auto e = expect_error(with(kMinimalTube, "set thickness = 0.43 mm", "set thickness"));
  expect_message(e, 5, "geometry/thickness", "");
}

TEST(CaseParser, WrongUnitIsRejected) {
  const auto e =
      expect_error(with(kMinimalTube, "set thickness = 0.43 mm", "set thickness = 0.43 kPa"));
  expect_message(e, 5, "geometry/thickness", "0.43 kPa");
  EXPECT_NE(std::string(e.what()).find("wrong unit 'kPa'"), std::string::npos);
}

TEST(CaseParser, ForceUnitForPressureProtocolIsRejected) {
  const auto e = expect_error(with(kMinimalTube, "set max load = 20 kPa", "set max load = 20 mN"));
  expect_message(e, 11, "loading/max load", "20 mN");
}

TEST(CaseParser, NegativeThicknessIsRejected) {
  const auto e =
      expect_error(with(kMinimalTube, "set thickness = 0.43 mm", "set thickness = -0.43 mm"));
  expect_message(e, 5, "geometry/thickness", "-0.43 mm");
  EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos);
}

TEST(CaseParser, AlphaOutsideZeroToNinetyIsRejected) {
  for (const std::string v : {"95 deg", "-5 deg", "1.7 rad"}) {
    const auto e = expect_error(with(kMinimalTube, "set alpha = 30 deg", "set alpha = " + v));
    expect_message(e, 8, "material/alpha", v);
  }
}

TEST(CaseParser, NotANumberAndBadSelectionAreRejected) {
  auto e = expect_error(with(kMinimalTube, "set radius = 4.745 mm", "set radius = big"));
  expect_message(e, 4, "geometry/radius", "big");
  e = expect_error(with(kMinimalTube, "set kind = tube", "set kind = cone"));
  expect_message(e, 3, "geometry/kind", "cone");
}

TEST(CaseParser, LinearSolverIsReadAndAnUnknownOneNamesItsLine) {
  const std::string dpd_block = "subsection dpd\n  set linear solver = cholmod\nend\n";
  const Case c = parse_case_string(kMinimalTube + dpd_block, "small.prm");
  EXPECT_EQ(c.solver.linear_solver, dpd::SolverConfig::LinearSolver::cholmod);
  EXPECT_EQ(c.to_scene_config().solver.linear_solver, dpd::SolverConfig::LinearSolver::cholmod);
  EXPECT_EQ(parse_case_string(kMinimalTube, "small.prm").solver.linear_solver,
            dpd::SolverConfig::LinearSolver::umfpack);
  auto e = expect_error(kMinimalTube + "subsection dpd\n  set linear solver = pardiso\nend\n");
  expect_message(e, 14, "dpd/linear solver", "pardiso");
}

TEST(CaseParser, DuplicateEntryAndUnbalancedSubsectionsAreRejected) {
  auto e = expect_error(with(kMinimalTube, "  set radius = 4.745 mm",
                             "  set radius = 4.745 mm\n  set radius = 5 mm"));
  expect_message(e, 5, "geometry/radius", "5 mm");
  e = expect_error(with(kMinimalTube, "  set alpha = 30 deg\nend", "  set alpha = 30 deg"));
  expect_message(e, 9, "material/loading", "loading"); // missing end: nested
  e = expect_error(kMinimalTube + "end\n");
  EXPECT_EQ(e.line, 13);
}

TEST(CaseParser, InconsistentProtocolAndGeometryIsRejected) {
  const auto e = expect_error(with(kMinimalTube, "set max load = 20 kPa",
                                   "set max load = 20 kPa\n  set protocol = edge_force"));
  expect_message(e, 12, "loading/protocol", "edge_force");
}

TEST(CaseParser, ReferenceModelMustBeRun) {
  const auto e = expect_error(kMinimalTube + "subsection comparison\n  set reference = fe\nend\n");
  expect_message(e, 14, "comparison/reference", "fe");
}

TEST(CaseParser, MissingFileIsACaseError) {
  EXPECT_THROW(parse_case_file("/nonexistent/none.prm"), CaseError);
}

TEST(CaseParser, TemplateParses) {
  const Case c = parse_case_string(case_template(), "template.prm");
  EXPECT_EQ(c.name, "template");
}

TEST(CaseFiles, EveryCaseInCasesParses) {
  const fs::path dir = cases_dir();
  int n = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    if (f.path().extension() != ".prm" || case_file_kind(f.path().string()) == CaseKind::peel)
      continue;
    SCOPED_TRACE(f.path().string());
    const Case c = parse_case_file(f.path().string());
    EXPECT_EQ(c.name + ".prm", f.path().filename().string());
    const auto s = c.to_scene_config();
    EXPECT_EQ(s.load_path.size(), c.loads().size() + c.n_preload_steps());
    ++n;
  }
  EXPECT_GE(n, 17);
}

TEST(CaseFiles, CarotidCasesMatchTableThree) {
  const Case c = parse_case_file((cases_dir() / "carotid_fl_p100.prm").string());
  EXPECT_NEAR(c.geometry.radius + c.geometry.thickness / 2, 0.447 / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.geometry.l0, 0.04277);
  EXPECT_DOUBLE_EQ(c.matrix.k_a, 0.0);
  EXPECT_DOUBLE_EQ(c.matrix.l_max_ratio, 2.0);
  EXPECT_NEAR(c.loading.fixed_pressure_kPa, 100 * 0.133322, 1e-12);
  EXPECT_EQ(c.load_column(), "F_mN");
  EXPECT_TRUE(c.loading.closed_vessel_axial_force);
  const auto g = c.goh_parameters();
  ASSERT_EQ(g.families.size(), 4u);
  EXPECT_NEAR(g.families[2].a0.dot(Eigen::Vector3d(0, 1, 0)), 1.0, 1e-15);
  EXPECT_NEAR(g.families[0].a0.z(), std::cos(M_PI / 6), 1e-15);
}

// ---- what a model cannot run is refused before anything runs ----

TEST(CaseParser, FibreDispersionReachesEveryModel) {
  const std::string t =
      with(kMinimalTube, "  set alpha = 30 deg", "  set alpha = 30 deg\n  set kappa = 0.1");
  const Case c = parse_case_string(t, "small.prm");
  for (const auto& f : c.goh_parameters().families)
    EXPECT_DOUBLE_EQ(f.kappa, 0.1);
  // the particle scene models it: its fibre term is the dispersed one
  const dpd::Scene s = dpd::build_scene(c.to_scene_config());
  const dpd::ForceTerm* fibres = s.find_term("fibre_springs");
  ASSERT_NE(fibres, nullptr);
  EXPECT_NE(dynamic_cast<const dpd::DispersedFibreSprings*>(fibres), nullptr);
  const Case plain = parse_case_string(kMinimalTube, "plain.prm");
  EXPECT_EQ(dynamic_cast<const dpd::DispersedFibreSprings*>(
                dpd::build_scene(plain.to_scene_config()).find_term("fibre_springs")),
            nullptr);
}

TEST(CaseRefusals, EdgeForceSharesOnlyOnSheets) {
  const auto e = expect_error(with(kMinimalTube, "  set max load = 20 kPa",
                                   "  set max load = 20 kPa\n  set y edge force share = 0.5"));
  expect_message(e, 12, "loading/y edge force share", "0.5");
  EXPECT_NE(std::string(e.what()).find("edge_force protocol"), std::string::npos) << e.what();
}

TEST(CaseRefusals, DpdRefusesAFibreAngleItsLatticeCannotBuild) {
  for (const std::string v : {"0 deg", "90 deg"}) {
    const auto e = expect_error(with(kMinimalTube, "set alpha = 30 deg", "set alpha = " + v));
    expect_message(e, 8, "material/alpha", v);
  }
  // the membrane alone takes fibres along the axis
  const Case c =
      parse_case_string(with(with(kMinimalTube, "set alpha = 30 deg", "set alpha = 0 deg"),
                             "set name = small", "set name = small\nset models = membrane"),
                        "small.prm");
  EXPECT_EQ(c.fibres.alpha_deg, 0.0);
}

TEST(CaseRefusals, TooFewParticlesAroundATubeNamesTheMeshSize) {
  // 2 pi 0.5 / 0.6 = 5.2 -> 5 particles around (< min_particles_around = 6)
  std::string t = with(kMinimalTube, "set radius = 4.745 mm", "set radius = 0.5 mm");
  t = with(t, "set thickness = 0.43 mm", "set thickness = 0.1 mm");
  t += "subsection dpd\n  set l0 = 0.6 mm\nend\n";
  const auto e = expect_error(t);
  expect_message(e, 14, "dpd/l0", "0.6 mm");
  EXPECT_NE(std::string(e.what()).find("5 particles around"), std::string::npos) << e.what();
  // one refinement level doubles them: 10 around
  const Case c = parse_case_string(
      with(t, "  set l0 = 0.6 mm", "  set l0 = 0.6 mm\n  set refinement = 1"), "small.prm");
  EXPECT_EQ(c.geometry.refinement, 1);
}

TEST(CaseRefusals, AnInconsistencyOnAnEntryTheFileDoesNotSetNamesItsDefault) {
  // an inconsistency found on an entry the file does not set names its declared default
  const std::string t = with(kMinimalTube, "  set kind = tube", "  set kind = sheet");
  const auto e = expect_error(t);
  EXPECT_EQ(e.entry, "loading/protocol");
  EXPECT_EQ(e.line, 0);
  EXPECT_EQ(e.value, "pressure (default)");
}

// ---- the kind of a file is its content ----

TEST(CaseKinds, KindIsReadFromTheContentNotTheFileName) {
  EXPECT_EQ(case_kind(kMinimalTube), CaseKind::model);
  EXPECT_EQ(case_kind("set name = x\nsubsection geometry\n  set kind = peel\nend\n"),
            CaseKind::peel);
  // a shipped peel case under a name that does not start with peel_
  const fs::path dir = fs::temp_directory_path() / "mesowall_test_case_kind";
  fs::create_directories(dir);
  fs::copy_file(cases_dir() / "peel_a60.prm", dir / "delamination_variant.prm",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(case_file_kind((dir / "delamination_variant.prm").string()), CaseKind::peel);
  // and a model case named like a peel case is a model case
  fs::copy_file(cases_dir() / "tube_a30_neo_hookean.prm", dir / "peel_lookalike.prm",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(case_file_kind((dir / "peel_lookalike.prm").string()), CaseKind::model);
  // the model parser refuses a peel case by its kind, at the kind's entry
  const auto e = expect_error("set name = x\nsubsection geometry\n  set kind = peel\nend\n");
  EXPECT_EQ(e.entry, "geometry/kind");
  fs::remove_all(dir);
}

// ---- the result cache key follows the declared readers ----

TEST(CacheKey, AnEntryChangesTheKeysOfExactlyTheModelsThatReadIt) {
  const Case base = parse_case_string(kMinimalTube, "small.prm");
  struct Change {
    std::string subsection, entry, value;
    std::vector<Model> changed;
  };
  const std::vector<Model> all{Model::dpd, Model::membrane, Model::thickwall, Model::fe,
                               Model::cauchy_born};
  const std::vector<Change> changes = {
      {"material", "mu0", "8 kPa", all},
      {"material", "kappa", "0.05", all}, // (the case below runs the membrane only)
      {"dpd", "matrix curvature difference stiffness", "2000", {Model::dpd}},
      {"dpd", "k_a", "3 kPa", {Model::dpd, Model::cauchy_born}},
      {"dpd", "stagnation steps", "0", {Model::dpd}},
      {"continuum", "fe refinement", "1", {Model::fe}},
      {"continuum", "thick wall points", "32", {Model::thickwall}},
      {"loading", "steps", "5", all},
      {"comparison", "relative tolerance", "0.5", {}},
  };
  for (const auto& ch : changes) {
    SCOPED_TRACE(ch.entry);
    std::string t = kMinimalTube + "subsection " + ch.subsection + "\n  set " + ch.entry + " = " +
                    ch.value + "\nend\n";
    if (ch.entry == "kappa")
      t = with(t, "set name = small", "set name = small\nset models = membrane");
    const Case c = parse_case_string(t, "small.prm");
    for (Model m : all) {
      const bool expected = std::find(ch.changed.begin(), ch.changed.end(), m) != ch.changed.end();
      EXPECT_EQ(model_input_key(c, m) != model_input_key(base, m), expected) << to_string(m);
    }
  }
  // the unit as written is an input (it names the output column): 150 mmHg vs the same in kPa
  const Case mmhg = parse_case_string(
      with(kMinimalTube, "set max load = 20 kPa", "set max load = 150 mmHg"), "a.prm");
  const Case kpa = parse_case_string(
      with(kMinimalTube, "set max load = 20 kPa", "set max load = 19.9983 kPa"), "a.prm");
  EXPECT_NE(model_input_key(mmhg, Model::membrane), model_input_key(kpa, Model::membrane));
}

TEST(Defaults, ADefaultConstructedCaseHasTheDeclaredDefaults) {
  // Case() and a file that sets nothing but its name read the same declaration
  const Case parsed = parse_case_string("set name = x\n", "x.prm");
  Case built;
  built.name = "x";
  built.file = "x.prm";
  for (Model m : {Model::dpd, Model::membrane, Model::thickwall, Model::fe, Model::cauchy_born})
    EXPECT_EQ(model_input_key(built, m), model_input_key(parsed, m)) << to_string(m);
  EXPECT_DOUBLE_EQ(built.fibres.diagonal.k1, 996.6);
  EXPECT_DOUBLE_EQ(built.continuum.fe_bulk_ratio, -1.0);
}

TEST(CaseKinds, APeelCaseWithoutItsKindIsToldSo) {
  const auto e = expect_error("set name = x\nset figures = fig7\n");
  expect_message(e, 2, "figures", "fig7");
  EXPECT_NE(std::string(e.what()).find("kind = peel"), std::string::npos) << e.what();
}
