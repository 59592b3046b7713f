// Normal-cycle curvature tensor, eq. 8.4, with exact clipping of edges and triangles by the ball B.
//
// Speed: one bounding-volume hierarchy per mesh over the triangles; every interior edge with β ≠ 0 is owned by
// one of its two faces, so a node's precomputed sums (Σ β|e| ē ēᵀ of the edges it owns and Σ area of its
// triangles) cover both halves of eq. 8.4 in a single traversal. A node entirely inside the ball adds its sums,
// one entirely outside is skipped, and only the triangles and edges actually cut by the sphere are clipped.
// The hierarchy does not depend on the radius, so it is built once and serves every scale (§8.2.4). Vertices
// are taken in compact clusters of kClusterSize (median splits) that share the upper levels of the traversal.
//
// Measured on bunny00 (one thread, process CPU, perf): 14.1 s for all 15 scales before the three changes
// below, 10.0 s after, 2/3 of it in the 8–32 % scales. Over the 15 scales ~67M (vertex, triangle) pairs are
// clipped exactly (~1 % of them turn out empty) and ~250M leaf boxes tested. The changes: (1) an exact
// rejection of triangles whose corners are all outside (TriCorners::gap; the axis-aligned box test let the
// whole band beside the sphere through to clipping), −14 %; (2) a series for the small arc angles instead of
// libm's atan2 (arc_atan2, 11 % of the samples before); (3) the per-vertex pass leaf-major over clusters of
// 16 (each leaf's triangles are reused from cache by the whole cluster), −10–15 %; clusters of 32 are slower.
// Earlier, with vertex-major loops: leaves of 2 or 8 and clusters of 1/4/16 were neutral (±5 %).
//
// Second round (horse, 48.5k vertices, the whole umbilics stage ~0.65× its earlier time, bench_curvature on
// bunny00 ~0.6×; measured against the previous version in alternation on a loaded machine, process CPU):
// (4) the leaf box test of a cluster's vertices two at a time in SSE2 lanes (D2 below), −12 % at 16 %;
// (5) cut_triangle_far, the clip of a triangle cut by a sphere wider than itself from its corners' distances,
// without projection or arc tangent: the general clip and its atan2 were 50 % of the 16 % scale, −20–25 %;
// it is exact like the general clip but rounds differently, so the tensors moved by ≤ 1.2e-13 relative
// (every per-scale count and the selected umbilics of bunny00 and horse unchanged); (6) leaves of ≤ 8
// triangles (5–6 after the median splits, 2–3 before): −8 % now that the leaf test is cheap; (7) each leaf's
// distinct corners stored once, so a vertex computes a corner distance once per leaf, not once per triangle,
// and an exact all-inside / all-outside test per leaf from them, −1–5 %; (8) compact clusters (median splits
// instead of runs of the Morton curve), −4 %; (9) the per-face set-up in parallel and permuted in place.
// Tried and dropped: clusters of 8 or 32 (±3 %), leaves of ~12 (+5 %), both crossings' roots in one SSE2
// register (no gain), branch-free weights for the inside triangles (+7 %), AVX2 (−3 %, not worth a second
// code path). What remains at 16 %: ~40 % cut_triangle_far (675 cut triangles per vertex, each needing two
// roots and the segment: three square roots and three divisions), ~15 % leaf tests, ~30 % the per-triangle
// classification of the ambiguous leaves, the rest traversal and sums.
//
// Third round (horse, one thread, process CPU, min of 3 alternating runs on a shared machine): (10) the
// leaf-level outcome of each cluster vertex (box inside / straddling / outside) and the class of each triangle of
// an ambiguous leaf (inside / possibly cut / missed) taken as bit masks and visited by set bit: the outcome
// changes from one vertex or triangle to the next, and the branch per item was mispredicted often, −5 % at 16 %.
// Same terms in the same order: the tensors are bit for bit those of before. Tried and dropped: the far clips of
// a whole leaf and cluster batched two per SSE2 register (+30 %: the extra pass and its records cost more than
// the lanes save), the far clip written branch-free (+8 %), adding the edge terms without the frac > 0 test (±0).
#include "curvature/curvature.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <emmintrin.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace umbi::curvature {

std::vector<double> CurvatureOptions::default_scales() {
  // s(t)_i = t·2^i·s0, s0 = 0.01 % of the diagonal, i = 1..5, t ∈ {1, 10, 100} (§8.2.4).
  std::vector<double> s;
  for (double t : {1.0, 10.0, 100.0})
    for (int i = 1; i <= 5; ++i) s.push_back(t * std::ldexp(1.0, i) * 0.01);
  std::sort(s.begin(), s.end());
  return s;
}

std::vector<double> absolute_radii(const CurvatureOptions& o, double diagonal) {
  std::vector<double> r;
  r.reserve(o.scales_percent.size());
  for (double p : o.scales_percent) {
    if (!(p > 0) || !std::isfinite(p))
      throw std::invalid_argument("curvature: scale " + std::to_string(p) + " % is not a positive number");
    r.push_back(p * 0.01 * diagonal);
  }
  return r;
}

double curvature_index(double kmin, double kmax) {
  // atan2 with a non-negative second argument is atan(y/x) where x > 0, ±π/2 at umbilics (x = 0) and 0 for
  // the flat umbilic 0/0, whose index is then 1/2 (neither elliptic nor hyperbolic).
  const double pi = 3.14159265358979323846;
  return 0.5 - std::atan2(kmin + kmax, std::max(0.0, kmax - kmin)) / pi;
}

// ---------------------------------------------------------------------------------------------------------
// Exact clipping primitives.

double segment_ball_fraction(const Vec3& a, const Vec3& b, const Vec3& c, double r) {
  // |a + t(b − a) − c|² = r²: t² A + 2 t B + C = 0; the segment part inside is [t0, t1] ∩ [0, 1].
  const Vec3 d = b - a, f = a - c;
  const double A = d.squaredNorm(), B = f.dot(d), C = f.squaredNorm() - r * r;
  if (A <= 0) return 0.0;
  const double disc = B * B - A * C;
  if (disc <= 0) return 0.0;
  const double s = std::sqrt(disc);
  const double t0 = std::max(0.0, (-B - s) / A), t1 = std::min(1.0, (-B + s) / A);
  return t1 > t0 ? t1 - t0 : 0.0;
}

namespace {

// Signed area of disk(0, ρ) ∩ triangle(0, a, b), all in the plane with unit normal n (positive when a→b turns
// counter-clockwise about n). The segment is split at the circle: inside pieces contribute the triangle
// (0, q0, q1), outside pieces the circular sector between their end rays.
inline double wedge_disk_area(const Vec3& a, const Vec3& b, const Vec3& n, double rho2) {
  auto sector = [&](const Vec3& u, const Vec3& v) { return 0.5 * rho2 * std::atan2(n.dot(u.cross(v)), u.dot(v)); };
  const Vec3 d = b - a;
  const double A = d.squaredNorm();
  if (A <= 0) return 0.0;
  const double B = a.dot(d), C = a.squaredNorm() - rho2;
  const double disc = B * B - A * C;
  if (disc <= 0) return sector(a, b);
  const double s = std::sqrt(disc);
  const double t0 = (-B - s) / A, t1 = (-B + s) / A;
  if (t1 <= 0 || t0 >= 1) return sector(a, b);
  const double u0 = std::max(t0, 0.0), u1 = std::min(t1, 1.0);
  const Vec3 q0 = a + u0 * d, q1 = a + u1 * d;
  double area = 0.5 * n.dot(q0.cross(q1));
  if (u0 > 0) area += sector(a, q0);
  if (u1 < 1) area += sector(q1, b);
  return area;
}

// Triangle ∩ ball with the unit normal n of the triangle given (precomputed by the hierarchy).
inline double triangle_ball_area_n(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& n, const Vec3& c,
                                   double r) {
  const double h = n.dot(c - p0);
  const double rho2 = r * r - h * h;
  if (rho2 <= 0) return 0.0;
  const Vec3 p = c - h * n;  // centre of the disk in the triangle's plane
  const Vec3 a = p0 - p, b = p1 - p, e = p2 - p;
  const double area = wedge_disk_area(a, b, n, rho2) + wedge_disk_area(b, e, n, rho2) + wedge_disk_area(e, a, n, rho2);
  return std::max(0.0, area);
}

}  // namespace

