#include "partition/harmonic.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <numbers>
#include <stdexcept>

namespace umbi::partition {

namespace {

// Face corners rotated so that the smallest local index comes first (orientation kept): every per-face
// formula is then evaluated in an order fixed by positions, whatever the mesh's corner rotation.
Face canonical(const Face& f) {
  int k = 0;
  if (f[1] < f[k]) k = 1;
  if (f[2] < f[k]) k = 2;
  return {f[k], f[(k + 1) % 3], f[(k + 2) % 3]};
}

}  // namespace

namespace {

// Shared core: local vertices, boundary loops, outer loop placement (circle, or triangle with given corners),
// cotangent solve. `corners` null: outer loop on the unit circle; else the three mesh vertices placed at the
// triangle's vertices (in the loop's order from corners[0]) and each arc between them on its side by arc length.
DiskMap harmonic_map_core(const Mesh& m, std::vector<int> faces, const HarmonicOptions& o,
                          const std::array<int, 3>* corners, std::array<Eigen::Vector2d, 3>* corner_uv,
                          const BoundaryPlacer* place = nullptr) {
  DiskMap d;
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  if (faces.empty()) throw std::invalid_argument("harmonic_disk_map: empty patch");
  for (int f : faces)
    if (f < 0 || static_cast<std::size_t>(f) >= m.nf())
      throw std::invalid_argument("harmonic_disk_map: face " + std::to_string(f) + " out of range");
  d.faces = faces;

  // Local vertices sorted by position (ties by mesh index, only on duplicated points).
  for (int f : faces)
    for (int c = 0; c < 3; ++c) d.vertices.push_back(m.F[f][c]);
  std::sort(d.vertices.begin(), d.vertices.end());
  d.vertices.erase(std::unique(d.vertices.begin(), d.vertices.end()), d.vertices.end());
  std::sort(d.vertices.begin(), d.vertices.end(), [&](int a, int b) {
    if (position_less(m.V[a], m.V[b])) return true;
    if (position_less(m.V[b], m.V[a])) return false;
    return a < b;
  });
  const int nv = static_cast<int>(d.vertices.size());
  std::vector<std::pair<int, int>> sorted_ids(nv);  // (mesh vertex, local)
  for (int i = 0; i < nv; ++i) sorted_ids[i] = {d.vertices[i], i};
  std::sort(sorted_ids.begin(), sorted_ids.end());
  auto local = [&](int v) {
    auto it = std::lower_bound(sorted_ids.begin(), sorted_ids.end(), std::make_pair(v, -1));
    return it == sorted_ids.end() || it->first != v ? -1 : it->second;
  };
  d.local_faces.resize(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int c = 0; c < 3; ++c) d.local_faces[i][c] = local(m.F[faces[i]][c]);

  // Edges: (lo, hi, face, corner-opposite) sorted; groups of one are boundary, of two interior.
  struct HalfEdge { int lo, hi, from, to, face, corner; };
  std::vector<HalfEdge> he;
  he.reserve(3 * faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Face& f = d.local_faces[i];
    for (int c = 0; c < 3; ++c) {
      const int a = f[(c + 1) % 3], b = f[(c + 2) % 3];
      he.push_back({std::min(a, b), std::max(a, b), a, b, static_cast<int>(i), c});
    }
  }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.face < y.face;
  });
  std::vector<int> next(nv, -1);
  std::vector<std::array<int, 2>> edges;
  std::vector<int> he_edge(he.size());
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].lo == he[i].lo && he[j].hi == he[i].hi) he_edge[j++] = static_cast<int>(edges.size());
    edges.push_back({he[i].lo, he[i].hi});
    if (j - i > 2) { d.reason = "non-manifold edge"; return d; }
    if (j - i == 1) {
      if (next[he[i].from] >= 0) { d.reason = "pinched boundary vertex"; return d; }
      next[he[i].from] = he[i].to;
    }
    i = j;
  }
  // Boundary loops in the order of their smallest local vertex.
  std::vector<std::vector<int>> loops;
  std::vector<char> seen(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (next[v] < 0 || seen[v]) continue;
    std::vector<int> loop;
    for (int u = v; !seen[u]; u = next[u]) {
      if (next[u] < 0) { d.reason = "open boundary chain"; return d; }
      seen[u] = 1;
      loop.push_back(u);
    }
    loops.push_back(std::move(loop));
  }
  d.boundary_loops = static_cast<int>(loops.size());
  const long chi = static_cast<long>(nv) - static_cast<long>(edges.size()) + static_cast<long>(faces.size());
  if (loops.empty()) { d.reason = "closed patch (no boundary)"; return d; }
  if (2 - d.boundary_loops - chi != 0) { d.reason = "patch has a handle (genus > 0)"; return d; }

  auto Vl = [&](int i) -> const Vec3& { return m.V[d.vertices[i]]; };
  std::size_t outer = 0;
  double outer_len = -1;
  std::vector<double> loop_len(loops.size(), 0);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    for (std::size_t i = 0; i < loops[l].size(); ++i)
      loop_len[l] += (Vl(loops[l][(i + 1) % loops[l].size()]) - Vl(loops[l][i])).norm();
    if (loop_len[l] > outer_len) { outer_len = loop_len[l]; outer = l; }
  }
  d.uv.assign(nv, Eigen::Vector2d::Zero());
  std::vector<char> fixed(nv, 0);
  if (place) {
    const std::vector<int>& L = loops[outer];
    std::vector<int> mv(L.size());
    for (std::size_t i = 0; i < L.size(); ++i) mv[i] = d.vertices[L[i]];
    std::vector<Eigen::Vector2d> buv;
    if (!(*place)(mv, buv) || buv.size() != L.size()) { d.reason = "boundary placement refused"; return d; }
    for (std::size_t i = 0; i < L.size(); ++i) {
      d.uv[L[i]] = buv[i];
      fixed[L[i]] = 1;
    }
  } else if (!corners) {
    const std::vector<int>& L = loops[outer];
    double s = 0;
    for (std::size_t i = 0; i < L.size(); ++i) {
      const double th = 2.0 * std::numbers::pi * s / outer_len;
      d.uv[L[i]] = Eigen::Vector2d(std::cos(th), std::sin(th));
      fixed[L[i]] = 1;
      s += (Vl(L[(i + 1) % L.size()]) - Vl(L[i])).norm();
    }
  } else {
    // Rotate the outer loop to start at corners[0]; the other two corners split it into three arcs.
    const std::vector<int>& L0 = loops[outer];
    const int n = static_cast<int>(L0.size());
    std::array<int, 3> pos{-1, -1, -1};
    for (int k = 0; k < 3; ++k) {
      const int lv = local((*corners)[k]);
      if (lv < 0 || lv >= nv || d.vertices[lv] != (*corners)[k]) { d.reason = "corner vertex not in the patch"; return d; }
      for (int i = 0; i < n; ++i)
        if (L0[i] == lv) pos[k] = i;
      if (pos[k] < 0) { d.reason = "corner vertex not on the outer boundary"; return d; }
    }
    if (pos[0] == pos[1] || pos[1] == pos[2] || pos[0] == pos[2]) { d.reason = "coincident corners"; return d; }
    std::vector<int> L(n);
    for (int i = 0; i < n; ++i) L[i] = L0[(pos[0] + i) % n];
    std::array<int, 3> at{0, (pos[1] - pos[0] + n) % n, (pos[2] - pos[0] + n) % n};  // loop offsets
    // Loop order of the corners: the first met after corners[0] goes to triangle vertex 1.
    const bool swap = at[2] < at[1];
    const std::array<int, 4> cut{0, std::min(at[1], at[2]), std::max(at[1], at[2]), n};
    // Equilateral triangle inscribed in the unit circle, counter-clockwise (uv stays in the closed unit disk).
    std::array<Eigen::Vector2d, 3> T;
    for (int k = 0; k < 3; ++k) {
      const double th = std::numbers::pi / 2 + 2.0 * std::numbers::pi * k / 3.0;
      T[k] = Eigen::Vector2d(std::cos(th), std::sin(th));
    }
    for (int side = 0; side < 3; ++side) {
      double len = 0;
      for (int i = cut[side]; i < cut[side + 1]; ++i) len += (Vl(L[(i + 1) % n]) - Vl(L[i])).norm();
      double s = 0;
      for (int i = cut[side]; i < cut[side + 1]; ++i) {
        const double tt = len > 0 ? s / len : 0.0;
        d.uv[L[i]] = (1.0 - tt) * T[side] + tt * T[(side + 1) % 3];
        fixed[L[i]] = 1;
        s += (Vl(L[(i + 1) % n]) - Vl(L[i])).norm();
      }
    }
    if (corner_uv) {
      (*corner_uv)[0] = T[0];
      (*corner_uv)[1] = swap ? T[2] : T[1];
      (*corner_uv)[2] = swap ? T[1] : T[2];
    }
  }

  // Cotangent weights (eq. of the discrete Dirichlet energy), per edge.
  std::vector<double> w(edges.size(), 0.0);
  for (std::size_t i = 0; i < he.size(); ++i) {
    const Face& f = d.local_faces[he[i].face];
    const int c = he[i].corner;
    const Vec3 a = Vl(f[(c + 1) % 3]) - Vl(f[c]), b = Vl(f[(c + 2) % 3]) - Vl(f[c]);
    const double cr = a.cross(b).norm();
    w[he_edge[i]] += 0.5 * (cr > 0 ? a.dot(b) / cr : 0.0);
  }
  double mean_abs = 0;
  for (double x : w) mean_abs += std::abs(x);
  mean_abs = edges.empty() ? 1.0 : mean_abs / static_cast<double>(edges.size());
  const double floor = std::max(o.min_weight, 0.0) * mean_abs;
  for (double& x : w) x = std::max(x, floor > 0 ? floor : x);

  std::vector<int> fidx(nv, -1);
  int nfree = 0;
  for (int v = 0; v < nv; ++v)
    if (!fixed[v]) fidx[v] = nfree++;
  // Inner loops are closed by a virtual fan vertex (spoke weight = mean |w|): the patch becomes a triangulated
  // disk with positive weights, so the Tutte guarantee (no fold-over) holds with holes too.
  const int nreal = nfree;
  nfree += static_cast<int>(loops.size()) - 1;
  if (nfree > 0) {
    std::vector<Eigen::Triplet<double>> trip;
    std::vector<double> diag(nfree, 0.0);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nfree, 2);
    int hub = nreal;
    for (std::size_t l = 0; l < loops.size(); ++l) {
      if (l == outer) continue;
      for (int v : loops[l]) {
        const int iv = fidx[v];
        diag[iv] += mean_abs;
        diag[hub] += mean_abs;
        trip.emplace_back(iv, hub, -mean_abs);
        trip.emplace_back(hub, iv, -mean_abs);
      }
      ++hub;
    }
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const int a = edges[e][0], b = edges[e][1];
      const int ia = fidx[a], ib = fidx[b];
      if (ia >= 0) diag[ia] += w[e];
      if (ib >= 0) diag[ib] += w[e];
      if (ia >= 0 && ib >= 0) {
        trip.emplace_back(ia, ib, -w[e]);
        trip.emplace_back(ib, ia, -w[e]);
      } else if (ia >= 0) {
        rhs.row(ia) += w[e] * d.uv[b].transpose();
      } else if (ib >= 0) {
        rhs.row(ib) += w[e] * d.uv[a].transpose();
      }
    }
    for (int i = 0; i < nfree; ++i) trip.emplace_back(i, i, diag[i]);
    Eigen::SparseMatrix<double> A(nfree, nfree);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success)
      throw std::runtime_error("harmonic_disk_map: factorisation failed (" + std::to_string(nfree) + " free vertices)");
    const Eigen::MatrixXd x = solver.solve(rhs);
    for (int v = 0; v < nv; ++v)
      if (fidx[v] >= 0) d.uv[v] = x.row(fidx[v]).transpose();
  }
  // A face with its three vertices on one straight side of the triangle (an "ear" of the patch boundary) has
  // zero uv area by construction: counted as degenerate, not flipped (harmless for point location).
  const bool polygon = corners || place;
  const double eps = polygon ? 1e-12 : 0.0;
  for (const Face& f0 : d.local_faces) {
    const Face f = canonical(f0);
    const Eigen::Vector2d e1 = d.uv[f[1]] - d.uv[f[0]], e2 = d.uv[f[2]] - d.uv[f[0]];
    const double a2 = e1.x() * e2.y() - e1.y() * e2.x();
    // (Tutte with a weakly convex boundary: faces squeezed onto a side — ears, and interior vertices whose
    // neighbours all lie on one side — have zero area up to rounding.)
    const bool degenerate = polygon && std::abs(a2) <= eps;
    if (degenerate) ++d.degenerate;
    else if (a2 <= 0) ++d.flipped;
  }
  d.ok = true;
  return d;
}

}  // namespace

