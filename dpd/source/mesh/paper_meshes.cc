#include <mesowall/dpd/mesh/paper_meshes.h>
#include <mesowall/dpd/mesh/sheet.h>
#include <mesowall/dpd/mesh/tube.h>

#include <cstdio>
#include <sstream>

namespace mesowall::dpd::mesh {

std::vector<PaperMesh> paper_meshes() {
  std::vector<PaperMesh> out;
  {
    GeometryConfig g;
    g.kind = GeometryConfig::Kind::tube;
    g.radius = 4.745;
    g.thickness = 0.43;
    g.l0 = 1.485;
    g.length = 15.4917; // 12 ring spacings of the 20-particle ring
    struct Row {
      double alpha, l0;
      int n;
    };
    for (const Row r : {Row{50, 1.485, 221}, Row{40, 1.440, 240}, Row{30, 1.484, 260}}) {
      PaperMesh m;
      m.name = "table1_alpha" + std::to_string(static_cast<int>(r.alpha));
      m.geometry = g;
      m.fibres.layout = FibreConfig::Layout::two_fibre;
      m.fibres.alpha_deg = r.alpha;
      m.fibres.l0 = r.l0;
      m.paper_matrix = 260;
      m.paper_fibre = r.n;
      out.push_back(m);
    }
  }
  {
    GeometryConfig g;
    g.kind = GeometryConfig::Kind::sheet;
    g.width = 10.094;  // 49 x 0.206
    g.length = 9.9905; // 56 x 0.206 sqrt(3)/2
    g.thickness = 0.5;
    g.l0 = 0.206;
    struct Row {
      double alpha, l0;
      int n;
    };
    for (const Row r : {Row{30, 0.206, 2822}, Row{40, 0.204, 2503}}) {
      PaperMesh m;
      m.name = "table2_alpha" + std::to_string(static_cast<int>(r.alpha));
      m.geometry = g;
      m.fibres.layout = FibreConfig::Layout::two_fibre;
      m.fibres.alpha_deg = r.alpha;
      m.fibres.l0 = r.l0;
      m.paper_matrix = 2879;
      m.paper_fibre = r.n;
      out.push_back(m);
    }
  }
  {
    PaperMesh m;
    m.name = "table3_four_fibre";
    m.geometry.kind = GeometryConfig::Kind::tube;
    m.geometry.radius = 0.191; // (0.447 - 0.065) / 2
    m.geometry.thickness = 0.065;
    m.geometry.l0 = 0.04277;
    m.geometry.length = 1.1135; // 30 ring spacings of the 28-particle ring
    m.fibres.layout = FibreConfig::Layout::four_fibre;
    m.fibres.alpha_deg = 30;
    m.fibres.l0 = 0.04311;
    m.paper_matrix = 868;
    m.paper_fibre = 812;
    out.push_back(m);
  }
  return out;
}

std::string paper_mesh_report(int refinement) {
  std::ostringstream s;
  char line[512];
  for (PaperMesh m : paper_meshes()) {
    m.geometry.refinement = refinement;
    const bool tube = m.geometry.kind == GeometryConfig::Kind::tube;
    const WallMesh w = tube ? make_tube(m.geometry, m.fibres) : make_sheet(m.geometry, m.fibres);
    double side = 0, len = 0, wid = 0;
    if (tube) {
      side = tube_fibres(m.geometry, m.fibres).side;
      len = tube_lattice(m.geometry).length;
      wid = tube_lattice(m.geometry).circumference;
    } else {
      side = sheet_fibres(m.geometry, m.fibres).side;
      len = sheet_lattice(m.geometry).length;
      wid = sheet_lattice(m.geometry).width;
    }
    std::snprintf(line, sizeof line,
                  "%-18s matrix %6d (paper %4d)  fibre %6d (paper %4d)  diamond side %.5f "
                  "(requested %.5f)  %s %.5f x length %.5f | %s\n",
                  m.name.c_str(), w.n_matrix_particles(), m.paper_matrix, w.n_fibre_particles(),
                  m.paper_fibre, side, m.fibres.l0, tube ? "circumference" : "width", wid, len,
                  w.summary().c_str());
    s << line;
  }
  return s.str();
}

} // namespace mesowall::dpd::mesh
