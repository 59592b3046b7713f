#pragma once
// Geodesic Delaunay partition of a mesh into curved triangles between seeds (chapter §8.3.2–8.3.3).
//
// Construction (one curved triangle per Voronoi vertex = geodesic Delaunay triangle):
//  1. Geodesic Voronoi diagram of the seeds (geodesic::propagate); its vertices c_{i1,i2,i3} (faces where three
//     fronts meet, geodesic::voronoi_vertices) are the centroids of the Delaunay triangles.
//  2. For each centroid, the geodesic circle patch: the faces within radius circle_margin × (farthest of its
//     three seeds) of the centroid (a bounded propagate from the centroid), kept to the component of the
//     centroid's face. The radius is enlarged until the three seeds' faces are inside, and shrunk (never below
//     the seeds) if the patch has a handle (the harmonic map needs a disk; mesh holes inside are allowed).
//  3. Harmonic map of that disk to the unit disk (harmonic.hpp). The seeds are located in the disk by their
//     barycentric coordinates; the straight triangle between their images is the Delaunay triangle in the
//     harmonic plane, and the faces whose barycentre image lies inside it are the curved triangle's claim.
//  4. Merging common edges: neighbouring curved triangles overlap or leave slivers along their shared edge
//     (each edge is straight in its own parameterization). A face claimed by several triangles goes to the
//     one whose parameterization is less distorted at that face (score |ln σ1/σ2| + |ln σ1σ2|, after scaling
//     uv to the patch's area); ties to the lower patch index. Faces the disk map crushes (σ1σ2 below
//     crushed_area_ratio: a leg or an ear inside the circle) are not claimed: no lattice drawn in that disk
//     could follow them. With min_claim_share, a sliver (a claim that is a small share of its own circle patch:
//     two Voronoi vertices close together) is left out of the merge. Each patch then keeps only its largest
//     connected piece (by area).
//  5. Coverage: faces nobody claims are "uncovered". Every uncovered region larger than virtual_region_percent
//     of the area (up to virtual_seeds_per_round of them, largest first) gets a virtual seed at its vertex
//     farthest from all seeds (chapter: "virtual geodesic circles centred at the farthest point") and
//     everything is recomputed, up to max_virtual_rounds times; circle patches whose Voronoi vertex did not
//     change are reused from the previous round. The remaining uncovered faces (slivers along edges, strips
//     along mesh borders) join the nearest patch through a face-to-face Dijkstra on barycentre distances.
//  6. Final parameterization (triangle_maps): each curved triangle's own faces are mapped onto a triangle
//     (harmonic_boundary_map): its three sides are its interfaces with its three neighbouring curved triangles
//     (by arc length), the short junction runs between interfaces collapse onto the triangle's vertices. The
//     regular lattice then covers exactly the patch's faces, and two neighbours parameterize their common side
//     by the same polyline, so their lattice rows agree (remesh.hpp merges them exactly). When the interfaces
//     are not three clean runs: corners at the boundary vertices nearest the seeds (harmonic_triangle_map);
//     when the faces are not a disk, the circle patch's map is kept.
//
// Uniqueness. Every step is a function of positions only (geodesic is reorder-invariant; disk vertices are
// sorted by position; sums run in fixed orders; ties broken by seed indices or positions), so relabelling the
// vertices/faces (the `reorder` attack) gives the same partition. Patches are sorted by seed triple; the
// per-patch work runs in parallel (TBB) but each patch's result depends on nothing else, and the merge runs in
// patch order, so the result does not depend on the thread count.
//
// Euler: on a closed surface of genus g with k well-spread seeds there are 2k − 4 + 4g curved triangles.
#include "geodesic/geodesic.hpp"
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"
#include "partition/harmonic.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace umbi::partition {

