#pragma once
// Regular remeshing of the curved triangles (chapter §8.3.3, Fig. 8.12): each patch's straight triangle in its
// harmonic plane is subdivided to level L (a barycentric lattice with 2^L + 1 points per side,
// (2^L + 1)(2^L + 2)/2 vertices, 4^L triangles) and every lattice point is mapped back to the surface through
// the patch's parameterization (point location in the disk image, barycentric on the original face).
// All patches share the same connectivity (regular_triangle(L)); lattice vertex (i, j) has weight
// (1 − (i + j)/n, i/n, j/n) on the corners seeds[corner[0..2]] (smallest seed first, counter-clockwise in
// the surface orientation), a canonical vertex order for the spectral watermark.
//
// Merging common edges (chapter §8.3.2, "giving the priority to the less distorted parameterization"): the
// side two neighbouring curved triangles share is evaluated on their common boundary polyline, taken from the
// less distorted of the two and copied into the other; every lattice corner goes to its seed, the move spread
// over the lattice by a discrete harmonic interpolation and projected back onto the surface. The patches then
// stitch into a watertight mesh (tests/remesh: on a sphere every shared side coincides point for point and the
// stitched remesh has no boundary edge). Hausdorff, per patch: remeshed samples → whole original surface, and
// the patch's original vertices → the whole remeshed surface (a vertex of a jagged face boundary is covered by
// the neighbour's lattice, not its own).
#include "mesh/mesh.hpp"
#include "partition/partition.hpp"

#include <string>
#include <vector>

namespace umbi::remesh {

struct RemeshOptions {
  int level = 4;  // subdivision level L ≥ 0 of the regular triangle
  // Hausdorff estimate: each remeshed triangle is sampled on a barycentric lattice with this many steps per
  // side (dimensionless, ≥ 1) and measured against the whole original surface (BVH); the reverse side measures
  // the original vertices whose uv lies inside the patch's triangle against the remeshed patch.
  int hausdorff_samples = 3;
  // Measure the Hausdorff distances (diagnostics; about a third of remesh()'s time on horse). false leaves
  // hausdorff, to_surface and from_surface at 0.
  bool hausdorff = true;
  // Merge the common edges of neighbouring patches (one definition per shared side, from the less distorted
  // parameterization; lattice corners at the seeds), so that the patches stitch into a watertight mesh.
  bool merge_shared_edges = true;
  // Sides (and seed corners) are merged only when the two versions are within this distance (% of the bounding
  // box diagonal): farther apart they are different curves of two patches touching twice (thin parts).
  // (the larger of the two: % of the diagonal, and mean edge lengths, since a corner can sit a few edges
  // from its seed on a coarse mesh).
  double merge_tolerance_percent = 1.0;
  // Also move every lattice corner onto its seed (the move spread over the lattice by a discrete harmonic
  // interpolation, re-projected onto the surface), so that corners coincide too and the stitched remesh is
  // closed (without it, a small hole remains around each seed: sphere max Hausdorff 0.40 % instead of 0.04 %).
  // Price: near the corners the lattice is no longer exactly the image of the regular uv lattice (offset up to
  // the corner's distance to its seed, a few mesh edges, fading to 0 inside), which a caller interpolating
  // lattice quantities at uv positions (watermark transfer) sees; false keeps the lattice = uv image.
  bool merge_corners = true;
  double merge_tolerance_edges = 3.0;
};

struct RemeshedPatch {
  Mesh mesh;               // regular_triangle(level) connectivity with surface positions
  std::array<int, 3> seeds{};  // corner seeds in lattice order (seeds[corner[k]] of the patch)
  double hausdorff = 0;    // symmetric Hausdorff distance estimate to the original surface patch, mesh units
  double to_surface = 0;   // one side: remeshed samples → original surface, mesh units
  // Other side: the patch's original vertices → the whole remeshed surface (triangle maps), or the original
  // vertices inside the uv triangle → this remeshed patch (circle maps), mesh units.
  double from_surface = 0;
  double angle_distortion = 1, area_distortion = 1;  // copied from the patch's parameterization
  // Merged sides: shared_side[c] = the patch whose boundary row is the same 3D points as this patch's side
  // opposite lattice corner c (−1: not shared, e.g. along a mesh border or a non-mutual neighbour).
  std::array<int, 3> shared_side{-1, -1, -1};
  double snap_distance = 0;  // largest move of a boundary lattice point by the merge, mesh units
};

// The shared connectivity: lattice vertices in row order (j outer, i inner), triangles counter-clockwise in
// (i, j). V holds the lattice in the plane z = 0 with corners (0,0), (1,0), (0,1). Throws if level ∉ [0, 10].
Mesh regular_triangle(int level);

// Remeshes every patch of the partition (parallel over patches; each result independent).
std::vector<RemeshedPatch> remesh(const Mesh& m, const partition::Partition& p, const RemeshOptions& o = {});

// Partition and remesh to a tolerance. The chapter adds virtual seeds where no geodesic circle reaches
// (coverage); the lattice of a curved triangle at level L can only follow the surface as closely as the triangle
// is small where the surface bends, so a fixed seed set cannot promise an accuracy (horse, 30 farthest-point
// seeds, L = 4: 37 of 76 patches within 0.2 % of the diagonal, the worst 2.9 %: legs and ears). Accuracy seeds close the gap the
// same way: every patch whose Hausdorff distance exceeds the tolerance gets a virtual seed at its vertex
// farthest from all seeds (the centre of its largest empty circle, where the lattice is coarsest), and the
// partition and remesh are recomputed, until every patch is within the tolerance or max_rounds is reached.
// Measured (L = 4, 0.2 %, 30 farthest-point seeds): bunny00 5 rounds → 111 seeds; horse 8 → 170;
// max-planck-remesh10k 4 → 77; igea 5 → 90; every mesh of the shared collection and the default data within 4–11
// rounds (bench_partition) except camel (0.207 % after 12 rounds, within after 13: hence max_rounds 20).
struct ToleranceOptions {
  double hausdorff_percent = 0.2;  // largest per-patch Hausdorff distance, % of the bounding-box diagonal
  int max_rounds = 20;             // refinement rounds at most (each: one partition and one remesh)
};
struct TolerantRemesh {
  partition::Partition partition;  // seeds = input seeds, then every virtual one (coverage and accuracy)
  std::vector<RemeshedPatch> patches;
  int rounds = 0;                  // refinement rounds run (0: the input seeds were enough)
  int accuracy_seeds = 0;          // virtual seeds added for accuracy (included in partition.virtual_seeds)
  double max_hausdorff = 0;        // worst patch, mesh units
  bool within = false;             // every patch within the tolerance
};
TolerantRemesh remesh_to_tolerance(const Mesh& m, const Topology& t, const std::vector<geodesic::SurfacePoint>& seeds,
                                   const partition::PartitionOptions& po, const RemeshOptions& ro,
                                   const ToleranceOptions& to = {});

// All remeshed patches in one PLY, faces coloured by patch (Fig. 8.12).
void write_remeshed_ply(const std::string& path, const std::vector<RemeshedPatch>& r);

// Everything a user looks at, into directory `dir` (created): patches.ply (mesh coloured by patch),
// delaunay_edges.ply (Fig. 8.11), remeshed.ply (Fig. 8.12), patches.csv (face,patch), remesh.csv (per patch:
// seeds, angle and area distortion, Hausdorff in mesh units and % of the diagonal) and summary.txt.
void write_outputs(const std::string& dir, const Mesh& m, const partition::Partition& p,
                   const std::vector<RemeshedPatch>& r);

}  // namespace umbi::remesh
