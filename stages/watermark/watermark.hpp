#pragma once
// The whole blind watermarking scheme of the chapter, on one mesh: robust umbilics (§8.2) → geodesic Delaunay
// partition and regular remesh (§8.3) → spectral triplet embedding per patch (§8.4) → transfer of the
// watermark to the original vertices (Fig. 8.13) — and its blind detector (re-synchronisation by the same
// chain on the possibly attacked mesh, majority vote over patches).
//
// Choices where the chapter is silent:
//  * Transfer (Fig. 8.13). The chapter projects the original points on the watermarked remeshed surface along
//    their normals. Taken literally that replaces the mesh by its lattice approximation and flattens every
//    detail finer than the lattice spacing; interpolating the lattice's displacement at each vertex instead
//    keeps the detail but low-passes the mark (measured on max-planck-remesh10k, band 90–290 at L = 5: the
//    detector, re-sampling at the very same parameters, read patch BER 0.43). We move the original vertices
//    along their normals by the regularised least-squares offsets whose effect on the re-sampled lattice
//    points (each a barycentric mix of three vertices) is the mark's normal component there. Where the mesh
//    has fewer vertices than its patches' lattices (max-planck-remesh10k: 32 × 561 points for 10 000
//    vertices) the mark cannot be represented in full — the chapter's own condition, §8.4: "at least equal to
//    the number of points of the remeshed triangles". (Asking only for the read coefficients, with minimum-norm
//    offsets per patch, was tried: overlapping patches then fight over their shared vertices and the offsets
//    diverge.)
//  * Triplets of the height (height.hpp): the patch's height over its own plane on three consecutive
//    eigenvectors, because only the surface's shape — not the lattice's in-plane coordinates, which are the
//    parameterization — survives the transfer to the original vertices and the detector's re-sampling.
//  * Lattice rotation: from the shape's own low frequencies (height.hpp: canonical_rotation).
//  * Vote. Each patch votes its bits (a bit repeated within the patch: sum of its soft values); the payload is
//    the per-bit majority of the patches, ties broken by the summed soft values. "Present" is decided by the
//    patches' agreement with the decoded payload (mean of 1 − 2·BER_patch): ≈ 1 when marked, ≈ 1/√patches
//    when not.
//  * Embedding rounds. The mark moves the surface, so the umbilics (hence patches) the detector finds on the
//    marked mesh can differ slightly from the embedder's. Round r re-runs the blind detector from scratch on
//    the current mesh and re-embeds into the patches *it* finds, until it reads the payload exactly.
//  * Everything runs on the mesh in canonical order (mesh.hpp: canonical_order), so the result does not
//    depend on the vertex and face order of the input (the `reorder` attack changes no bit).
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"
#include "spectral/spectral.hpp"
#include "watermark/height.hpp"
#include "umbilics/umbilics.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace umbi::watermark {

struct WatermarkOptions {
  umbilics::UmbilicsOptions features;     // the robust umbilics (seeds)
  // Geodesic Delaunay partition. The watermark uses the circle-map construction (triangle_maps = false): its
  // lattice moves ~3× less when the seeds move by 0.2 % of the diagonal (horse: median 0.16 % against 0.45 %),
  // and re-synchronisation is what the detector needs.
  partition::PartitionOptions partition = [] {
    partition::PartitionOptions p;
    p.triangle_maps = false;
    return p;
  }();
  int level = 5;                          // remesh level L: (2^L + 1)(2^L + 2)/2 lattice points per patch
  spectral::Laplacian laplacian = spectral::Laplacian::kCombinatorial;
  HeightOptions mark;                     // band (first, components), strength, correction rounds
  int payload_bits = 64;                  // payload length
  int rounds = 2;                         // embed → blind detect → re-embed rounds, ≥ 1 (each adds distortion)
  // A watermark is declared present when the patches' mean agreement with the decoded payload reaches this
  // (1 = every patch reads the same payload; ≈ 1/√patches on an unmarked mesh).
  double detect_agreement = 0.75;
};