struct PartitionOptions {
  // Radius of the geodesic circle patch around a centroid, as a multiple of the distance from the centroid to
  // its farthest seed (dimensionless, > 1 so that the seeds lie strictly inside the disk).
  double circle_margin = 1.3;
  // Virtual seeds before the coverage rounds, by farthest-point sampling from the given seeds until every vertex
  // is within this geodesic radius of a seed (geodesic::add_virtual_seeds), % of the principal diagonal; 0 = none.
  // The rounds below place each virtual seed from the previous round's coverage, so a small change of one input
  // seed cascades through them over the whole mesh; farthest points land first on the extremities, which a
  // change elsewhere does not move (see the README's watermark section).
  double cover_radius_percent = 0;
  // Rounds of "add a virtual seed in the largest uncovered region and recompute" (0: never add seeds).
  int max_virtual_rounds = 6;
  // An uncovered region (connected faces no curved triangle claims) triggers a virtual seed when its area
  // exceeds this % of the surface area; smaller ones are slivers along shared edges / borders and are merged.
  double virtual_region_percent = 2.0;
  // Virtual seeds added per round at most, one per uncovered region above virtual_region_percent, largest
  // first (several protrusions — legs, ears — are then covered in one round instead of one per round).
  int virtual_seeds_per_round = 8;
  // A face whose circle-map area scale σ1σ2 (uv scaled to the disk's area, so 1 on average) is below this
  // ratio is crushed — a protrusion inside the circle — and is not claimed (dimensionless; 0 claims all).
  double crushed_area_ratio = 0.01;
  // Withdraw a virtual seed that does not shrink the largest uncovered region by ≥ 5 % and stop the rounds
  // (faster: on horse with 30 seeds 1 round instead of 3; fewer virtual seeds, so Euler counts then use them).
  bool withdraw_unproductive_seeds = false;
  // Re-map each final curved triangle onto a triangle (sides = its interfaces with its neighbours, step 6) for
  // the remeshing; false keeps the circle patch's map with the seeds' triangle drawn in it (the chapter's
  // literal construction: its lattice can leave faces of the patch uncovered and cover a neighbour's, and
  // crushed protrusions inside the circle are skipped; but it is the smoother function of the seed positions:
  // horse, 30 seeds each moved by 0.2 % of the diagonal: lattice motion per patch median 0.16 % vs 0.45 %).
  bool triangle_maps = true;
  // Drop remnant curved triangles (a few faces left after merging that lie farther from one of their seeds than
  // they are wide); their faces join the nearest patches.
  bool drop_remnants = true;
  // Drop a curved triangle whose claim (step 3) covers less than this share of its own circle patch's area: the
  // sliver of two Voronoi vertices close together (four near-cocircular seeds), whose few faces it keeps or
  // loses to its neighbours by margins rounding decides; its faces are merged again without it (dimensionless;
  // a typical claim is 0.13–0.20 of its circle patch; 0 keeps all, the chapter's construction, whose Euler
  // count 2k − 4 + 4g a dropped sliver breaks). The watermark sets it (watermark.hpp).
  double min_claim_share = 0.0;
  // Cut each circle patch exactly at its geodesic circle (harmonic_clipped_disk_map), centred at the Voronoi
  // vertex's equidistant point, instead of keeping the whole faces within the circle around the junction face's
  // barycentre (§8.3.2): the circle map — and with triangle_maps = false the lattice — then follows the
  // surface, not its sampling (Head, midpoint subdivision, the same seeds: lattice motion median 0.068 → 0.025 %
  // of the diagonal). Off by default: the chapter's construction.
  bool clip_circles = false;
  HarmonicOptions harmonic;           // cotangent weight clamp of the disk maps
  geodesic::GeodesicOptions geodesic; // front method (max_distance is ignored: set per patch)
};

struct Patch {
  std::array<int, 3> seeds{};  // seed indices (into Partition::seeds), ascending
  // Corner order for remeshing: seeds[corner[0]], seeds[corner[1]], seeds[corner[2]] are counter-clockwise in
  // uv (hence in the surface's orientation); corner[0] = 0 (the smallest seed).
  std::array<int, 3> corner{0, 1, 2};
  int centroid_face = -1;      // the Voronoi vertex's face
  double radius = 0;           // geodesic circle radius used, mesh units
  // The map the lattice goes through. With triangle_map (the default): the final faces mapped onto the
  // triangle inscribed in the unit circle (harmonic_triangle_map), every vertex of `faces` inside the uv
  // triangle; otherwise (patch not a disk) the circle patch's map, a superset of the final faces.
  DiskMap disk;
  DiskMap circle;              // harmonic map of the geodesic circle patch (claims, merging scores)
  bool triangle_map = false;   // disk is the triangle map of `faces`
  // Triangle map: a mesh vertex at the uv corner of seeds[k] (interface placement: where the next interface
  // starts; the junction run before it shares that uv).
  std::array<int, 3> corner_vertex{-1, -1, -1};
  Eigen::Vector2d corners[3];  // uv of the corners of seeds[0], seeds[1], seeds[2] in `disk`
  // Side k joins seeds[(k+1)%3] and seeds[(k+2)%3]; edge_neighbor[k] is the patch on its other side (same two
  // seeds, most shared mesh edges; −1: none, e.g. a mesh border), edge_count[k] the mesh edges they share.
  std::array<int, 3> edge_neighbor{-1, -1, -1};
  std::array<int, 3> edge_count{0, 0, 0};
  std::vector<int> claimed;    // faces whose barycentre image is inside the uv triangle (own parameterization)
  std::vector<int> faces;      // final faces of the patch after merging (sorted)
  // Distortion of the parameterization over `faces` (area-weighted means; 1 = none): angle = σ1/σ2,
  // area = max(σ1σ2, 1/(σ1σ2)) with uv scaled to the disk's area.
  double angle_distortion = 1, area_distortion = 1;
  bool bijective = false;      // disk map without flipped triangles
};

