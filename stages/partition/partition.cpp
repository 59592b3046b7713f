#include "partition/partition.hpp"

#include "mesh/ply.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <tuple>

namespace umbi::partition {

namespace geo = umbi::geodesic;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int other_face(const Topology& t, int f, int k) {
  const int e = t.face_edges[f][k];
  const auto& ef = t.edge_faces[e];
  return ef[0] == f ? ef[1] : ef[0];
}

Vec3 barycentre(const Mesh& m, int f) {
  // Summed in position order so that a face rotation gives the same bits.
  std::array<Vec3, 3> p{m.V[m.F[f][0]], m.V[m.F[f][1]], m.V[m.F[f][2]]};
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) { return position_less(a, b); });
  return (p[0] + p[1] + p[2]) / 3.0;
}

// Corners of a local face in canonical rotation (smallest local index first), with the matching slot of the
// mesh corner order, so that sums over corners run in an order fixed by positions.
std::array<int, 3> canonical_slots(const Face& lf) {
  int k = 0;
  if (lf[1] < lf[k]) k = 1;
  if (lf[2] < lf[k]) k = 2;
  return {k, (k + 1) % 3, (k + 2) % 3};
}

int local_face(const DiskMap& d, int mesh_face) {
  auto it = std::lower_bound(d.faces.begin(), d.faces.end(), mesh_face);
  if (it == d.faces.end() || *it != mesh_face) return -1;
  return static_cast<int>(it - d.faces.begin());
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Barycentric coordinates of p w.r.t. triangle (a, b, c) in the plane.
Eigen::Vector3d bary2(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  const double area = cross2(b - a, c - a);
  if (area == 0) return Eigen::Vector3d(-1, -1, -1);
  const double wb = cross2(p - a, c - a) / area, wc = cross2(b - a, p - a) / area;
  return Eigen::Vector3d(1.0 - wb - wc, wb, wc);
}

// Faces outside the circle but enclosed by it (a bump whose top is beyond the radius, a pocket the front
// wrapped around) leave inner boundary loops that are not mesh holes. The complement of the patch splits into
// components; the largest (by face count) is the outside, and the others that touch no mesh border and are
// small (≤ 10 % of the patch's faces) are added. A large one is a protrusion (a leg whose tip is beyond the
// radius): filling it would crush it exponentially in the harmonic plane, so it stays a hole (closed by the
// virtual fan vertex of harmonic_disk_map).
std::vector<int> fill_islands(const Topology& t, const std::vector<int>& comp, std::size_t nf) {
  // Flood fills are capped at the island size limit: the outside (usually most of the mesh) is abandoned as
  // soon as it exceeds the limit, so the cost is O(patch) rather than O(mesh). A fill that meets a face of an
  // abandoned fill is connected to it, hence large too.
  const std::size_t limit = comp.size() / 10;
  std::vector<int> label(nf, -1);  // −2 = patch, ≥ 0 = complement fill id
  for (int g : comp) label[g] = -2;
  std::vector<std::vector<int>> islands;
  std::vector<char> small;  // fill completed within the limit, touching no mesh border
  for (int g0 : comp)
    for (int k0 = 0; k0 < 3; ++k0) {
      const int s = other_face(t, g0, k0);
      if (s < 0 || label[s] != -1) continue;
      const int id = static_cast<int>(islands.size());
      std::vector<int> isl{s};
      std::vector<int> stack{s};
      bool large = false, border = false;
      label[s] = id;
      while (!stack.empty() && !large) {
        const int g = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const int h = other_face(t, g, k);
          if (h < 0) { border = true; continue; }
          if (label[h] == -2 || label[h] == id) continue;
          if (label[h] >= 0) { large = true; break; }  // meets an abandoned fill
          label[h] = id;
          isl.push_back(h);
          stack.push_back(h);
          if (isl.size() > limit) { large = true; break; }
        }
      }
      small.push_back(!large && !border);
      islands.push_back(std::move(isl));
    }
  // Without any large fill, the largest one is the outside (the patch covers most of a component).
  bool any_large = false;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < islands.size(); ++i) {
    if (!small[i] && islands[i].size() > limit) any_large = true;
    if (islands[i].size() > islands[outside].size()) outside = i;
  }
  std::vector<int> out = comp;
  for (std::size_t i = 0; i < islands.size(); ++i)
    if (small[i] && (any_large || i != outside)) out.insert(out.end(), islands[i].begin(), islands[i].end());
  return out;
}

struct PatchWork {
  bool ok = false;
  Patch patch;
  std::vector<double> score;  // per claimed face
};

