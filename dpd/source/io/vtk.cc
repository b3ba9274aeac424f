#include <mesowall/dpd/io/vtk.h>

#include <mesowall/dpd/terms/dispersed_fibre_springs.h>
#include <mesowall/dpd/terms/fibre_springs.h>
#include <mesowall/dpd/terms/neo_hookean_matrix.h>
#include <mesowall/dpd/terms/wlc_pow_springs.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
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
  data_array(out, "Float64", "displacement", 3, n, [&](std::size_t i, int c) {
    const auto k = static_cast<Eigen::Index>(i);
    return k < scene.mesh.X0.cols() ? p.x(c, k) - scene.mesh.X0(c, k) : 0.0;
  });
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
  const DispersedFibreSprings* dispersed = nullptr;
  for (const auto& term : scene.terms)
    if ((fibres = dynamic_cast<const FibreSprings*>(term.get())) ||
        (dispersed = dynamic_cast<const DispersedFibreSprings*>(term.get())))
      break;
  if (fibres) {
    for (std::size_t b = 0; b < fibres->n_bonds(); ++b)
      lines.push_back({fibres->bond(b)[0], fibres->bond(b)[1], 1 + fibres->family(b),
                       fibres->tension(x, b)});
  } else if (dispersed) {
    for (std::size_t b = 0; b < dispersed->n_bonds(); ++b)
      lines.push_back({dispersed->bond(b)[0], dispersed->bond(b)[1], 1 + dispersed->family(b),
                       dispersed->tension(x, b)});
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
  // VTK's readers take cell connectivity as one flat component (2 ids per line here).
  data_array(out, "Int64", "connectivity", 1, 2 * m, [&](std::size_t k, int) {
    return double(k % 2 == 0 ? lines[k / 2].i : lines[k / 2].j);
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

SurfaceFields surface_fields(const Scene& scene) {
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  const Positions& x = scene.particles.x;
  const Positions& X0 = scene.mesh.X0;
  const Topology& topo = scene.mesh.topology;
  const std::size_t nt = topo.triangles.size();
  const auto n = static_cast<std::size_t>(x.cols());
  SurfaceFields s;
  s.area_stretch.resize(static_cast<Eigen::Index>(nt));
  s.thickness.resize(static_cast<Eigen::Index>(nt));
  s.stretch_1.resize(static_cast<Eigen::Index>(nt));
  s.stretch_2.resize(static_cast<Eigen::Index>(nt));
  s.stress_1.resize(static_cast<Eigen::Index>(nt));
  s.stress_2.resize(static_cast<Eigen::Index>(nt));
  s.direction_1.resize(nt);
  s.tension.resize(nt);
  s.stress.resize(nt);

  std::vector<double> area(nt), vertex_area(n, 0.0);
  std::vector<Vector3d> normal(nt), particle_normal(n, Vector3d::Zero());
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& v = topo.triangles[t];
    const Vector3d c = (x.col(v[1]) - x.col(v[0])).cross(x.col(v[2]) - x.col(v[0]));
    area[t] = 0.5 * c.norm();
    normal[t] = c.normalized();
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(v[static_cast<std::size_t>(k)]);
      vertex_area[i] += area[t] / 3.0;
      particle_normal[i] += c; // area-weighted
    }
  }
  for (auto& nv : particle_normal)
    if (nv.norm() > 0.0)
      nv.normalize();
  // A fibre particle: its binding triangle's vertex normals interpolated (barycentric), so that a
  // fibre particle on a vertex shares that vertex's tangent plane.
  for (const auto& b : topo.bindings) {
    const auto& t = topo.triangles[static_cast<std::size_t>(b.triangle)];
    Vector3d nf = Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      nf += b.bary[k] * particle_normal[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
    particle_normal[static_cast<std::size_t>(b.particle)] = nf.normalized();
  }
  // The rotation that turns unit vector a into unit vector b about a x b (Rodrigues): carries a
  // tension tensor from one tangent plane of the curved wall into another (identity if either is
  // unknown).
  auto rotation = [](const Vector3d& a, const Vector3d& b) {
    const double c = a.dot(b);
    if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0 || c <= -0.999)
      return Matrix3d(Matrix3d::Identity());
    const Vector3d w = a.cross(b);
    Matrix3d K;
    K << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
    return Matrix3d(Matrix3d::Identity() + K + K * K / (1.0 + c));
  };

  // Per-particle virials of the wall's own (in-plane) internal terms, each element's share moved
  // from the element's tangent plane (normal: the mean of its particles') into the particle's: a
  // chord spring of a faceted ring then adds its whole tension to the hoop direction.
  std::vector<Matrix3d> virial(n, Matrix3d::Zero());
  for (const auto& term : scene.terms) {
    if (!term->is_internal() || !term->has_virial() || term->name() == "layer_bonds")
      continue;
    if (!term->has_element_virials()) {
      term->add_particle_virials(x, virial);
      continue;
    }
    term->for_each_element_virial(x, [&](const int* p, int m, const Matrix3d& w) {
      Vector3d ne = Vector3d::Zero();
      for (int k = 0; k < m; ++k)
        ne += particle_normal[static_cast<std::size_t>(p[k])];
      if (ne.norm() > 0.0)
        ne.normalize();
      for (int k = 0; k < m; ++k) {
        const auto i = static_cast<std::size_t>(p[k]);
        const Matrix3d R = rotation(ne, particle_normal[i]);
        virial[i] += R * w * R.transpose() / m;
      }
    });
  }
  // A fibre particle's share goes to its binding triangle's vertices (barycentric weights).
  for (const auto& b : topo.bindings) {
    const auto f = static_cast<std::size_t>(b.particle);
    const auto& t = topo.triangles[static_cast<std::size_t>(b.triangle)];
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(t[static_cast<std::size_t>(k)]);
      const Matrix3d R = rotation(particle_normal[f], particle_normal[i]);
      virial[i] += b.bary[k] * R * virial[f] * R.transpose();
    }
    virial[f].setZero();
  }
  const bool tube = topo.groups.count("z_min") && topo.groups.count("z_max");
  if (tube) {
    s.stress_hoop.resize(static_cast<Eigen::Index>(nt));
    s.stress_axial.resize(static_cast<Eigen::Index>(nt));
  }
  const bool have_h = scene.triangle_thickness.size() == static_cast<Eigen::Index>(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& v = topo.triangles[t];
    const auto ti = static_cast<Eigen::Index>(t);
    const Vector3d p0 = x.col(v[0]), p1 = x.col(v[1]), p2 = x.col(v[2]);
    const Vector3d P0 = X0.col(v[0]), P1 = X0.col(v[1]), P2 = X0.col(v[2]);
    // Reference edges in an orthonormal frame of the reference triangle.
    const Vector3d E1 = P1 - P0, E2 = P2 - P0;
    const Vector3d r1 = E1.normalized(), r2 = (E2 - E2.dot(r1) * r1).normalized();
    Eigen::Matrix2d D;
    D << E1.dot(r1), E2.dot(r1), E1.dot(r2), E2.dot(r2);
    Eigen::Matrix<double, 3, 2> d;
    d.col(0) = p1 - p0;
    d.col(1) = p2 - p0;
    const Eigen::Matrix<double, 3, 2> F = d * D.inverse();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> cg(F.transpose() * F);
    s.stretch_1[ti] = std::sqrt(std::max(cg.eigenvalues()[1], 0.0));
    s.stretch_2[ti] = std::sqrt(std::max(cg.eigenvalues()[0], 0.0));
    s.direction_1[t] = (F * cg.eigenvectors().col(1)).normalized();
    const double a0 = 0.5 * E1.cross(E2).norm();
    s.area_stretch[ti] = area[t] / a0;
    s.thickness[ti] = have_h ? scene.triangle_thickness[ti]
                             : scene.mesh.triangle_h0[ti] * a0 / area[t];
    Matrix3d N = Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(v[static_cast<std::size_t>(k)]);
      const Matrix3d R = rotation(particle_normal[i], normal[t]);
      N -= R * virial[i] * R.transpose() / (3.0 * vertex_area[i]);
    }
    N = 0.5 * (N + N.transpose()).eval();
    s.tension[t] = N;
    s.stress[t] = N / s.thickness[ti];
    // Principal stresses in the current triangle's plane.
    const Vector3d t1 = (p1 - p0).normalized();
    const Vector3d t2 = normal[t].cross(t1);
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = t2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> se(T.transpose() * s.stress[t] * T);
    s.stress_1[ti] = se.eigenvalues()[1];
    s.stress_2[ti] = se.eigenvalues()[0];
    if (tube) {
      const Vector3d c = (p0 + p1 + p2) / 3.0;
      const Vector3d eth = Vector3d(-c.y(), c.x(), 0.0).normalized(), ez(0.0, 0.0, 1.0);
      s.stress_hoop[ti] = eth.dot(s.stress[t] * eth);
      s.stress_axial[ti] = ez.dot(s.stress[t] * ez);
    }
  }
  return s;
}

