#pragma once
// Test helper: a random relabelling of a mesh's vertices and faces, with a random corner rotation per face,
// and the maps needed to compare results before and after (the `reorder` attack, with its face maps).
#include "mesh/mesh.hpp"
#include "mesh/random.hpp"

#include <numeric>
#include <vector>

namespace umbi::testing {

struct Reordered {
  Mesh mesh;
  std::vector<int> vmap, fmap, rot;  // new index of old vertex/face; face f's vertex c is old vertex (c + rot) % 3
};

inline Reordered reorder(const Mesh& m, std::uint64_t seed) {
  Rng rng(seed);
  auto perm = [&](std::size_t n) {
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[rng.below(i)]);
    return p;
  };
  Reordered r;
  r.vmap = perm(m.nv());
  r.fmap = perm(m.nf());
  r.mesh.V.resize(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) r.mesh.V[r.vmap[v]] = m.V[v];
  r.mesh.F.resize(m.nf());
  r.rot.resize(m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const int k = static_cast<int>(rng.below(3));
    r.rot[f] = k;
    for (int c = 0; c < 3; ++c) r.mesh.F[r.fmap[f]][c] = r.vmap[m.F[f][(c + k) % 3]];
  }
  return r;
}

}  // namespace umbi::testing
