#pragma once
// The whole blind watermarking scheme of the chapter, on one mesh: robust umbilics (§8.2) → geodesic Delaunay
// partition and regular remesh (§8.3) → spectral triplet embedding per patch (§8.4) → transfer of the
// watermark to the original vertices (Fig. 8.13) — and its blind detector (re-synchronisation by the same
// chain on the possibly attacked mesh, majority vote over patches).
//
// Choices where the chapter is silent (each measured with bench/watermark/study_sync, README "Watermark"):
//  * Triplets of the height (height.hpp): the patch's height over its own plane on three consecutive
//    eigenvectors, because only the surface's shape — not the lattice's in-plane coordinates, which are the
//    parameterization — survives the transfer to the original vertices and the detector's re-sampling. The
//    rule is Cayre's on finer cells (HeightOptions::cells), in a low band (30–126) and with a guard window
//    that keeps the mark off the seeds and the patch sides. Since session 11 the height is measured from the
//    same lattice sampled on a copy faired at 10 % of the diagonal (residual_fairing) rather than from the
//    plane: the residual holds the fine relief and the mark without the patch's shape, so a lattice that the
//    detector's maps put slightly elsewhere (re-sampled surfaces) reads nearly the same.
//  * Transfer (Fig. 8.13). The chapter projects the original points on the watermarked remeshed surface along
//    their normals. Taken literally that replaces the mesh by its lattice approximation and flattens every
//    detail finer than the lattice spacing; we move the original vertices along their normals instead, by
//    regularised least squares (re-sampling each patch at its lattice parameters gives the mark back) or by
//    interpolating the lattice displacement at each vertex's uv (Transfer). Where the mesh has fewer
//    vertices than its patches' lattices the mark cannot be represented in full — the chapter's own
//    condition, §8.4: "at least equal to the number of points of the remeshed triangles".
//  * Synchronisation on a smoothed copy (sync_smoothing): the umbilics, the geodesic Delaunay partition and its
//    harmonic maps are computed on a Taubin-smoothed copy, the lattice points placed on the mesh itself. The
//    mark is a small bump field the copy does not see, so it moves the detector's seeds far less (horse: all
//    ten within 0.11 % of the diagonal after marking).
//  * Lattice rotation: from the shape's own low frequencies (height.hpp: canonical_rotation).
//  * Vote. Each patch votes its bits (a bit repeated within the patch: sum of its soft values); the payload is
//    the per-bit majority of the patches re-weighted by their agreement (weighted_majority), ties broken by
//    the summed soft values. "Present" is decided by the patches' agreement with the decoded payload (mean of
//    1 − 2·BER_patch): ≈ 1 when every patch reads it, ≈ 1/√patches when unmarked.
//  * Embedding rounds. The mark moves the surface, so the umbilics (hence patches) the detector finds on the
//    marked mesh can differ from the embedder's. Round r re-runs the blind detector from scratch on the
//    current mesh — in that mesh's own canonical order, so bit for bit what detect() will read — and re-embeds
//    into the patches *it* finds, until it reads the payload exactly; the state it read best is returned.
//  * Everything runs on the mesh in canonical order (mesh.hpp: canonical_order), so the result does not
//    depend on the vertex and face order of the input (the `reorder` attack changes no bit).
#include "attacks/attacks.hpp"
#include "mesh/fairing.hpp"
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"
#include "spectral/spectral.hpp"
#include "watermark/disks.hpp"
#include "watermark/height.hpp"
#include "umbilics/umbilics.hpp"

#include <Eigen/SparseCore>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace umbi::watermark {

// How the marked lattices reach the original vertices (Fig. 8.13), see transfer().
enum class Transfer {
  kInterpolate,   // each vertex moves by the lattice displacement at its uv (the mesh finer than the lattice)
  kLeastSquares,  // regularised least squares: re-sampling gives the lattice's displacement back
};