void write_surface_vtp(const std::string& path, const Scene& scene, int layer) {
  const Positions& x = scene.particles.x;
  const Topology& topo = scene.mesh.topology;
  const SurfaceFields f = surface_fields(scene);
  std::vector<std::size_t> cells;
  for (std::size_t t = 0; t < topo.triangles.size(); ++t)
    if (layer < 0 || scene.particles.layer[static_cast<std::size_t>(topo.triangles[t][0])] == layer)
      cells.push_back(t);
  const std::size_t n = static_cast<std::size_t>(x.cols()), m = cells.size();
  auto out = open(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\""
      << " NumberOfStrips=\"0\" NumberOfPolys=\"" << m << "\">\n";
  points(out, x);
  out << "      <PointData Vectors=\"displacement\">\n";
  data_array(out, "Float64", "displacement", 3, n, [&](std::size_t i, int c) {
    const auto k = static_cast<Eigen::Index>(i);
    return k < scene.mesh.X0.cols() ? x(c, k) - scene.mesh.X0(c, k) : 0.0;
  });
  out << "      </PointData>\n      <Polys>\n";
  data_array(out, "Int64", "connectivity", 1, 3 * m, [&](std::size_t k, int) {
    return double(topo.triangles[cells[k / 3]][k % 3]);
  });
  data_array(out, "Int64", "offsets", 1, m, [](std::size_t l, int) { return double(3 * (l + 1)); });
  out << "      </Polys>\n      <CellData Scalars=\"stress_1\" Tensors=\"stress\">\n";
  auto scalar = [&](const char* name, const Eigen::VectorXd& v) {
    data_array(out, "Float64", name, 1, m,
               [&](std::size_t l, int) { return v[static_cast<Eigen::Index>(cells[l])]; });
  };
  scalar("area_stretch", f.area_stretch);
  scalar("thickness", f.thickness);
  scalar("stretch_1", f.stretch_1);
  scalar("stretch_2", f.stretch_2);
  data_array(out, "Float64", "stretch_direction_1", 3, m,
             [&](std::size_t l, int c) { return f.direction_1[cells[l]][c]; });
  data_array(out, "Float64", "tension", 9, m,
             [&](std::size_t l, int c) { return f.tension[cells[l]](c / 3, c % 3); });
  data_array(out, "Float64", "stress", 9, m,
             [&](std::size_t l, int c) { return f.stress[cells[l]](c / 3, c % 3); });
  scalar("stress_1", f.stress_1);
  scalar("stress_2", f.stress_2);
  if (f.stress_hoop.size() > 0) {
    scalar("stress_hoop", f.stress_hoop);
    scalar("stress_axial", f.stress_axial);
  }
  data_array(out, "UInt8", "layer", 1, m, [&](std::size_t l, int) {
    return double(scene.particles.layer[static_cast<std::size_t>(topo.triangles[cells[l]][0])]);
  });
  out << "      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  finish(out, path);
}

void write_multiblock_vtm(const std::string& path, const std::vector<std::string>& files,
                          const std::vector<std::string>& names) {
  auto out = open(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
         "  <vtkMultiBlockDataSet>\n";
  for (std::size_t k = 0; k < files.size(); ++k)
    out << "    <DataSet index=\"" << k << "\" name=\"" << names[k] << "\" file=\"" << files[k]
        << "\"/>\n";
  out << "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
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
      bonds_(directory_ + "/bonds.pvd"), surface_(directory_ + "/surface.pvd") {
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
  const int n_layers =
      scene.particles.layer.empty()
          ? 1
          : 1 + *std::max_element(scene.particles.layer.begin(), scene.particles.layer.end());
  if (n_layers == 1) {
    std::snprintf(name, sizeof name, "surface_%04d.vtp", count_);
    write_surface_vtp(directory_ + "/" + name, scene);
  } else { // one block per layer
    std::vector<std::string> files, names;
    for (int l = 0; l < n_layers; ++l) {
      std::snprintf(name, sizeof name, "surface_%04d_layer%d.vtp", count_, l);
      write_surface_vtp(directory_ + "/" + name, scene, l);
      files.push_back(name);
      names.push_back("layer " + std::to_string(l));
    }
    std::snprintf(name, sizeof name, "surface_%04d.vtm", count_);
    write_multiblock_vtm(directory_ + "/" + name, files, names);
  }
  surface_.add(time, name);
  particles_.write();
  bonds_.write();
  surface_.write();
  ++count_;
}

} // namespace mesowall::dpd
