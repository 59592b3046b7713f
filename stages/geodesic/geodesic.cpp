// Fronts from surface seeds: circular-unfolding fast marching, the chapter's bottleneck-chord front and
// Dijkstra on edges, all in one label-setting (or, with re-opening, label-correcting) queue; then the
// Voronoi labelling of faces, Voronoi vertices, adjacency and farthest-point coverage. See geodesic.hpp.
#include "geodesic/geodesic.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace umbi::geodesic {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Strict lexicographic order on positions: the geometric tie-breaker that does not depend on indices.
bool lex_less(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

double sum3_sorted(double a, double b, double c) {
  // Sorted before summing so that the result does not depend on the face's vertex rotation.
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return (a + b) + c;
}

void check_inputs(const Mesh& m, const Topology& t) {
  if (t.face_edges.size() != m.nf() || t.vv_offset.size() != m.nv() + 1 || t.vf_offset.size() != m.nv() + 1)
    throw std::invalid_argument("geodesic: topology does not match the mesh (" + std::to_string(m.nv()) + " vertices, " +
                                std::to_string(m.nf()) + " faces)");
}

struct Entry {
  double d;
  int seed;
  int v;
};
struct EntryGreater {
  bool operator()(const Entry& a, const Entry& b) const {
    if (a.d != b.d) return a.d > b.d;
    if (a.seed != b.seed) return a.seed > b.seed;
    return a.v > b.v;
  }
};

// Circular (point-source) update of C from A and B (chapter §8.3.1 front, re-centred per triangle): unfold the
// virtual source S with |SA| = dA, |SB| = dB into the plane of ABC on the far side of AB; C gets |SC| if the
// segment SC crosses AB, +inf otherwise (the edge relaxations then apply). Exact on planar meshes.
double circular_update(const Vec3& pa, double da, const Vec3& pb, double db, const Vec3& pc) {
  // Fixed operand order (by distance, then position) so that the result does not depend on which of the
  // two was accepted first or on the face's vertex order.
  const Vec3* A = &pa;
  const Vec3* B = &pb;
  if (db < da || (db == da && lex_less(pb, pa))) {
    std::swap(A, B);
    std::swap(da, db);
  }
  const Vec3 e = *B - *A;
  const double c = e.norm();
  if (!(c > 0)) return kInf;
  const Vec3 w = pc - *A;
  const double cx = w.dot(e) / c;
  const double cy = w.cross(e).norm() / c;
  if (!(cy > 0)) return kInf;
  const double sx = (da * da - db * db + c * c) / (2 * c);
  const double sy2 = da * da - sx * sx;
  if (!(sy2 >= 0)) return kInf;  // dA, dB, |AB| violate the triangle inequality: no consistent source
  const double sy = -std::sqrt(sy2);
  const double tcross = -sy / (cy - sy);
  const double x = sx + tcross * (cx - sx);
  if (x < 0 || x > c) return kInf;
  return std::hypot(cx - sx, cy - sy);
}

// Distance of seed s extended from vertex u (of seed s, distance du) to vertex v through their common face.
double extend(Method method, const Mesh& m, const GeodesicField& f, int s, int u, int v) {
  if (method == Method::bottleneck_chord) return std::max(f.distance[u], (m.V[v] - f.seed_position[s]).norm());
  return f.distance[u] + (m.V[v] - m.V[u]).norm();
}

// d_s at the three corners of face fi: taken from the vertex itself where it carries s, else extended from the
// face's s-vertices (the nearest one).
void seed_corner_distances(const Mesh& m, const GeodesicField& f, int fi, int s, double e[3]) {
  const Face& F = m.F[fi];
  for (int k = 0; k < 3; ++k) {
    if (f.vertex_seed[F[k]] == s) {
      e[k] = f.distance[F[k]];
      continue;
    }
    e[k] = kInf;
    for (int j = 0; j < 3; ++j)
      if (f.vertex_seed[F[j]] == s) e[k] = std::min(e[k], extend(f.method, m, f, s, F[j], F[k]));
  }
}

// Interpolated distance of seed s at the barycentre of face fi: mean over the three corners of d_s.
double seed_at_barycentre(const Mesh& m, const GeodesicField& f, int fi, int s) {
  double e[3];
  seed_corner_distances(m, f, fi, s, e);
  return sum3_sorted(e[0], e[1], e[2]) / 3.0;
}

// The point of face fi where the three seeds' linearly interpolated distances are equal: w with Σ w = 1 and
// Σ w_k (d_a − d_b)_k = Σ w_k (d_a − d_c)_k = 0. Returns false when the system is singular or a distance is
// unknown; `outside` receives how far the solution is outside the face (0 inside), and w (barycentric, in the
// face's corner order) the solution clamped into the face.
bool equidistant_point(const Mesh& m, const GeodesicField& f, int fi, const std::array<int, 3>& seeds, Vec3& w, double& outside) {
  double e[3][3];
  for (int i = 0; i < 3; ++i) {
    seed_corner_distances(m, f, fi, seeds[i], e[i]);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(e[i][k])) return false;
  }
  // Solved with the corners in position order (order[j] = corner slot), so that the rounding does not depend on
  // the face's corner rotation or on vertex indices (the `reorder` attack).
  std::array<int, 3> order{0, 1, 2};
  const Face& F = m.F[fi];
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lex_less(m.V[F[a]], m.V[F[b]]); });
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j) {
    const int k = order[j];
    A(0, j) = e[0][k] - e[1][k];
    A(1, j) = e[0][k] - e[2][k];
    A(2, j) = 1.0;
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
  if (!lu.isInvertible()) return false;
  const Vec3 ws = lu.solve(Vec3(0, 0, 1));
  if (!ws.allFinite()) return false;
  outside = std::max(0.0, -ws.minCoeff());
  const Vec3 wc = ws.cwiseMax(0.0);
  for (int j = 0; j < 3; ++j) w[order[j]] = wc[j] / ((wc[0] + wc[1]) + wc[2]);
  return true;
}