// The patches the mark is written in (WatermarkOptions::patches).
enum class Patches {
  kCurvedTriangles,  // the chapter's: geodesic Delaunay partition of the seeds, remeshed curved triangles (§8.3)
  kDisks,            // one geodesic disk per seed, rotation-invariant Zernike features (disks.hpp)
};

struct WatermarkOptions {
  // The robust umbilics (seeds), with two changes from the feature-point defaults. No final polynomial fit of
  // their position: the fit spans ~6 edges, the scale at which the mark itself bends the surface, and moved a
  // quarter of Head's seeds by over 1 % of the diagonal after marking (0.3 % without it) — synchronisation
  // needs stable points more than accurate ones. And one seed per 10 % neighbourhood instead of 5 %: larger
  // patches hold more vertices per lattice point (the transfer needs them; bunny-libigl's 3485 vertices made
  // 79 patches at 5 %) and fewer seeds mean fewer that can be lost. And a sampling of the large scales
  // (curvature::SamplingOptions) that depends on the patches: spacing −1 means the patches' own (seed_sampling:
  // band-limited at DiskOptions::seed_sample_spacing for the disks, exact for the curved triangles); ≥ 0 is
  // used as given (pipeline key curvature.sample_spacing).
  umbilics::UmbilicsOptions features = [] {
    umbilics::UmbilicsOptions f;
    f.select.refine_edges = 0;
    f.select.nms_percent = 10;
    f.curvature.sampling.spacing = -1;
    return f;
  }();
  // Synchronisation on a smoothed copy of the mesh: the umbilics are detected, and the geodesic partition and
  // its harmonic maps computed, on the copy (same connectivity, so faces, barycentric coordinates and maps
  // carry over); only the lattice points are then placed on the mesh itself. The mark is a small bump field
  // that the smoothed surface does not see, so it cannot move the seeds, flip the geodesic Delaunay triangles
  // or bend the maps. iterations = 0: everything on the mesh itself.
  attacks::SmoothingOptions sync_smoothing = [] {  // Taubin λ|μ, volume-preserving
    attacks::SmoothingOptions s;
    s.iterations = 40;
    s.lambda = 0.5;
    s.taubin_mu = -0.53;
    return s;
  }();
  // ... or, when its wavelength is > 0, by implicit fairing (mesh/fairing.hpp), which replaces the Taubin
  // sweeps: their reach is a number of edges, so a re-sampled copy of the same surface (midpoint subdivision
  // of Head: not one point moved) was smoothed less and gave other seeds (median 0.68 % of the diagonal away,
  // 21 of 24 patches lost); the fairing damps one surface wavelength whatever the sampling. Its boundary is
  // pinned: a cropping's border would otherwise move the copy over a whole wavelength.
  FairingOptions sync_fairing = [] {
    FairingOptions f;
    f.pin_boundary = true;
    return f;
  }();
  // The partition and its harmonic maps on an implicitly faired copy (when its wavelength is > 0), the seeds
  // still on the copy above: the mark's own wavelengths (band 30–126 over a patch: 2.5–5 % of the diagonal)
  // are longer than the Taubin copy's reach, so that copy still sees the mark, and the maps slide under it.
  FairingOptions partition_fairing;
  // Heights read from a faired copy of the mesh (when its wavelength is > 0) instead of from each patch's
  // plane: the lattice point's offset from the same (face, barycentric) point of the copy, along the patch's
  // normal. A plane's heights hold the patch's whole shape (its bowl, slopes of 0.5 near the sides), so a
  // tangential slide δ of the lattice changes them by ~slope·δ; the residual over a copy faired below the
  // band's wavelengths holds only the fine relief and the mark, whose slopes are many times smaller. Re-sampling
  // the surface (decimation, subdivision) slides the lattices (Head, decimation 5 %, same seeds: median
  // 0.21 % of the diagonal; 1-to-4 midpoint subdivision, not one point moved: 0.13 %). Only the same
  // (face, barycentric) point of the copy is needed, so the offset slides with the lattice point. Faired at
  // 10 % of the diagonal, twice the mark's longest wavelengths (2.5–5 %), the copy barely carries the mark, so
  // the detector's copy of the marked mesh is nearly the embedder's. Measured over three keys
  // (configs/sweep_keys.yaml, Bunny / Horse / Head × noise 0.02 %, smoothing 2, decimation 5 %, cropping 1 %;
  // README "Session 11"): 10 with HeightOptions::step 0.2 recovers 28 of the 36 attacked cells (Bunny 10,
  // Horse 9, Head 9) against 17 over the plane (on the keys k1–k3 it was chosen on; on k4–k6 18 against 14),
  // at mean MRMS 0.025 / 0.017 / 0.029 % of the diagonal instead of 0.018 / 0.012 / 0.024 %, and decimation
  // 5 % on 5 of its 9 cells (none before); it reads all 18 closed
  // meshes with 30 rounds (elephant after 23). 0 = over the plane (the default until session 11).
  FairingOptions residual_fairing = [] {
    FairingOptions f;
    f.wavelength_percent = 10;
    return f;
  }();
  // Geodesic Delaunay partition. The watermark uses the circle-map construction (triangle_maps = false): its
  // lattice moves ~3× less when the seeds move by 0.2 % of the diagonal (horse: median 0.16 % against 0.45 %),
  // and re-synchronisation is what the detector needs. Cutting its circles at the geodesic circle
  // (partition.clip_circles) makes a re-sampling of the same surface move the lattices 3× less (Head, midpoint
  // subdivision, same seeds: median 0.068 → 0.025 % of the diagonal) and reads most meshes with more margin
  // (horse: mean agreement 0.68 against 0.43, at half the MRMS), but it recovers no more attacked cells
  // (configs/sweep_sync.yaml) and reads the payload on 15 of the 17 closed meshes of
  // configs/watermark_closed.yaml (hand and hand-small one bit off, read after 13 and 18 rounds with rounds = 20)
  // where the default reads all 17, at a higher MRMS on several meshes (man 0.059 % against 0.015): off.
  // partition.cover_radius_percent (farthest-point virtual seeds before the coverage rounds) stays 0. The rounds
  // place each virtual seed from the previous round's coverage, so one umbilic seed moved by an attack can
  // cascade through them: horse, cropping 1 % (study_sync, key 7): 9 of 10 umbilic seeds re-found, 14 of 25
  // virtual seeds new, most 40–80 % of the diagonal from the cut, 4 of 37 patches found again, BER 0.44; with
  // cover 25 % (farthest points land first on hooves, ears and tail) 34 of 39 patches, BER 0. But in
  // configs/fig8_15.yaml (another key and cut) cover 25 % recovers no more cells and loses Horse's noise
  // 0.01 % and Head's BER ≤ 0.1 at noise 0.02 %; smaller radii add seeds everywhere and the small patches read
  // worse (Head, 10 %: 118 patches, nothing read after noise 0.02 %).
  // partition.min_claim_share 0.025 (session 14): a curved triangle whose claim covers less than 2.5 % of its
  // own circle patch is a sliver between near-cocircular seeds and is dropped (its faces merged again without
  // it). Sorted, those shares leave a gap there (bunny-libigl marked: 0.007–0.020, then 0.060; bunny00
  // 0.006–0.008, then 0.058; horse 0.011, then 0.038; bunny00 cropped 1 %: 0.020, then 0.034; the median is
  // 0.13–0.20). Without it, a similarity of the marked bunny-libigl gave the detector one patch more in 3 of 7
  // trials (BlindRoundTrip.SimilarityChangesNoBit); with it 0 of 12, and the six-key protocol recovers the same
  // 61 of 72 attacked cells (mean BER 0.036 against 0.032, agreement 0.365 against 0.359). Measured against
  // the median claim instead (below 0.1 of it) the rule also dropped patches cut by a cropping's border (Bunny,
  // cropping 1 %: 2 of 6 keys lost) and recovered 59 (BER 0.041); 58 (BER 0.046) when the coverage rounds did
  // not see the slivers' claims either (other virtual seeds, so other partitions).
  partition::PartitionOptions partition = [] {
    partition::PartitionOptions p;
    p.triangle_maps = false;
    p.min_claim_share = 0.025;
    return p;
  }();
  // Curved triangles (the chapter's patches) or geodesic disks (disks.hpp, options `disks`). Disks use the
  // seeds, sync surfaces, residual heights (residual_fairing > 0), cell rule (mark.cells, mark.strength),
  // payload, rounds, budget and transfer settings above and below, except target_agreement and
  // transfer_iterations, which are DiskOptions' own; the partition, level, band and guards are the curved
  // triangles' alone, and the disks read one seed set (hypotheses = 0). Disks by default since session 20: on
  // every protocol measured they recover more attacked cells at the same distortion budget (README "Session
  // 19": ten attacks × three keys × Bunny, Horse, Head, 67 of 90 against 35, mean BER 0.046 against 0.222;
  // the six-key protocol 71 of 72 against 61; all 18 closed meshes read).
  Patches patches = Patches::kDisks;
  DiskOptions disks;
  int level = 5;                          // remesh level L: (2^L + 1)(2^L + 2)/2 lattice points per patch
  spectral::Laplacian laplacian = spectral::Laplacian::kCombinatorial;
  HeightOptions mark;                     // band (first, components), strength, correction rounds
  // Payload length. Each patch carries the whole payload on ⌊components/3⌋ triplets of mark.symbol_bits bits
  // each, so the payload is at most that; 16 by default because the band must stay low (64 one-bit triplets
  // need 192 eigenvectors, up to the 202nd, which the transfer reproduces badly: a third of the triplets wrong
  // on Head even at the embedder's own uv). 64 bits fit a band of 96 (mark.components) with mark.symbol_bits 2.
  int payload_bits = 16;
  // Embed → blind detect → re-embed rounds, ≥ 1 (each adds distortion; the loop stops at the first round the
  // blind detector reads the payload, so a mesh read early is marked exactly as with fewer rounds). With 6,
  // three of the 18 closed meshes stayed one or two bits off with key 0x5eed (elephant, fandisk, hand-small,
  // read after 8–9 rounds); 20 since session 7, for the key-independence of the coarsest meshes: over keys
  // k1…k12 (`umbibatch embed`) 10 rounds read hand-small 7, elephant 6 and the default hand 7 of 12, 20 rounds
  // 11, 10 and 9 (spot and bunny-libigl 12 of 12 in ≤ 6 rounds), at MRMS up to 0.079 % for the late ones.
  // 30 since session 11: with the residual heights (residual_fairing) elephant read with key "0x5eed" only
  // after 23 rounds (MRMS 0.053 %), every other closed mesh in 1–19.
  int rounds = 30;
  // The rounds stop once the blind detector reads the payload and its mean patch agreement reaches this
  // (0: at the first exact reading), or at the distortion budget below. Agreement is the margin an attack has
  // to eat: a state read exactly with agreement 0.13 (bunny00, key k4, at the first exact reading) is read by a
  // handful of patches and falls to the first small perturbation. 0.45 since session 12, measured over six
  // keys (configs/sweep_keys.yaml, Bunny / Horse / Head × noise 0.02 %, smoothing 2, decimation 5 %, cropping
  // 1 %; README "Session 12"): 53 of the 72 attacked cells against 46 at 0 (28 / 25 on keys k1–k3 / k4–k6
  // against 28 / 18), mean BER 0.055 against 0.079, every unattacked MRMS ≤ 0.048 % with the budget; the price
  // is embedding time (bunny00: up to 4 rounds). Session 13: 0.6 recovers 55 of 72 (BER 0.045, agreement
  // 0.308), and 61 with a band of 48 (HeightOptions::components); the pair is the default since session 14
  // (with partition.min_claim_share 0.025: 61 of 72, BER 0.036, agreement 0.365; README "Session 14").
  double target_agreement = 0.6;  // the curved triangles' (the disks': DiskOptions::target_agreement)
  // Distortion budget of those extra rounds (% of the diagonal, MRMS against the input; 0 = none): once the
  // payload is read, a round whose marked mesh exceeds it ends the rounds, and such a state is kept only if it
  // reads fewer wrong bits than every state within the budget (never for its agreement alone). The rounds to
  // the first exact reading are not limited: reading the payload comes before the aim.
  double max_mrms_percent = 0.05;
  // Embeddings again from the input, each with mark.strength × retry_strength_factor, when the one returned
  // is over max_mrms_percent (0: none). The margin is the embedder's alone — the detector reads the cells — so
  // a mesh whose first exact reading is over the budget (fandisk, 0.066 %) can be read within it at a smaller
  // margin; the first one read within the budget is returned (else the least distorted one read exactly).
  int budget_retries = 2;
  double retry_strength_factor = 0.7;
  // Still over max_mrms_percent after the retries: the displacement itself scaled by the ratio of the budget
  // to the MRMS (× 0.98; a small normal displacement moves the METRO distance almost linearly), kept when the
  // blind detector, from scratch, still reads the payload exactly on the scaled mesh and it meets the budget.
  // One synchronisation more, for such meshes only. The closed meshes the rounds take long to read (elephant,
  // hand, man, 0.051–0.057 % in session 21) then meet the 0.05 % aim (README "Session 22").
  bool budget_scaling = true;
  // Rounds after the first exact reading that may pass without a better reading (lower BER, or the same BER
  // with a higher agreement within the budget) before the rounds stop; −1 = no limit (the target, the budget or
  // `rounds` ends them). A round re-embeds into the patches the detector finds on the current state, whose
  // seeds the previous round moved; once they have moved for the worse, later rounds rarely come back
  // (bunny00, key 0x5eed: agreement 0.480 after round 1, then 0.197, 0.395, 0.214 until the budget).
  int target_patience = -1;
  // Least squares: at the embedder's own uv 10 % of the triplets are read wrong on Head, against 16 % with
  // the interpolation (the mesh is not much finer than the lattice: 312 vertices a patch for 561 points).
  Transfer transfer = Transfer::kLeastSquares;
  // Least squares only: weight of the thin-plate (bending) energy δᵀ L M⁻¹ L δ of the vertices' normal
  // displacement δ (L cotangent stiffness, M lumped mass), relative to the data term (traces equalised), times
  // the fraction of vertices in excess of the lattice points (0 on a mesh coarser than its lattices). Each
  // lattice point pins only the three vertices of the face it falls in; without a smoothness term every
  // vertex between them stays put, so on a mesh finer than the lattices the mark becomes a field of spikes
  // that a re-sampling or a smoothing does not read back (horse: 63 % of the displacement energy on 1 % of the
  // vertices, one vertex moved by 1.1 % of the diagonal for an MRMS of 0.019 %). 10 by default (README,
  // "Transfer"); 0 = the plain ridge-regularised fit.
  double transfer_bending = 10.0;
  // Transfers per embedding round, ≥ 1: after the first, each re-samples the moved mesh at the same uv (same
  // partition and maps), re-marks what the lattices then read and transfers that correction, so that the mesh
  // — not only the lattices — carries the mark at the embedder's own uv. The curved triangles' (the disks':
  // DiskOptions::transfer_iterations).
  int transfer_iterations = 1;
  // A watermark is declared present when the patches' mean agreement with the decoded payload reaches this
  // (1 = every patch reads the same payload; ≈ 1/√patches on an unmarked mesh).
  double detect_agreement = 0.75;
  // The vote across patches on the soft sums rather than on each patch's hard bits (weighted_majority).
  bool soft_votes = false;
  // Re-synchronisation by hypotheses: besides its selection of seeds, the detector tries up to this many
  // alternative ones (umbilics::select_hypotheses: each with one discrete decision of the selection undone —
  // one selected seed out, or one near miss in, the selection's virtual seeds kept) and reads the set whose
  // patches agree best with their own decoding. Patches several sets share (same three seeds, same circle)
  // are remeshed and read once. 0: the selection only. Off: over keys k1–k3 (Bunny, Horse, Head; noise,
  // smoothing, decimation, cropping) 40 alternatives recovered 14 of 36 attacked cells against the selection's
  // 17, at 2–3× the detection time — with patch agreements of 0.15–0.35 after an attack, the best of ~30 sets
  // is as often a wrong one (README, "A detector that tries several seed sets").
  int hypotheses = 0;
};