double triangle_ball_area(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& c, double r) {
  const Vec3 cr = (p1 - p0).cross(p2 - p0);
  const double l = cr.norm();
  if (!(l > 0)) return 0.0;
  return triangle_ball_area_n(p0, p1, p2, cr / l, c, r);
}

Eigen::Matrix3d edge_tensor(const Vec3& a, const Vec3& b, double beta) {
  // β|e| ē ēᵀ = (β/|e|) (b − a)(b − a)ᵀ.
  const Vec3 d = b - a;
  const double l = d.norm();
  if (!(l > 0)) return Eigen::Matrix3d::Zero();
  return (beta / l) * (d * d.transpose());
}

// ---------------------------------------------------------------------------------------------------------
// Principal frame.

PrincipalFrame principal_frame(const Eigen::Matrix3d& T, const Vec3& nref_in) {
  PrincipalFrame out;
  Vec3 nref = nref_in;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T);
  const Eigen::Vector3d lam = es.eigenvalues();  // ascending
  const Eigen::Matrix3d E = es.eigenvectors();
  if (!(nref.squaredNorm() > 0)) nref = E.col(0);  // no reference: fall back to any eigenvector
  nref.normalize();
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (std::abs(E.col(j).dot(nref)) > std::abs(E.col(k).dot(nref))) k = j;
  const double scale = lam.cwiseAbs().maxCoeff();
  Vec3 n = Vec3::Zero();
  int members = 0;
  for (int j = 0; j < 3; ++j)
    if (j == k || std::abs(lam[j] - lam[k]) <= kNormalDegeneracy * scale) {
      n += E.col(j).dot(nref) * E.col(j);
      ++members;
    }
  if (members == 1 || !(n.squaredNorm() > 1e-24)) n = E.col(k);
  n.normalize();
  if (n.dot(nref) < 0) n = -n;
  // Tangent basis (u, w) and the 2×2 restriction of T' to the tangent plane. When the normal is an eigenvector
  // these are exactly T's other two eigenpairs; otherwise the restriction is the tangential part of T'.
  Vec3 u = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
  u = (u - u.dot(n) * n).normalized();
  const Vec3 w = n.cross(u);
  const double a = u.dot(T * u), b = u.dot(T * w), c = w.dot(T * w);
  // Eigen-decomposition of [[a, b], [b, c]] in closed form.
  const double mid = 0.5 * (a + c), half = std::hypot(0.5 * (a - c), b);
  const double lhi = mid + half, llo = mid - half;
  // Eigenvector of lhi: angle θ with tan 2θ = 2b / (a − c).
  const double theta = 0.5 * std::atan2(2.0 * b, a - c);
  const Vec3 ehi = std::cos(theta) * u + std::sin(theta) * w;  // eigenvector of the larger eigenvalue
  // Larger eigenvalue ↔ κmax but its eigenvector is the direction of MINIMUM curvature (see the header).
  out.kmax = lhi;
  out.kmin = llo;
  out.dmin = ehi.normalized();
  out.normal = n;
  out.dmax = out.dmin.cross(n).normalized();  // so that dmin = n × dmax
  return out;
}

void analyse(CurvatureField& f, const std::vector<Vec3>& nref) {
  const std::size_t nv = f.tensor.size();
  f.kmin.assign(nv, 0.0);
  f.kmax.assign(nv, 0.0);
  f.dmin.assign(nv, Vec3::UnitY());
  f.dmax.assign(nv, Vec3::UnitX());
  f.normal.assign(nv, Vec3::UnitZ());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 512), [&](const tbb::blocked_range<std::size_t>& rg) {
    for (std::size_t v = rg.begin(); v != rg.end(); ++v) {
      if (!f.area.empty() && !(f.area[v] > 0)) continue;
      const PrincipalFrame p = principal_frame(f.tensor[v], nref[v]);
      f.kmin[v] = p.kmin;
      f.kmax[v] = p.kmax;
      f.dmin[v] = p.dmin;
      f.dmax[v] = p.dmax;
      f.normal[v] = p.normal;
    }
  });
}

// ---------------------------------------------------------------------------------------------------------
// Hierarchy.

namespace {

using Sym = std::array<double, 6>;  // xx, xy, xz, yy, yz, zz

inline Sym to_sym(const Eigen::Matrix3d& M) { return {M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2)}; }
inline void add(Sym& s, const Sym& x) {
  for (int i = 0; i < 6; ++i) s[i] += x[i];
}
inline void add(Sym& s, const Sym& x, double w) {
  for (int i = 0; i < 6; ++i) s[i] += w * x[i];
}

// The traversal touches node boxes and triangle corners for every vertex but the sums and edge tensors only
// where a node or triangle is inside or cut, so hot and cold data live in separate arrays.
struct NodeBox {
  float lo[3], hi[3];  // AABB rounded outwards to float: every inside/outside decision stays conservative
  int first = 0;       // leaf: first triangle; inner: index of the left child (right = first + 1)
  int count = 0;       // leaf: number of triangles; 0 for inner nodes
};
struct NodeSums {
  Sym tensor{};        // Σ of owned edge tensors below
  double area = 0;     // Σ of triangle areas below
};
struct TriCorners {
  Vec3 p[3];
  // Exact rejection of a triangle whose corners are all outside the ball: for p = Σ λ_i p_i in the triangle,
  // |p − c|² = Σ λ_i |p_i − c|² − Σ_{i<j} λ_i λ_j |p_i − p_j|² ≥ min_i |p_i − c|² − max_ij |p_i − p_j|²/3
  // (Σ_{i<j} λ_i λ_j ≤ 1/3), so min_i |p_i − c|² − gap > r² proves the triangle misses the ball. At radii of
  // many edges this rejects nearly every triangle beside the sphere, which an axis-aligned box test does not.
  double gap = 0;  // max_ij |p_i − p_j|² / 3, rounded up
};
struct TriData {
  // Fields in order of use: a triangle inside the ball reads the first cache line only.
  double area = 0;     // full area
  Sym edges_sum{};     // Σ of the owned edges' full tensors
  unsigned owned = 0;  // bit k: this triangle owns the edge opposite corner k
  Vec3 n{0, 0, 0};     // unit normal (zero for a degenerate triangle)
  Sym edge[3]{};       // full β|e| ē ēᵀ of the owned edge opposite corner k (zero when not owned)
};

// Two doubles in one SSE2 register (GCC/Clang vector extension): lane-wise IEEE operations, so each lane
// rounds exactly like the scalar code it replaces.
typedef double D2 __attribute__((vector_size(16)));
// std::max(a, b) lane by lane, with the same operand order (b when a < b, else a).
inline D2 vmax(D2 a, D2 b) { return a < b ? b : a; }
inline D2 vmin(D2 a, D2 b) { return b < a ? b : a; }
inline D2 load2(const double* p) {  // two consecutive doubles, any alignment
  D2 x;
  std::memcpy(&x, p, sizeof(D2));
  return x;
}

constexpr int kLeafSize = 8;
constexpr std::size_t kClusterSize = 16;  // vertices sharing one traversal (see at_radius)

