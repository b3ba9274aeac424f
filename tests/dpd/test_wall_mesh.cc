#include <mesowall/dpd/wall_mesh.h>

#include <gtest/gtest.h>

using namespace mesowall::dpd;

TEST(WallMesh, CountsParticlesByKind)
{
  WallMesh mesh;
  mesh.kind = {ParticleKind::matrix, ParticleKind::fibre, ParticleKind::matrix};
  EXPECT_EQ(mesh.n_matrix_particles(), 2);
  EXPECT_EQ(mesh.n_fibre_particles(), 1);
}