// The detector's view of a mesh: seeds, partition and the remeshed curved triangles (of the first seed set,
// the one the embedder marks), and the patches the alternative seed sets add (WatermarkOptions::hypotheses).
struct Synchronized {
  std::vector<umbilics::Umbilic> seeds;
  partition::Partition partition;
  std::vector<remesh::RemeshedPatch> patches;
  // Patches of the alternative seed sets that are not already among `patches` or an earlier set's.
  std::vector<remesh::RemeshedPatch> alternative_patches;
  // Per seed set (the first one included), its patches as indices into patches followed by
  // alternative_patches; empty when there is one set only.
  std::vector<std::vector<int>> hypothesis_patches;
  // WatermarkOptions::residual_fairing > 0: per patch (patches, then alternative_patches) the same lattice
  // sampled on the faired copy of m, the reference the heights are read from; empty otherwise.
  std::vector<std::vector<Vec3>> reference;
  // Patches::kDisks: one disk per seed (the partition and the lattices above stay empty), and the faired copy of
  // m the heights are read from (residual_fairing), with its vertex normals.
  std::vector<Disk> disks;
  Mesh faired;
  std::vector<Vec3> faired_normals;
};
// The reference lattice of patch k of s (Synchronized::reference), or of a reference_lattices() result;
// nullptr when heights are read from the plane (no references).
const std::vector<Vec3>* patch_reference(const std::vector<std::vector<Vec3>>& references, std::size_t k);
inline const std::vector<Vec3>* patch_reference(const Synchronized& s, std::size_t k) { return patch_reference(s.reference, k); }
Synchronized synchronize(const Mesh& m, const Topology& t, std::vector<umbilics::Umbilic> seeds,
                         const WatermarkOptions& o);