void label_faces(const Mesh& m, GeodesicField& f) {
  f.face_seed.assign(m.nf(), -1);
  for (std::size_t fi = 0; fi < m.nf(); ++fi) {
    const Face& F = m.F[fi];
    const int l0 = f.vertex_seed[F[0]], l1 = f.vertex_seed[F[1]], l2 = f.vertex_seed[F[2]];
    if (l0 == l1 && l1 == l2) {
      f.face_seed[fi] = l0;
      continue;
    }
    int best = -1;
    double best_d = kInf;
    for (int s : {l0, l1, l2}) {
      if (s < 0) continue;
      const double d = seed_at_barycentre(m, f, static_cast<int>(fi), s);
      if (best < 0 || d < best_d || (d == best_d && s < best)) {
        best = s;
        best_d = d;
      }
    }
    f.face_seed[fi] = best;
  }
}

// Vertices that belong to at least one face (the only ones a front can reach or a seed can sit on).
bool has_face(const Topology& t, int v) { return t.vf_offset[v + 1] > t.vf_offset[v]; }

// The next farthest-point seed: an unreached vertex (lexicographically smallest position) if there is one,
// else the vertex of largest distance (ties: smallest position). Returns −1 if the mesh has no face vertex.
int farthest_vertex(const Mesh& m, const Topology& t, const GeodesicField& f, double* dist_out) {
  int best = -1;
  double best_d = -1;
  for (int v = 0; v < static_cast<int>(m.nv()); ++v) {
    if (!has_face(t, v)) continue;
    const double d = f.distance[v];
    if (best < 0 || d > best_d || (d == best_d && lex_less(m.V[v], m.V[best]))) {
      best = v;
      best_d = d;
    }
  }
  if (dist_out) *dist_out = best_d;
  return best;
}

}  // namespace

const char* method_name(Method m) {
  switch (m) {
    case Method::fast_marching: return "fast_marching";
    case Method::bottleneck_chord: return "bottleneck_chord";
    case Method::dijkstra: return "dijkstra";
  }
  return "?";
}

