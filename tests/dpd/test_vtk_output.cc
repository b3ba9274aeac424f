/// VTK output (io/vtk.h). Every file kind (particles, bonds, surface, .vtm layers, .pvd; a peel
/// run's snapshots) loads in VTK's own XML readers (tests/tools/check_vtk.py, python3-vtk9), which
/// also fail on a missing array or a non-finite value. Values parsed back here: points and
/// thickness equal to the scene's; bond stretch from the positions and fibre bond force from
/// eq. 2.11 (written here independently). The surface's membrane stress: the neo-Hookean
/// membrane's exact Cauchy stress in a homogeneous stretch, and the hoop balance P r_in of the
/// pressurised table-1 tube; the per-particle virials of every term equal the definition (one
/// weighted virial per particle).
#include <mesowall/dpd/io/vtk.h>
#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/peel/peel.h>
#include <mesowall/dpd/run.h>
#include <mesowall/dpd/scene_builder.h>

#include "../tools/vtk_check_support.h"
#include "scene_test_support.h"
#include "test_peel_support.h"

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
  ASSERT_NE(lines->array("connectivity"), nullptr);
  EXPECT_EQ(components(*lines->array("connectivity")), 1); // VTK's readers refuse anything else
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
  for (const char* series : {"particles.pvd", "bonds.pvd", "surface.pvd"}) {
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
  const auto check = mesowall::test::check_vtk("--require particles --require bonds --require "
                                               "surface --require pvd '" + d.string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  fs::remove_all(d);
}

TEST(VtkOutput, PeelSnapshotsWriteOneSurfaceBlockPerLayerAndLoadInVtk) {
  auto c = peel_test::small_matrix_strip();
  c.n_snapshots = 3;
  const fs::path d = fresh_dir("peel");
  PeelRunOptions o;
  o.snapshot_dir = d.string();
  const PeelRun run = run_peel_seed(c, 1, o);
  ASSERT_EQ(run.snapshot_files.size(), 3u);
  const fs::path series = d / "seed1";
  for (int k = 0; k < 3; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "surface_%04d.vtm", k);
    const Element vtm = parse_file((series / name).string());
    const Element* mb = vtm.child("vtkMultiBlockDataSet");
    ASSERT_NE(mb, nullptr);
    ASSERT_EQ(mb->all("DataSet").size(), 2u); // the two layers
  }
  const auto check = mesowall::test::check_vtk("--require vtm --require surface --require pvd '" +
                                               series.string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  fs::remove_all(d);
}

// The checker can fail: a line connectivity written with two components (what VTK refuses).
TEST(VtkOutput, CheckerRejectsTwoComponentLineConnectivity) {
  const fs::path d = fresh_dir("bad");
  fs::create_directories(d);
  {
    std::ofstream out(d / "bonds_0000.vtp");
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
           "<Piece NumberOfPoints=\"2\" NumberOfLines=\"1\">\n<Points><DataArray "
           "type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0</DataArray>"
           "</Points>\n<Lines><DataArray type=\"Int64\" Name=\"connectivity\" "
           "NumberOfComponents=\"2\" format=\"ascii\">0 1</DataArray><DataArray type=\"Int64\" "
           "Name=\"offsets\" format=\"ascii\">2</DataArray></Lines>\n</Piece>\n</PolyData>\n"
           "</VTKFile>\n";
  }
  const auto check = mesowall::test::check_vtk("'" + (d / "bonds_0000.vtp").string() + "'");
  EXPECT_EQ(check.status, 1) << check.output;
  EXPECT_NE(check.output.find("connectivity"), std::string::npos) << check.output;
  fs::remove_all(d);
}

namespace {

/// Particles two or more edges away from the boundary of the matrix surface (a boundary edge
/// is an edge of one triangle): their whole neighbourhood is the regular lattice's.
std::vector<bool> interior_particles(const Scene& scene) {
  std::map<std::pair<int, int>, int> use;
  for (const auto& t : scene.mesh.topology.triangles)
    for (int k = 0; k < 3; ++k)
      ++use[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  const auto n = static_cast<std::size_t>(scene.particles.size());
  std::vector<bool> off_boundary(n, true), interior(n, true);
  for (const auto& [e, k] : use)
    if (k == 1)
      off_boundary[static_cast<std::size_t>(e.first)] =
          off_boundary[static_cast<std::size_t>(e.second)] = false;
  for (const auto& [e, k] : use)
    if (!off_boundary[static_cast<std::size_t>(e.first)] ||
        !off_boundary[static_cast<std::size_t>(e.second)])
      interior[static_cast<std::size_t>(e.first)] = interior[static_cast<std::size_t>(e.second)] =
          false;
  return interior;
}

} // namespace

// Incompressible neo-Hookean membrane, W = mu0 h0 / 2 (l1^2 + l2^2 + l3^2 - 3), l3 = 1/(l1 l2):
// Cauchy stress sigma_i = mu0 (l_i^2 - l3^2), thickness h0 l3. The neo-Hookean network is that
// membrane exactly, so every triangle away from the edges must carry it.
TEST(VtkOutput, SurfaceOfAStretchedNeoHookeanSheetCarriesTheExactMembraneStress) {
  SceneConfig c = test::table2_sheet("vtk_surface", MatrixConfig::Model::neo_hookean);
  c.fibres.layout = FibreConfig::Layout::none;
  c.load_path = {LoadStep{}};
  Scene scene = build_scene(c);
  const double lx = 1.3, ly = 1.1, l3 = 1.0 / (lx * ly), mu = c.matrix.mu0;
  scene.particles.x.row(0) = lx * scene.mesh.X0.row(0);
  scene.particles.x.row(1) = ly * scene.mesh.X0.row(1);
  scene.update_state();
  const SurfaceFields f = surface_fields(scene);
  const auto interior = interior_particles(scene);
  const auto& tris = scene.mesh.topology.triangles;
  ASSERT_EQ(f.stress.size(), tris.size());
  std::size_t n_checked = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto ti = static_cast<Eigen::Index>(t);
    EXPECT_NEAR(f.area_stretch[ti], lx * ly, 1e-12);
    EXPECT_NEAR(f.stretch_1[ti], lx, 1e-12);
    EXPECT_NEAR(f.stretch_2[ti], ly, 1e-12);
    EXPECT_NEAR(std::abs(f.direction_1[t].x()), 1.0, 1e-12);
    EXPECT_NEAR(f.thickness[ti], scene.mesh.triangle_h0[ti] * l3, 1e-12);
    if (!(interior[tris[t][0]] && interior[tris[t][1]] && interior[tris[t][2]]))
      continue;
    ++n_checked;
    const Eigen::Matrix3d& sg = f.stress[t];
    const double sxx = mu * (lx * lx - l3 * l3), syy = mu * (ly * ly - l3 * l3);
    ASSERT_NEAR(sg(0, 0), sxx, 1e-9 * sxx) << "triangle " << t;
    ASSERT_NEAR(sg(1, 1), syy, 1e-9 * sxx) << "triangle " << t;
    ASSERT_NEAR(sg(0, 1), 0.0, 1e-9 * sxx) << "triangle " << t;
    ASSERT_NEAR(f.stress_1[ti], sxx, 1e-9 * sxx);
    ASSERT_NEAR(f.stress_2[ti], syy, 1e-9 * sxx);
    ASSERT_NEAR(f.tension[t](0, 0), sxx * f.thickness[ti], 1e-9 * sxx);
  }
  EXPECT_GT(n_checked, tris.size() / 4);
}

// The per-particle virial of every term equals its definition: add_virial() with a unit weight on
// that particle alone (ForceTerm::add_particle_virials_from_weights), on a perturbed wlc_pow sheet with fibres and binding
// and on the neo-Hookean matrix.
TEST(VtkOutput, ParticleVirialsOfEveryTermEqualTheWeightedVirialOfEachParticle) {
  Scene a = deformed_sheet();
  SceneConfig c = test::table2_sheet("vtk_nh", MatrixConfig::Model::neo_hookean, 1.0);
  Scene b = build_scene(c);
  b.particles.x = b.mesh.X0;
  b.particles.x.row(0) *= 1.2;
  b.particles.x(2, 5) += 0.01;
  b.update_state();
  int n_terms = 0;
  for (const Scene* s : {&a, &b})
    for (const auto& term : s->terms) {
      if (!term->has_virial())
        continue;
      const Positions& x = s->particles.x;
      const auto n = static_cast<std::size_t>(x.cols());
      std::vector<Eigen::Matrix3d> fast(n, Eigen::Matrix3d::Zero()), slow = fast;
      term->add_particle_virials(x, fast);
      term->add_particle_virials_from_weights(x, slow);
      Eigen::Matrix3d total = Eigen::Matrix3d::Zero(), sum = Eigen::Matrix3d::Zero();
      term->add_virial(x, Eigen::VectorXd::Ones(x.cols()), total);
      double scale = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        scale = std::max(scale, slow[i].norm());
      ASSERT_GT(scale, 0.0) << term->name();
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_LT((fast[i] - slow[i]).norm(), 1e-10 * scale) << term->name() << " particle " << i;
        sum += fast[i];
      }
      EXPECT_LT((sum - total).norm(), 1e-9 * total.norm() + 1e-12) << term->name();
      ++n_terms;
    }
  EXPECT_GE(n_terms, 5); // wlc_pow, area, fibres, binding; neo-Hookean
}