// The lattices of a partition's patches sampled on m — the mesh it was built for, or the same connectivity with
// moved points (the embedder's own uv) — exactly as synchronize() samples them (no side stitching).
std::vector<remesh::RemeshedPatch> lattices(const Mesh& m, const partition::Partition& p, int level);
// The reference lattices of those patches (Synchronized::reference): the same sampling of m's faired copy
// (WatermarkOptions::residual_fairing; empty when that is off).
std::vector<std::vector<Vec3>> reference_lattices(const Mesh& m, const partition::Partition& p, const WatermarkOptions& o);
// The same with alternative seed sets: seed_sets[0] is partitioned as above, the others add their new patches.
Synchronized synchronize(const Mesh& m, const Topology& t, const std::vector<std::vector<umbilics::Umbilic>>& seed_sets,
                         const WatermarkOptions& o);
// The surface the detector synchronises on: m faired (sync_fairing) or Taubin-smoothed (sync_smoothing), or m.
Mesh sync_surface(const Mesh& m, const WatermarkOptions& o);
// The detector's seeds of a mesh (in canonical order): the selected umbilics of its smoothed copy
// (sync_smoothing), with the watermark's feature options.
std::vector<umbilics::Umbilic> sync_seeds(const Mesh& m, const WatermarkOptions& o);