PatchWork build_patch(const Mesh& m, const Topology& t, const std::vector<geo::SurfacePoint>& seeds,
                      const geo::VoronoiVertex& vv, const PartitionOptions& o, double mean_edge) {
  PatchWork w;
  Patch& P = w.patch;
  P.seeds = vv.seeds;
  P.centroid_face = vv.face;
  // The chapter's centre is the junction face's barycentre; a clipped circle is centred at the equidistant point
  // instead, which does not jump by a face when the surface is re-sampled.
  const geo::SurfacePoint c = o.clip_circles ? vv.equidistant : geo::SurfacePoint{vv.face, Vec3::Constant(1.0 / 3.0)};
  double R = std::max(o.circle_margin, 1.01) * std::max(vv.radius, 1e-12);
  double seed_dist = 0;
  bool have_seed_dist = false;
  for (int attempt = 0; attempt < 10; ++attempt) {
    geo::GeodesicOptions go = o.geodesic;
    // A little beyond R when the circle is clipped: the rim needs the distance at the first vertex outside.
    go.max_distance = o.clip_circles ? std::max(1.25 * R, R + 8 * mean_edge) : R;
    const geo::GeodesicField f = geo::propagate(m, t, {c}, go);
    const std::vector<int> comp = faces_within(m, t, f.distance, R, c.face);
    std::vector<char> in(m.nf(), 0);
    for (int g : comp) in[g] = 1;
    bool seeds_in = true;
    for (int s : vv.seeds) seeds_in = seeds_in && in[seeds[s].face];
    if (!seeds_in) {
      R *= 1.25;
      continue;
    }
    if (!have_seed_dist) {
      for (int s : vv.seeds) {
        const Face& F = m.F[seeds[s].face];
        double ds = 0;
        for (int k = 0; k < 3; ++k) ds = std::max(ds, f.distance[F[k]]);
        seed_dist = std::max(seed_dist, ds);
      }
      have_seed_dist = true;
    }
    // Prefer the patch with its enclosed islands filled (one boundary loop); fall back to the raw one if filling
    // closed a handle.
    const std::vector<int> filled = fill_islands(t, comp, m.nf());
    // If that closes a handle (the circle wraps around a tube), shrink towards the seeds; at the smallest radius
    // accept the raw patch with its inner loops (free boundaries, no bijectivity guarantee; counted in tests).
    DiskMap d = harmonic_disk_map(m, filled, o.harmonic);
    const double Rmin = 1.02 * seed_dist;
    if (!d.ok && R > Rmin * 1.0001) {
      R = std::max(Rmin, 0.85 * R);
      continue;
    }
    const bool of_filled = d.ok;
    if (!d.ok) d = harmonic_disk_map(m, comp, o.harmonic);
    if (!d.ok) return w;
    if (o.clip_circles && of_filled) {
      DiskMap clipped = harmonic_clipped_disk_map(m, t, filled, f.distance, R, o.harmonic);
      if (clipped.bijective()) d = std::move(clipped);
    }
    P.disk = std::move(d);
    P.radius = R;
    break;
  }
  if (!P.disk.ok) return w;
  const DiskMap& d = P.disk;
  for (int k = 0; k < 3; ++k) {
    const geo::SurfacePoint& s = seeds[P.seeds[k]];
    const int lf = local_face(d, s.face);
    if (lf < 0) return w;
    const Face& L = d.local_faces[lf];
    const auto sl = canonical_slots(L);
    Eigen::Vector2d u = Eigen::Vector2d::Zero();
    for (int j : sl) u += s.barycentric[j] * d.uv[L[j]];
    P.corners[k] = u;
  }
  P.corner = cross2(P.corners[1] - P.corners[0], P.corners[2] - P.corners[0]) >= 0 ? std::array<int, 3>{0, 1, 2}
                                                                                      : std::array<int, 3>{0, 2, 1};
  P.bijective = d.flipped == 0;
  const std::vector<Eigen::Vector2d> sv = face_singular_values(m, d);
  const Eigen::Vector2d &a = P.corners[P.corner[0]], &b = P.corners[P.corner[1]], &cc = P.corners[P.corner[2]];
  for (std::size_t i = 0; i < d.faces.size(); ++i) {
    // The pieces of the faces cut by the rim (clip_circles) are not claimed: claims are as without clipping.
    if (d.clipped_face(i)) continue;
    const Face& L = d.local_faces[i];
    const auto sl = canonical_slots(L);
    const Eigen::Vector2d u = (d.uv[L[sl[0]]] + d.uv[L[sl[1]]] + d.uv[L[sl[2]]]) / 3.0;
    const Eigen::Vector3d w3 = bary2(u, a, b, cc);
    if (w3.minCoeff() < 0) continue;
    const double s1 = sv[i].x(), s2 = sv[i].y();
    // A face the disk map crushes (a protrusion — leg, ear — inside the circle) is not really covered: no
    // lattice can follow it. Left unclaimed, it counts as uncovered, so that a virtual seed goes there.
    if (s1 * s2 < o.crushed_area_ratio) continue;
    P.claimed.push_back(d.faces[i]);
    w.score.push_back(s1 > 0 && s2 > 0 ? std::abs(std::log(s1 / s2)) + std::abs(std::log(s1 * s2)) : kInf);
  }
  w.ok = true;
  return w;
}

// Connected components of a face set (face adjacency through edges); each as a sorted list.
std::vector<std::vector<int>> components(const Topology& t, const std::vector<int>& faces, std::vector<char>& member) {
  std::vector<std::vector<int>> out;
  for (int f : faces) member[f] = 1;
  std::vector<char> seen(member.size(), 0);
  for (int f : faces) {
    if (seen[f]) continue;
    std::vector<int> comp{f}, stack{f};
    seen[f] = 1;
    while (!stack.empty()) {
      const int g = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int h = other_face(t, g, k);
        if (h < 0 || seen[h] || !member[h]) continue;
        seen[h] = 1;
        comp.push_back(h);
        stack.push_back(h);
      }
    }
    std::sort(comp.begin(), comp.end());
    out.push_back(std::move(comp));
  }
  for (int f : faces) member[f] = 0;
  return out;
}

struct Attempt {
  Partition part;
  std::vector<int> claim_patch;  // per face, before cleanup: −1 = uncovered
  geo::GeodesicField field;
};

