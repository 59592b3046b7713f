#include "remesh/remesh.hpp"

#include "geodesic/geodesic.hpp"
#include "metrics/bvh.hpp"
#include "mesh/ply.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace umbi::remesh {

namespace {

int lattice_index(int i, int j, int n) {
  // Row j holds n + 1 − j points; rows before j hold Σ_{r<j} (n + 1 − r).
  return j * (n + 1) - j * (j - 1) / 2 + i;
}

// Lattice index of the point at step s (of n) from lattice corner ca to lattice corner cb; corners 0, 1, 2 are
// (i, j) = (0, 0), (n, 0), (0, n).
int side_index(int ca, int cb, int s, int n) {
  const std::array<std::array<int, 2>, 3> C{{{0, 0}, {n, 0}, {0, n}}};
  const int i = ((n - s) * C[ca][0] + s * C[cb][0]) / n, j = ((n - s) * C[ca][1] + s * C[cb][1]) / n;
  return lattice_index(i, j, n);
}

int lattice_corner_of(const RemeshedPatch& R, int seed) {
  for (int c = 0; c < 3; ++c)
    if (R.seeds[c] == seed) return c;
  return -1;
}

// Lattice points of one side of a triangle-mapped patch, evaluated on the boundary polyline itself: the uv
// side from corner ua to corner ub carries a run of the patch's boundary loop (the interface with the
// neighbour) at its arc-length parameters, and the point at parameter s/n is interpolated between the two
// boundary vertices around it. Point location would give the same points except along boundary "ears", where
// the face next to the side spans the chord of two boundary edges (the two neighbours would then disagree by up
// to the ear's height); and the run is followed along the loop, so that the junction vertices collapsed onto
// the triangle's corners are not mistaken for its ends. Empty when the side holds no boundary vertex strictly
// inside (the caller keeps the located points).
std::vector<Vec3> side_polyline_points(const Mesh& m, const partition::DiskMap& d, const Eigen::Vector2d& ua,
                                       const Eigen::Vector2d& ub, int n) {
  const int nv = static_cast<int>(d.vertices.size());
  // Boundary loop: directed edges whose reverse is absent (interior on the left).
  std::vector<std::pair<int, int>> he;
  for (const Face& f : d.local_faces)
    for (int c = 0; c < 3; ++c) he.emplace_back(f[c], f[(c + 1) % 3]);
  std::sort(he.begin(), he.end());
  std::vector<int> next(nv, -1), prev(nv, -1);
  for (const auto& [a, b] : he)
    if (!std::binary_search(he.begin(), he.end(), std::make_pair(b, a))) {
      next[a] = b;
      prev[b] = a;
    }
  const Eigen::Vector2d dir = ub - ua;
  const double L2 = dir.squaredNorm();
  const auto tau_of = [&](int v) { return (d.uv[v] - ua).dot(dir) / L2; };
  const auto on_side = [&](int v) {
    if (v < 0 || next[v] < 0) return false;
    const Eigen::Vector2d w = d.uv[v] - ua;
    const double t = w.dot(dir) / L2;
    return t >= -1e-9 && t <= 1 + 1e-9 && std::abs(w.x() * dir.y() - w.y() * dir.x()) <= 1e-9 * L2;
  };
  int u = -1;  // a boundary vertex strictly inside the side (smallest local index: position order)
  for (int v = 0; v < nv && u < 0; ++v)
    if (on_side(v) && tau_of(v) > 1e-9 && tau_of(v) < 1 - 1e-9) u = v;
  if (u < 0) return {};
  // Walk towards τ = 0 and towards τ = 1 along the loop (whichever way the loop runs along the side).
  const bool forward_up = on_side(next[u]) && tau_of(next[u]) > tau_of(u);
  const auto step_down = [&](int v) { return forward_up ? prev[v] : next[v]; };
  const auto step_up = [&](int v) { return forward_up ? next[v] : prev[v]; };
  std::vector<int> down{u}, up;
  for (int v = u; tau_of(v) > 1e-9;) {
    const int w = step_down(v);
    if (!on_side(w) || !(tau_of(w) < tau_of(v))) return {};
    down.push_back(w);
    v = w;
    if (down.size() > static_cast<std::size_t>(nv)) return {};
  }
  for (int v = u; tau_of(v) < 1 - 1e-9;) {
    const int w = step_up(v);
    if (!on_side(w) || !(tau_of(w) > tau_of(v))) return {};
    up.push_back(w);
    v = w;
    if (up.size() > static_cast<std::size_t>(nv)) return {};
  }
  std::vector<int> run(down.rbegin(), down.rend());
  run.insert(run.end(), up.begin(), up.end());
  std::vector<Vec3> out(n + 1);
  std::size_t j = 0;
  for (int st = 0; st <= n; ++st) {
    const double tau = static_cast<double>(st) / n;
    while (j + 2 < run.size() && tau_of(run[j + 1]) <= tau) ++j;
    const double t0 = tau_of(run[j]), t1 = tau_of(run[j + 1]);
    const double w = t1 > t0 ? std::clamp((tau - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
    out[st] = (1 - w) * d.point(m, run[j]) + w * d.point(m, run[j + 1]);
  }
  // The run's ends are the interface's end vertices exactly (τ = 0 and 1 up to rounding).
  out[0] = d.point(m, run.front());
  out[n] = d.point(m, run.back());
  return out;
}

// Closest surface point, evaluated in a way that does not depend on face order or corner rotation (so that the
// `reorder` attack gives the same bits): the face the hierarchy finds is re-evaluated with its corners sorted by
// position, and a point on an edge or a vertex is recomputed from that edge or vertex alone (two faces sharing
// the edge then give the same bits).
Vec3 canonical_closest(const Mesh& m, const metrics::TriangleBVH& surface, const Vec3& q) {
  const metrics::ClosestHit h = surface.closest(q);
  std::array<Vec3, 3> c{m.V[m.F[h.face][0]], m.V[m.F[h.face][1]], m.V[m.F[h.face][2]]};
  std::sort(c.begin(), c.end(), [](const Vec3& a, const Vec3& b) { return partition::position_less(a, b); });
  Vec3 bary;
  const Vec3 x = closest_point_on_triangle(q, c[0], c[1], c[2], &bary);
  int zeros = 0;
  for (int k = 0; k < 3; ++k) zeros += bary[k] == 0.0;
  if (zeros == 0) return x;
  if (zeros >= 2) {
    for (int k = 0; k < 3; ++k)
      if (bary[k] != 0.0) return c[k];
  }
  int a = -1, b = -1;
  for (int k = 0; k < 3; ++k)
    if (bary[k] != 0.0) (a < 0 ? a : b) = k;
  const Vec3 e = c[b] - c[a];
  const double t = std::clamp((q - c[a]).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return c[a] + t * e;
}

// Merging common edges (§8.3.2: "giving the priority to the less distorted parameterization"):
//  1. the side two neighbouring curved triangles share is defined once, by the patch whose parameterization is
//     less distorted (angle × area distortion; ties to the lower index), and copied into the other's boundary
//     row (with triangle maps both rows already follow the same interface polyline, so this only removes
//     rounding and the rare interface mismatch);
//  2. every lattice corner goes to its seed's surface point, the displacement spread smoothly: along a side
//     linearly between its two ends (computed from the side's own row, hence identical in both patches),
//     inside by a discrete harmonic interpolation of the boundary displacements on the lattice, and each moved
//     point projected back onto the surface.
// Stitched together, the remeshed patches then form one watertight mesh.
using RowEnds = std::vector<std::array<std::array<Vec3, 2>, 3>>;

void merge_shared_edges(const Mesh& m, const partition::Partition& p, int n, double tol, bool corners,
                        const metrics::TriangleBVH& surface, RowEnds& ends, std::vector<RemeshedPatch>& out) {
  const int np = static_cast<int>(out.size());
  const auto score = [&](int i) { return p.patches[i].angle_distortion * p.patches[i].area_distortion; };
  for (int a = 0; a < np; ++a) {
    const partition::Patch& P = p.patches[a];
    for (int k = 0; k < 3; ++k) {
      const int b = P.edge_neighbor[k];
      if (b <= a) continue;  // each pair once, from its lower index
      const int s0 = std::min(P.seeds[(k + 1) % 3], P.seeds[(k + 2) % 3]);
      const int s1 = std::max(P.seeds[(k + 1) % 3], P.seeds[(k + 2) % 3]);
      const partition::Patch& Q = p.patches[b];
      int kq = -1;
      for (int j = 0; j < 3; ++j)
        if (std::min(Q.seeds[(j + 1) % 3], Q.seeds[(j + 2) % 3]) == s0 &&
            std::max(Q.seeds[(j + 1) % 3], Q.seeds[(j + 2) % 3]) == s1)
          kq = j;
      if (kq < 0 || Q.edge_neighbor[kq] != a) continue;  // not mutual: sides left as they are
      const int src = score(b) < score(a) ? b : a, dst = src == a ? b : a;
      RemeshedPatch &S = out[src], &D = out[dst];
      const int sa = lattice_corner_of(S, s0), sb = lattice_corner_of(S, s1);
      const int da = lattice_corner_of(D, s0), db = lattice_corner_of(D, s1);
      // Two sides far apart are not one curve (thin parts where the two patches touch along another piece of
      // boundary): merging them would drag a whole lattice row across the surface.
      double dd = 0;
      for (int st = 1; st < n; ++st)
        dd = std::max(dd, (S.mesh.V[side_index(sa, sb, st, n)] - D.mesh.V[side_index(da, db, st, n)]).norm());
      if (dd > tol) continue;
      for (int st = 1; st < n; ++st) {
        const Vec3 x = S.mesh.V[side_index(sa, sb, st, n)];
        Vec3& y = D.mesh.V[side_index(da, db, st, n)];
        D.snap_distance = std::max(D.snap_distance, (x - y).norm());
        y = x;
      }
      // Ends of D's side (opposite lattice corner 3 − da − db), oriented like D's side (corner+1 → corner+2).
      const int dc = 3 - da - db;
      const int sc = 3 - sa - sb;  // S's side, oriented (sc+1) → (sc+2)
      const Vec3 ea = sa == (sc + 1) % 3 ? ends[src][sc][0] : ends[src][sc][1];
      const Vec3 eb = sa == (sc + 1) % 3 ? ends[src][sc][1] : ends[src][sc][0];
      ends[dst][dc] = (da == (dc + 1) % 3) ? std::array<Vec3, 2>{ea, eb} : std::array<Vec3, 2>{eb, ea};
    }
  }
  // Corner displacements, spread over each patch (independent per patch: parallel, deterministic).
  if (corners) tbb::parallel_for(tbb::blocked_range<int>(0, np, 1), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k < r.end(); ++k) {
      RemeshedPatch& R = out[k];
      std::vector<Vec3> D(R.mesh.nv(), Vec3::Zero());
      std::vector<char> fixed(R.mesh.nv(), 0);
      Vec3 seed[3];
      for (int c = 0; c < 3; ++c) seed[c] = geodesic::position(m, p.seeds[R.seeds[c]]);
      const auto delta = [&](const Vec3& target, const Vec3& from) -> Vec3 {
        const Vec3 d = target - from;
        return d.norm() <= tol ? d : Vec3::Zero();  // a patch far from its seed (thin parts) is left alone
      };
      for (int c = 0; c < 3; ++c) {
        const int ca = (c + 1) % 3, cb = (c + 2) % 3;
        const Vec3 da = delta(seed[ca], ends[k][c][0]), db = delta(seed[cb], ends[k][c][1]);
        for (int st = 0; st <= n; ++st) {
          const double tau = static_cast<double>(st) / n;
          const int v = side_index(ca, cb, st, n);
          D[v] = (1 - tau) * da + tau * db;
          fixed[v] = 1;
        }
      }
      for (int c = 0; c < 3; ++c) D[side_index(c, c, 0, n)] = delta(seed[c], R.mesh.V[side_index(c, c, 0, n)]);
      // Discrete harmonic interpolation inside (uniform weights on the regular lattice), Gauss–Seidel sweeps in
      // a fixed order.
      const auto at = [&](int i, int j) { return lattice_index(i, j, n); };
      for (int sweep = 0; sweep < 4 * n; ++sweep)
        for (int j = 1; j < n; ++j)
          for (int i = 1; i + j < n; ++i) {
            const int v = at(i, j);
            D[v] = (D[at(i + 1, j)] + D[at(i - 1, j)] + D[at(i, j + 1)] + D[at(i, j - 1)] + D[at(i + 1, j - 1)] +
                    D[at(i - 1, j + 1)]) / 6.0;
          }
      for (std::size_t v = 0; v < R.mesh.nv(); ++v) {
        if (D[v].isZero(0)) continue;
        R.snap_distance = std::max(R.snap_distance, D[v].norm());
        R.mesh.V[v] = canonical_closest(m, surface, R.mesh.V[v] + D[v]);
      }
      for (int c = 0; c < 3; ++c)  // the corner exactly at its seed (the projection could round it)
        if (!D[side_index(c, c, 0, n)].isZero(0)) R.mesh.V[side_index(c, c, 0, n)] = seed[c];
    }
  });
  // Sides that coincide point for point.
  for (int a = 0; a < np; ++a)
    for (int k = 0; k < 3; ++k) {
      const int b = p.patches[a].edge_neighbor[k];
      if (b < 0) continue;
      const int s0 = p.patches[a].seeds[(k + 1) % 3], s1 = p.patches[a].seeds[(k + 2) % 3];
      const int aa = lattice_corner_of(out[a], s0), ab = lattice_corner_of(out[a], s1);
      const int ba = lattice_corner_of(out[b], s0), bb = lattice_corner_of(out[b], s1);
      if (ba < 0 || bb < 0) continue;
      bool same = true;
      for (int st = 0; st <= n && same; ++st)
        same = out[a].mesh.V[side_index(aa, ab, st, n)] == out[b].mesh.V[side_index(ba, bb, st, n)];
      if (same) out[a].shared_side[3 - aa - ab] = b;
    }
}

}  // namespace

Mesh regular_triangle(int level) {
  if (level < 0 || level > 10) throw std::invalid_argument("regular_triangle: level must be in [0, 10]");
  const int n = 1 << level;
  Mesh t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i + j <= n; ++i) t.V.emplace_back(static_cast<double>(i) / n, static_cast<double>(j) / n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      t.F.push_back({lattice_index(i, j, n), lattice_index(i + 1, j, n), lattice_index(i, j + 1, n)});
      if (i + j + 1 < n)
        t.F.push_back({lattice_index(i + 1, j, n), lattice_index(i + 1, j + 1, n), lattice_index(i, j + 1, n)});
    }
  return t;
}