DiskMap harmonic_disk_map(const Mesh& m, std::vector<int> faces, const HarmonicOptions& o) {
  return harmonic_map_core(m, std::move(faces), o, nullptr, nullptr);
}

DiskMap harmonic_triangle_map(const Mesh& m, std::vector<int> faces, const std::array<int, 3>& corners,
                              std::array<Eigen::Vector2d, 3>& corner_uv, const HarmonicOptions& o) {
  return harmonic_map_core(m, std::move(faces), o, &corners, &corner_uv);
}

DiskMap harmonic_clipped_disk_map(const Mesh& m, const Topology& t, std::vector<int> inner, const std::vector<double>& dist,
                                  double R, const HarmonicOptions& o) {
  DiskMap fail;
  auto failed = [&](const char* why) {
    fail.reason = why;
    return fail;
  };
  std::sort(inner.begin(), inner.end());
  inner.erase(std::unique(inner.begin(), inner.end()), inner.end());
  if (inner.empty()) throw std::invalid_argument("harmonic_clipped_disk_map: empty patch");
  if (dist.size() != m.nv()) throw std::invalid_argument("harmonic_clipped_disk_map: distance field does not match the mesh");
  std::vector<char> is_inner(m.nf(), 0), vin(m.nv(), 0);
  for (int f : inner) {
    if (f < 0 || static_cast<std::size_t>(f) >= m.nf()) throw std::invalid_argument("harmonic_clipped_disk_map: face out of range");
    is_inner[f] = 1;
    for (int c : m.F[f]) vin[c] = 1;
  }
  // Boundary loops of `inner` (half-edges whose other face is not in it, in face orientation); the longest is
  // the rim that is cut, the others (holes of the mesh, or islands beyond R that the caller could not fill) are
  // kept as they are, closed by the disk map's fans.
  std::map<int, int> next;  // boundary half-edge a → b
  for (int f : inner)
    for (int k = 0; k < 3; ++k) {
      const int e = t.face_edges[f][k];
      const int g = t.edge_faces[e][0] == f ? t.edge_faces[e][1] : t.edge_faces[e][0];
      if (g >= 0 && is_inner[g]) continue;
      const int a = m.F[f][(k + 1) % 3], b = m.F[f][(k + 2) % 3];
      if (!next.emplace(a, b).second) return failed("clipped disk: a pinched boundary vertex");
    }
  std::vector<char> outer(m.nv(), 0);
  int loops = 0;
  {
    std::map<int, int> loop_of;
    std::vector<std::pair<double, int>> length;  // per loop: (length, smallest vertex) — the outer one is the longest
    for (const auto& [a0, b0] : next) {
      if (loop_of.count(a0)) continue;
      double len = 0;
      int a = a0;
      while (!loop_of.count(a)) {
        loop_of[a] = loops;
        const auto it = next.find(a);
        if (it == next.end()) return failed("clipped disk: an open boundary");
        len += (m.V[it->second] - m.V[a]).norm();
        a = it->second;
      }
      length.push_back({len, a0});
      ++loops;
    }
    if (loops == 0) return failed("clipped disk: no boundary");
    int best = 0;
    for (int l = 1; l < loops; ++l)
      if (length[l].first > length[best].first) best = l;
    for (const auto& [v, l] : loop_of)
      if (l == best) outer[v] = 1;
  }
  // The ring: faces outside `inner` touching a vertex of the outer loop. Their inside corners must be outer-loop
  // vertices (at distance ≤ R) and their other corners at a known distance: beyond R the isoline crosses the
  // edge to them, within R they become rim vertices (rim_point).
  std::vector<int> patch = inner;
  for (int v = 0; v < static_cast<int>(m.nv()); ++v) {
    if (!outer[v]) continue;
    if (!(dist[v] <= R)) return failed("clipped disk: a vertex of the rim lies outside the circle");
    for (int i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i)
      if (!is_inner[t.vf[i]]) patch.push_back(t.vf[i]);
  }
  std::sort(patch.begin(), patch.end());
  patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
  // Local mesh: the patch's vertices, then the rim points (one per crossed edge), and the faces in mesh-face
  // order, each ring face replaced by its inside piece(s).
  Mesh L;
  std::vector<int> vsrc;      // local vertex → mesh vertex, −1 for a rim point
  std::vector<EdgePoint> es;  // rim point of each local vertex
  std::vector<int> local_of(m.nv(), -1);
  for (int v = 0; v < static_cast<int>(m.nv()); ++v)
    if (vin[v]) {
      local_of[v] = static_cast<int>(L.V.size());
      L.V.push_back(m.V[v]);
      vsrc.push_back(v);
      es.push_back({});
    }
  std::map<std::pair<int, int>, int> rim;  // (inside, outside) mesh vertices → local vertex
  std::map<int, int> rim_vertex;            // outside mesh vertex within the circle → its local vertex
  auto rim_point = [&](int in, int out) {
    // An outside corner that is itself within the circle (a vertex no face of the patch reaches: the circle
    // pokes out between two faces) becomes a rim vertex, shared by every piece that reaches it.
    if (dist[out] <= R) {
      auto it = rim_vertex.find(out);
      if (it != rim_vertex.end()) return it->second;
      const int id = static_cast<int>(L.V.size());
      L.V.push_back(m.V[out]);
      vsrc.push_back(out);
      es.push_back({});
      rim_vertex[out] = id;
      return id;
    }
    auto it = rim.find({in, out});
    if (it != rim.end()) return it->second;
    // The crossing of dist = R on the edge, linear in the distances; kept off the inside vertex itself (a
    // vertex just on the circle) so that no piece is degenerate.
    const double tt = std::clamp((R - dist[in]) / (dist[out] - dist[in]), 1e-3, 1.0);
    const int id = static_cast<int>(L.V.size());
    L.V.push_back((1 - tt) * m.V[in] + tt * m.V[out]);
    vsrc.push_back(-1);
    es.push_back({in, out, tt});
    rim[{in, out}] = id;
    return id;
  };
  std::vector<int> parent;
  for (int f : patch) {
    const Face& F = m.F[f];
    if (is_inner[f]) {
      L.F.push_back({local_of[F[0]], local_of[F[1]], local_of[F[2]]});
      parent.push_back(f);
      continue;
    }
    int nin = 0;
    for (int c : F) {
      if (vin[c]) {
        if (!outer[c]) return failed("clipped disk: a ring face touches an inner loop");
        ++nin;
      } else if (!std::isfinite(dist[c])) {
        return failed("clipped disk: a ring corner has no distance");
      }
    }
    if (nin == 3) return failed("clipped disk: a face with every corner in the patch is not in it");
    // Rotate so that corner k is the first inside one after an outside one (orientation kept).
    int k = 0;
    while (!(vin[F[k]] && !vin[F[(k + 2) % 3]])) ++k;
    const int a = F[k], b = F[(k + 1) % 3], c = F[(k + 2) % 3];
    if (nin == 1) {  // a inside: the triangle a, x(a, b), x(a, c)
      L.F.push_back({local_of[a], rim_point(a, b), rim_point(a, c)});
      parent.push_back(f);
      continue;
    }
    // a, b inside, c outside: the quadrilateral a, b, x(b, c), x(a, c), split along its shorter diagonal (the
    // whole triangle when c is a rim vertex).
    const int xb = rim_point(b, c), xa = rim_point(a, c);
    if (xa == xb) {
      L.F.push_back({local_of[a], local_of[b], xa});
      parent.push_back(f);
      continue;
    }
    const double d1 = (L.V[xb] - m.V[a]).squaredNorm(), d2 = (L.V[xa] - m.V[b]).squaredNorm();
    if (d1 <= d2) {
      L.F.push_back({local_of[a], local_of[b], xb});
      L.F.push_back({local_of[a], xb, xa});
    } else {
      L.F.push_back({local_of[a], local_of[b], xa});
      L.F.push_back({local_of[b], xb, xa});
    }
    parent.push_back(f);
    parent.push_back(f);
  }
  std::vector<int> all(L.F.size());
  std::iota(all.begin(), all.end(), 0);
  DiskMap d = harmonic_disk_map(L, all, o);
  if (!d.ok) return failed("clipped disk: the pieces do not make a disk");
  if (d.boundary_loops != loops) return failed("clipped disk: the pieces changed the boundary loops");
  // Back to the mesh: local faces keep their order (ascending local index = ascending parent face).
  for (auto& f : d.faces) f = parent[f];
  d.edge_points.assign(d.vertices.size(), EdgePoint{});
  bool any = false;
  for (auto& v : d.vertices) {
    const std::size_t i = static_cast<std::size_t>(&v - d.vertices.data());
    const int lv = v;
    v = vsrc[lv];
    if (v < 0) {
      d.edge_points[i] = es[lv];
      any = true;
    }
  }
  if (!any) d.edge_points.clear();
  return d;
}

