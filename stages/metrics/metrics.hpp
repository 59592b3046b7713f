#pragma once
// Surface distance between an original mesh and an attacked (or watermarked) one, METRO-style
// (Cignoni, Rocchini, Scopigno 1998): each surface is sampled densely (its vertices plus area-weighted,
// stratified face samples) and every sample's exact distance to the other surface is taken through a BVH.
// The chapter reports distortion this way, as RMS and Hausdorff distances in % of the bounding-box diagonal.
#include "mesh/mesh.hpp"
#include "metrics/bvh.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace umbi::metrics {

struct DistanceOptions {
  std::size_t min_samples = 200000;  // face samples per direction, at least (the figure converges well before)
  double samples_per_face = 3.0;     // and at least this many face samples per face of the sampled mesh
  double samples_per_area = 0.0;     // and at least this many per unit area (mesh units⁻²); 0 = not used
  bool include_vertices = true;      // also sample every vertex (METRO's vertex sampling)
  std::uint64_t seed = 0x6d6574726fULL;  // seeds the per-face stratified offsets (Rng(mix_seed(seed, face)))
};

struct DistanceResult {
  double rms_ab = 0, rms_ba = 0;              // one-sided RMS: samples of original → attacked, and back
  double hausdorff_ab = 0, hausdorff_ba = 0;  // one-sided maxima
  double rms = 0;        // symmetric: max of the two RMS (METRO's MRMS), mesh units
  double hausdorff = 0;  // symmetric Hausdorff: max of the two maxima, mesh units
  double diag = 0;       // bounding-box diagonal of the original, mesh units
  double rms_diag = 0, hausdorff_diag = 0;    // rms and hausdorff in % of diag
  std::size_t samples_ab = 0, samples_ba = 0; // sample counts of each direction
  std::size_t samples = 0;                    // samples_ab + samples_ba
};

// One-sided sums of the samples of mesh a measured against the surface in `b`.
struct OneSided {
  double sum_sq = 0;     // Σ d²
  double max = 0;        // max d
  std::size_t count = 0; // number of samples
  double rms() const { return count ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0; }
};
OneSided one_sided_distance(const Mesh& a, const TriangleBVH& b, const DistanceOptions& o = {});

// Symmetric METRO distance between two meshes (any connectivity). Deterministic for any thread count:
// samples are processed in fixed chunks whose partial sums are combined in chunk order.
// Throws std::invalid_argument on a mesh without faces.
DistanceResult surface_distance(const Mesh& original, const Mesh& attacked, const DistanceOptions& o = {});

// Distance of each point to the surface (e.g. to colour a mesh's vertices by their error).
std::vector<double> point_distances(const std::vector<Vec3>& points, const TriangleBVH& surface);

}  // namespace umbi::metrics