SurfacePoint vertex_point(const Mesh& m, const Topology& t, int v) {
  if (v < 0 || static_cast<std::size_t>(v) >= m.nv())
    throw std::invalid_argument("geodesic::vertex_point: vertex " + std::to_string(v) + " out of range");
  if (t.vf_offset.size() != m.nv() + 1) throw std::invalid_argument("geodesic::vertex_point: topology does not match the mesh");
  if (!has_face(t, v)) throw std::invalid_argument("geodesic::vertex_point: vertex " + std::to_string(v) + " has no face");
  // The incident face is chosen by similarity invariants (largest area, then angle at v, then edge lengths),
  // then by its corners' positions (sorted, lexicographically smallest), not by its index: callers that use
  // the face itself (the partition locates seeds by their face, and grows a circle until the seeds' faces are
  // inside) then see the same point after a relabelling of the mesh. Invariants first because a lexicographic
  // order of positions is not kept by a rotation: a virtual seed then sat in another face after an RST attack,
  // and a circle patch needed one growth step more (bunny-libigl marked, BlindRoundTrip). Faces tied on all
  // three (up to rounding) fall back on the positions.
  SurfacePoint p;
  const auto key = [&](int f) {
    std::array<Vec3, 3> c{m.V[m.F[f][0]], m.V[m.F[f][1]], m.V[m.F[f][2]]};
    std::sort(c.begin(), c.end(), lex_less);
    return c;
  };
  // Similarity invariants of an incident face, compared in turn up to rounding (relative 1e-9): its area, its
  // angle at v, the sum of its squared edge lengths. Congruent faces around a vertex (subdivided or regular
  // meshes) tie on area up to rounding, which a rotation changes; the angle at v usually tells them apart.
  const auto invariants = [&](int f) {
    int k = 0;
    while (m.F[f][k] != v) ++k;
    const Vec3& o = m.V[m.F[f][k]];
    const Vec3 a = m.V[m.F[f][(k + 1) % 3]] - o, b = m.V[m.F[f][(k + 2) % 3]] - o;
    const double n = a.cross(b).norm();
    return std::array<double, 3>{n, std::atan2(n, a.dot(b)), a.squaredNorm() + b.squaredNorm() + (a - b).squaredNorm()};
  };
  // −1: x first, +1: y first, 0: tied up to rounding.
  const auto compare = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    for (int i = 0; i < 3; ++i) {
      const double tol = 1e-9 * std::max(std::abs(x[i]), std::abs(y[i]));
      if (x[i] > y[i] + tol) return -1;
      if (y[i] > x[i] + tol) return 1;
    }
    return 0;
  };
  const auto less_key = [&](const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
    for (int k = 0; k < 3; ++k) {
      if (lex_less(a[k], b[k])) return true;
      if (lex_less(b[k], a[k])) return false;
    }
    return false;
  };
  p.face = t.vf[t.vf_offset[v]];
  std::array<double, 3> best_inv = invariants(p.face);
  std::array<Vec3, 3> best = key(p.face);
  for (int i = t.vf_offset[v] + 1; i < t.vf_offset[v + 1]; ++i) {
    const int f = t.vf[i];
    const std::array<double, 3> inv = invariants(f);
    const int c = compare(inv, best_inv);
    if (c > 0) continue;
    const std::array<Vec3, 3> k = key(f);
    if (c < 0 || less_key(k, best)) { best = k; best_inv = inv; p.face = f; }
  }
  p.barycentric.setZero();
  for (int k = 0; k < 3; ++k)
    if (m.F[p.face][k] == v) p.barycentric[k] = 1.0;
  return p;
}