namespace {

/// Relative error of the area-weighted mean hoop tension sigma_tt h of the surface's middle third
/// against P r_in (r_in = r_mid - h/2 from the particles there) on the table-1 alpha = 30 tube
/// (neo-Hookean matrix, P = 10 kPa) at a mesh refinement.
double surface_hoop_error(int refinement) {
  SceneConfig c;
  for (const auto& pm : mesh::paper_meshes())
    if (pm.name == "table1_alpha30") {
      c.geometry = pm.geometry;
      c.fibres = pm.fibres;
    }
  c.name = "vtk_hoop";
  c.geometry.refinement = refinement;
  c.fibres.diagonal = {996.6, 524.6};
  c.matrix.model = MatrixConfig::Model::neo_hookean;
  c.matrix.mu0 = 7.64;
  c.solver.method = SolverConfig::Method::newton;
  c.solver.force_tolerance = 1e-7;
  const double P = 10.0;
  c.load_path = test::pressure_ramp(2, P / 2);
  Scene scene = build_scene(c);
  const DpdRun run = run_quasi_static(scene);
  EXPECT_TRUE(run.completed) << run.failure;
  const SurfaceFields f = surface_fields(scene);
  EXPECT_EQ(f.stress_hoop.size(), static_cast<Eigen::Index>(scene.mesh.topology.triangles.size()));
  const Positions& X0 = scene.mesh.X0;
  const Positions& x = scene.particles.x;
  const double z0 = X0.row(2).minCoeff(), z1 = X0.row(2).maxCoeff(), L = z1 - z0;
  auto middle = [&](double z) { return z > z0 + L / 3 && z < z1 - L / 3; };
  double nt = 0.0, area = 0.0, rsum = 0.0, hsum = 0.0;
  int n_p = 0;
  for (Eigen::Index i = 0; i < scene.mesh.n_matrix_particles(); ++i)
    if (middle(X0(2, i))) {
      rsum += x.col(i).head<2>().norm();
      hsum += scene.particles.thickness[i];
      ++n_p;
    }
  for (std::size_t t = 0; t < scene.mesh.topology.triangles.size(); ++t) {
    const auto& v = scene.mesh.topology.triangles[t];
    if (!middle((X0(2, v[0]) + X0(2, v[1]) + X0(2, v[2])) / 3.0))
      continue;
    const double a = 0.5 * (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0])).norm();
    const auto ti = static_cast<Eigen::Index>(t);
    nt += a * f.stress_hoop[ti] * f.thickness[ti];
    area += a;
  }
  EXPECT_GT(n_p, 0);
  const double r_in = rsum / n_p - 0.5 * hsum / n_p, ref = P * r_in, got = nt / area;
  std::printf("surface hoop tension (refinement %d, %ld particles) %.5f mN/mm, P r_in %.5f mN/mm, "
              "rel. error %.2e\n",
              refinement, run.n_particles, got, ref, (got - ref) / ref);
  return (got - ref) / ref;
}

} // namespace

// Hoop balance from the surface stress, the faceting error second order in 1/N (N particles per
// ring): the cut-force measurement of the same tube is -1.15 % at N = 20
// (test_hoop_two_fibre_tube.cc); the per-particle estimate averages over a vertex's neighbourhood
// and is -3.1 % there.
TEST(VtkOutput, SurfaceStressOfThePressurisedTable1TubeBalancesTheHoopLoadToSecondOrder) {
  const double e0 = surface_hoop_error(0), e1 = surface_hoop_error(1);
  EXPECT_LT(std::abs(e0), 0.05);  // measured -3.10 %
  EXPECT_LT(std::abs(e1), 0.0125); // measured -0.77 %
  EXPECT_GT(e0 / e1, 3.0); // second order: 4
  EXPECT_LT(e0 / e1, 5.0);
}
