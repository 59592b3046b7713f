#include "mesh/topology.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace umbi {

std::vector<char> Topology::boundary_vertices() const {
  std::vector<char> on(vv_offset.empty() ? 0 : vv_offset.size() - 1, 0);
  for (std::size_t e = 0; e < num_edges(); ++e)
    if (is_boundary_edge(e)) on[edges[e][0]] = on[edges[e][1]] = 1;
  return on;
}

Topology Topology::build(const Mesh& m) {
  Topology t;
  const int nv = static_cast<int>(m.nv());
  const int nf = static_cast<int>(m.nf());
  // Half-edges (min, max, face, corner) sorted: equal (min,max) runs are the faces of one edge.
  struct HalfEdge {
    int a, b, f, k;
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = m.F[f][(k + 1) % 3], w = m.F[f][(k + 2) % 3];
      he.push_back({std::min(u, w), std::max(u, w), f, k});
    }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.a, x.b, x.f, x.k) < std::tie(y.a, y.b, y.f, y.k);
  });
  t.face_edges.assign(nf, {-1, -1, -1});
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].a == he[i].a && he[j].b == he[i].b) ++j;
    const int e = static_cast<int>(t.edges.size());
    t.edges.push_back({he[i].a, he[i].b});
    std::array<int, 2> ef{-1, -1};
    if (j - i > 2) ++t.nonmanifold_edges;
    for (std::size_t q = i; q < j; ++q) {
      const auto& h = he[q];
      t.face_edges[h.f][h.k] = e;
      const bool forward = m.F[h.f][(h.k + 1) % 3] == h.a;  // runs a→b in this face
      int& slot = ef[forward ? 0 : 1];
      if (slot < 0) slot = h.f;
      else if (ef[forward ? 1 : 0] < 0) ef[forward ? 1 : 0] = h.f;  // inconsistent orientation: still pair them
    }
    t.edge_faces.push_back(ef);
    i = j;
  }
  // CSR adjacency.
  t.vv_offset.assign(nv + 1, 0);
  for (const auto& e : t.edges) {
    ++t.vv_offset[e[0] + 1];
    ++t.vv_offset[e[1] + 1];
  }
  std::partial_sum(t.vv_offset.begin(), t.vv_offset.end(), t.vv_offset.begin());
  t.vv.assign(t.vv_offset.back(), 0);
  {
    std::vector<int> fill(t.vv_offset.begin(), t.vv_offset.end() - 1);
    for (const auto& e : t.edges) {
      t.vv[fill[e[0]]++] = e[1];
      t.vv[fill[e[1]]++] = e[0];
    }
  }
  for (int v = 0; v < nv; ++v) std::sort(t.vv.begin() + t.vv_offset[v], t.vv.begin() + t.vv_offset[v + 1]);
  t.vf_offset.assign(nv + 1, 0);
  for (const auto& f : m.F)
    for (int k = 0; k < 3; ++k) ++t.vf_offset[f[k] + 1];
  std::partial_sum(t.vf_offset.begin(), t.vf_offset.end(), t.vf_offset.begin());
  t.vf.assign(t.vf_offset.back(), 0);
  {
    std::vector<int> fill(t.vf_offset.begin(), t.vf_offset.end() - 1);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) t.vf[fill[m.F[f][k]]++] = f;  // faces visited in order: lists come out sorted
  }
  return t;
}

double signed_dihedral_angle(const Mesh& m, const Topology& t, std::size_t e) {
  const auto [f0, f1] = t.edge_faces[e];
  if (f0 < 0 || f1 < 0) return 0.0;
  const Vec3 n0 = face_normal_area(m, f0), n1 = face_normal_area(m, f1);
  const Vec3 a = m.V[t.edges[e][0]], b = m.V[t.edges[e][1]];
  const Vec3 dir = (b - a).normalized();
  // Angle between normals, signed by whether the fold is convex: in face f0 the edge runs a→b, so
  // (n0 × n1)·(b − a) > 0 exactly when the surface turns away from its outward normal (convex).
  const double s = n0.cross(n1).dot(dir);
  const double c = n0.dot(n1);
  return std::atan2(s, c);
}

TopologySummary summarize_topology(const Mesh& m, const Topology& t) {
  TopologySummary s;
  const int nv = static_cast<int>(m.nv());
  // Components by union–find over edges, counting only referenced vertices.
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& e : t.edges) parent[find(e[0])] = find(e[1]);
  long referenced = 0;
  for (int v = 0; v < nv; ++v)
    if (t.vf_offset[v + 1] > t.vf_offset[v]) {
      ++referenced;
      if (find(v) == v) ++s.components;
    }
  // Boundary loops: walk boundary edges through their endpoints (each boundary vertex of a manifold mesh has
  // exactly one outgoing boundary edge per loop it lies on).
  std::vector<char> used(t.edges.size(), 0);
  std::vector<std::vector<int>> bnd_at(nv);
  for (std::size_t e = 0; e < t.edges.size(); ++e)
    if (t.is_boundary_edge(e)) {
      bnd_at[t.edges[e][0]].push_back(static_cast<int>(e));
      bnd_at[t.edges[e][1]].push_back(static_cast<int>(e));
    }
  for (std::size_t e0 = 0; e0 < t.edges.size(); ++e0) {
    if (!t.is_boundary_edge(e0) || used[e0]) continue;
    ++s.boundary_loops;
    std::vector<int> stack{static_cast<int>(e0)};
    used[e0] = 1;
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      for (int v : t.edges[e])
        for (int e2 : bnd_at[v])
          if (!used[e2]) {
            used[e2] = 1;
            stack.push_back(e2);
          }
    }
  }
  s.euler_characteristic = referenced - static_cast<long>(t.edges.size()) + static_cast<long>(m.nf());
  // χ = 2C − 2g − b  ⇒  g = (2C − b − χ)/2
  s.genus = static_cast<int>((2L * s.components - s.boundary_loops - s.euler_characteristic) / 2);
  return s;
}

}  // namespace umbi