struct PatchResult {
  // Corner seeds (indices into the seeds of its set; the first set's: Synchronized::seeds); a disk: its seed,
  // then −1, −1.
  std::array<int, 3> seeds{};
  // Where it came from: index into the synchronisation's patches (then alternative_patches), or its disks.
  int source = -1;
  int hypothesis = 0;          // the seed set it was read in (0: the selection)
  int rotation = 0;            // lattice rotation read (0..2, canonical_rotation)
  double agreement = 0;        // 1 − 2·(fraction of its bits differing from the decoded payload)
  std::vector<std::uint8_t> bits;
  double ber = -1;             // against the expected payload (−1: none given)
};

struct Detection {
  std::vector<std::uint8_t> bits;  // decoded payload (weighted majority over patches)
  std::vector<double> votes;       // per payload bit, weighted patch votes for 1 minus those for 0 (> 0 ⇒ 1)
  std::vector<PatchResult> patches; // the patches of the seed set read
  int seeds = 0;
  double agreement = 0;            // mean patch agreement with the decoded payload
  int hypotheses = 1;              // seed sets tried (WatermarkOptions::hypotheses)
  int hypothesis = 0;              // the one read: its patches agree best with their decoding (0: the selection)
  bool detected = false;           // agreement ≥ detect_agreement
  double ber = -1;                 // against the expected payload (−1: none given)
  bool recovered = false;          // ber == 0
};