// Circle patches already built in an earlier coverage round: a patch is a function of its Voronoi vertex (face,
// seed triple, radius, equidistant point) and of those seeds' positions only, and adding a virtual seed leaves
// the Voronoi vertices away from it bit-identical, so they are reused instead of recomputed.
using PatchKey = std::tuple<int, int, int, int, double, int, double, double, double>;
using PatchCache = std::map<PatchKey, PatchWork>;
}  // namespace

// Faces inside the circle: every corner within R, connected to the centre's face through edges (depth first).
std::vector<int> faces_within(const Mesh& m, const Topology& t, const std::vector<double>& distance, double R, int face) {
  std::vector<char> mark(m.nf(), 0);
  std::vector<int> comp{face}, stack{face};
  mark[face] = 1;
  auto inside = [&](int g) {
    for (int k = 0; k < 3; ++k)
      if (!(distance[m.F[g][k]] <= R)) return false;
    return true;
  };
  while (!stack.empty()) {
    const int g = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const int h = other_face(t, g, k);
      if (h < 0 || mark[h]) continue;
      mark[h] = 1;
      if (!inside(h)) continue;
      comp.push_back(h);
      stack.push_back(h);
    }
  }
  return comp;
}

struct PartitionCache::Impl {
  PatchCache patches;
};
PartitionCache::PartitionCache() : impl(std::make_unique<Impl>()) {}
PartitionCache::~PartitionCache() = default;

