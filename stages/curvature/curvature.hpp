#pragma once
// Normal-cycle curvature tensor (chapter §8.2.2, eq. 8.4), at several scales, and its filtering (eq. 8.16).
//
// eq. 8.4 is evaluated exactly, with no approximation to state: B is the part of the mesh inside the closed
// ball of radius r centred on the vertex (every component of the mesh the ball reaches, not only the one through
// the vertex); |e ∩ B| comes from segment–sphere clipping and |B| from clipping each triangle by the disk in
// which the ball meets its plane (closed form). Only rounding separates the fast estimator from the naive
// per-element sum (≤ 3e-13 relative in the tests and on bunny00, bench_curvature; the contract is 1e-9).
// The one approximation is opt-in: at_radius(r, SamplingOptions) can evaluate the large scales exactly on a
// subset of the vertices and interpolate the rest (SamplingOptions; pipeline parameter curvature.sample_spacing).
//
// A property of eq. 8.4 itself, not of this implementation: T' sums ē ēᵀ in world coordinates, so edges far
// from v, whose tangent planes are tilted by up to r/R, leak part of their weight into the normal direction.
// On a sphere of radius R this lowers both principal curvatures by ≈ r²/(4R²) (−0.75 % at r = 5 % of the
// diagonal, R = 1) — measured, and within the bounds.
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"

#include <Eigen/Core>
#include <vector>