Vec3 position(const Mesh& m, const SurfacePoint& p) {
  if (p.face < 0 || static_cast<std::size_t>(p.face) >= m.nf())
    throw std::invalid_argument("geodesic::position: face " + std::to_string(p.face) + " out of range");
  const Face& F = m.F[p.face];
  int o[3] = {0, 1, 2};
  std::sort(o, o + 3, [&](int a, int b) { return lex_less(m.V[F[a]], m.V[F[b]]); });
  return (p.barycentric[o[0]] * m.V[F[o[0]]] + p.barycentric[o[1]] * m.V[F[o[1]]]) + p.barycentric[o[2]] * m.V[F[o[2]]];
}

SurfacePoint closest_surface_point(const Mesh& m, const Vec3& q) {
  if (m.nf() == 0) throw std::invalid_argument("geodesic::closest_surface_point: mesh has no face");
  SurfacePoint best;
  double best_d2 = kInf;
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const Vec3 &a = m.V[m.F[f][0]], &b = m.V[m.F[f][1]], &c = m.V[m.F[f][2]];
    Vec3 bc;
    const double d2q = (closest_point_on_triangle(q, a, b, c, &bc) - q).squaredNorm();
    if (d2q < best_d2) {
      best_d2 = d2q;
      best.face = static_cast<int>(f);
      best.barycentric = bc;
    }
  }
  return best;
}

namespace {

// Validated, normalised copy of a seed (barycentric clamped to ≥ 0 and summed in a rotation-invariant order).
SurfacePoint checked_seed(const Mesh& m, SurfacePoint s, std::size_t i) {
  if (s.face < 0 || static_cast<std::size_t>(s.face) >= m.nf())
    throw std::invalid_argument("geodesic::propagate: seed " + std::to_string(i) + " has face " + std::to_string(s.face) +
                                " out of range [0, " + std::to_string(m.nf()) + ")");
  if (!s.barycentric.allFinite())
    throw std::invalid_argument("geodesic::propagate: seed " + std::to_string(i) + " has non-finite barycentric coordinates");
  s.barycentric = s.barycentric.cwiseMax(0.0);
  const double sum = sum3_sorted(s.barycentric[0], s.barycentric[1], s.barycentric[2]);
  if (!(sum > 0)) throw std::invalid_argument("geodesic::propagate: seed " + std::to_string(i) + " has zero barycentric coordinates");
  s.barycentric /= sum;
  return s;
}

// The queue of fronts over one field. propagate() starts it empty; the farthest-point loops warm-start it from
// the previous field and add one seed (its front takes over every vertex it reaches first, the other fronts are
// not re-run), which costs the new cell instead of the whole mesh.
class Front {
 public:
  Front(const Mesh& m, const Topology& t, const GeodesicOptions& o, GeodesicField& f)
      : m_(m), t_(t), o_(o), f_(f), final_(m.nv(), 0), reopen_count_(m.nv(), 0), fmm_(o.method == Method::fast_marching) {}

  // Warm start: every reached vertex is final.
  void freeze_reached() {
    for (std::size_t v = 0; v < m_.nv(); ++v) final_[v] = f_.vertex_seed[v] >= 0;
  }
  // Adds seed sp (already checked) as index f.seed_position.size(); its face's vertices get the exact
  // straight-line distance (the seed's own triangle is planar).
  void add_seed(const SurfacePoint& sp, bool takes_over) {
    const int i = static_cast<int>(f_.seed_position.size());
    f_.seed_position.push_back(position(m_, sp));
    if (takes_over) warm_seed_ = i;
    for (int k = 0; k < 3; ++k) {
      const int v = m_.F[sp.face][k];
      relax(v, (m_.V[v] - f_.seed_position[i]).norm(), i);
    }
  }
  void run() {
    while (!heap_.empty()) {
      const Entry e = heap_.top();
      heap_.pop();
      if (final_[e.v] || e.d != f_.distance[e.v] || e.seed != f_.vertex_seed[e.v]) continue;  // stale entry
      final_[e.v] = 1;
      const int v = e.v, s = e.seed;
      const Vec3& pv = m_.V[v];
      // All updates of this pop are computed from the state at the pop, then applied: a re-opening applied
      // in between would otherwise change which triangles count as known, depending on the face order.
      pending_.clear();
      for (int k = t_.vv_offset[v]; k < t_.vv_offset[v + 1]; ++k) {
        const int u = t_.vv[k];
        if (o_.method == Method::bottleneck_chord)
          pending_.push_back({u, std::max(e.d, (m_.V[u] - f_.seed_position[s]).norm())});
        else pending_.push_back({u, e.d + (m_.V[u] - pv).norm()});
      }
      if (fmm_)
        for (int k = t_.vf_offset[v]; k < t_.vf_offset[v + 1]; ++k) {
          const Face& F = m_.F[t_.vf[k]];
          int a = -1, b = -1;
          for (int c = 0; c < 3; ++c)
            if (F[c] != v) (a < 0 ? a : b) = F[c];
          if (a < 0 || b < 0) continue;  // degenerate face repeating v
          // A triangle update needs the two known vertices on the same front (seed).
          if (final_[a] && f_.vertex_seed[a] == s)
            pending_.push_back({b, circular_update(pv, e.d, m_.V[a], f_.distance[a], m_.V[b])});
          if (final_[b] && f_.vertex_seed[b] == s)
            pending_.push_back({a, circular_update(pv, e.d, m_.V[b], f_.distance[b], m_.V[a])});
        }
      for (const auto& [u, d] : pending_) relax(u, d, s);
    }
  }

