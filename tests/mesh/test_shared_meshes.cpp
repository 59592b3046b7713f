// Every real mesh of the shared data folder loads, and its report matches the facts in SOURCES.md
// (computed there by an independent Python checker).
#include "mesh/io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace umbi {
namespace {

struct Facts {
  const char* file;
  std::size_t V, F, file_V, unreferenced;
  int boundary_loops;
  long euler;
  int genus;
  double diag, volume, mean_edge;  // SOURCES.md values, 6 (diag) and 3 (volume, edge) significant digits
};

// clang-format off
const Facts kFacts[] = {
    {"stanford-bunny.obj",       34834,  69451, 35947, 1113, 5, -3, 0, 0.250247, 7.70e-4, 1.47e-3},
    {"bunny-libigl.off",          3485,   6966,  3485,    0, 0,  2, 0, 0.250389, 7.54e-4, 4.66e-3},
    {"horse.off",                48485,  96966, 48485,    0, 0,  2, 0, 0.253041, -2.63e-4, 9.77e-4},
    {"max-planck-decimated.obj",  5272,  10540,  5272,    0, 0,  2, 0, 460.951, 5.72e6, 6.99},
    {"max-planck-remesh10k.obj", 10000,  19996, 10000,    0, 0,  2, 0, 1.376741, 0.166, 1.42e-2},
    {"igea.off",                134345, 268686, 134345,   0, 0,  2, 0, 0.156399, 2.79e-4, 4.80e-4},
    {"hand.off",                  6338,  12672,  6338,    0, 0,  2, 0, 2.388314, 0.681, 3.39e-2},
    {"hand-small.off",            1502,   3000,  1502,    0, 0,  2, 0, 1.09538, 0.0195, 2.74e-2},
    {"armadillo.obj",            43243,  86482, 43243,    0, 0,  2, 0, 1.511642, 0.0686, 6.75e-3},
    {"spot.obj",                  2930,   5856,  2930,    0, 0,  2, 0, 2.58809, 0.718, 4.77e-2},
    {"fandisk.obj",               6475,  12946,  6475,    0, 0,  2, 0, 7.615589, 20.24, 0.108},
    {"fertility.off",             4494,   9000,  4494,    0, 0, -6, 4, 256.6534, 4.32e5, 4.17},
    {"rocker-arm.obj",           10044,  20088, 10044,    0, 0,  0, 1, 1.165, 0.0425, 1.20e-2},
};
// clang-format on

TEST(SharedMeshes, ReportsMatchSources) {
  const std::filesystem::path root = UMBI_TEST_SHARED_DATA;
  if (!std::filesystem::is_directory(root)) GTEST_SKIP() << "no shared data at " << root;
  for (const auto& x : kFacts) {
    SCOPED_TRACE(x.file);
    const auto path = root / x.file;
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << "missing " << path;
      continue;
    }
    LoadedMesh lm;
    ASSERT_NO_THROW(lm = load_mesh(path.string()));
    const auto& r = lm.report;
    EXPECT_EQ(r.vertices, x.V);
    EXPECT_EQ(r.faces, x.F);
    EXPECT_EQ(r.file_vertices, x.file_V);
    EXPECT_EQ(r.file_faces, x.F);
    EXPECT_EQ(r.unreferenced_removed, x.unreferenced);
    EXPECT_EQ(r.boundary_loops, x.boundary_loops);
    EXPECT_EQ(r.closed, x.boundary_loops == 0);
    EXPECT_EQ(r.euler, x.euler);
    EXPECT_EQ(r.genus, x.genus);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.duplicate_vertices, 0u);
    EXPECT_EQ(r.degenerate_faces, 0u);
    EXPECT_EQ(r.duplicate_faces, 0u);
    EXPECT_EQ(r.nonmanifold_edges, 0u);
    EXPECT_EQ(r.nonmanifold_vertices, 0u);
    EXPECT_EQ(r.misoriented_edges, 0u);
    EXPECT_EQ(r.polygons_triangulated, 0u);
    EXPECT_NEAR(r.bbox_diagonal, x.diag, 1e-5 * x.diag);
    EXPECT_NEAR(r.signed_volume, x.volume, 0.01 * std::abs(x.volume));
    EXPECT_NEAR(r.mean_edge, x.mean_edge, 0.01 * x.mean_edge);
    // Only the horse is stored inside-out; it comes back outward.
    const bool horse = std::string(x.file) == "horse.off";
    EXPECT_EQ(r.inward, horse);
    EXPECT_EQ(r.flipped, horse);
    EXPECT_GT(signed_volume(lm.mesh), 0.0);
  }
}

TEST(SharedMeshes, BunnyDetails) {
  const std::filesystem::path path = std::filesystem::path(UMBI_TEST_SHARED_DATA) / "stanford-bunny.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const auto r = load_mesh(path.string()).report;
  EXPECT_EQ(r.boundary_edges, 223u);  // SOURCES.md: 223 boundary edges in 5 loops
  EXPECT_FALSE(r.inward);             // open: never flipped
  LoadOptions keep;
  keep.drop_unreferenced = false;
  const auto k = load_mesh(path.string(), keep).report;
  EXPECT_EQ(k.vertices, 35947u);
  EXPECT_EQ(k.euler, -3);  // χ counts referenced vertices only
}

}  // namespace
}  // namespace umbi