namespace {

PatchKey key_of(const geo::VoronoiVertex& v) {
  return {v.face, v.seeds[0], v.seeds[1], v.seeds[2], v.radius, v.equidistant.face, v.equidistant.barycentric[0],
          v.equidistant.barycentric[1], v.equidistant.barycentric[2]};
}

Attempt run_once(const Mesh& m, const Topology& t, const std::vector<geo::SurfacePoint>& seeds,
                 const PartitionOptions& o, PatchCache& cache) {
  Attempt A;
  Partition& out = A.part;
  out.seeds = seeds;
  geo::GeodesicOptions go = o.geodesic;
  go.max_distance = kInf;
  A.field = geo::propagate(m, t, seeds, go);
  const std::vector<geo::VoronoiVertex> vvs = geo::voronoi_vertices(m, A.field);
  std::vector<PatchWork> work(vvs.size());
  std::vector<std::size_t> todo;
  const double mean_edge = o.clip_circles ? mean_edge_length(m) : 0.0;
  for (std::size_t i = 0; i < vvs.size(); ++i) {
    auto it = cache.find(key_of(vvs[i]));
    if (it != cache.end()) work[i] = it->second;
    else todo.push_back(i);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t j = r.begin(); j < r.end(); ++j) work[todo[j]] = build_patch(m, t, seeds, vvs[todo[j]], o, mean_edge);
  });
  for (std::size_t i : todo) cache.emplace(key_of(vvs[i]), work[i]);
  // Patches in Voronoi-vertex order (sorted by seed triple, then position); drop failures.
  std::vector<std::vector<double>> scores;
  for (PatchWork& w : work) {
    if (!w.ok) { ++out.failed_patches; continue; }
    out.patches.push_back(std::move(w.patch));
    scores.push_back(std::move(w.score));
  }
  const int np = static_cast<int>(out.patches.size());
  // Merge (step 4): each claimed face to the least distorted claim; `skip` patches claim nothing.
  const auto compete = [&](const std::vector<char>& skip) {
    std::vector<double> best(m.nf(), kInf);
    std::vector<int> owner(m.nf(), -1);
    for (int p = 0; p < np; ++p) {
      if (!skip.empty() && skip[p]) continue;
      const auto& cl = out.patches[p].claimed;
      for (std::size_t i = 0; i < cl.size(); ++i)
        if (owner[cl[i]] < 0 || scores[p][i] < best[cl[i]]) { best[cl[i]] = scores[p][i]; owner[cl[i]] = p; }
    }
    return owner;
  };
  std::vector<int> owner = compete({});
  A.claim_patch = owner;
  for (std::size_t f = 0; f < m.nf(); ++f) out.uncovered_faces += owner[f] < 0;
  // Slivers (min_claim_share): four near-cocircular seeds give two Voronoi vertices close together, and one of
  // their curved triangles is a sliver of its circle patch, claiming a few faces which it keeps or loses to its
  // neighbours (the merge above, then drop_remnants) by margins that rounding decides — a similarity of the
  // marked bunny-libigl gave one patch more in 3 of 7 trials. Its claim is small either way, so the faces are
  // merged again without it. The measure is the patch's own (claim / circle patch area), not relative to the
  // other patches, so that a cut elsewhere does not change it. Coverage (the virtual seeds) still counts the
  // sliver's claim: its few faces are not an uncovered region, and the virtual seeds, hence the rest of the
  // partition, stay those without the rule.
  if (o.min_claim_share > 0 && np > 0) {
    std::vector<char> sliver(np, 0);
    for (int p = 0; p < np; ++p) {
      double claim = 0, disk = 0;
      for (int f : out.patches[p].claimed) claim += face_area(m, f);
      for (int f : out.patches[p].disk.faces) disk += face_area(m, f);
      sliver[p] = claim < o.min_claim_share * disk;
      out.sliver_patches += sliver[p];
    }
    if (out.sliver_patches > 0) owner = compete(sliver);
  }
  // Each patch keeps its largest connected piece (area, then lexicographically smallest barycentre).
  std::vector<std::vector<int>> pf(np);
  for (std::size_t f = 0; f < m.nf(); ++f)
    if (owner[f] >= 0) pf[owner[f]].push_back(static_cast<int>(f));
  std::vector<char> member(m.nf(), 0);
  for (int p = 0; p < np; ++p) {
    auto comps = components(t, pf[p], member);
    if (comps.size() <= 1) continue;
    std::size_t keep = 0;
    double keep_area = -1;
    Vec3 keep_min;
    for (std::size_t c = 0; c < comps.size(); ++c) {
      double area = 0;
      Vec3 mn = Vec3::Constant(kInf);
      bool first = true;
      for (int f : comps[c]) {
        area += face_area(m, f);
        const Vec3 b = barycentre(m, f);
        if (first || position_less(b, mn)) mn = b;
        first = false;
      }
      if (area > keep_area || (area == keep_area && position_less(mn, keep_min))) {
        keep = c;
        keep_area = area;
        keep_min = mn;
      }
    }
    for (std::size_t c = 0; c < comps.size(); ++c)
      if (c != keep)
        for (int f : comps[c]) owner[f] = -1;
  }
  // Remaining faces join the nearest patch: Dijkstra over faces, key (distance, patch), lexicographic.
  std::vector<Vec3> bc(m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) bc[f] = barycentre(m, static_cast<int>(f));
  const auto fill = [&] {
    std::vector<double> dist(m.nf(), kInf);
    using Item = std::tuple<double, int, int>;  // distance, patch, face
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    for (std::size_t f = 0; f < m.nf(); ++f)
      if (owner[f] >= 0) {
        dist[f] = 0;
        q.emplace(0.0, owner[f], static_cast<int>(f));
      }
    while (!q.empty()) {
      const auto [d, p, f] = q.top();
      q.pop();
      if (d != dist[f] || p != owner[f]) continue;
      for (int k = 0; k < 3; ++k) {
        const int g = other_face(t, f, k);
        if (g < 0) continue;
        const double nd = d + (bc[g] - bc[f]).norm();
        if (nd < dist[g] || (nd == dist[g] && p < owner[g])) {
          dist[g] = nd;
          owner[g] = p;
          q.emplace(nd, p, g);
        }
      }
    }
  };
  fill();
  // Remnants: a curved triangle that lost most of its claim to less distorted neighbours keeps a few faces that
  // do not reach one of its seeds (farther from it than the piece is wide). No lattice drawn between its seeds
  // can follow such a piece (its corners would be dragged 1–3 % of the diagonal across the surface), so its faces
  // join their neighbours as above and the triangle is dropped.
  if (o.drop_remnants) {
    std::vector<std::vector<int>> pf(np);
    for (std::size_t f = 0; f < m.nf(); ++f)
      if (owner[f] >= 0) pf[owner[f]].push_back(static_cast<int>(f));
    bool any = false;
    for (int p = 0; p < np; ++p) {
      if (pf[p].empty()) continue;
      Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
      for (int f : pf[p])
        for (int v : m.F[f]) { lo = lo.cwiseMin(m.V[v]); hi = hi.cwiseMax(m.V[v]); }
      double reach = 0;
      for (int s : out.patches[p].seeds) {
        const Vec3 x = geo::position(m, seeds[s]);
        double r = kInf;
        for (int f : pf[p])
          for (int v : m.F[f]) r = std::min(r, (m.V[v] - x).norm());
        reach = std::max(reach, r);
      }
      if (reach > (hi - lo).norm()) {
        for (int f : pf[p]) owner[f] = -1;
        any = true;
      }
    }
    if (any) fill();
  }
  // Drop curved triangles left without faces (all their claims lost to less distorted neighbours).
  {
    std::vector<int> count(np, 0), renum(np, -1);
    for (std::size_t f = 0; f < m.nf(); ++f)
      if (owner[f] >= 0) ++count[owner[f]];
    std::vector<Patch> kept;
    for (int p = 0; p < np; ++p) {
      if (count[p] == 0) { ++out.failed_patches; continue; }
      renum[p] = static_cast<int>(kept.size());
      kept.push_back(std::move(out.patches[p]));
    }
    out.patches = std::move(kept);
    for (std::size_t f = 0; f < m.nf(); ++f)
      if (owner[f] >= 0) owner[f] = renum[owner[f]];
  }
  out.face_patch = owner;
  for (auto& P : out.patches) P.faces.clear();
  for (std::size_t f = 0; f < m.nf(); ++f) {
    if (owner[f] >= 0) out.patches[owner[f]].faces.push_back(static_cast<int>(f));
    else ++out.unassigned_faces;
  }
  return A;
}