// The payload from the patches' votes: per-bit majority of the patches, then three rounds weighing patch k by
// max(0, agreement_k)², agreement = 1 − 2·(its bits' distance to the previous decoding). A patch the detector
// rebuilt from other seeds than the embedder's reads noise (agreement ≈ 0 ± 1/√bits), a synchronised one the
// payload (≈ 1), so the noise loses its vote. Ties go to the summed soft values. `tally` (if given): the last
// round's weighted votes for 1 minus those for 0, per bit.
// soft_votes: each patch votes its soft sums (spectral::PatchVote::sum: the triplets' signed distances to their
// cell borders) instead of its hard bits, so a patch whose repetitions of a bit sit near the borders weighs little.
std::vector<std::uint8_t> weighted_majority(const std::vector<spectral::PatchVote>& votes, int bits,
                                            std::vector<double>* tally = nullptr, bool soft_votes = false);

// Reads the payload from a synchronized mesh (m must be the mesh `s` was built on).
Detection read_payload(const Mesh& m, const Synchronized& s, std::uint64_t key, const WatermarkOptions& o,
                       const std::vector<std::uint8_t>* expected = nullptr);

// Blind detection from scratch: canonical order, umbilics, partition, remesh, read, vote.
// face_patch (if given): per face of m (its own order), the index into the result's patches of the patch
// covering it, −1 for none (where patches overlap, the last one read; the alternative seed sets' own patches
// are not drawn) — for a picture of where the mark was read (`umbibatch detect --ply`).
Detection detect(const Mesh& m, std::uint64_t key, const WatermarkOptions& o,
                 const std::vector<std::uint8_t>* expected = nullptr, std::vector<int>* face_patch = nullptr);
