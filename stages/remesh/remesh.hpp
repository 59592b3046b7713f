#pragma once
// Regular remeshing of the curved triangles (chapter §8.3.3, Fig. 8.12): each patch's straight triangle in its
// harmonic plane is subdivided to level L (a barycentric lattice with 2^L + 1 points per side,
// (2^L + 1)(2^L + 2)/2 vertices, 4^L triangles) and every lattice point is mapped back to the surface through
// the patch's parameterization (point location in the disk image, barycentric on the original face).
// All patches share the same connectivity (regular_triangle(L)); lattice vertex (i, j) has weight
// (1 − (i + j)/n, i/n, j/n) on the corners seeds[corner[0..2]] (smallest seed first, counter-clockwise in
// the surface orientation), a canonical vertex order for the spectral watermark.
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
};

struct RemeshedPatch {
  Mesh mesh;               // regular_triangle(level) connectivity with surface positions
  std::array<int, 3> seeds{};  // corner seeds in lattice order (seeds[corner[k]] of the patch)
  double hausdorff = 0;    // symmetric Hausdorff distance estimate to the original surface patch, mesh units
  double to_surface = 0;   // one side: remeshed samples → original surface, mesh units
  double from_surface = 0; // other side: original vertices inside the uv triangle → remeshed patch, mesh units
  double angle_distortion = 1, area_distortion = 1;  // copied from the patch's parameterization
};

// The shared connectivity: lattice vertices in row order (j outer, i inner), triangles counter-clockwise in
// (i, j). V holds the lattice in the plane z = 0 with corners (0,0), (1,0), (0,1). Throws if level ∉ [0, 10].
Mesh regular_triangle(int level);

// Remeshes every patch of the partition (parallel over patches; each result independent).
std::vector<RemeshedPatch> remesh(const Mesh& m, const partition::Partition& p, const RemeshOptions& o = {});

// All remeshed patches in one PLY, faces coloured by patch (Fig. 8.12).
void write_remeshed_ply(const std::string& path, const std::vector<RemeshedPatch>& r);

// Everything a user looks at, into directory `dir` (created): patches.ply (mesh coloured by patch),
// delaunay_edges.ply (Fig. 8.11), remeshed.ply (Fig. 8.12), patches.csv (face,patch), remesh.csv (per patch:
// seeds, angle and area distortion, Hausdorff in mesh units and % of the diagonal) and summary.txt.
void write_outputs(const std::string& dir, const Mesh& m, const partition::Partition& p,
                   const std::vector<RemeshedPatch>& r);

}  // namespace umbi::remesh