std::vector<RemeshedPatch> remesh(const Mesh& m, const partition::Partition& p, const RemeshOptions& o) {
  const Mesh lattice = regular_triangle(o.level);
  const int n = 1 << o.level;
  const int hs = std::max(1, o.hausdorff_samples);
  const metrics::TriangleBVH surface(m);
  std::vector<RemeshedPatch> out(p.patches.size());
  RowEnds ends(p.patches.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.patches.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      const partition::Patch& P = p.patches[k];
      RemeshedPatch& R = out[k];
      R.angle_distortion = P.angle_distortion;
      R.area_distortion = P.area_distortion;
      for (int c = 0; c < 3; ++c) R.seeds[c] = P.seeds[P.corner[c]];
      const Eigen::Vector2d c0 = P.corners[P.corner[0]], c1 = P.corners[P.corner[1]], c2 = P.corners[P.corner[2]];
      const partition::UVLocator loc(P.disk);
      R.mesh.F = lattice.F;
      R.mesh.V.resize(lattice.V.size());
      for (std::size_t v = 0; v < lattice.V.size(); ++v) {
        const double a = lattice.V[v].x(), b = lattice.V[v].y();
        R.mesh.V[v] = partition::map_to_surface(m, P.disk, loc, (1 - a - b) * c0 + a * c1 + b * c2);
      }
      for (int c = 0; c < 3; ++c) {  // row ends of the side opposite c: by default the lattice corners
        const int ca = (c + 1) % 3, cb = (c + 2) % 3;
        ends[k][c] = {R.mesh.V[side_index(ca, ca, 0, n)], R.mesh.V[side_index(cb, cb, 0, n)]};
      }
      if (P.triangle_map) {
        const Eigen::Vector2d cc[3] = {c0, c1, c2};
        for (int c = 0; c < 3; ++c) {
          const int ca = (c + 1) % 3, cb = (c + 2) % 3;
          const std::vector<Vec3> row = side_polyline_points(m, P.disk, cc[ca], cc[cb], n);
          if (row.empty()) continue;
          for (int st = 1; st < n; ++st) R.mesh.V[side_index(ca, cb, st, n)] = row[st];
          ends[k][c] = {row[0], row[n]};
        }
      }
      R.from_surface = 0;
    }
  });
  if (o.merge_shared_edges)
    merge_shared_edges(m, p, n,
                       std::max(0.01 * o.merge_tolerance_percent * bbox_diagonal(m),
                                o.merge_tolerance_edges * mean_edge_length(m)),
                       o.merge_corners, surface, ends, out);
  if (!o.hausdorff) return out;
  // The remeshed surface (all patches): the original vertices of a patch are measured against it, since a vertex
  // of a jagged face boundary (a "tooth" across the merged side) is covered by the neighbour's lattice.
  Mesh all;
  for (const RemeshedPatch& R : out) {
    const int base = static_cast<int>(all.V.size());
    all.V.insert(all.V.end(), R.mesh.V.begin(), R.mesh.V.end());
    for (const Face& f : R.mesh.F) all.F.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  const metrics::TriangleBVH remeshed(all);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.patches.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      const partition::Patch& P = p.patches[k];
      RemeshedPatch& R = out[k];
      const Eigen::Vector2d c0 = P.corners[P.corner[0]], c1 = P.corners[P.corner[1]], c2 = P.corners[P.corner[2]];
      // Remesh → surface: a barycentric lattice of samples on every remeshed triangle, against the whole surface.
      std::vector<Vec3> samples;
      samples.reserve(R.mesh.nf() * (hs + 1) * (hs + 2) / 2);
      for (const Face& f : R.mesh.F)
        for (int j = 0; j <= hs; ++j)
          for (int i = 0; i + j <= hs; ++i) {
            const double wb = static_cast<double>(i) / hs, wc = static_cast<double>(j) / hs;
            samples.push_back((1 - wb - wc) * R.mesh.V[f[0]] + wb * R.mesh.V[f[1]] + wc * R.mesh.V[f[2]]);
          }
      double h = std::sqrt(surface.max_distance2(samples));
      R.to_surface = h;
      // Surface → remesh: the original vertices the patch stands for. With a triangle map these are all the
      // vertices of the patch's faces (all inside the uv triangle by construction), against the whole remeshed
      // surface; with a circle map, the vertices whose uv lies inside the seeds' triangle, against the patch.
      const metrics::TriangleBVH patch_bvh(R.mesh);
      const metrics::TriangleBVH& target = P.triangle_map ? remeshed : patch_bvh;
      const double area = (c1 - c0).x() * (c2 - c0).y() - (c1 - c0).y() * (c2 - c0).x();
      std::vector<Vec3> originals;
      for (std::size_t v = 0; v < P.disk.vertices.size(); ++v) {
        const Eigen::Vector2d u = P.disk.uv[v] - c0;
        const double wb = (u.x() * (c2 - c0).y() - u.y() * (c2 - c0).x()) / area;
        const double wc = ((c1 - c0).x() * u.y() - (c1 - c0).y() * u.x()) / area;
        if (!P.triangle_map && (wb < 0 || wc < 0 || wb + wc > 1)) continue;
        if (P.disk.vertices[v] < 0) continue;  // a rim point of a clipped circle map, not an original vertex
        originals.push_back(m.V[P.disk.vertices[v]]);
      }
      R.from_surface = std::sqrt(target.max_distance2(originals));
      h = std::max(h, R.from_surface);
      R.hausdorff = h;
    }
  });
  return out;
}