#ifdef UMBI_CURV_STATS
}  // namespace
std::atomic<long> stat_nodes{0}, stat_tri_clips{0}, stat_inside_nodes{0};
namespace {
#define UMBI_STAT(x) stat_##x.fetch_add(1, std::memory_order_relaxed)
#else
#define UMBI_STAT(x) (void)0
#endif

// atan2(y, x), with a series for the small angles that dominate at large radii (an arc across one triangle
// subtends ~ edge/ρ): for x > 0 and |y| ≤ x/8, atan(t) = t − t³/3 + … − t¹⁵/15 with t = y/x leaves a relative
// error below t¹⁶/17 < 4e-16, i.e. rounding. libm's atan2 was 11 % of the whole stage.
inline double arc_atan2(double y, double x) {
  if (x > 0 && std::abs(y) <= 0.125 * x) {
    const double t = y / x, u = t * t;
    const double p = 1.0 - u * (1.0 / 3 - u * (1.0 / 5 - u * (1.0 / 7 - u * (1.0 / 9 - u * (1.0 / 11 - u * (1.0 / 13 - u * (1.0 / 15)))))));
    return t * p;
  }
  return std::atan2(y, x);
}

// Area of triangle ∩ ball for a triangle cut by the sphere, walking the boundary of the (convex) intersection:
// straight pieces along the triangle's edges and one circular arc per exit→entry pair. Same value as the
// per-edge wedge decomposition of triangle_ball_area (tested to agree) with one atan2 per arc instead of one
// per outside piece of every edge.
// frac[j] receives |e ∩ B|/|e| for the edge from corner j to corner j+1 (the crossings are the same parameters
// as in 3D: |x − c|² = |x − pc|² + h² along the edge).
inline double cut_triangle_area(const TriCorners& tc, const TriData& td, const Vec3& c, double r, double frac[3]) {
  const Vec3& n = td.n;
  const double h = n.dot(c - tc.p[0]);
  const double rho2 = r * r - h * h;
  frac[0] = frac[1] = frac[2] = 0.0;
  if (rho2 <= 0) return 0.0;  // the plane, hence the triangle and its edges, is out of reach
  const Vec3 pc = c - h * n;
  const Vec3 a[3] = {tc.p[0] - pc, tc.p[1] - pc, tc.p[2] - pc};
  bool in[3];
  for (int k = 0; k < 3; ++k) in[k] = a[k].squaredNorm() <= rho2;
  // Boundary sequence of the intersection: corners inside, entry and exit points, in triangle order.
  Vec3 q[9];
  int kind[9];  // 0 corner, 1 entry, 2 exit
  int edge_of[9];
  int nq = 0, crossings = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec3& u = a[k];
    const Vec3& w = a[(k + 1) % 3];
    if (in[k]) {
      q[nq] = u;
      kind[nq] = 0;
      edge_of[nq++] = k;
    }
    if (in[k] && in[(k + 1) % 3]) {
      frac[k] = 1.0;
      continue;
    }
    const Vec3 d = w - u;
    const double A = d.squaredNorm(), B = u.dot(d);
    // Both ends outside: the chord [t0, t1] lies inside the edge only if t0 = (−B − s)/A > 0 and
    // t1 = (−B + s)/A < 1, impossible (rounding being monotone) when B ≥ 0 or −B ≥ A; such edges, the
    // common case beside a large sphere, skip the square root and the divisions.
    if (!in[k] && !in[(k + 1) % 3] && (B >= 0 || -B >= A)) continue;
    const double C = u.squaredNorm() - rho2;
    const double disc = B * B - A * C;
    if (in[k] != in[(k + 1) % 3]) {
      // Exactly one crossing (convexity of the disk).
      const double s = std::sqrt(std::max(0.0, disc));
      const double t = std::clamp(in[k] ? (-B + s) / A : (-B - s) / A, 0.0, 1.0);
      frac[k] = in[k] ? t : 1.0 - t;
      q[nq] = u + t * d;
      kind[nq] = in[k] ? 2 : 1;
      edge_of[nq++] = k;
      ++crossings;
    } else if (disc > 0) {
      const double s = std::sqrt(disc);
      const double t0 = (-B - s) / A, t1 = (-B + s) / A;
      if (t0 > 0 && t1 < 1) {
        frac[k] = t1 - t0;
        q[nq] = u + t0 * d;
        kind[nq] = 1;
        edge_of[nq++] = k;
        q[nq] = u + t1 * d;
        kind[nq] = 2;
        edge_of[nq++] = k;
        crossings += 2;
      }
    }
  }
  if (crossings == 0) {
    if (in[0]) return td.area;  // all corners inside
    // No corner inside and no crossing: the disk is inside the triangle or disjoint from it.
    for (int k = 0; k < 3; ++k)
      if (n.dot(a[k].cross(a[(k + 1) % 3])) < 0) return 0.0;
    return 3.14159265358979323846 * rho2;
  }
  double twice = 0;  // twice the area: triangle parts n·(q_i × q_j), arcs ρ²θ
  for (int i = 0; i < nq; ++i) {
    const int j = (i + 1) % nq;
    if (kind[i] != 2) {
      twice += n.dot(q[i].cross(q[j]));
      continue;
    }
    // Arc from the exit q_i to the next entry q_j, counter-clockwise about n, inside the triangle.
    const double sn = n.dot(q[i].cross(q[j])), cs = q[i].dot(q[j]);
    double theta;
    if (edge_of[i] == edge_of[j] && kind[j] == 1 && nq == 2) {
      // The only crossings are two on one edge: the arc is the long one when the disk centre is on the inner
      // side of that edge, the short one otherwise (decided from the edge, not from a near-zero sine).
      const double phi = arc_atan2(std::abs(sn), cs);
      const int k = edge_of[i];
      theta = n.dot(a[k].cross(a[(k + 1) % 3])) > 0 ? 2 * 3.14159265358979323846 - phi : phi;
    } else {
      // Exit and entry on different edges: the arc cannot come close to a full turn (a near-zero sine means a
      // near-zero arc by a corner just outside the disk).
      theta = arc_atan2(sn, cs);
      if (theta < 0) theta = theta > -1e-9 ? 0.0 : theta + 2 * 3.14159265358979323846;
    }
    twice += rho2 * theta;
  }
  return std::clamp(0.5 * twice, 0.0, td.area);
}

