// canonical_order: the same geometry in any vertex/face order gives bit-identical canonical meshes.
#include "mesh/mesh.hpp"
#include "mesh/random.hpp"

#include <gtest/gtest.h>

#include <numeric>

using namespace umbi;

namespace {
Mesh lumpy_octahedron() {
  Mesh m;
  m.V = {{1.1, 0, 0}, {-1, 0.05, 0}, {0, 1.2, 0}, {0, -0.9, 0.02}, {0, 0, 1.3}, {0.03, 0, -1}};
  m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}
}  // namespace

TEST(Canonical, PermutedAndRotatedInputGivesTheSameMesh) {
  const Mesh m = lumpy_octahedron();
  Rng rng(42);
  std::vector<int> perm(m.nv());
  std::iota(perm.begin(), perm.end(), 0);
  for (std::size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[rng.below(i)]);
  Mesh r;
  r.V.resize(m.nv());
  for (std::size_t i = 0; i < m.nv(); ++i) r.V[perm[i]] = m.V[i];
  for (std::size_t f = m.nf(); f-- > 0;) {
    const int k = static_cast<int>(rng.below(3));
    const Face t = m.F[f];
    r.F.push_back({perm[t[k]], perm[t[(k + 1) % 3]], perm[t[(k + 2) % 3]]});
  }
  const auto a = canonical_order(m), b = canonical_order(r);
  ASSERT_EQ(a.mesh.nv(), b.mesh.nv());
  for (std::size_t i = 0; i < a.mesh.nv(); ++i) EXPECT_EQ(a.mesh.V[i], b.mesh.V[i]);
  EXPECT_EQ(a.mesh.F, b.mesh.F);
  // The maps lead back to the input: positions and oriented corners.
  for (std::size_t f = 0; f < b.mesh.nf(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(b.mesh.V[b.mesh.F[f][k]], r.V[r.F[b.face_original[f]][(k + b.face_shift[f]) % 3]]);
  EXPECT_DOUBLE_EQ(signed_volume(a.mesh), signed_volume(m));
}