TolerantRemesh remesh_to_tolerance(const Mesh& m, const Topology& t, const std::vector<geodesic::SurfacePoint>& seeds,
                                   const partition::PartitionOptions& po, const RemeshOptions& ro,
                                   const ToleranceOptions& to) {
  if (!(to.hausdorff_percent > 0)) throw std::invalid_argument("remesh_to_tolerance: hausdorff_percent must be > 0");
  RemeshOptions r = ro;
  r.hausdorff = true;  // the refinement is driven by it
  const double tol = 0.01 * to.hausdorff_percent * bbox_diagonal(m);
  std::vector<geodesic::SurfacePoint> cur = seeds;
  int accuracy = 0;
  partition::PartitionCache cache;  // circle patches away from the new seeds are reused between rounds
  for (int round = 0;; ++round) {
    TolerantRemesh out;
    out.partition = partition::partition(m, t, cur, po, cache);
    out.patches = remesh(m, out.partition, r);
    out.rounds = round;
    out.accuracy_seeds = accuracy;
    // Every seed after the caller's is virtual: coverage seeds of earlier rounds are passed back as seeds.
    out.partition.virtual_seeds = static_cast<int>(out.partition.seeds.size() - seeds.size());
    std::vector<Vec3> sp;
    for (const auto& s : out.partition.seeds) sp.push_back(geodesic::position(m, s));
    std::vector<int> add;
    for (std::size_t k = 0; k < out.patches.size(); ++k) {
      out.max_hausdorff = std::max(out.max_hausdorff, out.patches[k].hausdorff);
      if (out.patches[k].hausdorff <= tol) continue;
      // The patch's vertex farthest from all seeds (ties by position, so that the choice is index-free).
      int vb = -1;
      double db = -1;
      for (int f : out.partition.patches[k].faces)
        for (int v : m.F[f]) {
          double d = std::numeric_limits<double>::infinity();
          for (const Vec3& q : sp) d = std::min(d, (m.V[v] - q).squaredNorm());
          if (d > db || (d == db && partition::position_less(m.V[v], m.V[vb]))) { db = d; vb = v; }
        }
      if (vb >= 0) add.push_back(vb);
    }
    out.within = add.empty();
    if (out.within || round >= to.max_rounds) return out;
    // In position order (seed order breaks ties in the partition, so it must not follow the vertex indexing).
    std::sort(add.begin(), add.end(), [&](int a, int b) { return partition::position_less(m.V[a], m.V[b]); });
    add.erase(std::unique(add.begin(), add.end()), add.end());
    cur = out.partition.seeds;
    for (int v : add) cur.push_back(geodesic::vertex_point(m, t, v));
    accuracy += static_cast<int>(add.size());
  }
}