// The same area and edge fractions for the common case at large radii, from quantities the caller already
// has (d[k] = p_k − c, q[k] = |d[k]|², hence the corners' side of the sphere): one or two corners inside, the
// disk that the ball cuts in the triangle's plane wider than the triangle (ρ > diameter), and no edge with
// both ends outside dipping into the ball. Returns false otherwise (the caller then runs cut_triangle_area).
// Let m be the corner alone on its side of the sphere and x_a = p_m + t_a(p_{m+1} − p_m), x_b = p_m +
// t_b(p_{m+2} − p_m) the two crossings (roots of the 3D segment–sphere equation, the same points as the
// planar segment–circle ones). The corner triangle (p_m, x_a, x_b) has area t_a t_b |T|, and ball ∩ triangle
// is the polygon inside (that corner triangle if p_m is inside, the rest of T otherwise) plus the circular
// segment between the chord x_a x_b and the arc. That arc is the minor one: ρ > diameter with a corner outside
// puts the disk centre outside T, hence outside the convex region, which the hull of a major arc would
// contain. With s = |x_a − x_b|/(2ρ) = sin(θ/2) < 1/2, the segment is ρ²(asin s − s√(1 − s²)) =
// ρ² s³ Σ_n c_n s^{2n}, c_n = 2·C(2n, n)/(4ⁿ(2n + 3)) = 2/3, 1/5, 3/28, …: 4 terms for s² ≤ 2⁻¹², 9 for
// s² ≤ 2⁻⁶ (truncation below 1e-16 of the segment), the closed form beyond (at most two digits lost to
// cancellation, of a term that is itself a small part of the area). No projection onto the plane, no cross
// product, no arc tangent. Checked against cut_triangle_area on random configurations (a throw-away harness,
// 2·10⁶ draws): the differences stay within what perturbing the centre by one ulp changes in
// cut_triangle_area itself; the estimator tests and bench_curvature compare the whole with the naive sum.
inline bool cut_triangle_far(const TriCorners& tc, const TriData& td, const Vec3 d[3], const double q[3], double r2,
                             double frac[3], double& area) {
  const double h = td.n.dot(d[0]);  // distance from the centre to the triangle's plane (up to sign)
  const double rho2 = r2 - h * h;   // squared radius of the disk the ball cuts in that plane
  if (!(rho2 > 3 * tc.gap)) return false;  // 3·gap ≥ (longest edge)² = diameter²: ρ > diameter
  const int mask = (q[0] <= r2 ? 1 : 0) | (q[1] <= r2 ? 2 : 0) | (q[2] <= r2 ? 4 : 0);
  if (mask == 0 || mask == 7) return false;  // no corner inside (the disk may still cross an edge), or all
  const bool apex_in = mask == 1 || mask == 2 || mask == 4;  // the lone corner is inside (else outside)
  const int lone = apex_in ? mask : 7 & ~mask;
  const int m = lone == 1 ? 0 : lone == 2 ? 1 : 2;
  const int k1 = m == 2 ? 0 : m + 1, k2 = m == 0 ? 2 : m - 1;
  const Vec3& pm = tc.p[m];
  const Vec3 ea = tc.p[k1] - pm, eb = tc.p[k2] - pm;
  if (apex_in) {
    // The opposite edge has both ends outside: it must not dip into the ball (closest point inside the edge and
    // nearer than r, with a relative margin so that rounding cannot hide a dip from the general clip).
    const Vec3 e = tc.p[k2] - tc.p[k1];
    const double A = e.squaredNorm(), B = d[k1].dot(e);
    if (B < 0 && -B < A && B * B - A * (q[k1] - r2) > -1e-12 * (B * B)) return false;
  }
  // Root of |d_m + t e|² = r² in [0, 1] along each edge from p_m (one end inside, one outside): the larger root
  // when p_m is inside, the smaller one when it is outside, each in the form that does not cancel (product of
  // the roots C/A).
  const double C = q[m] - r2;
  auto root = [&](const Vec3& e) {
    const double A = e.squaredNorm(), B = d[m].dot(e);
    const double sq = std::sqrt(std::max(0.0, B * B - A * C));
    // Numerator and denominator chosen first, then one division. C > 0 and B < 0 when p_m is outside (a root
    // lies in (0, 1]).
    const bool stable = apex_in && B >= 0;
    const double num = stable ? -C : apex_in ? sq - B : C;
    const double den = stable ? B + sq : apex_in ? A : sq - B;
    return den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
  };
  const double ta = root(ea), tb = root(eb);
  const double corner = ta * tb;  // corner triangle / |T|
  // Edge j runs from corner j to corner j + 1: edge m is p_m → p_k1, edge k2 is p_k2 → p_m, edge k1 the opposite.
  frac[m] = apex_in ? ta : 1.0 - ta;
  frac[k2] = apex_in ? tb : 1.0 - tb;
  frac[k1] = apex_in ? 0.0 : 1.0;
  const double chord2 = (ta * ea - tb * eb).squaredNorm();
  const double u = chord2 / (4 * rho2);  // s²
  double segment;
  if (u <= 0x1p-12) {
    segment = rho2 * u * std::sqrt(u) * (2.0 / 3 + u * (1.0 / 5 + u * (3.0 / 28 + u * (5.0 / 72))));
  } else if (u <= 0x1p-6) {
    segment = rho2 * u * std::sqrt(u) *
              (2.0 / 3 + u * (1.0 / 5 + u * (3.0 / 28 + u * (5.0 / 72 + u * (35.0 / 704 + u * (63.0 / 1664 +
               u * (77.0 / 2560 + u * (429.0 / 17408 + u * (6435.0 / 311296)))))))));
  } else {  // s > 1/8: the closed form, which loses at most two digits to cancellation here
    const double sn = std::sqrt(u);
    segment = rho2 * (std::asin(sn) - sn * std::sqrt(1.0 - u));
  }
  area = std::clamp((apex_in ? corner : 1.0 - corner) * td.area + segment, 0.0, td.area);
  return true;
}

}  // namespace