// Boundary placement of a curved triangle on its interfaces (see finalize). loop: outer boundary, CCW. Each
// loop edge is labelled with the patch across it (−1: mesh border); side k's interface is the longest run of
// edges labelled P.edge_neighbor[k]. Refused (false) when a side has no neighbour or interface, or when a
// junction between two interfaces is longer than half the shortest interface.
bool place_on_interfaces(const Mesh& m, const Topology& t, const std::vector<int>& owner, int p, const Patch& P,
                         const std::vector<int>& loop, std::vector<Eigen::Vector2d>& uv,
                         std::array<Eigen::Vector2d, 3>& corner_uv, std::array<int, 3>& corner_vertex) {
  const int n = static_cast<int>(loop.size());
  if (n < 3) return false;
  for (int k = 0; k < 3; ++k)
    if (P.edge_neighbor[k] < 0) return false;
  if (P.edge_neighbor[0] == P.edge_neighbor[1] || P.edge_neighbor[1] == P.edge_neighbor[2] ||
      P.edge_neighbor[0] == P.edge_neighbor[2])
    return false;
  std::vector<int> lab(n, -1);
  std::vector<double> len(n);
  for (int i = 0; i < n; ++i) {
    const int a = loop[i], b = loop[(i + 1) % n];
    len[i] = (m.V[a] - m.V[b]).norm();
    const std::array<int, 2> key{std::min(a, b), std::max(a, b)};
    auto it = std::lower_bound(t.edges.begin(), t.edges.end(), key);
    if (it == t.edges.end() || *it != key) return false;
    const auto& ef = t.edge_faces[it - t.edges.begin()];
    for (int g : {ef[0], ef[1]})
      if (g >= 0 && owner[g] != p) lab[i] = owner[g];
  }
  // Longest cyclic run of each side's label: start edge and edge count.
  std::array<int, 3> start{-1, -1, -1}, count{0, 0, 0};
  std::array<double, 3> run_len{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const int q = P.edge_neighbor[k];
    int first = -1;  // an edge not labelled q, so that runs do not wrap unseen
    for (int i = 0; i < n; ++i)
      if (lab[i] != q) { first = i; break; }
    if (first < 0) return false;
    for (int j = 1; j <= n; ++j) {
      const int i = (first + j) % n;
      if (lab[i] != q || lab[(i - 1 + n) % n] == q) continue;  // run starts at i
      int c = 0;
      double l = 0;
      while (lab[(i + c) % n] == q && c < n) { l += len[(i + c) % n]; ++c; }
      if (l > run_len[k]) { run_len[k] = l; start[k] = i; count[k] = c; }
    }
    if (start[k] < 0) return false;
  }
  // Sides in loop order.
  std::array<int, 3> ord{0, 1, 2};
  std::sort(ord.begin(), ord.end(), [&](int x, int y) { return start[x] < start[y]; });
  const double shortest = std::min({run_len[0], run_len[1], run_len[2]});
  std::array<Eigen::Vector2d, 3> T;
  for (int j = 0; j < 3; ++j) {
    const double th = std::numbers::pi / 2 + 2.0 * std::numbers::pi * j / 3.0;
    T[j] = Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  uv.assign(n, Eigen::Vector2d::Zero());
  for (int j = 0; j < 3; ++j) {
    const int k = ord[j], kn = ord[(j + 1) % 3];
    // Interface k from T_j to T_{j+1}, by arc length.
    double s = 0;
    for (int c = 0; c <= count[k]; ++c) {
      const int i = (start[k] + c) % n;
      uv[i] = (1.0 - s / run_len[k]) * T[j] + (s / run_len[k]) * T[(j + 1) % 3];
      if (c < count[k]) s += len[i];
    }
    // Junction from the end of interface k to the start of interface kn: collapsed onto T_{j+1}.
    const int end = (start[k] + count[k]) % n;
    double jl = 0;
    for (int i = end; i != start[kn]; i = (i + 1) % n) {
      uv[i] = T[(j + 1) % 3];
      jl += len[i];
    }
    uv[start[kn]] = T[(j + 1) % 3];
    if (jl > 0.5 * shortest) return false;
    // The seed at this junction is the one sides k and kn share, i.e. neither k nor kn.
    const int seed_slot = 3 - k - kn;
    corner_uv[seed_slot] = T[(j + 1) % 3];
    corner_vertex[seed_slot] = loop[start[kn]];
  }
  return true;
}

// Final parameterization of the curved triangles and their side neighbours (after the coverage rounds).
void finalize(const Mesh& m, const Topology& t, Partition& out, const PartitionOptions& o) {
  const int nk = static_cast<int>(out.patches.size());
  const std::vector<int>& owner = out.face_patch;
  const std::vector<geo::SurfacePoint>& seeds = out.seeds;
  // Neighbour across each side: the patch holding the same two seeds that shares the most mesh edges with it.
  {
    std::map<std::pair<int, int>, int> shared;  // (p, q) → mesh edges between them
    for (std::size_t f = 0; f < m.nf(); ++f) {
      const int p = owner[f];
      if (p < 0) continue;
      for (int k = 0; k < 3; ++k) {
        const int g = other_face(t, static_cast<int>(f), k);
        if (g >= 0 && owner[g] >= 0 && owner[g] != p) ++shared[{p, owner[g]}];
      }
    }
    for (const auto& [pq, cnt] : shared) {
      Patch& P = out.patches[pq.first];
      const Patch& Q = out.patches[pq.second];
      for (int k = 0; k < 3; ++k) {
        const int a = P.seeds[(k + 1) % 3], b = P.seeds[(k + 2) % 3];
        const bool has = (Q.seeds[0] == a || Q.seeds[1] == a || Q.seeds[2] == a) &&
                         (Q.seeds[0] == b || Q.seeds[1] == b || Q.seeds[2] == b);
        if (!has) continue;
        if (P.edge_neighbor[k] < 0 || cnt > P.edge_count[k]) {  // ties: lower index (map order)
          P.edge_neighbor[k] = pq.second;
          P.edge_count[k] = cnt;
        }
      }
    }
  }
  // Final parameterization of each curved triangle: its own faces mapped onto the triangle (§8.3.3), corners at
  // the patch's boundary vertices nearest to its seeds. The regular lattice then covers exactly the faces the
  // partition gave the patch (no lattice over a neighbour's faces, no face without lattice), and the lattice
  // points of a side lie on the boundary curve the patch shares with its neighbour. Patches whose faces do not
  // form a disk keep the circle patch's map.
  std::vector<Vec3> seed_pos(seeds.size());
  for (std::size_t s = 0; s < seeds.size(); ++s) seed_pos[s] = geo::position(m, seeds[s]);
  tbb::parallel_for(tbb::blocked_range<int>(0, nk, 1), [&](const tbb::blocked_range<int>& r) {
    for (int p = r.begin(); p < r.end(); ++p) {
      Patch& P = out.patches[p];
      P.circle = std::move(P.disk);
      P.disk = P.circle;  // replaced below by the triangle map when it exists
      if (o.triangle_maps) {
        // Boundary vertices of the patch (vertices of edges whose other face belongs elsewhere or to nobody).
        std::vector<int> bnd;
        for (int f : P.faces)
          for (int k = 0; k < 3; ++k) {
            const int g = other_face(t, f, k);
            if (g >= 0 && owner[g] == p) continue;
            const int e = t.face_edges[f][k];
            bnd.push_back(t.edges[e][0]);
            bnd.push_back(t.edges[e][1]);
          }
        std::sort(bnd.begin(), bnd.end());
        bnd.erase(std::unique(bnd.begin(), bnd.end()), bnd.end());
        std::array<int, 3> cv{-1, -1, -1};
        for (int k = 0; k < 3; ++k) {
          const Vec3& q = seed_pos[P.seeds[k]];
          double bd = kInf;
          for (int v : bnd) {
            const double dv = (m.V[v] - q).squaredNorm();
            if (cv[k] < 0 || dv < bd || (dv == bd && position_less(m.V[v], m.V[cv[k]]))) { bd = dv; cv[k] = v; }
          }
        }
        std::array<Eigen::Vector2d, 3> cuv;
        // Takes a triangle map that succeeded, with its corner vertices and their uv (`cuv`, filled by the map).
        // `corners` by reference: it is read after the map has filled it.
        auto adopt = [&](DiskMap&& d, const std::array<int, 3>& corners) {
          if (!d.ok) return;
          P.disk = std::move(d);
          P.triangle_map = true;
          P.corner_vertex = corners;
          for (int k = 0; k < 3; ++k) P.corners[k] = cuv[k];
          P.corner = cross2(P.corners[1] - P.corners[0], P.corners[2] - P.corners[0]) >= 0 ? std::array<int, 3>{0, 1, 2}
                                                                                              : std::array<int, 3>{0, 2, 1};
          P.bijective = P.disk.flipped == 0;
        };
        // Preferred: sides = the interfaces with the three neighbours (so two neighbours parameterize the same
        // polyline by arc length and their lattice rows agree), the short junction runs between interfaces
        // collapsed onto the triangle's vertices.
        {
          std::array<int, 3> jv{-1, -1, -1};
          const BoundaryPlacer place = [&](const std::vector<int>& loop, std::vector<Eigen::Vector2d>& uv) {
            return place_on_interfaces(m, t, owner, p, P, loop, uv, cuv, jv);
          };
          adopt(harmonic_boundary_map(m, P.faces, place, o.harmonic), jv);
        }
        if (!P.triangle_map && cv[0] >= 0) adopt(harmonic_triangle_map(m, P.faces, cv, cuv, o.harmonic), cv);
      }
      // Distortion over the final faces, in the map the lattice goes through.
      const std::vector<Eigen::Vector2d> sv = face_singular_values(m, P.disk);
      double wsum = 0, ang = 0, area = 0;
      for (int f : P.faces) {
        const int lf = local_face(P.disk, f);
        // Degenerate boundary ears (zero uv area, σ2 ≈ 0 by construction) carry no lattice: not counted.
        if (lf < 0 || !(sv[lf].y() > 1e-9 * sv[lf].x())) continue;
        const double a = face_area(m, f), s1 = sv[lf].x(), s2 = sv[lf].y();
        wsum += a;
        ang += a * s1 / s2;
        area += a * std::max(s1 * s2, 1.0 / (s1 * s2));
      }
      P.angle_distortion = wsum > 0 ? ang / wsum : kInf;
      P.area_distortion = wsum > 0 ? area / wsum : kInf;
    }
  });
}

}  // namespace