struct Partition {
  std::vector<geodesic::SurfacePoint> seeds;  // input seeds followed by the virtual ones
  int virtual_seeds = 0;
  std::vector<Patch> patches;                 // sorted by seed triple
  std::vector<int> face_patch;                // per mesh face: patch index, −1 if none (component without patch)
  int uncovered_faces = 0;                    // faces no curved triangle claimed (before merging into neighbours)
  int unassigned_faces = 0;                   // faces left with patch −1 at the end
  int failed_patches = 0;                     // dropped centroids: circle patch not mappable, or left empty
  int sliver_patches = 0;                     // of those, dropped by PartitionOptions::min_claim_share
};

// Partition of the mesh into curved triangles between the seeds. Throws std::invalid_argument on bad seeds or
// a topology that does not match the mesh.
Partition partition(const Mesh& m, const Topology& t, const std::vector<geodesic::SurfacePoint>& seeds,
                    const PartitionOptions& o = {});

// Circle patches built by earlier partition() calls on the same mesh, topology and options, reused where a
// Voronoi vertex (face, seed triple, radius) is bit-identical — e.g. after appending seeds, away from them. The
// result is the same as without the cache; only the time differs (remesh_to_tolerance's rounds).
class PartitionCache {
 public:
  PartitionCache();
  ~PartitionCache();
  struct Impl;
  std::unique_ptr<Impl> impl;
};
Partition partition(const Mesh& m, const Topology& t, const std::vector<geodesic::SurfacePoint>& seeds,
                    const PartitionOptions& o, PartitionCache& cache);

// The faces of a geodesic disk: those with every corner at `distance` ≤ R (per-vertex distances from its centre,
// e.g. a bounded geodesic::propagate), connected through edges to `face` (the centre's face, always included),
// in depth-first order from it. The circle patches' faces (step 2 above) before islands are filled.
std::vector<int> faces_within(const Mesh& m, const Topology& t, const std::vector<double>& distance, double R, int face);

// Topology of one patch (faces given as mesh face indices): χ = V − E + F and boundary loops. A topological
// disk has χ = 1 and one boundary loop.
struct PatchTopology {
  long euler = 0;
  int boundary_loops = 0;
  bool disk() const { return euler == 1 && boundary_loops == 1; }
};
PatchTopology patch_topology(const Mesh& m, const std::vector<int>& faces);

// Point location in a disk map: the local face containing uv point p (barycentric within −tol), or the face
// with the largest minimum barycentric coordinate among the nearby ones. Built once per disk (uniform grid).
class UVLocator {
 public:
  explicit UVLocator(const DiskMap& d);
  // Returns the local face index and writes barycentric coordinates w.r.t. local_faces[f][0..2]; −1 if none.
  int locate(const Eigen::Vector2d& p, Eigen::Vector3d& bary) const;
 private:
  const DiskMap& d_;
  int n_ = 1;
  double lo_ = -1.0, cell_ = 2.0;
  std::vector<std::vector<int>> grid_;
};

// Surface point of uv point p in patch's disk: 3D position (barycentric on the located face).
Vec3 map_to_surface(const Mesh& m, const DiskMap& d, const UVLocator& loc, const Eigen::Vector2d& p);

// Writers (what a user looks at): mesh coloured by patch (Fig. 8.11 left), the Delaunay edges between seeds as
// polylines drawn straight in the less distorted of the two adjacent parameterizations (Fig. 8.11),
// patches.csv (face,patch) and a plain-text summary (seeds, virtual seeds, patches, uncovered faces).
void write_partition_ply(const std::string& path, const Mesh& m, const Partition& p);
void write_delaunay_edges_ply(const std::string& path, const Mesh& m, const Partition& p, int samples_per_edge = 16);
void write_patches_csv(const std::string& path, const Partition& p);
void write_partition_summary(const std::string& path, const Partition& p);

}  // namespace umbi::partition
