/// VTK output (io/vtk.h) parsed back: well-formed XML (every tag closed in order), the VTKFile
/// type, piece counts, every DataArray present with NumberOfComponents x count values, no NaN
/// where the scene has the terms; points and thickness equal to the scene's; bond stretch from the
/// positions and fibre bond force from eq. 2.11 (written here independently); .pvd collections.
#include <mesowall/dpd/io/vtk.h>
#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene_builder.h>

#include "scene_test_support.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace mesowall::dpd;
namespace fs = std::filesystem;

namespace {

/// One XML element: name, attributes, text content (concatenated), children.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<Element> children;

  const Element* child(const std::string& n) const {
    for (const auto& c : children)
      if (c.name == n)
        return &c;
    return nullptr;
  }
  std::vector<const Element*> all(const std::string& n) const {
    std::vector<const Element*> r;
    for (const auto& c : children)
      if (c.name == n)
        r.push_back(&c);
    return r;
  }
  const Element* array(const std::string& n) const {
    for (const auto& c : children)
      if (c.name == "DataArray" && c.attributes.count("Name") && c.attributes.at("Name") == n)
        return &c;
    return nullptr;
  }
};

/// A minimal strict XML parser (elements, attributes, text, <?xml?> prolog): throws on a
/// mismatched or unclosed tag, a malformed attribute or trailing garbage.
class XmlParser {
 public:
  explicit XmlParser(std::string s)
      : s_(std::move(s)) {}

  Element parse() {
    skip_ws();
    if (s_.compare(pos_, 5, "<?xml") == 0) {
      const auto e = s_.find("?>", pos_);
      if (e == std::string::npos)
        throw std::runtime_error("unterminated prolog");
      pos_ = e + 2;
    }
    skip_ws();
    Element root = element();
    skip_ws();
    if (pos_ != s_.size())
      throw std::runtime_error("content after the root element at " + std::to_string(pos_));
    return root;
  }

 private:
  void skip_ws() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])))
      ++pos_;
  }
  std::string name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == ':' || s_[pos_] == '-'))
      ++pos_;
    if (pos_ == b)
      throw std::runtime_error("expected a name at " + std::to_string(pos_));
    return s_.substr(b, pos_ - b);
  }
  void expect(char c) {
    if (pos_ >= s_.size() || s_[pos_] != c)
      throw std::runtime_error(std::string("expected '") + c + "' at " + std::to_string(pos_));
    ++pos_;
  }
  Element element() {
    expect('<');
    Element e;
    e.name = name();
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size())
        throw std::runtime_error("unterminated tag <" + e.name);
      if (s_[pos_] == '/') {
        ++pos_;
        expect('>');
        return e;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      const std::string a = name();
      skip_ws();
      expect('=');
      skip_ws();
      expect('"');
      const auto q = s_.find('"', pos_);
      if (q == std::string::npos)
        throw std::runtime_error("unterminated attribute " + a);
      if (!e.attributes.emplace(a, s_.substr(pos_, q - pos_)).second)
        throw std::runtime_error("duplicate attribute " + a);
      pos_ = q + 1;
    }
    for (;;) {
      const auto lt = s_.find('<', pos_);
      if (lt == std::string::npos)
        throw std::runtime_error("unclosed element <" + e.name + ">");
      e.text += s_.substr(pos_, lt - pos_);
      pos_ = lt;
      if (s_.compare(pos_, 2, "</") == 0) {
        pos_ += 2;
        const std::string n = name();
        if (n != e.name)
          throw std::runtime_error("</" + n + "> closes <" + e.name + ">");
        skip_ws();
        expect('>');
        return e;
      }
      e.children.push_back(element());
    }
  }

  std::string s_;
  std::size_t pos_ = 0;
};

Element parse_file(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return XmlParser(ss.str()).parse();
}

/// The numbers of a DataArray ("nan" parses as NaN).
std::vector<double> values(const Element& a) {
  std::vector<double> v;
  std::istringstream in(a.text);
  std::string tok;
  while (in >> tok)
    v.push_back(tok == "nan" ? std::nan("") : std::stod(tok));
  return v;
}

int components(const Element& a) {
  return a.attributes.count("NumberOfComponents") ? std::stoi(a.attributes.at("NumberOfComponents"))
                                                  : 1;
}

