#pragma once
// The one mesh type every stage passes around: an indexed triangle list.
// Plain arrays (not OpenMesh) so that artefacts are cheap to copy, hash and compare; OpenMesh is used
// inside the stages that need its algorithms (I/O, decimation, subdivision) through to_openmesh/from_openmesh.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(): used by mesh.cpp/topology.cpp and every stage on Vec3
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace umbi {

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

struct Mesh {
  std::vector<Vec3> V;  // vertex positions, file units
  std::vector<Face> F;  // triangles, counter-clockwise seen from outside (outward normals)

  std::size_t nv() const { return V.size(); }
  std::size_t nf() const { return F.size(); }
  bool empty() const { return V.empty() || F.empty(); }
};

struct BBox {
  Vec3 lo{Vec3::Constant(0.0)}, hi{Vec3::Constant(0.0)};
  double diagonal() const { return (hi - lo).norm(); }
  Vec3 center() const { return 0.5 * (lo + hi); }
};

BBox bounding_box(const std::vector<Vec3>& points);
inline BBox bounding_box(const Mesh& m) { return bounding_box(m.V); }
// Length of the axis-aligned bounding-box diagonal: the paper's unit for every scale and strength.
inline double bbox_diagonal(const Mesh& m) { return bounding_box(m).diagonal(); }

// Rotation-invariant size for feature scales: the diagonal of the bounding box taken in the surface's own
// principal axes (area-weighted PCA of the surface, exact triangle second moments). It equals the
// axis-aligned diagonal for a shape already in its principal frame, and — unlike the axis-aligned one — is
// unchanged by a rotation, so scales and distances in "% of the diagonal" mean the same after an RST attack.
double principal_diagonal(const Mesh& m);

// A vertex and face order that depends on the geometry only: vertices sorted by position (x, then y, then z),
// each face rotated to start at its smallest vertex (orientation kept), faces sorted by their vertex triples.
// Running a stage on `mesh` instead of the input makes its result exactly — bit for bit — independent of the
// input's vertex and face order (the `reorder` attack), floating-point summation order included.
struct CanonicalMesh {
  Mesh mesh;
  std::vector<int> vertex_original;  // canonical vertex i is input vertex vertex_original[i]
  std::vector<int> face_original;    // canonical face f is input face face_original[f] ...
  std::vector<int> face_shift;       // ... whose corner k is input corner (k + face_shift[f]) % 3
};
CanonicalMesh canonical_order(const Mesh& m);
// m with the positions V of c.mesh's vertices (same connectivity as c.mesh, e.g. computed on it) put back in
// m's own vertex order: how a position-changing operation run in canonical order returns its result.
Mesh with_canonical_positions(const Mesh& m, const CanonicalMesh& c, const std::vector<Vec3>& V);

// Unnormalised face normal (twice the area times the unit normal).
Vec3 face_normal_area(const Mesh& m, std::size_t f);
double face_area(const Mesh& m, std::size_t f);
double surface_area(const Mesh& m);
// Signed volume (divergence theorem); negative when the faces point inward.
double signed_volume(const Mesh& m);
double mean_edge_length(const Mesh& m);
// Area-weighted vertex normals, unit length (zero vector for isolated vertices).
std::vector<Vec3> vertex_normals(const Mesh& m);

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection §5.1.5: Voronoi regions
// of the vertices, then the edges, then the interior; a zero-area triangle gives the closest of its edges).
// Writes the barycentric coordinates (wa, wb, wc) of the returned point when bary is given. Vertex regions
// return the vertex bit-exactly.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3* bary = nullptr);

// Reverses every face's orientation in place.
void flip_orientation(Mesh& m);
// Removes vertices that no face references; returns how many were removed. Face indices are remapped,
// vertex order otherwise kept.
std::size_t remove_unreferenced_vertices(Mesh& m);

// Order-independent but content-sensitive 64-bit fingerprint (FNV-1a over the raw arrays); used as
// an artefact identity, not as a cryptographic hash.
std::uint64_t fingerprint(const Mesh& m);

}  // namespace umbi
