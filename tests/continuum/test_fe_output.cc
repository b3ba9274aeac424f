/// @file test_fe_output.cc
/// @brief FE outputs and inputs: VTU/PVTU/PVD files per load step naming the displacement,
/// Cauchy stress, J, fibre-stretch and material-id arrays, every one loaded by VTK's own XML
/// readers (tests/tools/check_vtk.py); a Gmsh .msh quarter ring (written with deal.II's
/// GridOut::write_msh) solved by solve_mesh equals the tube driver on the same mesh.

#include "mesowall/continuum/fe/fe_problem.h"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include "../tools/vtk_check_support.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace mesowall::continuum;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> files_with(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext)
      out.push_back(e.path());
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mesowall_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

} // namespace

TEST(FeOutput, TubeWritesVtuPerLoadStepWithDisplacementStressJAndFibreStretches) {
  const fs::path dir = fresh_dir("fe_vtu");
  fe::FeTubeProblem pb;
  pb.material = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 40.0 * M_PI / 180.0);
  pb.material.bulk_modulus = 1000 * pb.material.mu;
  pb.loads = {1.0, 2.0};
  pb.n_radial = 1;
  pb.n_circumferential = 4;
  pb.options.output_dir = dir.string();
  pb.options.output_name = "fe"; // the checker knows fe_* files by name
  const fe::FeRun run = fe::solve_tube(pb, MPI_COMM_WORLD);
  ASSERT_EQ(run.table.rows.size(), 2u);
  const auto pvtu = files_with(dir, ".pvtu");
  const auto vtu = files_with(dir, ".vtu");
  EXPECT_EQ(pvtu.size(), pb.loads.size()); // one record per load step
  EXPECT_GE(vtu.size(), pb.loads.size());
  ASSERT_TRUE(fs::exists(dir / "fe.pvd"));
  const std::string pvd = read_all(dir / "fe.pvd");
  for (const auto& p : pvtu) {
    EXPECT_NE(pvd.find(p.filename().string()), std::string::npos) << p;
    const std::string text = read_all(p);
    for (const char* name : {"displacement", "sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy",
                             "sigma_yz", "sigma_xz", "\"J\"", "fibre_stretch_0", "fibre_stretch_1"})
      EXPECT_NE(text.find(name), std::string::npos) << name << " missing in " << p;
  }
  for (const auto& v : vtu) {
    const std::string text = read_all(v);
    EXPECT_NE(text.find("UnstructuredGrid"), std::string::npos) << v;
    EXPECT_NE(text.find("fibre_stretch_1"), std::string::npos) << v;
    EXPECT_NE(text.find("material_id"), std::string::npos) << v;
  }
  const auto check = mesowall::test::check_vtk("--require fe --require pvtu --require pvd '" +
                                               (dir / "fe.pvd").string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  fs::remove_all(dir);
}

/// Quarter ring written as a Gmsh mesh: boundary ids 1 inner (pressure), 3 x = 0, 4 y = 0,
/// 5 both end planes (u_z = 0: λz = 1), outer surface id 6 (free). solve_mesh with the
/// cylindrical manifold must reproduce the tube driver at λz = 1 (stretch mode) on the same
/// cells.
TEST(FeMesh, GmshQuarterRingMatchesTubeDriver) {
  const fs::path dir = fresh_dir("fe_msh");
  const double R = 4.745, H = 0.43, L = H;
  const double R_in = R - H / 2, R_out = R + H / 2;
  const unsigned nr = 2, nc = 8;
  {
    dealii::Triangulation<3> tria;
    dealii::GridGenerator::subdivided_hyper_rectangle(tria, {nr, nc, 1u},
                                                      dealii::Point<3>(R_in, 0, 0),
                                                      dealii::Point<3>(R_out, M_PI / 2, L), true);
    dealii::GridTools::transform(
        [](const dealii::Point<3>& p) {
          return dealii::Point<3>(p[0] * std::cos(p[1]), p[0] * std::sin(p[1]), p[2]);
        },
        tria);
    // colorize ids of (r, θ, z): 0 r_in, 1 r_out, 2 θ = 0 (y = 0), 3 θ = π/2 (x = 0), 4, 5 z.
    const int new_id[6] = {1, 6, 4, 3, 5, 5};
    for (const auto& cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          cell->face(f)->set_boundary_id(
              dealii::types::boundary_id(new_id[cell->face(f)->boundary_id()]));
    dealii::GridOut out;
    dealii::GridOutFlags::Msh flags(true, true);
    out.set_flags(flags);
    std::ofstream file(dir / "ring.msh");
    out.write_msh(tria, file);
  }
  const GohParameters p = GohParameters::two_fibre_tube(7.64, 996.6, 524.6, 40.0 * M_PI / 180.0);

  fe::FeMeshProblem mp;
  mp.material = p;
  mp.material.bulk_modulus = 1000 * p.mu;
  mp.cylindrical_fibres = true;
  mp.cylindrical_manifold = true;
  mp.msh_file = (dir / "ring.msh").string();
  mp.pressures_kPa = {1.0, 2.0};
  const fe::FeRun mesh = fe::solve_mesh(mp, MPI_COMM_WORLD);

  fe::FeTubeProblem tp;
  tp.material = mp.material;
  tp.R = R;
  tp.H = H;
  tp.length = L;
  tp.axial_mode = fe::AxialMode::stretch;
  tp.lambda_z = 1.0;
  tp.loads = mp.pressures_kPa;
  tp.n_radial = int(nr);
  tp.n_circumferential = int(nc);
  const fe::FeRun tube = fe::solve_tube(tp, MPI_COMM_WORLD);
  EXPECT_EQ(mesh.n_dofs, tube.n_dofs);
  const auto umax = mesh.table.column("max_displacement_mm");
  const auto r_in = tube.table.column("r_in_mm");
  for (std::size_t k = 0; k < umax.size(); ++k) {
    // At λz = 1 the largest displacement is the radial one of the inner surface.
    const double u_tube = r_in[k] - R_in;
    std::printf("P = %.1f kPa: Gmsh max |u| = %.10f mm, tube driver r_in - R_in = %.10f mm\n",
                mp.pressures_kPa[k], umax[k], u_tube);
    EXPECT_GT(u_tube, 0.005 * R_in); // a real inflation (radial strain ≥ 0.5 %)
    // Same cells, same manifold: equal up to the spread of the inner-node radii (vertices and
    // edge midpoints are different orbits of the discrete rotational symmetry), which is of the
    // order of the discretization error; a faceted (manifold-free) ring differs by ~ 1e-2.
    EXPECT_NEAR(umax[k], u_tube, 1e-4 * u_tube);
  }
  fs::remove_all(dir);
}

int main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