// Recursive median splits of the vertex list `ord` (positions V) along the longest axis of each range's box, at
// multiples of `leaf`, depth first: every run of `leaf` consecutive entries from the start is a compact group,
// and consecutive groups are close. Ties are broken by vertex index, so the groups are a function of the
// coordinates. on_leaf(b, e) is called for each final range [b, e) (at most `leaf` entries), in order.
namespace {
template <class OnLeaf>
void median_split(const std::vector<Vec3>& V, std::vector<int>& ord, std::size_t leaf, OnLeaf&& on_leaf) {
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, ord.size()}};
  while (!todo.empty()) {
    const auto [b, e] = todo.back();
    todo.pop_back();
    if (e - b <= leaf) {
      if (e > b) on_leaf(b, e);
      continue;
    }
    Vec3 lo = V[ord[b]], hi = lo;
    for (std::size_t q = b; q < e; ++q) {
      lo = lo.cwiseMin(V[ord[q]]);
      hi = hi.cwiseMax(V[ord[q]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::size_t k = (e - b + leaf - 1) / leaf, mid = b + k / 2 * leaf;
    std::nth_element(ord.begin() + b, ord.begin() + mid, ord.begin() + e,
                     [&](int x, int y) { return V[x][axis] < V[y][axis] || (V[x][axis] == V[y][axis] && x < y); });
    todo.push_back({mid, e});
    todo.push_back({b, mid});
  }
}
}  // namespace

struct MultiScaleEstimator::Impl {
  std::vector<Vec3> V;
  std::vector<Vec3> nref;
  std::vector<char> referenced;
  std::vector<int> order;  // referenced vertices, cluster by cluster (see the constructor)
  std::vector<NodeBox> boxes;
  std::vector<NodeSums> sums;
  std::vector<TriCorners> corners;  // in hierarchy order
  std::vector<TriData> data;
  // Per leaf (indexed by node id): its distinct corners, in structure-of-arrays blocks padded to an even count
  // (by repeating the last corner), and the largest TriCorners::gap of its triangles; per triangle (hierarchy
  // order) the indices of its corners in its leaf's block. One vertex tests a leaf's corners once instead of
  // once per triangle they belong to (a corner is shared by ~3 of a leaf's triangles).
  std::vector<int> leaf_vfirst, leaf_vcount;
  std::vector<double> leaf_gap;
  std::vector<double> lvx, lvy, lvz;
  std::vector<std::array<std::uint8_t, 3>> tri_local;
  double diag = 0;
  double vertex_area = 0;  // surface area per referenced vertex (SamplingOptions: vertices per sample)

  void build_hierarchy(std::vector<TriCorners>& tc, std::vector<TriData>& td, std::vector<std::array<int, 3>>& tv);
  // eq. 8.4 exactly at the vertices `order` (clusters of kClusterSize consecutive entries share one traversal):
  // writes their out.tensor and out.area, nothing else.
  void evaluate(const std::vector<int>& order, double radius, CurvatureField& out) const;
};

void MultiScaleEstimator::Impl::build_hierarchy(std::vector<TriCorners>& tc, std::vector<TriData>& td,
                                                 std::vector<std::array<int, 3>>& tv) {
  const int n = static_cast<int>(tc.size());
  std::vector<int> ord(n);
  std::iota(ord.begin(), ord.end(), 0);
  std::vector<Vec3> cent(n);
  for (int i = 0; i < n; ++i) cent[i] = (tc[i].p[0] + tc[i].p[1] + tc[i].p[2]) / 3.0;
  struct Job {
    int node, begin, end;
  };
  boxes.clear();
  boxes.reserve(static_cast<std::size_t>(4 * n / kLeafSize + 4));
  boxes.emplace_back();
  std::vector<Job> stack{{0, 0, n}};
  while (!stack.empty()) {
    const Job j = stack.back();
    stack.pop_back();
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300), clo = lo, chi = hi;
    for (int i = j.begin; i < j.end; ++i) {
      for (const auto& p : tc[ord[i]].p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      clo = clo.cwiseMin(cent[ord[i]]);
      chi = chi.cwiseMax(cent[ord[i]]);
    }
    NodeBox& nb = boxes[j.node];
    for (int a = 0; a < 3; ++a) {
      nb.lo[a] = std::nextafter(static_cast<float>(lo[a]), -std::numeric_limits<float>::infinity());
      nb.hi[a] = std::nextafter(static_cast<float>(hi[a]), std::numeric_limits<float>::infinity());
    }
    if (j.end - j.begin <= kLeafSize) {
      nb.first = j.begin;
      nb.count = j.end - j.begin;
      continue;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int mid = (j.begin + j.end) / 2;
    // Ties broken by triangle index: the hierarchy is a function of the mesh only.
    std::nth_element(ord.begin() + j.begin, ord.begin() + mid, ord.begin() + j.end, [&](int x, int y) {
      return cent[x][axis] < cent[y][axis] || (cent[x][axis] == cent[y][axis] && x < y);
    });
    const int left = static_cast<int>(boxes.size());
    nb.first = left;
    nb.count = 0;
    boxes.emplace_back();  // (nb dangles from here on)
    boxes.emplace_back();
    stack.push_back({left + 1, mid, j.end});
    stack.push_back({left, j.begin, mid});
  }
  // Triangles in leaf order; sums bottom-up (children have larger indices than their parent).
  // Permuted in place (x'[i] = x[ord[i]], cycle by cycle): no second copy of the largest arrays to allocate.
  auto permute = [&](auto& x) {
    std::vector<char> done(n, 0);
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      auto tmp = x[i];
      int j = i;
      while (true) {
        done[j] = 1;
        const int k = ord[j];
        if (k == i) {
          x[j] = tmp;
          break;
        }
        x[j] = x[k];
        j = k;
      }
    }
  };
  permute(tc);
  permute(td);
  corners = std::move(tc);
  data = std::move(td);
  // Leaf corner blocks.
  leaf_vfirst.assign(boxes.size(), 0);
  leaf_vcount.assign(boxes.size(), 0);
  leaf_gap.assign(boxes.size(), 0.0);
  tri_local.resize(n);
  for (std::size_t id = 0; id < boxes.size(); ++id) {
    const NodeBox& nb = boxes[id];
    if (nb.count == 0) continue;
    std::vector<int> ids;  // distinct vertex ids of the leaf, in order of first appearance
    for (int i = nb.first; i < nb.first + nb.count; ++i) {
      leaf_gap[id] = std::max(leaf_gap[id], corners[i].gap);
      for (int k = 0; k < 3; ++k) {
        const int v = tv[ord[i]][k];
        auto it = std::find(ids.begin(), ids.end(), v);
        if (it == ids.end()) it = ids.insert(ids.end(), v);
        tri_local[i][k] = static_cast<std::uint8_t>(it - ids.begin());
      }
    }
    leaf_vfirst[id] = static_cast<int>(lvx.size());
    if (ids.size() % 2) ids.push_back(ids.back());
    leaf_vcount[id] = static_cast<int>(ids.size());
    for (const int v : ids) {
      lvx.push_back(V[v].x());
      lvy.push_back(V[v].y());
      lvz.push_back(V[v].z());
    }
  }
  sums.assign(boxes.size(), NodeSums{});
  for (int id = static_cast<int>(boxes.size()) - 1; id >= 0; --id) {
    const NodeBox& nb = boxes[id];
    NodeSums& ns = sums[id];
    if (nb.count > 0) {
      for (int i = nb.first; i < nb.first + nb.count; ++i) {
        add(ns.tensor, data[i].edges_sum);
        ns.area += data[i].area;
      }
    } else {
      add(ns.tensor, sums[nb.first].tensor);
      add(ns.tensor, sums[nb.first + 1].tensor);
      ns.area = sums[nb.first].area + sums[nb.first + 1].area;
    }
  }
}

MultiScaleEstimator::MultiScaleEstimator(const Mesh& m, const Topology& t) : impl_(new Impl) {
  try {
    if (t.face_edges.size() != m.nf() || t.vv_offset.size() != m.nv() + 1)
      throw std::invalid_argument("curvature: topology does not belong to this mesh (face or vertex count differs)");
    for (std::size_t f = 0; f < m.nf(); ++f)
      for (int k = 0; k < 3; ++k)
        if (m.F[f][k] < 0 || static_cast<std::size_t>(m.F[f][k]) >= m.nv())
          throw std::invalid_argument("curvature: face " + std::to_string(f) + " has an out-of-range vertex index");
    for (std::size_t v = 0; v < m.nv(); ++v)
      if (!m.V[v].allFinite())
        throw std::invalid_argument("curvature: vertex " + std::to_string(v) + " has a non-finite coordinate");
    Impl& I = *impl_;
    I.V = m.V;
    I.nref = vertex_normals(m);
    // Scales are % of the principal-axes box diagonal (mesh.hpp): the same after a rotation (RST attack).
    I.diag = principal_diagonal(m);
    I.referenced.assign(m.nv(), 0);
    for (const auto& f : m.F)
      for (int k = 0; k < 3; ++k) I.referenced[f[k]] = 1;
    {
      for (std::size_t v = 0; v < m.nv(); ++v)
        if (I.referenced[v]) I.order.push_back(static_cast<int>(v));
      I.vertex_area = surface_area(m) / static_cast<double>(std::max<std::size_t>(1, I.order.size()));
      // Clusters: recursive median splits along the longest axis of each range's box, at multiples of
      // kClusterSize, so that every run of kClusterSize consecutive vertices is a compact cluster (the cluster
      // radius widens the band of leaves each of its vertices examines; runs of the Morton curve used before
      // straddle its jumps, −4 % on the whole stage). Depth-first order keeps consecutive clusters close. The
      // split sets are a function of the coordinates (ties broken by vertex index), so the clusters are too.
      median_split(m.V, I.order, kClusterSize, [](std::size_t, std::size_t) {});
    }
    std::vector<TriCorners> tc(m.nf());
    std::vector<TriData> td(m.nf());
    std::vector<std::array<int, 3>> tv(m.nf());
    // Per face, in parallel (each face writes only its own entries): corners, gap, area, normal, and the edges
    // it owns. Each interior edge with β ≠ 0 is owned by its first face (edge_faces[e][0]); boundary edges
    // contribute nothing (β = 0).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.nf(), 1024), [&](const tbb::blocked_range<std::size_t>& rg) {
      for (std::size_t f = rg.begin(); f != rg.end(); ++f) {
        for (int k = 0; k < 3; ++k) tc[f].p[k] = m.V[m.F[f][k]];
        for (int k = 0; k < 3; ++k) tv[f][k] = m.F[f][k];
        tc[f].gap = std::max({(tc[f].p[0] - tc[f].p[1]).squaredNorm(), (tc[f].p[1] - tc[f].p[2]).squaredNorm(),
                              (tc[f].p[2] - tc[f].p[0]).squaredNorm()}) / 3.0 * (1 + 1e-9);
        const Vec3 cr = (tc[f].p[1] - tc[f].p[0]).cross(tc[f].p[2] - tc[f].p[0]);
        const double l = cr.norm();
        TriData& d = td[f];
        d.area = 0.5 * l;
        d.n = l > 0 ? Vec3(cr / l) : Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
          const int e = t.face_edges[f][k];
          if (t.is_boundary_edge(e) || t.edge_faces[e][0] != static_cast<int>(f)) continue;
          if ((k > 0 && t.face_edges[f][0] == e) || (k > 1 && t.face_edges[f][1] == e)) continue;  // first slot only
          const double beta = signed_dihedral_angle(m, t, e);
          if (beta == 0.0) continue;
          d.edge[k] = to_sym(edge_tensor(m.V[t.edges[e][0]], m.V[t.edges[e][1]], beta));
          d.owned |= 1u << k;
        }
        for (int k = 0; k < 3; ++k)
          if (d.owned & (1u << k)) add(d.edges_sum, d.edge[k]);
      }
    });
    if (!tc.empty()) I.build_hierarchy(tc, td, tv);
  } catch (...) {
    delete impl_;
    throw;
  }
}

