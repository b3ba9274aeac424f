#include <mesowall/dpd/io/vtk.h>

#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <stdexcept>

namespace mesowall::dpd {

namespace {

std::ofstream open(const std::string& path) {
  std::ofstream out(path);
  if (!out)
    throw std::runtime_error("cannot write " + path);
  out << std::setprecision(10);
  return out;
}

void finish(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out)
    throw std::runtime_error("error while writing " + path);
}

template <class F>
void data_array(std::ostream& out, const char* type, const char* name, int n_comp, std::size_t n,
                F&& value) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name
      << "\" NumberOfComponents=\"" << n_comp << "\" format=\"ascii\">\n          ";
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < n_comp; ++c) {
      const double v = value(i, c);
      if (std::isfinite(v))
        out << v << ' ';
      else
        out << "nan ";
    }
    if (i % 8 == 7)
      out << "\n          ";
  }
  out << "\n        </DataArray>\n";
}

void points(std::ostream& out, const Positions& x) {
  out << "      <Points>\n";
  data_array(out, "Float64", "Points", 3, static_cast<std::size_t>(x.cols()),
             [&](std::size_t i, int c) { return x(c, static_cast<Eigen::Index>(i)); });
  out << "      </Points>\n";
}

} // namespace

void write_particles_vtu(const std::string& path, const Scene& scene) {
  const Particles& p = scene.particles;
  const std::size_t n = static_cast<std::size_t>(p.size());
  auto out = open(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n";
  points(out, p.x);
  out << "      <Cells>\n";
  data_array(out, "Int64", "connectivity", 1, n, [](std::size_t i, int) { return double(i); });
  data_array(out, "Int64", "offsets", 1, n, [](std::size_t i, int) { return double(i + 1); });
  data_array(out, "UInt8", "types", 1, n, [](std::size_t, int) { return 1.0; }); // VTK_VERTEX
  out << "      </Cells>\n      <PointData Scalars=\"thickness\" Vectors=\"force\">\n";
  data_array(out, "Float64", "thickness", 1, n,
             [&](std::size_t i, int) { return p.thickness[static_cast<Eigen::Index>(i)]; });
  data_array(out, "UInt8", "kind", 1, n, [&](std::size_t i, int) { return double(p.kind[i]); });
  data_array(out, "UInt8", "layer", 1, n, [&](std::size_t i, int) { return double(p.layer[i]); });
  data_array(out, "Float64", "force", 3, n, [&](std::size_t i, int c) {
    return p.f.cols() == p.x.cols() ? p.f(c, static_cast<Eigen::Index>(i)) : 0.0;
  });
  out << "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  finish(out, path);
}

void write_bonds_vtp(const std::string& path, const Scene& scene) {
  const Positions& x = scene.particles.x;
  const Positions& X0 = scene.mesh.X0;
  struct Line {
    int i, j, kind;
    double force;
  };
  std::vector<Line> lines;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Matrix edges, with the spring tension where the matrix term exposes its springs.
  bool matrix_done = false;
  for (const auto& term : scene.terms) {
    if (const auto* nh = dynamic_cast<const NeoHookeanMatrix*>(term.get())) {
      const auto& s = nh->springs();
      const auto& k = nh->spring_stiffness();
      for (std::size_t e = 0; e < s.size(); ++e)
        lines.push_back({s[e][0], s[e][1], 0, k[e] * (x.col(s[e][0]) - x.col(s[e][1])).norm()});
      matrix_done = true;
    } else if (const auto* w = dynamic_cast<const WlcPowSprings*>(term.get())) {
      for (std::size_t e = 0; e < w->n_springs(); ++e) {
        const auto& b = w->spring(e);
        double u, d1, d2;
        w->spring_law(e, (x.col(b[0]) - x.col(b[1])).norm(), u, d1, d2);
        lines.push_back({b[0], b[1], 0, d1});
      }
      matrix_done = true;
    }
    if (matrix_done)
      break;
  }
  if (!matrix_done)
    for (const auto& e : scene.mesh.topology.matrix_edges)
      lines.push_back({e[0], e[1], 0, nan});
  const FibreSprings* fibres = nullptr;
  for (const auto& term : scene.terms)
    if ((fibres = dynamic_cast<const FibreSprings*>(term.get())))
      break;
  if (fibres) {
    for (std::size_t b = 0; b < fibres->n_bonds(); ++b)
      lines.push_back({fibres->bond(b)[0], fibres->bond(b)[1], 1 + fibres->family(b),
                       fibres->tension(x, b)});
  } else {
    int fam = 0;
    for (const auto& family : scene.mesh.topology.fibre_families) {
      for (const auto& b : family.bonds)
        lines.push_back({b[0], b[1], 1 + fam, nan});
      ++fam;
    }
  }
  const std::size_t n = static_cast<std::size_t>(x.cols()), m = lines.size();
  auto out = open(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << m
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  points(out, x);
  out << "      <Lines>\n";
  data_array(out, "Int64", "connectivity", 2, m, [&](std::size_t l, int c) {
    return double(c == 0 ? lines[l].i : lines[l].j);
  });
  data_array(out, "Int64", "offsets", 1, m, [](std::size_t l, int) { return double(2 * (l + 1)); });
  out << "      </Lines>\n      <CellData Scalars=\"stretch\">\n";
  data_array(out, "UInt8", "kind", 1, m, [&](std::size_t l, int) { return double(lines[l].kind); });
  data_array(out, "Float64", "stretch", 1, m, [&](std::size_t l, int) {
    const double L = (X0.col(lines[l].i) - X0.col(lines[l].j)).norm();
    return (x.col(lines[l].i) - x.col(lines[l].j)).norm() / L;
  });
  data_array(out, "Float64", "force", 1, m, [&](std::size_t l, int) { return lines[l].force; });
  out << "      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  finish(out, path);
}

void PvdSeries::write() const {
  const std::string tmp = path_ + ".tmp";
  {
    auto out = open(tmp);
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    for (const auto& e : entries_)
      out << "    <DataSet timestep=\"" << e.time << "\" group=\"\" part=\"0\" file=\"" << e.file
          << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    finish(out, tmp);
  }
  if (std::rename(tmp.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path_);
}

VtkSeriesWriter::VtkSeriesWriter(std::string directory)
    : directory_(std::move(directory)), particles_(directory_ + "/particles.pvd"),
      bonds_(directory_ + "/bonds.pvd") {
  std::filesystem::create_directories(directory_);
}

void VtkSeriesWriter::write(const Scene& scene, double time) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%04d.vtu", count_);
  write_particles_vtu(directory_ + "/" + name, scene);
  particles_.add(time, name);
  std::snprintf(name, sizeof name, "bonds_%04d.vtp", count_);
  write_bonds_vtp(directory_ + "/" + name, scene);
  bonds_.add(time, name);
  particles_.write();
  bonds_.write();
  ++count_;
}

} // namespace mesowall::dpd
