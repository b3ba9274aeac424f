/// `mesowall run CASE --model fe` (the program, as a process: the FE needs MPI) writes the FE's
/// VTU series into the case folder, `fe/fe.pvd` over one `fe_NNNN.pvtu` per load step, every
/// file loaded by VTK's own readers (tests/tools/check_vtk.py) with the displacement, Cauchy
/// stress, J, fibre stretches and material id; under `mpirun -np 2` each record has one piece per
/// rank. The run also leaves walls.png and figure.png, and no staging folder; without VTK for
/// Python it still succeeds, with a note instead of walls.png.

#include <gtest/gtest.h>

#include "../tools/vtk_check_support.h"
#include "case_text_support.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef MESOWALL_EXE
#error "MESOWALL_EXE must name the mesowall program (tests/compare/CMakeLists.txt defines it)"
#endif

namespace fs = std::filesystem;

namespace {

constexpr int kSteps = 2; // loads 0, 5, 10 kPa: three records

using mesowall::test::run_shell;

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto k = text.find(what); k != std::string::npos; k = text.find(what, k + 1))
    ++n;
  return n;
}

bool is_png(const fs::path& p) {
  return read_all(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

/// A case file of the cheap tube in a fresh folder, and the output folder beside it.
struct Folder {
  fs::path root, prm, out;
  explicit Folder(const std::string& tag)
      : root(mesowall::compare::test::fresh_temp_dir("mesowall_test_run_fe_vtk", tag))
      , prm(root / "tube.prm")
      , out(root / "out") {
    std::ofstream(prm) << mesowall::compare::test::cheap_tube_case("fe_vtk_tube", 10, kSteps);
  }
  ~Folder() { fs::remove_all(root); }
  fs::path case_dir() const { return out / "fe_vtk_tube"; }
};

/// The FE series of a case folder: every record listed in fe.pvd, n_pieces pieces per record,
/// every file loaded by VTK with the FE's arrays.
void expect_fe_series(const fs::path& dir, int n_pieces) {
  const fs::path fe = dir / "fe";
  ASSERT_TRUE(fs::is_regular_file(fe / "fe.pvd")) << fe;
  const std::string pvd = read_all(fe / "fe.pvd");
  for (int k = 0; k <= kSteps; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "fe_%04d", k);
    const fs::path pvtu = fe / (std::string(name) + ".pvtu");
    EXPECT_NE(pvd.find(pvtu.filename().string()), std::string::npos) << pvtu;
    const std::string record = read_all(pvtu);
    EXPECT_EQ(count(record, "<Piece "), n_pieces) << pvtu;
    for (const char* array : {"displacement", "sigma_xx", "sigma_xy", "\"J\"", "fibre_stretch_0",
                              "fibre_stretch_1", "material_id", "rank"})
      EXPECT_NE(record.find(array), std::string::npos) << array << " missing in " << pvtu;
    for (int r = 0; r < n_pieces; ++r)
      EXPECT_TRUE(fs::is_regular_file(fe / (std::string(name) + "." + std::to_string(r) + ".vtu")))
          << name << " piece " << r;
  }
  const auto check =
      mesowall::test::check_vtk("--require fe --require pvtu --require pvd '" + fe.string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
}

/// Nothing but the case folder in the output folder (no staging folder left behind).
void expect_only_the_case_folder(const Folder& f) {
  for (const auto& e : fs::directory_iterator(f.out))
    EXPECT_EQ(e.path(), f.case_dir()) << "left behind: " << e.path();
}

} // namespace

TEST(RunFeVtk, SerialRunWritesTheFeSeriesAndTheWallPicturesIntoTheCaseFolder) {
  const Folder f("serial");
  const auto c = run_shell(std::string("'") + MESOWALL_EXE + "' run '" + f.prm.string() +
                           "' --model dpd,fe --out '" + f.out.string() + "'");
  ASSERT_EQ(c.status, 0) << c.output;
  expect_fe_series(f.case_dir(), 1);
  EXPECT_TRUE(fs::is_regular_file(f.case_dir() / "vtk" / "surface.pvd"));
  for (const char* png : {"walls.png", "figure.png"})
    EXPECT_TRUE(is_png(f.case_dir() / png)) << png << "\n" << c.output;
  expect_only_the_case_folder(f);
}

TEST(RunFeVtk, TwoMpiRanksWriteOnePiecePerRankIntoOneSeries) {
#ifndef MESOWALL_MPIRUN
  GTEST_SKIP() << "no mpirun";
#else
  const Folder f("mpi");
  const auto c = run_shell(
      std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 '") +
      MESOWALL_MPIRUN + "' --allow-run-as-root --oversubscribe -np 2 '" + MESOWALL_EXE + "' run '" +
      f.prm.string() + "' --model fe --out '" + f.out.string() + "'");
  ASSERT_EQ(c.status, 0) << c.output;
  expect_fe_series(f.case_dir(), 2);
  EXPECT_TRUE(is_png(f.case_dir() / "walls.png")) << c.output;
  expect_only_the_case_folder(f);
#endif
}

TEST(RunPictures, WithoutVtkForPythonTheRunSucceedsWithANoteAndWithoutTheWallsPicture) {
  const Folder f("no_vtk");
  const fs::path fake = f.root / "python" / "vtkmodules"; // an installation that cannot import
  fs::create_directories(fake);
  std::ofstream(fake / "__init__.py") << "raise ImportError('not installed')\n";
  const auto c =
      run_shell("PYTHONPATH='" + (f.root / "python").string() + "' '" + MESOWALL_EXE + "' run '" +
                f.prm.string() + "' --model dpd --out '" + f.out.string() + "'");
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("note: the walls were not rendered"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("apt-get install python3-vtk9"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(f.case_dir() / "walls.png"));
  EXPECT_TRUE(is_png(f.case_dir() / "figure.png")) << c.output;
  EXPECT_TRUE(fs::is_regular_file(f.case_dir() / "vtk" / "surface.pvd"));
}
