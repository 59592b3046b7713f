#pragma once
// Harmonic parameterization of a topological disk cut out of a mesh (chapter §8.3.2, "a harmonic
// parameterization of the disk": the geodesic circle patch around a centroid is mapped to the unit disk).
//
// Choices. Cotangent weights w_ij = (cot α_ij + cot β_ij)/2 (the discrete Dirichlet energy), clamped below at
// HarmonicOptions::min_weight × (mean |w|): negative cotangents (obtuse triangles) are what can fold a
// harmonic map, and with positive symmetric weights and a convex boundary the map is a Tutte embedding, hence
// bijective (Floater 2003). The outer boundary loop (the longest by length) goes to the unit circle by arc
// length, counter-clockwise in the face orientation, starting at its lexicographically smallest vertex, so
// uv orientation agrees with the surface's. Inner loops (mesh holes inside the patch) are closed by a virtual
// fan vertex (spoke weight = mean |w|), so the system is that of a triangulated disk with positive weights and
// the Tutte guarantee still holds; the hole's image is the fan's polygon.
// Eigen SimplicialLDLT on a matrix assembled in an order fixed by vertex positions (local vertices are sorted
// lexicographically by position), so relabelling the mesh gives bit-identical uv.
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"

#include <Eigen/Core>

#include <array>
#include <functional>

#include <string>
#include <vector>

namespace umbi::partition {

struct HarmonicOptions {
  // Lower clamp of the cotangent weights, relative to the mean absolute weight (dimensionless). > 0 keeps
  // every weight positive (bijective Tutte-type map); 0 would allow the negative weights of obtuse triangles.
  double min_weight = 1e-3;
};

// A point of a mesh edge: (1 − t)·V[a] + t·V[b] (the local vertices of a clipped disk map on its rim).
struct EdgePoint {
  int a = -1, b = -1;
  double t = 0;
};

struct DiskMap {
  bool ok = false;           // false: not a disk with holes (handles, pinched boundary, no boundary); uv empty
  std::string reason;        // why not ok
  std::vector<int> vertices; // local → mesh vertex, sorted by position; −1: a point on a mesh edge (edge_points)
  std::vector<EdgePoint> edge_points;  // per local vertex where vertices[i] < 0 (empty for an unclipped map)
  std::vector<int> faces;    // mesh faces of the patch (as given, sorted ascending; a clipped face once per piece)
  std::vector<Face> local_faces;            // per face, local vertex indices (mesh corner order)
  std::vector<Eigen::Vector2d> uv;          // per local vertex, in the closed unit disk
  int boundary_loops = 0;    // 1 for a disk; > 1 when mesh holes lie inside the patch
  int flipped = 0;           // faces with uv signed area ≤ 0 (0 ⇔ bijective, the boundary being convex)
  int degenerate = 0;        // triangle maps only: boundary "ears" (3 vertices on one side), zero uv area
  bool bijective() const { return ok && flipped == 0; }
  // The surface point of local vertex i (a mesh vertex or a point of a mesh edge).
  Vec3 point(const Mesh& m, int i) const {
    const int v = vertices[static_cast<std::size_t>(i)];
    if (v >= 0) return m.V[static_cast<std::size_t>(v)];
    const EdgePoint& e = edge_points[static_cast<std::size_t>(i)];
    return (1 - e.t) * m.V[static_cast<std::size_t>(e.a)] + e.t * m.V[static_cast<std::size_t>(e.b)];
  }
  // Whether local face i is a piece of a face cut by the rim (it has a vertex on a mesh edge).
  bool clipped_face(std::size_t i) const {
    for (int c : local_faces[i])
      if (vertices[static_cast<std::size_t>(c)] < 0) return true;
    return false;
  }
};

// Maps the mesh faces `faces` (a connected patch) to the unit disk. Returns ok = false (with a reason) when
// the patch has genus > 0, a vertex with two boundary fans, or no boundary; throws std::invalid_argument on
// out-of-range faces and std::runtime_error if the sparse factorisation fails.
DiskMap harmonic_disk_map(const Mesh& m, std::vector<int> faces, const HarmonicOptions& o = {});

// The geodesic disk {dist ≤ R} cut exactly at its rim and mapped to the unit disk like harmonic_disk_map.
// `inner`: the faces with every corner inside (one connected patch; inner boundary loops — islands beyond R the
// caller did not fill, mesh holes — are kept and closed by fans); `dist`: the distance from the disk's centre at
// the vertices of `inner` and of the faces around it. The faces outside `inner` that touch a vertex of its
// outer (longest) boundary loop are clipped along the isoline dist = R (linear on their edges: a triangle or a
// quadrilateral piece, split along its shorter diagonal; a corner outside the patch but within R — the circle
// poking out between two faces — becomes a rim vertex itself), so the boundary that goes onto the unit circle
// is the geodesic circle, not the zig-zag of whole faces inside it, which moved with every re-sampling of the
// surface (and the whole map with it: Head, midpoint subdivision, lattice moved by 0.03–0.2 % of the diagonal
// with the very same seeds). ok = false (with a reason) when that ring is not clean (a distance unknown, a
// pinched rim, a ring face touching an inner loop, pieces that change the boundary loops); the caller then
// keeps the unclipped map.
DiskMap harmonic_clipped_disk_map(const Mesh& m, const Topology& t, std::vector<int> inner, const std::vector<double>& dist,
                                  double R, const HarmonicOptions& o = {});

// Harmonic map of a topological disk (faces) onto the equilateral triangle inscribed in the unit circle
// (vertices at angles 90°, 210°, 330°, counter-clockwise): the three mesh vertices `corners` (on the outer
// boundary loop) go to the triangle's vertices, corners[0] to the first and the next one met along the loop
// (face orientation) to the second; each boundary arc between two corners goes to its side by arc length, the
// interior by the same cotangent system as harmonic_disk_map (Tutte: convex boundary, positive weights ⇒ no
// fold-over). corner_uv[k] receives the uv of corners[k]. ok = false (with a reason) also when a corner is not
// on the outer loop or two corners coincide. The partition's fallback for final curved triangles whose
// interfaces are not three clean runs (harmonic_boundary_map with interface sides is the default).
DiskMap harmonic_triangle_map(const Mesh& m, std::vector<int> faces, const std::array<int, 3>& corners,
                              std::array<Eigen::Vector2d, 3>& corner_uv, const HarmonicOptions& o = {});

// General convex boundary: `place` receives the outer boundary loop (mesh vertices, counter-clockwise in the
// face orientation, starting at its smallest-position vertex) and writes one uv per loop vertex on a convex
// polygon (several consecutive vertices may share one uv: faces between them are then degenerate); returning
// false gives ok = false. The interior is solved as in harmonic_disk_map.
using BoundaryPlacer = std::function<bool(const std::vector<int>& loop, std::vector<Eigen::Vector2d>& uv)>;
DiskMap harmonic_boundary_map(const Mesh& m, std::vector<int> faces, const BoundaryPlacer& place,
                              const HarmonicOptions& o = {});

// Per-face Jacobian singular values σ1 ≥ σ2 of the map surface → uv, after scaling uv so that the total uv
// area equals the total surface area of the faces (so σ1σ2 = 1 on average). Returned as (σ1, σ2).
std::vector<Eigen::Vector2d> face_singular_values(const Mesh& m, const DiskMap& d);

// Lexicographic order of positions (x, then y, then z): the tie-breaker that makes results index-free.
inline bool position_less(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

}  // namespace umbi::partition
