/// What a user opens after `mesowall run`: the DPD series (particles, bonds, surface) and the FE
/// series (`--model fe`: .pvtu + .pvd, one piece per MPI rank in a parallel run) load in VTK's own
/// XML readers (tests/tools/check_vtk.py); compare/plots/render_walls.py renders the two walls
/// side by side into walls.png. Runs the program (MPI is initialised there), so it is slower than
/// the in-process tests: one cheap tube, a coarse FE.

#include <gtest/gtest.h>

#include "../tools/vtk_check_support.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// The table-1 open tube (alpha = 30 deg, 520 particles, 2 steps to 8 kPa), DPD and a coarse FE
/// (one radial, four circumferential quadratic cells of the quarter ring).
const std::string kTube = R"(set name = outputs_tube
set models = dpd, fe
subsection geometry
  set kind = tube
  set radius = 4.745 mm
  set length = 15.4917 mm
  set thickness = 0.43 mm
end
subsection material
  set alpha = 30 deg
end
subsection dpd
  set matrix model = neo_hookean
  set l0 = 1.485 mm
  set fibre l0 = 1.484 mm
end
subsection continuum
  set fe radial cells = 1
  set fe circumferential cells = 4
  set fe bulk ratio = 1000
end
subsection loading
  set max load = 8 kPa
  set steps = 2
end
)";

fs::path temp_dir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() /
                     ("mesowall_test_run_outputs_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// Runs a shell command; returns its exit status and appends what it printed to `log`.
int shell(const std::string& cmd, std::string& log) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p)
    return -1;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p))
    log += buf.data();
  const int rc = pclose(p);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Width and height of a PNG file from its IHDR chunk (0, 0 if it is not a PNG).
std::pair<unsigned, unsigned> png_size(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, h))
    return {0, 0};
  auto be = [&](int k) {
    return (unsigned(h[k]) << 24) | (unsigned(h[k + 1]) << 16) | (unsigned(h[k + 2]) << 8) |
           unsigned(h[k + 3]);
  };
  return {be(16), be(20)};
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto k = text.find(what); k != std::string::npos; k = text.find(what, k + 1))
    ++n;
  return n;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

TEST(RunOutputs, DpdAndFeSeriesLoadInVtkAndRenderSideBySide) {
  const fs::path dir = temp_dir("serial");
  std::ofstream(dir / "outputs_tube.prm") << kTube;
  std::string log;
  const int rc = shell(std::string("'") + MESOWALL_PROGRAM + "' run '" +
                           (dir / "outputs_tube.prm").string() + "' --out '" +
                           (dir / "out").string() + "'",
                       log);
  ASSERT_EQ(rc, 0) << log;
  const fs::path cd = dir / "out" / "outputs_tube";
  ASSERT_TRUE(fs::exists(cd / "fe" / "fe.pvd")) << log;
  ASSERT_TRUE(fs::exists(cd / "vtk" / "surface.pvd")) << log;
  EXPECT_EQ(count(read_all(cd / "fe" / "fe.pvd"), "<DataSet"), 3); // loads 0, 4, 8 kPa
  const auto check = mesowall::test::check_vtk(
      "--require particles --require bonds --require surface --require fe --require pvtu "
      "--require pvd '" +
      cd.string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  // Nothing staged is left beside the case folder.
  for (const auto& e : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().filename().string().rfind('.', 0), std::string::npos) << e.path();

  log.clear();
  const int rr = shell(std::string("/usr/bin/python3 '") + MESOWALL_SOURCE_DIR +
                           "/compare/plots/render_walls.py' '" + cd.string() + "'",
                       log);
  EXPECT_EQ(rr, 0) << log;
  std::cout << log;
  const auto [w, h] = png_size(cd / "walls.png");
  EXPECT_GE(w, 1000u) << log;
  EXPECT_GE(h, 400u) << log;
  fs::remove_all(dir);
}

TEST(RunOutputs, ParallelFeRunWritesPvtuWithOnePiecePerRank) {
  const fs::path dir = temp_dir("mpi");
  std::ofstream(dir / "outputs_tube.prm") << kTube;
  std::string log;
  const int rc = shell(
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 mpirun -np 2 "
      "--oversubscribe '" +
          std::string(MESOWALL_PROGRAM) + "' run '" + (dir / "outputs_tube.prm").string() +
          "' --model fe --out '" + (dir / "out").string() + "'",
      log);
  ASSERT_EQ(rc, 0) << log;
  const fs::path fe = dir / "out" / "outputs_tube" / "fe";
  ASSERT_TRUE(fs::exists(fe / "fe.pvd")) << log;
  const std::string pvtu = read_all(fe / "fe_0002.pvtu");
  EXPECT_EQ(count(pvtu, "<Piece"), 2) << pvtu;
  const auto check =
      mesowall::test::check_vtk("--require fe --require pvtu --require pvd '" + fe.string() + "'");
  EXPECT_EQ(check.status, 0) << check.output;
  fs::remove_all(dir);
}