Partition partition(const Mesh& m, const Topology& t, const std::vector<geo::SurfacePoint>& seeds,
                    const PartitionOptions& o) {
  PartitionCache cache;
  return partition(m, t, seeds, o, cache);
}

Partition partition(const Mesh& m, const Topology& t, const std::vector<geo::SurfacePoint>& seeds,
                    const PartitionOptions& o, PartitionCache& reuse) {
  if (t.face_edges.size() != m.nf()) throw std::invalid_argument("partition: topology does not match the mesh");
  if (!(o.circle_margin > 1.0)) throw std::invalid_argument("partition: circle_margin must be > 1");
  if (!(o.cover_radius_percent >= 0) || !std::isfinite(o.cover_radius_percent))
    throw std::invalid_argument("partition: cover_radius_percent must be >= 0");
  std::vector<geo::SurfacePoint> cur = seeds;
  if (o.cover_radius_percent > 0 && m.nf() > 0) {
    geo::GeodesicOptions g = o.geodesic;
    g.max_distance = kInf;
    cur = geo::add_virtual_seeds(m, t, seeds, o.cover_radius_percent / 100.0 * principal_diagonal(m), g);
  }
  PatchCache& cache = reuse.impl->patches;
  const double total_area = surface_area(m);
  // Option: a virtual seed that does not shrink the largest uncovered region (by ≥ 5 %) is withdrawn and the
  // rounds stop (the region is one the neighbouring circles cannot claim; further rounds only cost time).
  Attempt prev;
  double prev_area = kInf;
  for (int round = 0;; ++round) {
    Attempt A = run_once(m, t, cur, o, cache);
    A.part.virtual_seeds = static_cast<int>(cur.size() - seeds.size());
    // Largest uncovered region (area; ties by smallest barycentre).
    std::vector<int> unc;
    for (std::size_t f = 0; f < m.nf(); ++f)
      if (A.claim_patch[f] < 0) unc.push_back(static_cast<int>(f));
    std::vector<char> member(m.nf(), 0);
    const auto comps = components(t, unc, member);
    // Regions by decreasing area (ties by their smallest face index, a function of positions only after the
    // geodesic stage's canonical ordering of equal keys).
    std::vector<std::pair<double, const std::vector<int>*>> regions;
    for (const auto& c : comps) {
      double a = 0;
      for (int f : c) a += face_area(m, f);
      regions.emplace_back(a, &c);
    }
    std::stable_sort(regions.begin(), regions.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    const double best_area = regions.empty() ? 0.0 : regions[0].first;
    if (o.withdraw_unproductive_seeds && round > 0 && best_area > 0.95 * prev_area) {
      finalize(m, t, prev.part, o);
      return std::move(prev.part);
    }
    const double threshold = 0.01 * o.virtual_region_percent * total_area;
    if (round >= o.max_virtual_rounds || best_area <= threshold) {
      finalize(m, t, A.part, o);
      return std::move(A.part);
    }
    // One virtual seed per large region (at most virtual_seeds_per_round), each at the region's vertex farthest
    // from all seeds (chapter: "virtual geodesic circles centred at the farthest point").
    for (std::size_t ri = 0; ri < regions.size() && static_cast<int>(ri) < std::max(1, o.virtual_seeds_per_round); ++ri) {
      if (regions[ri].first <= threshold) break;
      int vbest = -1;
      for (int f : *regions[ri].second)
        for (int k = 0; k < 3; ++k) {
          const int v = m.F[f][k];
          const double dv = A.field.distance[v], db = vbest < 0 ? -1 : A.field.distance[vbest];
          if (vbest < 0 || dv > db || (dv == db && position_less(m.V[v], m.V[vbest]))) vbest = v;
        }
      cur.push_back(geo::vertex_point(m, t, vbest));
    }
    prev = std::move(A);
    prev_area = best_area;
  }
}

PatchTopology patch_topology(const Mesh& m, const std::vector<int>& faces) {
  PatchTopology pt;
  std::vector<std::array<int, 2>> e;
  std::vector<int> vs;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F[f][k], b = m.F[f][(k + 1) % 3];
      e.push_back({std::min(a, b), std::max(a, b)});
      vs.push_back(a);
    }
  std::sort(vs.begin(), vs.end());
  vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
  std::sort(e.begin(), e.end());
  std::vector<std::array<int, 2>> bnd;
  long ne = 0;
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j] == e[i]) ++j;
    ++ne;
    if (j - i == 1) bnd.push_back(e[i]);
    i = j;
  }
  pt.euler = static_cast<long>(vs.size()) - ne + static_cast<long>(faces.size());
  // Boundary loops = components of the boundary-edge graph (union–find on vertex ranks).
  auto rank = [&](int v) { return static_cast<int>(std::lower_bound(vs.begin(), vs.end(), v) - vs.begin()); };
  std::vector<int> parent(vs.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> onb(vs.size(), 0);
  for (const auto& b : bnd) {
    const int x = rank(b[0]), y = rank(b[1]);
    onb[x] = onb[y] = 1;
    parent[find(x)] = find(y);
  }
  for (std::size_t i = 0; i < vs.size(); ++i)
    if (onb[i] && find(static_cast<int>(i)) == static_cast<int>(i)) ++pt.boundary_loops;
  return pt;
}