namespace umbi::curvature {

// Band-limited evaluation of a scale (an approximation of eq. 8.4, unlike at_radius(radius)): T'(c) is a smooth
// function of the ball's centre c at the scale of the radius r — moving c by δ changes the ball only in a shell
// of width δ, and its second differences are ~ |T'|·(δ/r)² — so at radii of many edges every vertex's exact
// value oversamples it. With spacing s > 0 the scale is evaluated exactly on samples about s·r apart (a greedy
// Poisson-disk set, picked in an order that depends on the shape only, so that a rotation or a renumbering of
// the mesh gives the same field), and every other vertex gets the moving-least-squares fit (linear in 3D, over
// the samples within 2·s·r) of the samples' unnormalised sums and areas. Only where a sample would stand for
// at least min_vertices vertices: the finer scales stay exact.
// Off by default here and for the feature points; on (1/8) for the seeds of the watermark's disks since session
// 21 (watermark::seed_sampling, DiskOptions::seed_sample_spacing). Measured with s = 1/8 and session 13's samples
// (median splits; bench_curvature, tune_selection, configs/sweep_keys.yaml; README, "Session 13"): the 8, 16 and 32 % scales of horse 3.9×, 9.9× and 13.6× faster, the whole umbilics stage 2×,
// at a median relative difference of 1.35–1.6 % from eq. 8.4 — what the fit misses is the exact field's roughness
// from vertex to vertex; the Fig 8.14 repeatability is unchanged within its noise (bunny00 / horse / Head mean
// 0.79 / 0.81 / 0.78 against 0.78 / 0.82 / 0.82), but the selection moves: with the watermark's 10 %
// suppression Head's seeds go from 14 to 32 (its best score drops by one, so the slack admits a whole tier),
// and the watermark's six-key sweep recovers 46 of 72 attacked cells against 53.
struct SamplingOptions {
  double spacing = 0;        // sample spacing, fraction of the radius; 0 = exact at every vertex
  double min_vertices = 4;   // vertices per sample below which the scale is evaluated exactly (>= 1)
};

struct CurvatureOptions {
  // Radii of the ball B, in % of the bounding-box diagonal. Default: s(t)_i = t·2^i·s0 with s0 = 0.01 %,
  // i = 1..5, t ∈ {1, 10, 100} (15 scales, §8.2.4), sorted ascending.
  std::vector<double> scales_percent = default_scales();
  static std::vector<double> default_scales();
  SamplingOptions sampling;
};

// Absolute radii (mesh units) of the scales in % of the bounding-box diagonal `diagonal`, in the given order.
std::vector<double> absolute_radii(const CurvatureOptions& o, double diagonal);

// Per-vertex result at one scale.
//
// `tensor` is T'(v) of eq. 8.4 exactly as computed, in world coordinates: (1/|B|) Σ_e β(e)|e∩B| ē ēᵀ.
// Its eigenvectors are SWAPPED with respect to the curvatures they carry (an edge bends the surface across
// itself): the eigenvector of its largest tangential eigenvalue is dmin and that eigenvalue is κmax; the
// eigenvector of the smallest tangential eigenvalue is dmax with eigenvalue κmin; the third eigenvalue is ≈ 0
// with eigenvector ≈ normal. So T' ≈ κmax·dmin dminᵀ + κmin·dmax dmaxᵀ, which is how filter() rebuilds it.
// Frame: (dmax, dmin, normal) is right-handed, dmin = normal × dmax.
// A vertex no face references has |B| = 0: zero tensor, zero curvatures, frame = world axes.
struct CurvatureField {
  double radius = 0;                    // absolute radius of B (mesh units)
  std::vector<Eigen::Matrix3d> tensor;  // T'(v), eq. 8.4 (symmetric 3×3), see above for its eigenvectors
  std::vector<double> area;             // |B|: area of the mesh inside the ball (exact clipping), mesh units²
  std::vector<double> kmin, kmax;       // principal curvatures, kmin <= kmax, positive on convex parts
  std::vector<Vec3> dmin, dmax;         // unit principal directions
  std::vector<Vec3> normal;             // unit normal, oriented like the area-weighted face normal
  std::size_t size() const { return kmin.size(); }
  double mean(std::size_t v) const { return 0.5 * (kmin[v] + kmax[v]); }
};

// Curvature index of Fig 8.2: 1/2 − (1/π)·atan((κmin + κmax)/(κmax − κmin)), in [0, 1]: 0 at convex umbilics,
// 1/4 on convex cylinders, 1/2 on minimal saddles and flats, 1 at concave umbilics.
double curvature_index(double kmin, double kmax);

// eq. 8.4 at one absolute radius (mesh units, > 0), for every vertex. One-shot: builds a MultiScaleEstimator;
// throws std::invalid_argument on a non-positive radius or on a mesh with out-of-range indices or non-finite
// coordinates.
CurvatureField estimate(const Mesh& m, const Topology& t, double radius);

// ---- Building blocks (shared with the naive reference in bench/curvature and the tests) ----

// |e ∩ B| / |e| for the segment a→b and the closed ball (centre c, radius r): exact, in [0, 1].
double segment_ball_fraction(const Vec3& a, const Vec3& b, const Vec3& c, double r);
// Area of triangle (p0, p1, p2) ∩ ball(c, r), exact: the ball cuts the triangle's plane in a disk of radius
// sqrt(r² − d²) and the area of triangle ∩ disk is the sum over the triangle's edges of the signed area of
// (disk centre, edge) ∩ disk (a triangle part where the edge is inside, circular sectors where it is outside).
double triangle_ball_area(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& c, double r);
// The eq. 8.4 contribution of a whole interior edge a→b with signed dihedral angle beta: β|e| ē ēᵀ.
Eigen::Matrix3d edge_tensor(const Vec3& a, const Vec3& b, double beta);

// Principal frame of one tensor T' (see CurvatureField). nref is the reference normal (area-weighted face
// normal of the 1-ring): the normal is the eigenvector closest to it, not the one of smallest |eigenvalue|,
// which fails on developable regions where the zero principal curvature competes with it. When other
// eigenvalues lie within kNormalDegeneracy·max|λ| of the chosen one their eigenvectors are not separable, and
// the normal is nref projected onto that whole eigenspace; the principal pair then comes from T' restricted to
// the plane orthogonal to the normal.
struct PrincipalFrame {
  double kmin = 0, kmax = 0;
  Vec3 dmin{0, 1, 0}, dmax{1, 0, 0}, normal{0, 0, 1};
};
inline constexpr double kNormalDegeneracy = 0.05;
PrincipalFrame principal_frame(const Eigen::Matrix3d& T, const Vec3& nref);
// Fills kmin/kmax/dmin/dmax/normal of f from f.tensor (principal_frame per vertex, nref = vertex_normals).
void analyse(CurvatureField& f, const std::vector<Vec3>& nref);

// Reusable multi-scale estimator: the neighbourhood structure is built once per mesh and each scale is
// then one call (each scale is its own task-graph node in the engine).
//
// Structure: a bounding-volume hierarchy over the triangles (leaves of ≤ 8), each interior edge with β ≠ 0 owned by
// one of its faces, every node carrying Σ area and Σ β|e| ē ēᵀ of what it holds. A node entirely inside the ball
// adds its sums, one entirely outside is skipped, and only triangles and edges cut by the sphere are clipped.
// Vertices are processed in compact clusters of 16 (median splits) that share the traversal of the upper levels.
// Each vertex's sum runs in an order fixed by the mesh: same bits whatever the thread count.
// Cost on bunny00 (37.7k vertices): see bench/curvature (all 15 scales in seconds; naive: minutes).
// The estimator copies what it needs: the mesh and topology may be destroyed after construction.
class MultiScaleEstimator {
 public:
  MultiScaleEstimator(const Mesh& m, const Topology& t);
  ~MultiScaleEstimator();
  MultiScaleEstimator(const MultiScaleEstimator&) = delete;
  MultiScaleEstimator& operator=(const MultiScaleEstimator&) = delete;
  CurvatureField at_radius(double radius) const;  // thread-safe; radius in mesh units, > 0; exact (eq. 8.4)
  // The same, band-limited where `sampling` asks for it (SamplingOptions); spacing 0 = the exact at_radius.
  CurvatureField at_radius(double radius, const SamplingOptions& sampling) const;
  // One scale given in % of the bounding-box diagonal.
  CurvatureField at_percent(double percent) const { return at_radius(percent * 0.01 * diagonal()); }
  // The size "% of the diagonal" refers to: principal_diagonal(m) (rotation-invariant; equals the
  // axis-aligned bounding-box diagonal for a shape in its principal frame).
  double diagonal() const;

 private:
  struct Impl;
  Impl* impl_;
};

struct FilterOptions {
  int steps = 2;      // number of smoothing passes (normals, then directions); Fig 8.6 uses two; 0 = identity
  double nu = 0.5;    // ν of eq. 8.16 (dimensionless weight of the 1-ring average against the vertex itself)
};
// eq. 8.16, `steps` times: (1) n_i := normalize(n_i + ν Σ_j w_ij n_j) over the 1-ring, w_ij = |q_j − q_i| /
// Σ_k |q_k − q_i| (the chapter's distance ratios); (2) the principal directions of the current tensor in the
// smoothed tangent planes; (3) the same filter on dmax (neighbours' axes sign-aligned first, result projected on
// the tangent plane), dmin = n × dmax; (4) T' := κmax dmin dminᵀ + κmin dmax dmaxᵀ with the ORIGINAL κ (the
// filter moves frames, not curvatures). steps = 0 returns the input unchanged. Jacobi updates (each pass reads
// the previous one only), so the result does not depend on the thread count. `in` is taken by value: a caller
// that replaces its field by the filtered one moves it in and saves a copy of every per-vertex array.
CurvatureField filter(const Mesh& m, const Topology& t, CurvatureField in, const FilterOptions& o);

}  // namespace umbi::curvature
