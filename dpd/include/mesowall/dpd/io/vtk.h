#pragma once
/// @file vtk.h
/// @brief ParaView output: particles as VTU (ASCII XML UnstructuredGrid of vertices), bonds as VTP
/// (ASCII XML PolyData lines), and .pvd collections over load steps.

#include <mesowall/dpd/scene.h>

#include <string>
#include <vector>

namespace mesowall::dpd {

/// Particles of a scene: points x, point data "thickness" (mm), "kind" (0 matrix, 1 fibre),
/// "layer", "force" (mN, vector of Particles::f).
void write_particles_vtu(const std::string& path, const Scene& scene);

/// Bonds of a scene as lines: matrix edges (kind 0) and fibre bonds (kind 1 + family), cell data
/// "kind", "stretch" (l / reference l) and "force" (mN, the tension dU/dl of the bond: fibre bonds
/// from FibreSprings::tension, matrix edges from the neo-Hookean spring k_e l or the WLC-POW spring
/// law; NaN where the scene has no such term).
void write_bonds_vtp(const std::string& path, const Scene& scene);

/// A .pvd collection: (time, file) entries written as a ParaView "Collection".
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  /// Adds a dataset (file path relative to the .pvd) at a time value.
  void add(double time, const std::string& file) { entries_.push_back({time, file}); }
  /// Writes (rewrites) the .pvd file.
  void write() const;

 private:
  struct Entry {
    double time;
    std::string file;
  };
  std::string path_;
  std::vector<Entry> entries_;
};

/// Writes particles_NNNN.vtu and bonds_NNNN.vtp per call into a directory (created if missing)
/// and keeps particles.pvd and bonds.pvd up to date (the "time" of a step is the load value).
class VtkSeriesWriter {
 public:
  explicit VtkSeriesWriter(std::string directory);
  /// Writes step number `count()` at load value `time`.
  void write(const Scene& scene, double time);
  int count() const { return count_; }
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  PvdSeries particles_, bonds_;
  int count_ = 0;
};

} // namespace mesowall::dpd
