#pragma once
// Bounding-volume hierarchy over the triangles of a mesh: exact closest-point and ray queries.
// Used by the METRO-style surface distance (metrics.hpp) and by later stages that project points onto a
// surface (closest point) or along normals (ray / line queries). Queries are const and thread-safe.
#include "mesh/mesh.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace umbi::metrics {

// Ray o + t·d against triangle (a, b, c) (Möller–Trumbore, double-sided). On a hit with t in [tmin, tmax]
// returns true and writes t and the barycentric coordinates (wa, wb, wc) of the hit point.
bool ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, double tmin,
                  double tmax, double& t, Vec3& bary);

struct ClosestHit {
  double dist = std::numeric_limits<double>::infinity();  // Euclidean distance from the query, mesh units
  int face = -1;                                           // face index in the mesh given to build()
  Vec3 point = Vec3::Zero();                               // closest surface point
  Vec3 barycentric = Vec3::Zero();                         // of `point` in face (weights of F[face][0..2])
};

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  // ray parameter of the hit (distance if |dir| = 1)
  int face = -1;                                        // -1: no hit
  Vec3 barycentric = Vec3::Zero();
  bool hit() const { return face >= 0; }
};

struct BVHOptions {
  int leaf_size = 4;  // maximum triangles per leaf
};

class TriangleBVH {
 public:
  using Options = BVHOptions;

  TriangleBVH() = default;
  explicit TriangleBVH(const Mesh& m) { build(m); }
  TriangleBVH(const Mesh& m, const Options& o) { build(m, o); }

  // Median split on the longest axis of the centroid bounds; AABB nodes stored depth-first in one array
  // (left child = next node). Copies the triangle corners, so the mesh may die after build().
  void build(const Mesh& m, const Options& o = {});

  // Exact closest point of the surface to p; throws std::runtime_error on an empty hierarchy.
  ClosestHit closest(const Vec3& p) const;
  // Closest point among the triangles within max_dist of p; face = -1 when there is none.
  ClosestHit closest(const Vec3& p, double max_dist) const;

  // Whether some triangle lies within squared distance r2 of p (stops at the first one found).
  bool any_within2(const Vec3& p, double r2) const;
  // max(floor2, max over `points` of the squared distance to the surface): the one-sided Hausdorff distance
  // squared, bit-identical to the maximum of closest() over the points, at the cost of an any-hit test for
  // every point that cannot raise the running maximum.
  double max_distance2(const std::vector<Vec3>& points, double floor2 = 0) const;

  // First hit of the ray origin + t·dir with t in [tmin, tmax] (both faces of a triangle count).
  RayHit intersect(const Vec3& origin, const Vec3& dir, double tmax = std::numeric_limits<double>::infinity(),
                   double tmin = 0.0) const;
  // Hit of the line origin + t·dir nearest to the origin in |t| ≤ max_abs_t (t negative behind the origin):
  // projection of a point onto a surface along its normal, whichever side the surface lies on.
  RayHit intersect_line(const Vec3& origin, const Vec3& dir,
                        double max_abs_t = std::numeric_limits<double>::infinity()) const;

  bool empty() const { return nodes_.empty(); }
  std::size_t num_faces() const { return face_.size(); }
  std::size_t num_nodes() const { return nodes_.size(); }

 private:
  struct Node {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // AABB
    int index = 0;  // leaf: first slot in face_/tri_; internal: right child (left child is this + 1)
    int count = 0;  // leaf: number of triangles; 0 for an internal node
  };
  std::vector<Node> nodes_;
  std::vector<int> face_;                    // original face index per slot (leaf order)
  std::vector<std::array<Vec3, 3>> tri_;     // triangle corners per slot

  int build_node(std::vector<int>& order, const std::vector<Vec3>& centroid, int begin, int end, int leaf_size);
};

}  // namespace umbi::metrics