// The detector's view of a mesh: seeds, partition and the remeshed curved triangles.
struct Synchronized {
  std::vector<umbilics::Umbilic> seeds;
  partition::Partition partition;
  std::vector<remesh::RemeshedPatch> patches;
};
Synchronized synchronize(const Mesh& m, const Topology& t, std::vector<umbilics::Umbilic> seeds,
                         const WatermarkOptions& o);

struct PatchResult {
  std::array<int, 3> seeds{};  // corner seeds (indices into Synchronized::seeds)
  int rotation = 0;            // lattice rotation read (0..2, canonical_rotation)
  double agreement = 0;        // 1 − 2·(fraction of its bits differing from the decoded payload)
  std::vector<std::uint8_t> bits;
  double ber = -1;             // against the expected payload (−1: none given)
};

struct Detection {
  std::vector<std::uint8_t> bits;  // decoded payload (weighted majority over patches)
  std::vector<double> votes;       // per payload bit, patches voting 1 minus patches voting 0 (> 0 ⇒ 1)
  std::vector<PatchResult> patches;
  int seeds = 0;
  double agreement = 0;            // mean patch agreement with the decoded payload
  bool detected = false;           // agreement ≥ detect_agreement
  double ber = -1;                 // against the expected payload (−1: none given)
  bool recovered = false;          // ber == 0
};

// Reads the payload from a synchronized mesh (m must be the mesh `s` was built on).
Detection read_payload(const Mesh& m, const Synchronized& s, std::uint64_t key, const WatermarkOptions& o,
                       const std::vector<std::uint8_t>* expected = nullptr);

// Blind detection from scratch: canonical order, umbilics, partition, remesh, read, vote.
Detection detect(const Mesh& m, std::uint64_t key, const WatermarkOptions& o,
                 const std::vector<std::uint8_t>* expected = nullptr);
// The same with the umbilics already detected (e.g. by the task graph's scale nodes); `seeds` refer to m's
// own vertex/face order, as detect_robust_umbilics(m) would give them.
Detection detect_with_seeds(const Mesh& m, const std::vector<umbilics::Umbilic>& seeds, std::uint64_t key,
                            const WatermarkOptions& o, const std::vector<std::uint8_t>* expected = nullptr);

struct Embedding {
  Mesh mesh;                        // watermarked: the input's connectivity and vertex order
  std::vector<std::uint8_t> payload;
  int rounds = 0;                   // embedding rounds run
  std::vector<double> round_ber;    // blind detector's BER before each re-embedding round and at the end
  // The blind detector's reading after the last round: umbilics, partition and remesh re-run from scratch on
  // the marked mesh (in the canonical order of the unmarked input; detect(mesh) re-sorts the moved vertices,
  // which can only change rounding).
  Detection check;
  int seeds = 0, patches = 0;       // of the first round (on the original)
  // Distortion against the input (engine metrics, METRO), % of the input's bounding-box diagonal.
  double mrms_percent = 0, hausdorff_percent = 0, max_displacement_percent = 0;
};
Embedding embed(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload, const WatermarkOptions& o);

// Moves the vertices of `m` along their normals so that re-sampling each patch at its lattice parameters gives
// the marked lattice's normal displacement (marked[k] − s.patches[k].mesh.V), in the regularised
// least-squares sense (Fig. 8.13; see the header comment).
// Returns the new vertex positions.
std::vector<Vec3> transfer(const Mesh& m, const Synchronized& s, const std::vector<std::vector<Vec3>>& marked, int level);

// The key of a user-given string (CLI --key): hash_string, so any text is a key.
std::uint64_t key_from_string(const std::string& key);
// The payload used when none is given: payload_bits bits drawn from the key.
std::vector<std::uint8_t> default_payload(std::uint64_t key, int payload_bits);

}  // namespace umbi::watermark
