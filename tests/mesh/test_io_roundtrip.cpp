// save → load round trips: bit-exact for the text formats (shortest round-trip decimals), exactly the
// float32 rounding of every coordinate for PLY and STL.
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

namespace umbi {
namespace {

// A closed, outward torus whose coordinates use all 53 mantissa bits.
Mesh jittered_torus() {
  Mesh m = test::torus_grid(24, 12);
  Rng rng(mix_seed(42, hash_string("io-roundtrip")));
  for (auto& v : m.V)
    for (int k = 0; k < 3; ++k) v[k] += 1e-3 * rng.uniform(-1.0, 1.0);
  return m;
}

bool bit_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(MeshRoundTrip, OffAndObjAreBitExact) {
  test::TempDir dir;
  Mesh m = jittered_torus();
  // Unreferenced extremes stress the number formatting: signed zero, subnormal, huge, many digits.
  m.V.emplace_back(-0.0, std::numeric_limits<double>::denorm_min(), 1e300);
  m.V.emplace_back(std::numeric_limits<double>::max(), -std::numeric_limits<double>::min(), 0.1 + 0.2);
  LoadOptions keep;
  keep.drop_unreferenced = false;
  for (const char* ext : {".off", ".obj", ".OBJ"}) {
    SCOPED_TRACE(ext);
    const std::string path = dir.path(std::string("torus") + ext);
    save_mesh(path, m);
    const auto lm = load_mesh(path, keep);
    ASSERT_EQ(lm.mesh.nv(), m.nv());
    ASSERT_EQ(lm.mesh.nf(), m.nf());
    EXPECT_FALSE(lm.report.flipped);
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < m.nv(); ++i)
      for (int k = 0; k < 3; ++k) mismatches += !bit_equal(lm.mesh.V[i][k], m.V[i][k]);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(lm.mesh.F, m.F);
    EXPECT_EQ(fingerprint(lm.mesh), fingerprint(m));
    EXPECT_EQ(lm.report.genus, 1);
  }
}

TEST(MeshRoundTrip, PlyAndStlKeepExactlyTheFloat32Rounding) {
  test::TempDir dir;
  const Mesh m = jittered_torus();
  auto f32 = [](double x) { return static_cast<double>(static_cast<float>(x)); };
  {
    const std::string path = dir.path("torus.ply");
    save_mesh(path, m);
    const auto lm = load_mesh(path);
    ASSERT_EQ(lm.mesh.nv(), m.nv());
    EXPECT_EQ(lm.mesh.F, m.F);
    double worst = 0;
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < m.nv(); ++i)
      for (int k = 0; k < 3; ++k) {
        mismatches += lm.mesh.V[i][k] != f32(m.V[i][k]);
        worst = std::max(worst, std::abs(lm.mesh.V[i][k] - m.V[i][k]) / std::abs(m.V[i][k]));
      }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_LE(worst, 0x1.0p-24);  // float32 rounding: half an ulp
  }
  {
    // STL has no shared vertices: compare corner positions face by face (OpenMesh welds equal corners).
    const std::string path = dir.path("torus.stl");
    save_mesh(path, m);
    const auto lm = load_mesh(path);
    ASSERT_EQ(lm.mesh.nf(), m.nf());
    EXPECT_EQ(lm.mesh.nv(), m.nv());
    EXPECT_EQ(lm.report.genus, 1);
    std::size_t mismatches = 0;
    for (std::size_t f = 0; f < m.nf(); ++f)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) mismatches += lm.mesh.V[lm.mesh.F[f][c]][k] != f32(m.V[m.F[f][c]][k]);
    EXPECT_EQ(mismatches, 0u);
  }
}

TEST(MeshRoundTrip, SaveRefusesInvalidMeshesAndExtensions) {
  test::TempDir dir;
  Mesh m = test::torus_grid(6, 4);
  EXPECT_THROW(save_mesh(dir.path("x.xyz"), m), std::invalid_argument);
  Mesh bad_index = m;
  bad_index.F[3][1] = static_cast<int>(m.nv());
  EXPECT_THROW(save_mesh(dir.path("x.off"), bad_index), std::invalid_argument);
  Mesh bad_point = m;
  bad_point.V[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(save_mesh(dir.path("x.obj"), bad_point), std::invalid_argument);
  EXPECT_THROW(save_mesh(dir.path("no-such-folder/x.off"), m), std::runtime_error);
}

}  // namespace
}  // namespace umbi