void write_remeshed_ply(const std::string& path, const std::vector<RemeshedPatch>& r) {
  Mesh all;
  std::vector<RGB> fc;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const int base = static_cast<int>(all.V.size());
    all.V.insert(all.V.end(), r[k].mesh.V.begin(), r[k].mesh.V.end());
    for (const Face& f : r[k].mesh.F) {
      all.F.push_back({f[0] + base, f[1] + base, f[2] + base});
      fc.push_back(colormap_category(static_cast<int>(k)));
    }
  }
  write_ply(path, all, {}, fc);
}

void write_outputs(const std::string& dir, const Mesh& m, const partition::Partition& p,
                   const std::vector<RemeshedPatch>& r) {
  std::filesystem::create_directories(dir);
  partition::write_partition_ply(dir + "/patches.ply", m, p);
  partition::write_delaunay_edges_ply(dir + "/delaunay_edges.ply", m, p);
  partition::write_patches_csv(dir + "/patches.csv", p);
  partition::write_partition_summary(dir + "/summary.txt", p);
  write_remeshed_ply(dir + "/remeshed.ply", r);
  std::ofstream os(dir + "/remesh.csv");
  if (!os) throw std::runtime_error("write_outputs: cannot open " + dir + "/remesh.csv");
  const double diag = bbox_diagonal(m);
  os << "patch,seed0,seed1,seed2,angle_distortion,area_distortion,hausdorff,hausdorff_percent_diagonal\n";
  for (std::size_t k = 0; k < r.size(); ++k)
    os << k << ',' << r[k].seeds[0] << ',' << r[k].seeds[1] << ',' << r[k].seeds[2] << ',' << r[k].angle_distortion << ','
       << r[k].area_distortion << ',' << r[k].hausdorff << ',' << 100.0 * r[k].hausdorff / diag << '\n';
}

}  // namespace umbi::remesh