 private:
  void relax(int v, double d, int s) {
    if (!(d <= o_.max_distance)) return;
    if (!(d < f_.distance[v] || (d == f_.distance[v] && s < f_.vertex_seed[v]))) return;
    if (final_[v]) {
      // A warm-started seed takes over any vertex it reaches first. Otherwise only fast marching re-opens,
      // and only for a real improvement (not a rounding-level one).
      const bool take_over = s == warm_seed_ && f_.vertex_seed[v] != s;
      if (!take_over) {
        if (!(fmm_ && o_.reopen && d < f_.distance[v] * (1.0 - o_.reopen_tolerance) && reopen_count_[v] < o_.max_reopen))
          return;
        ++reopen_count_[v];
        ++f_.reopened;
      }
      final_[v] = 0;
    }
    f_.distance[v] = d;
    f_.vertex_seed[v] = s;
    heap_.push({d, s, v});
  }

  const Mesh& m_;
  const Topology& t_;
  const GeodesicOptions& o_;
  GeodesicField& f_;
  std::vector<char> final_;
  std::vector<int> reopen_count_;
  bool fmm_;
  int warm_seed_ = -1;
  std::priority_queue<Entry, std::vector<Entry>, EntryGreater> heap_;
  std::vector<std::pair<int, double>> pending_;
};

GeodesicField run_fronts(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds, const GeodesicOptions& o) {
  check_inputs(m, t);
  if (!(o.max_distance > 0)) throw std::invalid_argument("geodesic::propagate: max_distance must be > 0");
  GeodesicField f;
  f.method = o.method;
  f.distance.assign(m.nv(), kInf);
  f.vertex_seed.assign(m.nv(), -1);
  f.seed_position.reserve(seeds.size());
  std::vector<SurfacePoint> sp;
  for (std::size_t i = 0; i < seeds.size(); ++i) sp.push_back(checked_seed(m, seeds[i], i));
  Front front(m, t, o, f);
  for (const SurfacePoint& s : sp) front.add_seed(s, false);
  front.run();
  return f;
}

// Adds one seed to a field without re-running the others (farthest-point loops); face labels not updated.
void add_seed_warm(const Mesh& m, const Topology& t, const GeodesicOptions& o, GeodesicField& f, const SurfacePoint& s) {
  Front front(m, t, o, f);
  front.freeze_reached();
  front.add_seed(checked_seed(m, s, f.seed_position.size()), true);
  front.run();
}

}  // namespace

GeodesicField propagate(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds,
                        const GeodesicOptions& o) {
  GeodesicField f = run_fronts(m, t, seeds, o);
  label_faces(m, f);
  return f;
}