// The same with the umbilics already detected (e.g. by the task graph's scale nodes); `seeds` refer to m's
// own vertex/face order, as detect_robust_umbilics(m) would give them.
Detection detect_with_seeds(const Mesh& m, const std::vector<umbilics::Umbilic>& seeds, std::uint64_t key,
                            const WatermarkOptions& o, const std::vector<std::uint8_t>* expected = nullptr);
// ... or with the seed sets of umbilics::select_hypotheses (the first one the selection), in m's order.
Detection detect_with_seeds(const Mesh& m, const std::vector<std::vector<umbilics::Umbilic>>& seed_sets, std::uint64_t key,
                            const WatermarkOptions& o, const std::vector<std::uint8_t>* expected = nullptr);

struct Embedding {
  Mesh mesh;                        // watermarked: the input's connectivity and vertex order
  std::vector<std::uint8_t> payload;
  int rounds = 0;                   // embedding rounds of the state returned (the best-read one)
  std::vector<double> round_ber;    // blind detector's BER before each re-embedding round and at the end
  std::vector<double> round_agreement;  // and its mean patch agreement
  // Re-embedding rounds run: round_ber.size() − 1, plus one when the last round's state went over the
  // distortion budget once the payload had been read (it could no longer be kept, so it was not read).
  int rounds_run = 0;
  // The blind detector's reading of the mesh returned: umbilics, partition and remesh re-run from scratch on
  // it, in its own canonical order — bit for bit what detect(mesh) reads.
  Detection check;
  int seeds = 0, patches = 0;       // of the first round (on the original); patches: curved triangles or disks
  double strength = 1;              // mark.strength of the embedding returned (WatermarkOptions::budget_retries)
  int strength_retries = 0;         // embeddings run again at a smaller strength
  double displacement_scale = 1;    // factor of the displacement returned (WatermarkOptions::budget_scaling)
  // Distortion against the input (engine metrics, METRO), % of the input's bounding-box diagonal.
  double mrms_percent = 0, hausdorff_percent = 0, max_displacement_percent = 0;
};
Embedding embed(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload, const WatermarkOptions& o);