/// Table-2-like small sheet with fibres, wlc_pow matrix and edge loads, stretched and perturbed.
Scene deformed_sheet() {
  SceneConfig c = test::table2_sheet("vtk_sheet", MatrixConfig::Model::wlc_pow);
  LoadStep s;
  s.edge_force_mN = 1.0;
  c.load_path = {s};
  Scene scene = build_scene(c);
  scene.particles.x.row(0) *= 1.04;
  scene.particles.x.row(1) *= 1.08;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.002, 0.002);
  for (Eigen::Index i = 0; i < scene.particles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      scene.particles.x(k, i) += u(rng);
  scene.update_state();
  scene.compute_forces();
  return scene;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mesowall_test_vtk_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// Eq. 2.11 with eq. A9 for one fibre bond (independent of FibreSprings).
double eq_2_11(double k1, double k2, double l0, double d_f0, double h0, double l) {
  const double lam2 = l * l / (l0 * l0);
  if (lam2 <= 1.0)
    return 0.0;
  const double dfh = d_f0 * l0 * h0 / l;
  return 2.0 * k1 * dfh * lam2 * (lam2 - 1.0) * std::exp(k2 * (lam2 - 1.0) * (lam2 - 1.0));
}

void check_particles(const Element& root, const Scene& scene) {
  const Eigen::Index n = scene.particles.size();
  EXPECT_EQ(root.name, "VTKFile");
  EXPECT_EQ(root.attributes.at("type"), "UnstructuredGrid");
  const Element* grid = root.child("UnstructuredGrid");
  ASSERT_NE(grid, nullptr);
  const Element* piece = grid->child("Piece");
  ASSERT_NE(piece, nullptr);
  EXPECT_EQ(std::stol(piece->attributes.at("NumberOfPoints")), n);
  EXPECT_EQ(std::stol(piece->attributes.at("NumberOfCells")), n);
  const Element* pts = piece->child("Points");
  ASSERT_NE(pts, nullptr);
  ASSERT_EQ(pts->all("DataArray").size(), 1u);
  const auto xv = values(*pts->all("DataArray").front());
  ASSERT_EQ(xv.size(), static_cast<std::size_t>(3 * n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(xv[static_cast<std::size_t>(3 * i + k)], scene.particles.x(k, i), 1e-8);
  const Element* cells = piece->child("Cells");
  ASSERT_NE(cells, nullptr);
  for (const char* a : {"connectivity", "offsets", "types"}) {
    ASSERT_NE(cells->array(a), nullptr) << a;
    EXPECT_EQ(values(*cells->array(a)).size(), static_cast<std::size_t>(n)) << a;
  }
  const auto off = values(*cells->array("offsets"));
  for (std::size_t i = 0; i < off.size(); ++i)
    ASSERT_EQ(off[i], double(i + 1));
  const Element* pd = piece->child("PointData");
  ASSERT_NE(pd, nullptr);
  for (const char* a : {"thickness", "kind", "layer", "force"}) {
    const Element* arr = pd->array(a);
    ASSERT_NE(arr, nullptr) << a;
    const auto v = values(*arr);
    EXPECT_EQ(v.size(), static_cast<std::size_t>(n * components(*arr))) << a;
    for (double d : v)
      ASSERT_TRUE(std::isfinite(d)) << a;
  }
  EXPECT_EQ(components(*pd->array("force")), 3);
  const auto h = values(*pd->array("thickness"));
  const auto kind = values(*pd->array("kind"));
  for (Eigen::Index i = 0; i < n; ++i) {
    ASSERT_NEAR(h[static_cast<std::size_t>(i)], scene.particles.thickness[i],
                1e-8 * scene.particles.thickness[i]);
    ASSERT_EQ(kind[static_cast<std::size_t>(i)],
              scene.particles.kind[static_cast<std::size_t>(i)] == ParticleKind::fibre ? 1.0 : 0.0);
  }
}

void check_bonds(const Element& root, const Scene& scene) {
  const Eigen::Index n = scene.particles.size();
  const Topology& topo = scene.mesh.topology;
  std::size_t n_fibre = 0;
  for (const auto& f : topo.fibre_families)
    n_fibre += f.bonds.size();
  const std::size_t m = topo.matrix_edges.size() + n_fibre;
  EXPECT_EQ(root.attributes.at("type"), "PolyData");
  const Element* piece = root.child("PolyData") ? root.child("PolyData")->child("Piece") : nullptr;
  ASSERT_NE(piece, nullptr);
  EXPECT_EQ(std::stol(piece->attributes.at("NumberOfPoints")), n);
  EXPECT_EQ(std::stoul(piece->attributes.at("NumberOfLines")), m);
  const Element* lines = piece->child("Lines");
  ASSERT_NE(lines, nullptr);
  const auto conn = values(*lines->array("connectivity"));
  const auto off = values(*lines->array("offsets"));
  ASSERT_EQ(conn.size(), 2 * m);
  ASSERT_EQ(off.size(), m);
  for (std::size_t l = 0; l < m; ++l) {
    ASSERT_EQ(off[l], double(2 * (l + 1)));
    ASSERT_GE(conn[2 * l], 0.0);
    ASSERT_LT(conn[2 * l + 1], double(n));
  }
  const Element* cd = piece->child("CellData");
  ASSERT_NE(cd, nullptr);
  for (const char* a : {"kind", "stretch", "force"}) {
    ASSERT_NE(cd->array(a), nullptr) << a;
    const auto v = values(*cd->array(a));
    EXPECT_EQ(v.size(), m) << a;
    for (double d : v)
      ASSERT_TRUE(std::isfinite(d)) << a; // the scene has a matrix and a fibre term: no NaN
  }
  const auto kind = values(*cd->array("kind"));
  const auto stretch = values(*cd->array("stretch"));
  const auto force = values(*cd->array("force"));
  const Positions& x = scene.particles.x;
  const Positions& X0 = scene.mesh.X0;
  // fibre bonds, in family order after the matrix edges: stretch and eq. 2.11 force
  std::map<std::pair<int, int>, std::pair<int, double>> fibre; // -> family, d_f0
  for (std::size_t fi = 0; fi < topo.fibre_families.size(); ++fi)
    for (std::size_t b = 0; b < topo.fibre_families[fi].bonds.size(); ++b) {
      const auto& bd = topo.fibre_families[fi].bonds[b];
      fibre[{bd[0], bd[1]}] = {static_cast<int>(fi), topo.fibre_families[fi].d_f0[b]};
    }
  std::size_t n_fibre_seen = 0, n_taut = 0;
  double max_stretch = 0.0;
  for (std::size_t l = 0; l < m; ++l) {
    const int i = static_cast<int>(conn[2 * l]), j = static_cast<int>(conn[2 * l + 1]);
    const double len = (x.col(i) - x.col(j)).norm(), len0 = (X0.col(i) - X0.col(j)).norm();
    ASSERT_NEAR(stretch[l], len / len0, 1e-8);
    if (kind[l] >= 1.0) {
      const auto it = fibre.find({i, j});
      ASSERT_NE(it, fibre.end()) << "line " << l << " is not a fibre bond";
      EXPECT_EQ(kind[l], 1.0 + it->second.first);
      const double h0 = 0.5 * (scene.mesh.h0[i] + scene.mesh.h0[j]);
      const double ref = eq_2_11(996.6, 524.6, len0, it->second.second, h0, len);
      ASSERT_NEAR(force[l], ref, 1e-8 * std::max(1.0, std::abs(ref))) << "fibre line " << l;
      ++n_fibre_seen;
      n_taut += ref > 0.0;
      max_stretch = std::max(max_stretch, stretch[l]);
    }
  }
  EXPECT_EQ(n_fibre_seen, n_fibre);
  EXPECT_GT(n_taut, n_fibre / 4); // the stretched state puts fibres in tension
  EXPECT_GT(max_stretch, 1.0);
}

} // namespace

TEST(VtkOutput, ParticlesAndBondsParseBackWithCountsArraysAndValues) {
  const Scene scene = deformed_sheet();
  const fs::path d = fresh_dir("single");
  fs::create_directories(d);
  write_particles_vtu((d / "p.vtu").string(), scene);
  write_bonds_vtp((d / "b.vtp").string(), scene);
  check_particles(parse_file((d / "p.vtu").string()), scene);
  check_bonds(parse_file((d / "b.vtp").string()), scene);
  fs::remove_all(d);
}

TEST(VtkOutput, ParserRejectsMalformedXml) {
  EXPECT_THROW(XmlParser("<a><b></a></b>").parse(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a x=\"1\"><b/>").parse(), std::runtime_error);
  EXPECT_THROW(XmlParser("<a/><a/>").parse(), std::runtime_error);
  EXPECT_NO_THROW(XmlParser("<?xml version=\"1.0\"?>\n<a x=\"1\"><b/>t</a>\n").parse());
}

TEST(VtkOutput, QuasiStaticRunWritesOneFilePairPerLoadStepAndPvdCollections) {
  SceneConfig c = test::table2_sheet("vtk_run", MatrixConfig::Model::neo_hookean);
  for (double f : {0.0, 0.5, 1.0}) {
    LoadStep s;
    s.edge_force_mN = f;
    c.load_path.push_back(s);
  }
  const fs::path d = fresh_dir("run");
  RunOptions o;
  o.vtk_directory = d.string();
  const DpdRun run = run_quasi_static(c, o);
  ASSERT_TRUE(run.completed) << run.failure;
  for (const char* series : {"particles.pvd", "bonds.pvd"}) {
    const Element root = parse_file((d / series).string());
    EXPECT_EQ(root.attributes.at("type"), "Collection");
    const Element* coll = root.child("Collection");
    ASSERT_NE(coll, nullptr);
    const auto sets = coll->all("DataSet");
    ASSERT_EQ(sets.size(), 3u) << series;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      EXPECT_DOUBLE_EQ(std::stod(sets[k]->attributes.at("timestep")), c.load_path[k].edge_force_mN);
      const fs::path file = d / sets[k]->attributes.at("file");
      ASSERT_TRUE(fs::exists(file)) << file;
      const Element data = parse_file(file.string()); // every step parses
      EXPECT_EQ(data.name, "VTKFile");
    }
  }
  fs::remove_all(d);
}