GeodesicField dijkstra(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds) {
  GeodesicOptions o;
  o.method = Method::dijkstra;
  return propagate(m, t, seeds, o);
}

std::vector<VoronoiVertex> voronoi_vertices(const Mesh& m, const GeodesicField& field) {
  if (field.vertex_seed.size() != m.nv()) throw std::invalid_argument("geodesic::voronoi_vertices: field does not match the mesh");
  struct Cand {
    std::array<int, 3> seeds;
    int face;
    double spread, radius;
  };
  std::vector<Cand> cands;
  for (std::size_t fi = 0; fi < m.nf(); ++fi) {
    const Face& F = m.F[fi];
    std::array<int, 3> l = {field.vertex_seed[F[0]], field.vertex_seed[F[1]], field.vertex_seed[F[2]]};
    if (l[0] < 0 || l[1] < 0 || l[2] < 0 || l[0] == l[1] || l[1] == l[2] || l[0] == l[2]) continue;
    std::sort(l.begin(), l.end());
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = seed_at_barycentre(m, field, static_cast<int>(fi), l[k]);
    const double lo = std::min({d[0], d[1], d[2]}), hi = std::max({d[0], d[1], d[2]});
    cands.push_back({l, static_cast<int>(fi), hi - lo, sum3_sorted(d[0], d[1], d[2]) / 3.0});
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    return a.seeds != b.seeds ? a.seeds < b.seeds : a.face < b.face;
  });
  std::vector<VoronoiVertex> out;
  auto shares_vertex = [&](int f, int g) {
    for (int a : m.F[f])
      for (int b : m.F[g])
        if (a == b) return true;
    return false;
  };
  for (std::size_t i = 0; i < cands.size();) {
    std::size_t j = i;
    while (j < cands.size() && cands[j].seeds == cands[i].seeds) ++j;
    // Faces of one triple that touch (through a vertex, transitively) are one junction: union-find.
    const std::size_t g = j - i;
    std::vector<std::size_t> parent(g);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (std::size_t a = 0; a < g; ++a)
      for (std::size_t b = a + 1; b < g; ++b)
        if (shares_vertex(cands[i + a].face, cands[i + b].face)) parent[find(a)] = find(b);
    std::map<std::size_t, std::size_t> rep;  // root → best member
    for (std::size_t a = 0; a < g; ++a) {
      const std::size_t r = find(a);
      auto it = rep.find(r);
      if (it == rep.end()) rep[r] = a;
      else {
        const Cand &x = cands[i + a], &y = cands[i + it->second];
        if (x.spread < y.spread || (x.spread == y.spread && x.face < y.face)) it->second = a;
      }
    }
    // Each junction's equidistant point: where the three seeds' interpolated distances are equal, in the junction
    // face that holds it (or lies nearest to holding it; ties by spread, then face index).
    struct Equidistant {
      std::size_t member;  // the candidate whose face holds it
      double outside;
      Vec3 w;
    };
    std::map<std::size_t, Equidistant> exact;  // junction root → its best equidistant point
    for (std::size_t a = 0; a < g; ++a) {
      Equidistant e{a, 0, Vec3::Zero()};
      if (!equidistant_point(m, field, cands[i + a].face, cands[i + a].seeds, e.w, e.outside)) continue;
      auto [it, fresh] = exact.emplace(find(a), e);
      const Cand &x = cands[i + a], &y = cands[i + it->second.member];
      if (!fresh && (e.outside < it->second.outside ||
                     (e.outside == it->second.outside &&
                      (x.spread < y.spread || (x.spread == y.spread && x.face < y.face)))))
        it->second = e;
    }
    for (const auto& [r, a] : rep) {
      const Cand& c = cands[i + a];
      const Face& F = m.F[c.face];
      Vec3 p[3] = {m.V[F[0]], m.V[F[1]], m.V[F[2]]};
      std::sort(p, p + 3, lex_less);
      VoronoiVertex v{c.face, ((p[0] + p[1]) + p[2]) / 3.0, c.seeds, c.radius, {c.face, Vec3::Constant(1.0 / 3.0)}};
      if (auto it = exact.find(r); it != exact.end() && it->second.outside <= kVoronoiOutside)
        v.equidistant = {cands[i + it->second.member].face, it->second.w};
      out.push_back(v);
    }
    i = j;
  }
  std::sort(out.begin(), out.end(), [](const VoronoiVertex& a, const VoronoiVertex& b) {
    return a.seeds != b.seeds ? a.seeds < b.seeds : lex_less(a.position, b.position);
  });
  return out;
}