UVLocator::UVLocator(const DiskMap& d) : d_(d) {
  n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(d.local_faces.size()) / 2.0)));
  lo_ = -1.0 - 1e-9;
  cell_ = (2.0 + 2e-9) / n_;
  grid_.assign(static_cast<std::size_t>(n_) * n_, {});
  auto cl = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - lo_) / cell_)), 0, n_ - 1); };
  for (std::size_t i = 0; i < d.local_faces.size(); ++i) {
    const Face& f = d.local_faces[i];
    // Faces of (near) zero uv area — the ears and junctions a triangle map squeezes onto its sides — carry no
    // lattice point: their barycentric coordinates are ratios of rounding errors.
    const auto sl = canonical_slots(f);
    if (std::abs(cross2(d.uv[f[sl[1]]] - d.uv[f[sl[0]]], d.uv[f[sl[2]]] - d.uv[f[sl[0]]])) <= 1e-12) continue;
    double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    for (int k = 0; k < 3; ++k) {
      x0 = std::min(x0, d.uv[f[k]].x()); x1 = std::max(x1, d.uv[f[k]].x());
      y0 = std::min(y0, d.uv[f[k]].y()); y1 = std::max(y1, d.uv[f[k]].y());
    }
    for (int gx = cl(x0); gx <= cl(x1); ++gx)
      for (int gy = cl(y0); gy <= cl(y1); ++gy) grid_[gx * n_ + gy].push_back(static_cast<int>(i));
  }
}

