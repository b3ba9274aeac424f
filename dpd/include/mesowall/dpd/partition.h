#pragma once
/// @file partition.h
/// @brief The fixed particle partition of the parallel passes (scene.h "Threads"): particles in
/// blocks, a term's elements in groups by the blocks they touch.

#include <mesowall/dpd/wall_mesh.h>

#include <array>
#include <cstddef>
#include <vector>

namespace mesowall::dpd {

/// Every particle in one of n_blocks blocks. Matrix particles go by index in contiguous blocks
/// (the mesh generators number them in lattice order, so a block is a band of rows); a fibre
/// particle goes with the first vertex of the triangle it is bound to; any other particle by its
/// index. Built from the mesh and a block size only, never from the thread count.
struct BlockPartition {
  int n_blocks = 1;
  std::vector<int> block; ///< block of each particle

  /// Element groups: 0 .. n_blocks-1 the interior of one block, n_blocks .. 2 n_blocks - 2 the
  /// seam between blocks s and s+1 (group n_blocks + s), 2 n_blocks - 1 the rest.
  std::size_t n_groups() const { return 2 * static_cast<std::size_t>(n_blocks); }
  std::size_t rest_group() const { return n_groups() - 1; }
  std::size_t seam_group(int s) const { return static_cast<std::size_t>(n_blocks + s); }
};

/// Default matrix particles per block (~2-3 lattice rows of a 10^4-particle sheet or tube: about
/// 20 blocks, so that two threads share the passes evenly; elements still span two neighbouring
/// blocks at most).
constexpr int default_block_size = 256;
/// With the default block size, a mesh of fewer matrix particles is one block (the serial path:
/// small scenes are not slowed by the passes' barriers and keep their serial sums to the bit).
constexpr int min_partitioned_matrix_particles = 4096;

/// The partition of mesh with block_size matrix particles per block (<= 0: default_block_size,
/// and one block below min_partitioned_matrix_particles).
BlockPartition partition_particles(const WallMesh& mesh, int block_size = 0);

/// A term's elements (bonds, triangles, bindings) in the groups of a BlockPartition: an element
/// whose particles are all in block b is in interior group b, one whose blocks are b and b+1 in
/// seam group b, any other in the rest group. Each group is a list of runs [begin, end) of
/// element indices in increasing order, so a group keeps the elements' order and a term runs its
/// loops on contiguous ranges. Between an element of seam s and the next one, interior elements
/// of block s join seam s (fewer, longer runs; still only blocks s, s+1 written).
class ElementGroups {
 public:
  using Run = std::array<std::size_t, 2>;

  /// Groups n elements; blocks_of(e, lo, hi) gives the smallest and largest block of element e.
  template <class BlocksOf>
  void build(const BlockPartition& p, std::size_t n, BlocksOf blocks_of) {
    runs_.assign(p.n_groups(), {});
    std::size_t last_group = p.n_groups();
    for (std::size_t e = 0; e < n; ++e) {
      int lo = 0, hi = 0;
      blocks_of(e, lo, hi);
      std::size_t g = p.rest_group();
      if (lo == hi)
        g = static_cast<std::size_t>(lo);
      else if (hi == lo + 1)
        g = p.seam_group(lo);
      if (lo == hi && last_group == p.seam_group(lo) && last_group != p.rest_group())
        g = last_group;
      add(g, e);
      last_group = g;
    }
  }

  /// Groups from a partition and the particle lists of the elements (K particles each).
  template <std::size_t K, class Index>
  void build(const BlockPartition& p, const std::vector<std::array<Index, K>>& elements) {
    build(p, elements.size(), [&](std::size_t e, int& lo, int& hi) {
      lo = hi = p.block[static_cast<std::size_t>(elements[e][0])];
      for (std::size_t k = 1; k < K; ++k) {
        const int b = p.block[static_cast<std::size_t>(elements[e][k])];
        lo = b < lo ? b : lo;
        hi = b > hi ? b : hi;
      }
    });
  }

  /// True once build() ran.
  bool built() const { return !runs_.empty(); }
  /// The runs of group g.
  const std::vector<Run>& runs(std::size_t g) const { return runs_[g]; }
  /// Number of elements in group g.
  std::size_t size(std::size_t g) const {
    std::size_t n = 0;
    for (const Run& r : runs_[g])
      n += r[1] - r[0];
    return n;
  }

 private:
  void add(std::size_t g, std::size_t e) {
    auto& rg = runs_[g];
    if (!rg.empty() && rg.back()[1] == e)
      ++rg.back()[1];
    else
      rg.push_back({e, e + 1});
  }
  std::vector<std::vector<Run>> runs_;
};

} // namespace mesowall::dpd