MultiScaleEstimator::~MultiScaleEstimator() { delete impl_; }

double MultiScaleEstimator::diagonal() const { return impl_->diag; }

void MultiScaleEstimator::Impl::evaluate(const std::vector<int>& order, double radius, CurvatureField& out) const {
  const Impl& I = *this;
  const double r2 = radius * radius;
  const std::size_t nvert = order.size();
  const std::size_t nclusters = (nvert + kClusterSize - 1) / kClusterSize;
  // Clusters of kClusterSize consecutive vertices of `order` share one traversal of the hierarchy
  // (dual-tree): a node inside the balls of all of them (farthest point from the cluster centre + cluster
  // radius ≤ r) adds its sums once for the cluster, a node outside all of them is skipped once, and only the
  // leaves in between are examined per vertex. The clusters are fixed by the mesh and each vertex sums in a
  // fixed order, so the thread count and chunking change no bit.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, I.boxes.empty() ? 0 : nclusters, 4),
                    [&](const tbb::blocked_range<std::size_t>& rg) {
    std::vector<int> stack, leaves;
    stack.reserve(128);
    for (std::size_t g = rg.begin(); g != rg.end(); ++g) {
      const std::size_t q0 = g * kClusterSize, q1 = std::min(nvert, q0 + kClusterSize);
      Vec3 lo = I.V[order[q0]], hi = lo;
      for (std::size_t q = q0 + 1; q < q1; ++q) {
        lo = lo.cwiseMin(I.V[order[q]]);
        hi = hi.cwiseMax(I.V[order[q]]);
      }
      const Vec3 cc = 0.5 * (lo + hi);
      double rc = 0;
      for (std::size_t q = q0; q < q1; ++q) rc = std::max(rc, (I.V[order[q]] - cc).norm());
      rc = rc * (1 + 1e-12) + 1e-15 * radius;  // conservative against rounding
      const double rout2 = (radius + rc) * (radius + rc);
      const double rin = radius - rc, rin2 = rin > 0 ? rin * rin : -1.0;
      // Shared part.
      Sym Ts{};
      double As = 0;
      leaves.clear();
      stack.clear();
      stack.push_back(0);
      while (!stack.empty()) {
        const int id = stack.back();
        stack.pop_back();
        const NodeBox& nb = I.boxes[id];
        UMBI_STAT(nodes);
        double dmin2 = 0, dmax2 = 0;
        for (int i = 0; i < 3; ++i) {
          const double l = nb.lo[i] - cc[i], h = cc[i] - nb.hi[i];
          const double o = std::max(std::max(l, h), 0.0);
          dmin2 += o * o;
          const double far = std::max(-l, -h);
          dmax2 += far * far;
        }
        if (dmin2 > rout2) continue;
        if (dmax2 <= rin2) {
          const NodeSums& ns = I.sums[id];
          add(Ts, ns.tensor);
          As += ns.area;
          UMBI_STAT(inside_nodes);
          continue;
        }
        if (nb.count > 0) {
          leaves.push_back(id);
        } else {
          stack.push_back(nb.first + 1);
          stack.push_back(nb.first);
        }
      }
      // Per vertex: the ambiguous leaves, leaf-major (each leaf's triangles stay in cache for the whole
      // cluster; the band of leaves of one cluster is megabytes at the large radii). Each vertex still adds
      // its leaves in the same order, so the sums are those of a vertex-major loop, bit for bit. Each leaf's
      // box is tested against all the cluster's vertices at once, two per SSE2 register (the same operations
      // as the scalar test, which compiled to a branch per vertex and was a quarter of the time at 16 %).
      const std::size_t nq = q1 - q0;
      Sym Tq[kClusterSize];
      double Aq[kClusterSize];
      Vec3 Cq[kClusterSize];
      for (std::size_t j = 0; j < nq; ++j) {
        Tq[j] = Ts;
        Aq[j] = As;
        Cq[j] = I.V[order[q0 + j]];
      }
      // Structure-of-arrays copy of the cluster's vertices for the leaf test below; missing vertices of the
      // last cluster are put at infinity, where every box test says "outside" (no NaN arises: inf − x = inf).
      alignas(16) double cx[kClusterSize], cy[kClusterSize], cz[kClusterSize];
      for (std::size_t j = 0; j < kClusterSize; ++j) {
        const Vec3 c = j < nq ? Cq[j] : Vec3::Constant(std::numeric_limits<double>::infinity());
        cx[j] = c.x();
        cy[j] = c.y();
        cz[j] = c.z();
      }
      for (const int id : leaves) {
        const NodeBox& nb = I.boxes[id];
        // Bit j: vertex j has the leaf's box inside its ball / the box straddles its sphere (neither bit: outside,
        // as for the padding vertices at infinity). The vertices are then visited by set bit, so that the
        // three-way outcome, which varies from vertex to vertex, costs no mispredicted branch per vertex.
        unsigned in_bits = 0, cut_bits = 0;
        {
          const D2 lo[3] = {D2{} + nb.lo[0], D2{} + nb.lo[1], D2{} + nb.lo[2]};
          const D2 hi[3] = {D2{} + nb.hi[0], D2{} + nb.hi[1], D2{} + nb.hi[2]};
          const D2 zero{}, rr = D2{} + r2;
          for (std::size_t j = 0; j < kClusterSize; j += 2) {
            const D2 c[3] = {load2(cx + j), load2(cy + j), load2(cz + j)};
            D2 dmin2 = zero, dmax2 = zero;
            for (int i = 0; i < 3; ++i) {
              const D2 l = lo[i] - c[i], h = c[i] - hi[i];
              const D2 o = vmax(vmax(l, h), zero);
              dmin2 += o * o;
              const D2 far = vmax(-l, -h);
              dmax2 += far * far;
            }
            const unsigned out2 = static_cast<unsigned>(_mm_movemask_pd(reinterpret_cast<__m128d>(dmin2 > rr)));
            const unsigned in2 = static_cast<unsigned>(_mm_movemask_pd(reinterpret_cast<__m128d>(dmax2 <= rr)));
            in_bits |= in2 << j;
            cut_bits |= (~(out2 | in2) & 3u) << j;
          }
        }
        for (unsigned b = in_bits; b != 0; b &= b - 1) {
          const int j = std::countr_zero(b);
          const NodeSums& ns = I.sums[id];
          add(Tq[j], ns.tensor);
          Aq[j] += ns.area;
        }
        for (unsigned b = cut_bits; b != 0; b &= b - 1) {
          const int j = std::countr_zero(b);
          const Vec3& c = Cq[j];
          Sym& T = Tq[j];
          double& area = Aq[j];
          // The leaf's distinct corners, two at a time: every corner inside means every triangle inside
          // (convexity); the nearest corner minus the largest gap beyond r means every triangle misses the ball
          // (TriCorners::gap). Otherwise triangle by triangle, from the same distances.
          const int vf = I.leaf_vfirst[id], vn = I.leaf_vcount[id];
          double qv[3 * kLeafSize + 1];
          D2 qmin = D2{} + std::numeric_limits<double>::infinity(), qmax = D2{};
          {
            const D2 px = D2{} + c.x(), py = D2{} + c.y(), pz = D2{} + c.z();
            for (int k = 0; k < vn; k += 2) {
              const D2 dx = load2(&I.lvx[vf + k]) - px, dy = load2(&I.lvy[vf + k]) - py, dz = load2(&I.lvz[vf + k]) - pz;
              const D2 q = dx * dx + dy * dy + dz * dz;
              std::memcpy(&qv[k], &q, sizeof(D2));
              qmin = vmin(qmin, q);
              qmax = vmax(qmax, q);
            }
          }
          if (std::max(qmax[0], qmax[1]) <= r2) {
            const NodeSums& ns = I.sums[id];
            add(T, ns.tensor);
            area += ns.area;
            continue;
          }
          if (std::min(qmin[0], qmin[1]) - I.leaf_gap[id] > r2) continue;
          // Each triangle's class from the same distances, as bits (as for the vertices above): inside, or
          // possibly cut (not excluded by TriCorners::gap); the rest miss the ball. Then in triangle order.
          unsigned tri_in = 0, tri_cut = 0;
          for (int k = 0; k < nb.count; ++k) {
            const auto& loc = I.tri_local[nb.first + k];
            const double q0 = qv[loc[0]], q1 = qv[loc[1]], q2 = qv[loc[2]];
            const bool in0 = q0 <= r2, in1 = q1 <= r2, in2 = q2 <= r2;
            const bool all = in0 & in1 & in2;  // convex: the whole triangle and its edges are inside
            const bool missed = !(in0 | in1 | in2) & (std::min({q0, q1, q2}) - I.corners[nb.first + k].gap > r2);
            tri_in |= static_cast<unsigned>(all) << k;
            tri_cut |= static_cast<unsigned>(!all & !missed) << k;
          }
          for (unsigned b = tri_in | tri_cut; b != 0; b &= b - 1) {
            const int k = std::countr_zero(b), i = nb.first + k;
            if (tri_in & (1u << k)) {
              const TriData& td = I.data[i];
              add(T, td.edges_sum);
              area += td.area;
              continue;
            }
            const TriCorners& tc = I.corners[i];
            const auto& loc = I.tri_local[i];
            const double q0 = qv[loc[0]], q1 = qv[loc[1]], q2 = qv[loc[2]];
            const bool in0 = q0 <= r2, in1 = q1 <= r2, in2 = q2 <= r2;
            const Vec3 d0 = tc.p[0] - c, d1 = tc.p[1] - c, d2 = tc.p[2] - c;
            if (!(in0 || in1 || in2)) {
              // Quick rejection on the triangle's own box.
              double tmin2 = 0;
              for (int a = 0; a < 3; ++a) {
                const double o = std::max({std::min({d0[a], d1[a], d2[a]}), -std::max({d0[a], d1[a], d2[a]}), 0.0});
                tmin2 += o * o;
              }
              if (tmin2 > r2) continue;
            }
            UMBI_STAT(tri_clips);
            const TriData& td = I.data[i];
            if (td.area > 0) {
              double frac[3], a;
              const Vec3 dk[3] = {d0, d1, d2};
              const double qk[3] = {q0, q1, q2};
              if (!cut_triangle_far(tc, td, dk, qk, r2, frac, a)) a = cut_triangle_area(tc, td, c, radius, frac);
              area += a;
              // The edge opposite corner k runs from corner k+1 to corner k+2: crossing index (k+1) mod 3.
              for (int k = 0; k < 3; ++k)
                if ((td.owned & (1u << k)) && frac[(k + 1) % 3] > 0) add(T, td.edge[k], frac[(k + 1) % 3]);
            } else if (td.owned) {  // degenerate triangle: no area, but its owned edges still count
              for (int k = 0; k < 3; ++k)
                if (td.owned & (1u << k)) {
                  const double f = segment_ball_fraction(tc.p[(k + 1) % 3], tc.p[(k + 2) % 3], c, radius);
                  if (f > 0) add(T, td.edge[k], f);
                }
            }
          }
        }
      }
      for (std::size_t j = 0; j < nq; ++j) {
        const int v = order[q0 + j];
        const Sym& T = Tq[j];
        const double area = Aq[j];
        Eigen::Matrix3d M;
        M << T[0], T[1], T[2], T[1], T[3], T[4], T[2], T[4], T[5];
        out.area[v] = area;
        out.tensor[v] = area > 0 ? Eigen::Matrix3d(M / area) : Eigen::Matrix3d::Zero();
      }
    }
  });
}