std::vector<Eigen::Vector2d> face_singular_values(const Mesh& m, const DiskMap& d) {
  std::vector<Eigen::Vector2d> out(d.local_faces.size(), Eigen::Vector2d::Zero());
  if (!d.ok) return out;
  double a3 = 0, auv = 0;
  for (const Face& f0 : d.local_faces) {
    const Face f = canonical(f0);
    const Vec3 p0 = d.point(m, f[0]), p1 = d.point(m, f[1]), p2 = d.point(m, f[2]);
    a3 += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Eigen::Vector2d e1 = d.uv[f[1]] - d.uv[f[0]], e2 = d.uv[f[2]] - d.uv[f[0]];
    auv += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  }
  const double s = auv > 0 ? std::sqrt(a3 / auv) : 1.0;
  for (std::size_t i = 0; i < d.local_faces.size(); ++i) {
    const Face f = canonical(d.local_faces[i]);
    const Vec3 p0 = d.point(m, f[0]), e1 = d.point(m, f[1]) - p0, e2 = d.point(m, f[2]) - p0;
    const double l1 = e1.norm();
    const double cr = e1.cross(e2).norm();
    if (l1 <= 0 || cr <= 0) continue;
    Eigen::Matrix2d P;  // 3D triangle in its own orthonormal frame (x along e1)
    P << l1, e1.dot(e2) / l1, 0, cr / l1;
    Eigen::Matrix2d U;
    U.col(0) = s * (d.uv[f[1]] - d.uv[f[0]]);
    U.col(1) = s * (d.uv[f[2]] - d.uv[f[0]]);
    const Eigen::Matrix2d J = U * P.inverse();
    const double E = 0.5 * (J(0, 0) + J(1, 1)), F = 0.5 * (J(0, 0) - J(1, 1));
    const double G = 0.5 * (J(1, 0) + J(0, 1)), H = 0.5 * (J(1, 0) - J(0, 1));
    const double Q = std::hypot(E, H), R = std::hypot(F, G);
    out[i] = Eigen::Vector2d(Q + R, std::abs(Q - R));
  }
  return out;
}

}  // namespace umbi::partition

namespace umbi::partition {

DiskMap harmonic_boundary_map(const Mesh& m, std::vector<int> faces, const BoundaryPlacer& place,
                              const HarmonicOptions& o) {
  return harmonic_map_core(m, std::move(faces), o, nullptr, nullptr, &place);
}

}  // namespace umbi::partition
