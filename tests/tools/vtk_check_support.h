#pragma once
/// @file vtk_check_support.h
/// @brief Runs tests/tools/check_vtk.py (VTK's own XML readers, python3-vtk9) on files a test
/// wrote: the outputs are judged by the library ParaView reads them with, not by our own parser.

#include <array>
#include <cstdio>
#include <string>

#ifndef MESOWALL_SOURCE_DIR
#error "MESOWALL_SOURCE_DIR must name the source root (tests/*/CMakeLists.txt defines it)"
#endif

namespace mesowall::test {

/// Result of a command: exit status and everything it printed (stdout and stderr).
struct CommandOutput {
  int status = -1;
  std::string output;
};

/// Runs a shell command line (shell-quoted by the caller), stderr into the output.
inline CommandOutput run_shell(const std::string& line) {
  CommandOutput r;
  FILE* p = popen((line + " 2>&1").c_str(), "r");
  if (!p)
    return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p))
    r.output += buf.data();
  const int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

/// Runs the checker on `args` (paths and --require KIND options, shell-quoted by the caller);
/// status 0: every file loaded and carries its arrays.
inline CommandOutput check_vtk(const std::string& args) {
  return run_shell(std::string("/usr/bin/python3 '") + MESOWALL_SOURCE_DIR +
                   "/tests/tools/check_vtk.py' " + args);
}

} // namespace mesowall::test