CurvatureField MultiScaleEstimator::at_radius(double radius) const { return at_radius(radius, SamplingOptions{}); }

namespace {
// Hash of an integer grid cell (the sampled evaluation's neighbour grids).
struct CellHash {
  std::size_t operator()(const std::array<long long, 3>& c) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(c[0]) * 73856093u) ^ (static_cast<std::uint64_t>(c[1]) * 19349663u) ^
                                    (static_cast<std::uint64_t>(c[2]) * 83492791u));
  }
};
}  // namespace

CurvatureField MultiScaleEstimator::at_radius(double radius, const SamplingOptions& so) const {
  if (!(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("curvature: radius " + std::to_string(radius) + " is not a positive number");
  if (!(so.spacing >= 0) || !std::isfinite(so.spacing) || !(so.min_vertices >= 1) || !std::isfinite(so.min_vertices))
    throw std::invalid_argument("curvature: sampling spacing must be >= 0 and min_vertices >= 1");
  const Impl& I = *impl_;
  const std::size_t nv = I.V.size();
  CurvatureField out;
  out.radius = radius;
  out.tensor.assign(nv, Eigen::Matrix3d::Zero());
  out.area.assign(nv, 0.0);
  const double h = so.spacing * radius;
  // Vertices per sample: a patch of area h² (sample spacing ≈ h).
  const double per_sample = I.vertex_area > 0 ? h * h / I.vertex_area : 0.0;
  if (so.spacing <= 0 || per_sample < so.min_vertices || I.boxes.empty()) {
    I.evaluate(I.order, radius, out);
    analyse(out, I.nref);
    return out;
  }
  // Samples: a greedy Poisson-disk set — no two closer than kSampleGap·h — over the vertices in order of
  // decreasing distance from their centroid (ties by index). That order and those distances are functions of
  // the shape alone, so a rotation, a translation or a renumbering of the mesh picks the same surface points.
  // (Median splits along the world axes did not: rotated, the mesh got other samples and the watermark's seeds
  // moved — test CurvatureSampling.RotationAndRenumberingPickTheSameField.) kSampleGap makes the density about
  // one sample per h² of surface, as intended by `spacing`.
  constexpr double kSampleGap = 0.9;
  const double gap = kSampleGap * h, gap2 = gap * gap;
  std::vector<int> samples;
  std::vector<char> is_sample(nv, 0);
  {
    Vec3 c = Vec3::Zero();
    for (const int v : I.order) c += I.V[v];
    c /= static_cast<double>(I.order.size());
    std::vector<std::pair<double, int>> by_distance;
    by_distance.reserve(I.order.size());
    for (const int v : I.order) by_distance.push_back({-(I.V[v] - c).squaredNorm(), v});
    std::sort(by_distance.begin(), by_distance.end());
    const auto cell_of = [&](const Vec3& p) {
      return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / gap)), static_cast<long long>(std::floor(p.y() / gap)),
                                      static_cast<long long>(std::floor(p.z() / gap))};
    };
    std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> taken;
    for (const auto& [negd, v] : by_distance) {
      const auto cc = cell_of(I.V[v]);
      bool free = true;
      for (long long dx = -1; dx <= 1 && free; ++dx)
        for (long long dy = -1; dy <= 1 && free; ++dy)
          for (long long dz = -1; dz <= 1 && free; ++dz) {
            const auto it = taken.find({cc[0] + dx, cc[1] + dy, cc[2] + dz});
            if (it == taken.end()) continue;
            for (const int q : it->second)
              if ((I.V[q] - I.V[v]).squaredNorm() < gap2) { free = false; break; }
          }
      if (!free) continue;
      taken[cc].push_back(v);
      is_sample[v] = 1;
    }
    // In cluster order (I.order), so that runs of samples make compact clusters for evaluate().
    for (const int v : I.order)
      if (is_sample[v]) samples.push_back(v);
  }
  I.evaluate(samples, radius, out);
  // Every other vertex: moving least squares over the samples within ρ = 2h, linear in the 3D position (T'(c)
  // is a function of the centre c in space, so samples across a thin part are as valid as those beside the
  // vertex), of the unnormalised sum Σ β|e∩B| ē ēᵀ and of |B| separately. Weights (1 − d²/ρ²)²; a small ridge
  // on the gradient keeps the fit defined where the samples are nearly coplanar (its normal component) without
  // biasing the value at the vertex, the fit's centre. What the fit misses is mostly the exact field's own
  // roughness from one vertex to the next, not its smooth variation: a quadratic fit over 3h left 0.8× the
  // linear fit's error at 5× its cost (horse, bench_curvature). A vertex with fewer than 6 samples in reach (a
  // small component, a thin tip) is evaluated exactly instead.
  constexpr int kBasis = 4;
  const double rho = 2 * h;
  const auto cell_of = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / rho)), static_cast<long long>(std::floor(p.y() / rho)),
                                    static_cast<long long>(std::floor(p.z() / rho))};
  };
  using Cell = std::array<long long, 3>;
  std::unordered_map<Cell, std::vector<int>, CellHash> grid;  // keyed by the cell itself: colliding hashes stay apart
  for (const int q : samples) grid[cell_of(I.V[q])].push_back(q);
  using Row = Eigen::Matrix<double, 7, 1>;  // the six entries of the sum (Sym order), then |B|
  std::vector<Row> sample_row(nv);
  for (const int q : samples) {
    const Eigen::Matrix3d M = out.tensor[q] * out.area[q];
    sample_row[q] << M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2), out.area[q];
  }
  std::vector<char> exact(nv, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, I.order.size(), 256), [&](const tbb::blocked_range<std::size_t>& rg) {
    for (std::size_t k = rg.begin(); k != rg.end(); ++k) {
      const int v = I.order[k];
      if (is_sample[v]) continue;
      const Vec3& x = I.V[v];
      const auto c = cell_of(x);
      Eigen::Matrix<double, kBasis, kBasis> A = Eigen::Matrix<double, kBasis, kBasis>::Zero();
      Eigen::Matrix<double, kBasis, 7> B = Eigen::Matrix<double, kBasis, 7>::Zero();
      int count = 0;
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find(Cell{c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (const int q : it->second) {
              const Eigen::Vector3d d = (I.V[q] - x) / rho;
              const double d2 = d.squaredNorm();
              if (d2 >= 1) continue;
              const double w = (1 - d2) * (1 - d2);
              const Eigen::Matrix<double, kBasis, 1> a(1, d.x(), d.y(), d.z());
              A.selfadjointView<Eigen::Lower>().rankUpdate(a, w);
              B.noalias() += (w * a) * sample_row[q].transpose();
              ++count;
            }
          }
      if (count < 6) {
        exact[v] = 1;
        continue;
      }
      A = A.selfadjointView<Eigen::Lower>();
      for (int i = 1; i < kBasis; ++i) A(i, i) += 1e-3 * A(0, 0);
      const Eigen::Matrix<double, kBasis, 7> X = A.ldlt().solve(B);
      const Row f = X.row(0).transpose();
      if (!f.allFinite() || !(f[6] > 0)) {
        exact[v] = 1;
        continue;
      }
      Eigen::Matrix3d M;
      M << f[0], f[1], f[2], f[1], f[3], f[4], f[2], f[4], f[5];
      out.area[v] = f[6];
      out.tensor[v] = M / f[6];
    }
  });
  std::vector<int> rest;
  for (const int v : I.order)
    if (exact[v]) rest.push_back(v);
  if (!rest.empty()) I.evaluate(rest, radius, out);
  analyse(out, I.nref);
  return out;
}


