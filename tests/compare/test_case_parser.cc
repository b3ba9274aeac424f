/// Case files: every file in cases/ parses; each malformed-case kind is rejected with the file,
/// the line and the entry in the message; unit conversions (mmHg -> kPa, um -> mm).

#include "mesowall/compare/case_parser.h"
#include "mesowall/dpd/scene_builder.h"

#include <gtest/gtest.h>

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
      {"matrix bending stiffness", [](const Case& c) { return c.dpd.bending_stiffness; },
       [](const Case& c) { return c.to_scene_config().matrix.bending_stiffness; }},
      {"matrix curvature difference stiffness",
       [](const Case& c) { return c.dpd.curvature_difference_stiffness; },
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
  EXPECT_EQ(c.dpd.bending_stiffness, 0.0);
  EXPECT_LT(c.dpd.curvature_difference_stiffness, 0.0); // "default"
  const auto s = dpd::select_terms(c.to_scene_config());
  // D = 250 mu0 H l0^2 from the case's numbers
  const double expected =
      250.0 * c.material.mu0 * c.geometry.thickness * c.dpd.l0 * c.dpd.l0;
  EXPECT_NEAR(s.curvature_difference_stiffness, expected, 1e-12 * expected);
  EXPECT_TRUE(s.matrix_curvature_difference);
  EXPECT_FALSE(s.matrix_bending);
  // an explicit 0 removes the term; sheets get none by default
  const Case off = parse_case_string(
      kMinimalTube + "subsection dpd\n  set matrix curvature difference stiffness = 0\nend\n",
      "small.prm");
  EXPECT_FALSE(dpd::select_terms(off.to_scene_config()).matrix_curvature_difference);
  EXPECT_EQ(c.dpd.fibre_end_rows, dpd::FibreConfig::EndRows::cut);
  EXPECT_DOUBLE_EQ(c.continuum.fe_bulk_ratio, 1e5);
}

TEST(CaseParser, AngleInRadiansConvertsToDegrees) {
  const Case c =
      parse_case_string(with(kMinimalTube, "set alpha = 30 deg", "set alpha = 0.5 rad"), "x.prm");
  EXPECT_NEAR(c.material.alpha_deg, 28.64788975654116, 1e-10);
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
    if (f.path().extension() != ".prm" || f.path().filename().string().rfind("peel_", 0) == 0)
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
  EXPECT_DOUBLE_EQ(c.dpd.l0, 0.04277);
  EXPECT_DOUBLE_EQ(c.dpd.k_a, 0.0);
  EXPECT_DOUBLE_EQ(c.dpd.l_max_ratio, 2.0);
  EXPECT_NEAR(c.loading.fixed_pressure_kPa, 100 * 0.133322, 1e-12);
  EXPECT_EQ(c.load_column(), "F_mN");
  EXPECT_TRUE(c.loading.closed_vessel_axial_force);
  const auto g = c.goh_parameters();
  ASSERT_EQ(g.families.size(), 4u);
  EXPECT_NEAR(g.families[2].a0.dot(Eigen::Vector3d(0, 1, 0)), 1.0, 1e-15);
  EXPECT_NEAR(g.families[0].a0.z(), std::cos(M_PI / 6), 1e-15);
}
