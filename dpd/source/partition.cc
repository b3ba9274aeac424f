#include <mesowall/dpd/partition.h>

#include <algorithm>

namespace mesowall::dpd {

BlockPartition partition_particles(const WallMesh& mesh, int block_size) {
  BlockPartition p;
  const std::size_t n = static_cast<std::size_t>(mesh.X0.cols());
  const int bs = block_size > 0 ? block_size : default_block_size;
  std::size_t n_matrix = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (i >= mesh.kind.size() || mesh.kind[i] == ParticleKind::matrix)
      ++n_matrix;
  p.n_blocks = std::max(1, static_cast<int>(n_matrix / static_cast<std::size_t>(bs)));
  if (block_size <= 0 && n_matrix < static_cast<std::size_t>(min_partitioned_matrix_particles))
    p.n_blocks = 1;
  p.block.assign(n, 0);
  if (p.n_blocks == 1)
    return p;
  // n_blocks blocks of at least bs matrix particles: the last one takes the remainder
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    p.block[i] = std::min(p.n_blocks - 1, static_cast<int>(i / static_cast<std::size_t>(bs)));
  for (std::size_t i = 0; i < n; ++i)
    if (i < mesh.kind.size() && mesh.kind[i] == ParticleKind::matrix)
      p.block[i] = std::min(p.n_blocks - 1, static_cast<int>(k++ / static_cast<std::size_t>(bs)));
  const auto& tris = mesh.topology.triangles;
  for (const auto& b : mesh.topology.bindings)
    if (b.particle >= 0 && static_cast<std::size_t>(b.particle) < n && b.triangle >= 0 &&
        static_cast<std::size_t>(b.triangle) < tris.size())
      p.block[static_cast<std::size_t>(b.particle)] =
          p.block[static_cast<std::size_t>(tris[static_cast<std::size_t>(b.triangle)][0])];
  return p;
}

} // namespace mesowall::dpd