int UVLocator::locate(const Eigen::Vector2d& p, Eigen::Vector3d& bary) const {
  auto cl = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - lo_) / cell_)), 0, n_ - 1); };
  const int cx = cl(p.x()), cy = cl(p.y());
  int best = -1;
  double best_min = -kInf;
  std::array<int, 3> best_key{};
  for (int ring = 0; ring <= 2 && best_min < -1e-12; ++ring) {
    for (int gx = std::max(0, cx - ring); gx <= std::min(n_ - 1, cx + ring); ++gx)
      for (int gy = std::max(0, cy - ring); gy <= std::min(n_ - 1, cy + ring); ++gy) {
        for (int i : grid_[gx * n_ + gy]) {
          // Evaluated in canonical corner rotation, ties (a point on a shared edge) broken by the sorted local
          // vertex triple: the result is a function of positions only, not of face indices or rotations.
          const Face& f = d_.local_faces[i];
          const auto sl = canonical_slots(f);
          const Eigen::Vector3d bc = bary2(p, d_.uv[f[sl[0]]], d_.uv[f[sl[1]]], d_.uv[f[sl[2]]]);
          const double mn = bc.minCoeff();
          std::array<int, 3> key{f[0], f[1], f[2]};
          std::sort(key.begin(), key.end());
          if (best < 0 || mn > best_min || (mn == best_min && key < best_key)) {
            best_min = mn;
            best = i;
            best_key = key;
            for (int j = 0; j < 3; ++j) bary[sl[j]] = bc[j];
          }
        }
      }
  }
  if (best >= 0 && best_min < 0) {  // outside every face (on the rim): clamp into the best face
    for (int k = 0; k < 3; ++k) bary[k] = std::max(bary[k], 0.0);
    bary /= bary.sum();
  }
  return best;
}

Vec3 map_to_surface(const Mesh& m, const DiskMap& d, const UVLocator& loc, const Eigen::Vector2d& p) {
  Eigen::Vector3d b;
  const int lf = loc.locate(p, b);
  if (lf < 0) throw std::runtime_error("map_to_surface: uv point outside the disk map");
  const Face& L = d.local_faces[lf];
  const auto sl = canonical_slots(L);
  Vec3 x = Vec3::Zero();
  for (int j : sl) x += b[j] * d.point(m, L[j]);
  return x;
}

void write_partition_ply(const std::string& path, const Mesh& m, const Partition& p) {
  std::vector<RGB> fc(m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) fc[f] = colormap_category(p.face_patch[f]);
  write_ply(path, m, {}, fc);
}

void write_delaunay_edges_ply(const std::string& path, const Mesh& m, const Partition& p, int samples) {
  samples = std::max(samples, 1);
  // Edge (a, b) → the less distorted patch containing it, and the corner slots of a and b there.
  std::map<std::pair<int, int>, std::tuple<double, int, int, int>> best;
  for (int i = 0; i < static_cast<int>(p.patches.size()); ++i) {
    const Patch& P = p.patches[i];
    const double score = P.angle_distortion * P.area_distortion;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) {
        const auto key = std::make_pair(P.seeds[a], P.seeds[b]);
        auto it = best.find(key);
        if (it == best.end() || score < std::get<0>(it->second)) best[key] = {score, i, a, b};
      }
  }
  std::vector<Vec3> pts;
  std::vector<std::array<int, 2>> edges;
  std::vector<RGB> colors;
  for (const auto& [key, val] : best) {
    const Patch& P = p.patches[std::get<1>(val)];
    const UVLocator loc(P.disk);
    const Eigen::Vector2d ua = P.corners[std::get<2>(val)], ub = P.corners[std::get<3>(val)];
    const int base = static_cast<int>(pts.size());
    for (int s = 0; s <= samples; ++s) {
      const double tt = static_cast<double>(s) / samples;
      pts.push_back(map_to_surface(m, P.disk, loc, (1 - tt) * ua + tt * ub));
      colors.push_back(RGB{{230, 40, 40}});
      if (s > 0) edges.push_back({base + s - 1, base + s});
    }
  }
  write_edges_ply(path, pts, edges, colors);
}

void write_patches_csv(const std::string& path, const Partition& p) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error("write_patches_csv: cannot open " + path);
  os << "face,patch\n";
  for (std::size_t f = 0; f < p.face_patch.size(); ++f) os << f << ',' << p.face_patch[f] << '\n';
}

void write_partition_summary(const std::string& path, const Partition& p) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error("write_partition_summary: cannot open " + path);
  int nonbij = 0;
  for (const Patch& P : p.patches) nonbij += !P.bijective;
  os << "seeds: " << p.seeds.size() << "\nvirtual_seeds: " << p.virtual_seeds << "\npatches: " << p.patches.size()
     << "\nfailed_patches: " << p.failed_patches << "\nsliver_patches: " << p.sliver_patches << "\nuncovered_faces: " << p.uncovered_faces
     << "\nunassigned_faces: " << p.unassigned_faces << "\nnon_bijective_patches: " << nonbij << '\n';
}

}  // namespace umbi::partition
