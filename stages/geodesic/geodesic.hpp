#pragma once
// Wavefronts, approximate geodesic distance and the geodesic Voronoi diagram of a set of surface seeds
// (chapter §8.3.1 "Sampling Independent Wavefronts" and the first half of §8.3.2).
//
// What the chapter asks for. A front grown from a seed s is the intersection of the surface with a sphere
// of radius ρ around s, kept to the part connected to s through the mesh (the combinatorial front discards
// the disconnected pieces so that the patch stays a topological disk). Read literally, the radius at which
// that front reaches a vertex v is the minimax ("bottleneck") Euclidean distance
//        ρ(v) = min over mesh paths s → v of  max over the path's vertices x of |x − s|,
// which a Dijkstra-like queue computes in O(n log n) (Method::bottleneck_chord). It is sampling
// independent (it depends on the connectivity only through which vertices are connected, not on edge
// lengths), but it is a chord, not an arc: on a sphere ρ = 2R sin(θ/2) instead of Rθ (36 % short at the
// antipode), and on a bent shape (a finger, a horse's leg) ρ measures straight across.
//
// What we use instead (Method::fast_marching, the default). A fast-marching front with an exact circular
// ("point source") update per triangle: when A and B of triangle ABC are final with distances dA, dB from
// the same seed, the virtual source S is unfolded into the plane of ABC on the far side of AB
// (|SA| = dA, |SB| = dB) and C gets |SC| if the segment SC crosses AB (the front entered ABC through AB);
// every accepted vertex also relaxes its neighbours along edges (dA + |AC|), which is the only update
// Dijkstra has. The wavefront is therefore a circle in every unfolded strip of triangles, i.e. still
// "a sphere around the seed ∩ the surface, kept connected", but re-centred on the unfolded source each
// triangle, so it follows the surface (arc length) instead of cutting across it (chord). It is exact on a
// planar mesh for any sampling (so sampling independent in the strong sense there) and converges to the
// geodesic distance on smooth surfaces as the mesh is refined; Dijkstra on edges does not converge (it
// measures zig-zag paths along edge directions, the grid anisotropy of the chapter's Fig. 8.8).
// Obtuse triangles can make C final before the pair (A, B) whose unfolding would reach it; a later,
// smaller triangle update then re-opens C (label-correcting, GeodesicOptions::reopen), which removes most of
// the remaining sampling dependence at a negligible cost (each vertex is re-opened at most a few times).
//
// Measured (tests/geodesic/test_accuracy.cpp; relative error |d − exact|/exact over vertices ≥ 0.1 from one seed
// inside a triangle; synthetic sphere R = 1, plane 2 × 2, cylinder R = 1 × 4; max / mean):
//                         fast_marching         dijkstra (edges)    bottleneck_chord    fmm without reopen
//   sphere   10k regular  5.6e-3 / 1.1e-3       0.25 / 0.070        0.36 / 0.12         5.6e-3 / 1.1e-3
//   sphere   10k jittered 7.4e-3 / 1.4e-3       0.21 / 0.054        0.36 / 0.12         2.4e-2 / 1.1e-3
//   sphere   40k regular  3.2e-3 / 5.5e-4       0.18 / 0.069        0.36 / 0.12         3.2e-3 / 5.5e-4
//   sphere   40k jittered 3.7e-3 / 6.6e-4       0.17 / 0.051        0.36 / 0.12         5.2e-2 / 1.1e-3
//   plane    10k/40k      ≤ 3e-11 (exact)       0.13–0.20 / 0.04–0.06   0 (exact)       0.006–0.067 / 2e-4–3e-3
//   cylinder 10k regular  1.1e-4 / 6.5e-5       0.23 / 0.059        0.36 / 0.099        1.9e-2 / 1.9e-4
//   cylinder 10k jittered 2.8e-3 / 7.5e-5       0.33 / 0.052        0.36 / 0.099        4.3e-2 / 1.8e-3
//   cylinder 40k regular  2.7e-5 / 1.6e-5       0.15 / 0.057        0.36 / 0.099        3.1e-3 / 3.9e-5
//   cylinder 40k jittered 2.1e-3 / 2.0e-5       0.19 / 0.044        0.36 / 0.099        4.5e-2 / 2.3e-3
// Dijkstra's error does not shrink with refinement (it is the metric of the edge graph); the chord's is the
// 2 sin(θ/2)/θ of the arc. Voronoi labels of 12 seeds at two samplings agree on (area) 99.2–99.3 % (fast
// marching), 96.3–99.2 % (Dijkstra), 99.3–99.4 % (chord; on these convex shapes the chord is a monotone
// function of the arc near the seeds, so its Voronoi diagram is nearly the geodesic one, unlike on a bent
// shape: on horse.off the chord's labels differ from fast marching's on 5 % of the area).
// Known limitation: near a Voronoi boundary a triangle whose third vertex belongs to another cell gives no
// circular update, so the distances there fall back to edge updates (on a plane with two seeds: exact in the
// interior, up to 0.4 mean edge lengths too long along the bisector; the labels themselves are within 2 % of an
// edge of the exact bisector).
//
// Many seeds propagate simultaneously: each vertex keeps the first front that reaches it, which is the
// geodesic Voronoi diagram; a triangle update only combines two vertices of the same seed.
//
// Determinism and uniqueness. The queue pops by (distance, seed index, vertex index); the vertex index
// matters only on exact distance ties, which a jittered or real mesh does not have. Every floating-point
// formula is evaluated in an order fixed by the geometry (the two known vertices of a triangle update are
// ordered by distance, then position; sums over a face's three vertices are sorted), so relabelling the
// vertices and faces and rotating each face's vertex order (the `reorder` attack) gives bit-identical
// distances and labels. Single-threaded: a front is inherently sequential, and the engine parallelises
// across cells. O(n log n) (binary heap with lazy deletion).
//
// Multiple connected components: a component without a seed is not reached (distance +inf, seed −1);
// add_virtual_seeds gives such a component a virtual seed (its vertex of lexicographically smallest
// position), so that after coverage every face is labelled.
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"