CurvatureField estimate(const Mesh& m, const Topology& t, double radius) {
  return MultiScaleEstimator(m, t).at_radius(radius);
}

// ---------------------------------------------------------------------------------------------------------
// Filtering, eq. 8.16.

CurvatureField filter(const Mesh& m, const Topology& t, CurvatureField in, const FilterOptions& o) {
  if (o.steps < 0) throw std::invalid_argument("curvature filter: steps must be >= 0");
  if (!(o.nu >= 0) || !std::isfinite(o.nu)) throw std::invalid_argument("curvature filter: nu must be >= 0");
  const std::size_t nv = m.nv();
  if (in.size() != nv || in.tensor.size() != nv || in.normal.size() != nv)
    throw std::invalid_argument("curvature filter: field has " + std::to_string(in.size()) + " vertices, mesh " +
                                std::to_string(nv));
  if (t.vv_offset.size() != nv + 1) throw std::invalid_argument("curvature filter: topology does not match the mesh");
  CurvatureField f = std::move(in);
  if (o.steps == 0) return f;
  // w_ij = |q_j − q_i| / Σ_k |q_k − q_i| over the 1-ring N(q_i) (the chapter's distance ratios).
  std::vector<double> w(t.vv.size(), 0.0);
  for (std::size_t i = 0; i < nv; ++i) {
    double s = 0;
    for (int k = t.vv_offset[i]; k < t.vv_offset[i + 1]; ++k) s += (m.V[t.vv[k]] - m.V[i]).norm();
    for (int k = t.vv_offset[i]; k < t.vv_offset[i + 1]; ++k) w[k] = s > 0 ? (m.V[t.vv[k]] - m.V[i]).norm() / s : 0.0;
  }
  auto smooth = [&](const std::vector<Vec3>& x, bool is_axis, std::vector<Vec3>& y) {
    // Directions are axes (±d): align each neighbour with the vertex's own before averaging.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 1024), [&](const tbb::blocked_range<std::size_t>& rg) {
      for (std::size_t i = rg.begin(); i != rg.end(); ++i) {
        Vec3 s = Vec3::Zero();
        for (int k = t.vv_offset[i]; k < t.vv_offset[i + 1]; ++k) {
          const Vec3& xj = x[t.vv[k]];
          s += w[k] * ((is_axis && xj.dot(x[i]) < 0) ? Vec3(-xj) : xj);
        }
        y[i] = x[i] + o.nu * s;
      }
    });
  };
  std::vector<Vec3> tmp(nv);
  for (int step = 0; step < o.steps; ++step) {
    // 1. Normals, eq. 8.16.
    smooth(f.normal, false, tmp);
    for (std::size_t i = 0; i < nv; ++i) {
      const double l = tmp[i].norm();
      if (l > 0) f.normal[i] = tmp[i] / l;
    }
    // 2. Principal directions of the (unchanged) tensor in the smoothed tangent planes: the eigenvector of the
    //    larger tangential eigenvalue of T' is dmin (see the header).
    for (std::size_t i = 0; i < nv; ++i) {
      const Vec3 n = f.normal[i];
      Vec3 u = f.dmax[i] - f.dmax[i].dot(n) * n;
      if (!(u.squaredNorm() > 1e-24)) u = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
      u = (u - u.dot(n) * n).normalized();
      const Vec3 v = n.cross(u);
      const Eigen::Matrix3d& T = f.tensor[i];
      const double a = u.dot(T * u), b = u.dot(T * v), c = v.dot(T * v);
      if (a == c && b == 0) {
        f.dmax[i] = u;  // tangentially isotropic: keep the previous direction
        continue;
      }
      const double theta = 0.5 * std::atan2(2.0 * b, a - c);
      const Vec3 ehi = std::cos(theta) * u + std::sin(theta) * v;
      f.dmax[i] = ehi.cross(n).normalized();
    }
    // 3. The same filter on the directions, kept tangent.
    smooth(f.dmax, true, tmp);
    for (std::size_t i = 0; i < nv; ++i) {
      const Vec3 n = f.normal[i];
      Vec3 d = tmp[i] - tmp[i].dot(n) * n;
      if (d.squaredNorm() > 1e-24) f.dmax[i] = d.normalized();
      f.dmin[i] = n.cross(f.dmax[i]);
    }
    // 4. Rebuild the tensor from the smoothed frame and the original curvatures (the next step starts from it):
    //    T' = κmax dmin dminᵀ + κmin dmax dmaxᵀ.
    for (std::size_t i = 0; i < nv; ++i)
      f.tensor[i] = f.kmax[i] * f.dmin[i] * f.dmin[i].transpose() + f.kmin[i] * f.dmax[i] * f.dmax[i].transpose();
  }
  return f;
}

}  // namespace umbi::curvature