// Moves the vertices of `m` along their normals by the marked lattices' displacement (marked[k] −
// s.patches[k].mesh.V): kInterpolate — at each vertex's uv in the patches containing it; kLeastSquares — so that
// re-sampling each patch at its lattice parameters gives the displacement back, in the regularised
// least-squares sense (Fig. 8.13; see the header comment). Returns the new vertex positions.
// bending (kLeastSquares only, ≥ 0): weight of the thin-plate energy of the normal displacement, see
// WatermarkOptions::transfer_bending.
std::vector<Vec3> transfer(const Mesh& m, const Synchronized& s, const std::vector<std::vector<Vec3>>& marked, int level,
                           Transfer mode = Transfer::kInterpolate, double bending = 0.0);
// The least-squares core of kLeastSquares, factorised once: row r of `rows` (entries (r, vertex, weight)) says
// that moving the vertices of m along their `normals` by δ moves a surface point along its own normal by
// Σ weight·δ, which must equal rhs[r]; solved with the thin-plate term `bending` (on m's cotan Laplacian) and a
// small ridge, as above. For patches sampled otherwise than by transfer()'s lattices, and for several
// right-hand sides on one operator (the disks' transfers within an embedding round: their rows depend on the
// disks' grid points and the normals only, not on the marks).
class NormalTransfer {
 public:
  // support_rings ≥ 0: only the vertices the rows reference and `support_rings` rings of faces around them
  // move (δ = 0 elsewhere, the same system otherwise); −1: every vertex is an unknown.
  NormalTransfer(const Mesh& m, std::vector<Vec3> normals, const std::vector<Eigen::Triplet<double>>& rows, int nrows, double bending,
                 int support_rings = -1);
  ~NormalTransfer();
  NormalTransfer(NormalTransfer&&) noexcept;
  int unknowns() const;  // vertices that may move
  // V (positions of m's vertices, possibly moved since) moved along the operator's normals by the least-squares δ
  // of rhs (one value per row).
  std::vector<Vec3> displace(const std::vector<Vec3>& V, const std::vector<double>& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
// NormalTransfer(m, normals, rows, rhs.size(), bending).displace(m.V, rhs).
std::vector<Vec3> transfer_rows(const Mesh& m, const std::vector<Vec3>& normals, const std::vector<Eigen::Triplet<double>>& rows,
                                const std::vector<double>& rhs, double bending);

// The sampling the seeds' curvature scales are evaluated with: o.features.curvature.sampling, its spacing −1
// resolved to the patches' own (DiskOptions::seed_sample_spacing for the disks, 0 = exact for the triangles).
curvature::SamplingOptions seed_sampling(const WatermarkOptions& o);
// o.features with that sampling: what detect_robust_umbilics needs to find the watermark's seeds.
umbilics::UmbilicsOptions seed_options(const WatermarkOptions& o);

// The key of a user-given string (CLI --key): hash_string, so any text is a key.
std::uint64_t key_from_string(const std::string& key);
// The payload used when none is given: payload_bits bits drawn from the key.
std::vector<std::uint8_t> default_payload(std::uint64_t key, int payload_bits);

}  // namespace umbi::watermark