#include <array>
#include <limits>
#include <vector>

namespace umbi::geodesic {

// A point on the surface: inside (or on the border of) face `face`, barycentric coordinates w.r.t.
// F[face][0..2] (non-negative, summing to 1). Umbilics lie inside triangles, hence not a vertex index.
struct SurfacePoint {
  int face = -1;
  Vec3 barycentric{1.0, 0.0, 0.0};
};

// The surface point at vertex v: the incident face of largest area (then largest angle at v, then largest sum
// of squared edges, each up to rounding), remaining ties by the lexicographically smallest sorted corner
// positions — index-free, and kept by a similarity unless faces tie on all three — with weight 1 on v. The
// distances do not depend on which incident face is chosen.
// Throws std::invalid_argument if v is out of range or isolated.
SurfacePoint vertex_point(const Mesh& m, const Topology& t, int v);
// Position b0·V0 + b1·V1 + b2·V2 (summed in an order fixed by the vertex positions, so invariant under
// face rotation). Throws std::invalid_argument for a face out of range.
Vec3 position(const Mesh& m, const SurfacePoint& p);
// Closest point of the mesh to q (brute force over all faces, O(F)); ties by lowest face index.
// For mapping points given in 3D (e.g. from another sampling of the same shape) onto the mesh.
SurfacePoint closest_surface_point(const Mesh& m, const Vec3& q);

enum class Method {
  fast_marching,     // circular-unfolding fast marching + edge relaxation (default; see above)
  bottleneck_chord,  // the chapter's literal front: minimax Euclidean distance along mesh paths
  dijkstra,          // shortest path along mesh edges (the classical baseline of Fig. 8.8)
};
const char* method_name(Method m);

struct GeodesicOptions {
  Method method = Method::fast_marching;
  // Fronts stop at this radius (mesh units): vertices farther from every seed stay unreached
  // (distance +inf, seed −1). +inf: propagate over the whole surface. For growing bounded patches.
  double max_distance = std::numeric_limits<double>::infinity();
  // fast_marching only: re-open a final vertex when a later triangle update lowers its distance by more
  // than reopen_tolerance (relative), and propagate the correction. false: classic one-pass fast marching.
  bool reopen = true;
  double reopen_tolerance = 1e-9;  // relative to the vertex's distance
  int max_reopen = 8;              // re-openings per vertex at most (bounds the cost on degenerate meshes)
};

struct GeodesicField {
  // Per vertex: the front radius at which it was first reached, i.e. the approximate geodesic distance to
  // the nearest seed (mesh units); +inf if unreached (no seed in its component, or beyond max_distance).
  std::vector<double> distance;
  // Per vertex: index (into the seed list) of the seed whose front reached it first; −1 if unreached.
  std::vector<int> vertex_seed;
  // Per face: the seed reached first at the face's barycentre. Where the three vertices agree, theirs;
  // otherwise, for each candidate seed s among them, d_s is extended to the other vertices through the face
  // (d_s(v) = min over the face's s-vertices u of d(u) + |u − v|; bottleneck: max(d(u), |v − s|)), averaged
  // over the three vertices (= linear interpolation at the barycentre), and the smallest wins (ties: lower
  // seed index). −1 if none of its vertices is reached.
  std::vector<int> face_seed;
  std::vector<Vec3> seed_position;  // position() of each seed, mesh units
  Method method = Method::fast_marching;  // the method that produced the field
  std::size_t reopened = 0;  // diagnostics: number of re-openings (fast_marching with reopen)
};

// Propagates fronts from all seeds at once (geodesic Voronoi diagram). Seeds: face index in range and
// barycentric coordinates finite (clamped to ≥ 0 and renormalised). Throws std::invalid_argument on a bad
// seed or a topology that does not match the mesh. Empty seed list: everything unreached.
GeodesicField propagate(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds,
                        const GeodesicOptions& o = {});
// The baseline: shortest paths along mesh edges (= propagate with Method::dijkstra).
GeodesicField dijkstra(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds);

// A point where three cells meet: a face whose three vertices carry three different seeds (chapter §8.3.2:
// "when three different wavefronts ... meet in a triangle, a new centroid c_{i1,i2,i3} is added with the
// coordinates of the barycenter of this triangle"). Adjacent such faces with the same seed triple (a
// jagged junction can produce 3 of them, by Sperner's lemma an odd number with orientation) are one
// Voronoi vertex, represented by the face where the three seeds' interpolated distances at the barycentre
// are closest (smallest max − min; ties by face index).
//
// Beside it, `equidistant`: the point of the junction where the three seeds' distances, interpolated linearly
// over a face, are equal (in the junction face that holds it, or nearly — within kVoronoiOutside in barycentric
// units —, clamped into it; else the barycentre above). It moves continuously with the surface, where the
// barycentre jumps by a face under any re-sampling (PartitionOptions::clip_circles centres the circles there).
inline constexpr double kVoronoiOutside = 0.25;
struct VoronoiVertex {
  int face = -1;
  Vec3 position{Vec3::Zero()};   // barycentre of `face`
  std::array<int, 3> seeds{};    // the three seed indices, ascending
  double radius = 0;             // mean of the three seeds' interpolated distances at the barycentre
  SurfacePoint equidistant;      // see above
};
// Voronoi vertices, sorted by (seeds, position lexicographic), hence in an order independent of the indexing.
// Faces touching an unreached vertex are ignored. On a closed genus-0 surface with k well-spread seeds there are
// 2k − 4 of them and 3k − 6 adjacencies (Euler; asserted in tests/geodesic).
std::vector<VoronoiVertex> voronoi_vertices(const Mesh& m, const GeodesicField& field);

// Two cells that touch: at least one mesh edge joins a vertex of seed a to a vertex of seed b (the Voronoi
// boundary crosses it). The dual of this graph is the geodesic Delaunay triangulation (§8.3.2).
struct VoronoiEdge {
  int a = -1, b = -1;      // seed indices, a < b
  int crossing_edges = 0;  // number of mesh edges joining the two cells
  double length = 0;       // Σ of those edges' lengths: a scale for how strongly the cells touch, mesh units
};
// Voronoi adjacency sorted by (a, b).
std::vector<VoronoiEdge> voronoi_adjacency(const Mesh& m, const Topology& t, const GeodesicField& field);

// Coverage (§8.3.2, "virtual geodesic circles centred at the farthest point"): returns `seeds` followed by
// virtual seeds, added one at a time at the vertex farthest (by o.method's distance) from all current seeds,
// until every vertex that belongs to a face is within max_radius (mesh units) of a seed. Unreached
// components come first (their vertex of lexicographically smallest position); distance ties are broken by
// position (lexicographic), so the result does not depend on vertex order. Each added seed's front is
// warm-started on the previous field (it takes over the vertices it reaches first; the other fronts are not
// re-run), so a step costs about the new cell, not the mesh; coverage is confirmed on a full propagate() of the
// returned seeds (the field the caller will compute), resuming from it if needed. So
// propagate(m, t, result, o).distance ≤ max_radius on every face vertex. Throws std::invalid_argument if
// max_radius ≤ 0 or not finite.
std::vector<SurfacePoint> add_virtual_seeds(const Mesh& m, const Topology& t, const std::vector<SurfacePoint>& seeds,
                                            double max_radius, const GeodesicOptions& o = {});
// k farthest-point samples (by o.method's distance, warm-started as above), the first one given; same tie
// rules. Components not containing `first` get a sample before any other farthest point. Fewer than k only if
// every face vertex is already a sample. Throws std::invalid_argument if k < 1.
std::vector<SurfacePoint> farthest_point_samples(const Mesh& m, const Topology& t, int k, const SurfacePoint& first,
                                                 const GeodesicOptions& o = {});

}  // namespace umbi::geodesic
