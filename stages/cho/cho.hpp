#pragma once
// The blind peer the chapter's scheme is compared against: the vertex-norm histogram watermark of Cho,
// Prost and Jung, "An oblivious watermarking for 3-D polygonal meshes using distribution of vertex norms",
// IEEE Trans. Signal Processing 55(1), 2007 — method I (mean modification).
//
// The distances ρ_i = |v_i − c| of the vertices to the surface centroid c (area-weighted: Σ A_f·b_f / Σ A_f,
// b_f the barycentre of face f) are split into `bins` equal-width bins over [ρ_min, ρ_max]. Inside bin n the
// norms are normalised to ρ̃ = (ρ − ρ_min,n)/(ρ_max,n − ρ_min,n) ∈ [0, 1), whose mean is ≈ 1/2 for a locally
// flat distribution. Bit 1 is written by raising that mean to ≥ 1/2 + α, bit 0 by lowering it to ≤ 1/2 − α,
// through the histogram mapping ρ̃' = ρ̃^k (k < 1 raises the mean, k > 1 lowers it); each vertex then moves
// radially, v' = c + ρ'·(v − c)/ρ. Detection needs no original: the same centroid and bins are computed from
// the received mesh, and a bin whose mean of ρ̃ exceeds 1/2 reads 1.
//
// The map ρ̃^k fixes 0 and 1, so the bin edges — and the two vertices that define ρ_min and ρ_max — never
// move: the watermarked mesh carries its own bin layout. The centroid, however, moves slightly with the
// vertices, so embedding is repeated `iterations` times, each pass re-computing the centroid of the current
// mesh, re-measuring every bin about it and correcting only the bins that no longer meet their target.
//
// Invariances: ρ̃ is unchanged by rotation, translation and uniform scale. Everything is computed on the
// geometry-only canonical vertex/face order (canonical_order in mesh/mesh.hpp), so embed() commutes exactly
// — bit for bit — with any relabelling of the vertices and faces, and detect() gives identical means.
#include "mesh/mesh.hpp"
#include "metrics/metrics.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace umbi::cho {

struct ChoOptions {
  int bins = 64;          // N: number of vertex-norm bins = payload length in bits, ≥ 1
  double strength = 0.05; // α: the bin mean of ρ̃ is pushed to ≥ 1/2 + α (bit 1) or ≤ 1/2 − α (bit 0);
                          // dimensionless (a fraction of the bin width), in [0, 0.5)
  int iterations = 3;     // embedding passes, each about the re-computed centroid of the current mesh, ≥ 1
};

// The key's assignment of payload bits to bins: bin_of_bit[j] = the bin (0 = innermost) carrying bit j.
// A Fisher–Yates permutation drawn from Rng(mix_seed(key, hash_string("cho-bins"))).
std::vector<int> bin_permutation(std::uint64_t key, int bins);

// Area-weighted centroid of the surface, Σ A_f·b_f / Σ A_f, summed in the canonical face order so the result
// is independent of the vertex and face order. Throws std::invalid_argument on a mesh without area.
Vec3 surface_centroid(const Mesh& m);

// Embeds `payload` (one 0/1 byte per bin, payload.size() == o.bins) under `key`. Returns a mesh with the same
// vertex count and faces as `m`; only vertex positions change, each along its ray from the centroid.
// Throws std::invalid_argument on a bad payload or options, or a mesh without faces/area or with all vertices
// at one distance from the centroid.
Mesh embed(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload, const ChoOptions& o = {});

struct ChoDetection {
  std::vector<std::uint8_t> bits;   // bits[j] = 1 when bin_means[j] > 1/2, in payload order
  std::vector<double> bin_means;    // mean of ρ̃ in the bin carrying payload bit j (0.5 for an empty bin)
  std::vector<int> bin_counts;      // vertices counted in that bin (the ρ_min/ρ_max vertices excluded)
};

// Blind detection: bins from the mesh's own centroid, ρ_min and ρ_max; only o.bins is used.
ChoDetection detect(const Mesh& m, std::uint64_t key, const ChoOptions& o = {});

// Fraction of positions where a and b differ; throws std::invalid_argument on different or zero lengths.
double bit_error_rate(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);

struct CalibrationOptions {
  double strength_max = 0.3;  // upper end of the α bracket (dimensionless); doubled (up to 0.49) if too weak
  int max_evaluations = 10;   // embed + distance evaluations of the bisection, ≥ 2
  double tolerance = 0.03;    // stop once |achieved / target − 1| ≤ this (relative)
  metrics::DistanceOptions distance;  // the METRO sampling of the distortion measure
};

struct ChoCalibration {
  double strength = 0;      // α found
  double mrms_percent = 0;  // achieved surface_distance(original, watermarked).rms_diag, in % of the diagonal
  int evaluations = 0;      // embeds (and distances) computed
};

// Finds α by bisection so that the METRO MRMS (metrics::surface_distance, rms_diag = max of the two one-sided
// RMS, in % of the original's bounding-box diagonal) of the watermarked mesh is ≈ target_rms_percent.
// o.strength is ignored; o.bins and o.iterations are used as given. Returns the evaluated α whose MRMS is
// closest to the target. Throws std::invalid_argument for target ≤ 0, std::runtime_error if even the
// strongest α stays below the target.
ChoCalibration calibrate_strength(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload,
                                  double target_rms_percent, const ChoOptions& o = {},
                                  const CalibrationOptions& c = {});

}  // namespace umbi::cho