std::vector<VoronoiEdge> voronoi_adjacency(const Mesh& m, const Topology& t, const GeodesicField& field) {
  check_inputs(m, t);
  if (field.vertex_seed.size() != m.nv()) throw std::invalid_argument("geodesic::voronoi_adjacency: field does not match the mesh");
  struct Crossing {
    int a, b;
    double len;
  };
  std::vector<Crossing> xs;
  for (const auto& e : t.edges) {
    int a = field.vertex_seed[e[0]], b = field.vertex_seed[e[1]];
    if (a < 0 || b < 0 || a == b) continue;
    if (a > b) std::swap(a, b);
    xs.push_back({a, b, (m.V[e[0]] - m.V[e[1]]).norm()});
  }
  // Sorted by (a, b, length) so that the sums do not depend on the edge (vertex index) order.
  std::sort(xs.begin(), xs.end(), [](const Crossing& x, const Crossing& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.len < y.len;
  });
  std::vector<VoronoiEdge> out;
  for (const Crossing& x : xs) {
    if (out.empty() || out.back().a != x.a || out.back().b != x.b) out.push_back({x.a, x.b, 0, 0.0});
    ++out.back().crossing_edges;
    out.back().length += x.len;
  }
  return out;
}

std::vector<SurfacePoint> add_virtual_seeds(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds,
                                            double max_radius, const GeodesicOptions& o) {
  if (!(max_radius > 0) || !std::isfinite(max_radius))
    throw std::invalid_argument("geodesic::add_virtual_seeds: max_radius must be positive and finite, got " +
                                std::to_string(max_radius));
  GeodesicOptions oo = o;
  oo.max_distance = kInf;  // coverage is judged on the full field
  std::vector<SurfacePoint> out = seeds;
  // Farthest points from a warm-started field (each new front only re-runs its own cell); coverage is then
  // confirmed on a full propagate of all seeds, the field the caller will use, and the loop resumes from that
  // field in the rare case where the two differ enough to leave a vertex beyond max_radius.
  GeodesicField f = run_fronts(m, t, out, oo);
  bool full = true;
  for (std::size_t guard = 0; guard <= 2 * m.nv(); ++guard) {
    double d = 0;
    const int v = farthest_vertex(m, t, f, &d);
    if (v < 0) return out;
    if (d <= max_radius) {
      if (full) return out;
      f = run_fronts(m, t, out, oo);
      full = true;
      continue;
    }
    out.push_back(vertex_point(m, t, v));
    add_seed_warm(m, t, oo, f, out.back());
    full = false;
  }
  throw std::runtime_error("geodesic::add_virtual_seeds: coverage did not converge");
}

std::vector<SurfacePoint> farthest_point_samples(const Mesh& m, const Topology& t, int k, const SurfacePoint& first,
                                                 const GeodesicOptions& o) {
  if (k < 1) throw std::invalid_argument("geodesic::farthest_point_samples: k must be >= 1, got " + std::to_string(k));
  GeodesicOptions oo = o;
  oo.max_distance = kInf;
  std::vector<SurfacePoint> out = {first};
  GeodesicField f = run_fronts(m, t, out, oo);
  while (static_cast<int>(out.size()) < k) {
    double d = 0;
    const int v = farthest_vertex(m, t, f, &d);
    if (v < 0 || d <= 0) break;  // every vertex is a sample already
    out.push_back(vertex_point(m, t, v));
    add_seed_warm(m, t, oo, f, out.back());
  }
  return out;
}

}  // namespace umbi::geodesic
