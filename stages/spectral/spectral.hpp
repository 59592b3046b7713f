#pragma once
// Blind spectral watermark of one regularly remeshed patch (chapter §8.4; the triplet scheme of Cayre,
// Rondao-Alface, Schmitt, Macq and Maître, Signal Processing: Image Communication 18(4), 2003).
//
// Every curved triangle is remeshed with the same connectivity (remesh::regular_triangle(L)), so the spectral
// basis — eigenvectors of a Laplacian of that connectivity — is computed once per level and shared by all
// patches of all meshes (basis_for_level caches it). A patch's points, expressed in its own frame (PatchFrame:
// rotation- and translation-free), project on eigenvector i to the triplet (P_i, Q_i, R_i). One bit per
// triplet: sort into Cmin ≤ Cinter ≤ Cmax, m = (Cmin + Cmax)/2, h = (Cmax − Cmin)/2; the bit is 1 when
// Cinter > m ("the median of the triplet ... superior to the mean of the two other spectral components").
// Writing a bit moves Cinter only, to m ± strength·h, and only when it is not already beyond that margin;
// Cmin and Cmax are kept (free 3D mode; the normal-only mode may move any component, see EmbedOptions).
#include "mesh/mesh.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace umbi::spectral {

// kCombinatorial is the default: D − A is symmetric, so its eigenvectors are orthonormal and analysis is the
// plain transpose (coefficients of a displacement are exactly its ΔC); it has no per-vertex weights that would
// change with the geometry, and the connectivity — hence the basis — is the same for every patch. (Geometric,
// cotangent weights would make the basis patch-dependent, defeating the shared basis of §8.4.)
enum class Laplacian {
  kCombinatorial,  // L = D − A on the lattice graph; eigenvectors orthonormal, analysis = eigenvectorsᵀ
  // I − D⁻¹A (random-walk): eigenvectors φ = D^{-1/2}u of the symmetric I − D^{-1/2} A D^{-1/2} (u orthonormal),
  // so φᵀDφ = I and analysis = φᵀD: analysis·eigenvectors = I, and X = eigenvectors·(analysis·X) when k = nv.
  kNormalized,
};

// Eigen-decomposition of a Laplacian of regular_triangle(level), lowest eigenvalues first.
struct SpectralBasis {
  int level = 0;
  Laplacian laplacian = Laplacian::kCombinatorial;
  Eigen::VectorXd eigenvalues;   // ascending, size k
  Eigen::MatrixXd eigenvectors;  // nv × k, columns orthonormal in the basis' inner product (I, or D: normalized)
  // Analysis: coefficients = analysis * coordinates (k × nv; the transpose for kCombinatorial).
  Eigen::MatrixXd analysis;
  int vertices() const { return static_cast<int>(eigenvectors.rows()); }
  int size() const { return static_cast<int>(eigenvectors.cols()); }
};

// Computes the lowest `count` eigenpairs (count ≤ nv; 0 = all): dense Eigen (SelfAdjointEigenSolver) up to level
// 5, and at level 6 when count > nv/4; otherwise Spectra (shift-invert just below 0; level 6 with 220 pairs:
// 0.4 s instead of ~10 s dense). Throws std::invalid_argument for a level outside [1, 8] or a bad count
// (above 3000 vertices count must be in [1, nv/2): a dense solve of 8385 or 33153 vertices takes minutes / GBs).
// Deterministic: the same call gives bit-identical output; each eigenvector's sign is fixed (its largest-|·|
// entry, lowest index among near-ties, positive). Degenerate eigenspaces (the lattice's D3 symmetry makes about
// half the eigenvalues double: 104 pairs among the lowest 220 at level 6) get an arbitrary but reproducible
// basis, which differs between the two solvers (and, for Spectra, with count): embedder and detector must make
// the same call (basis_for_level with the same level, count and laplacian).
SpectralBasis compute_basis(int level, int count, Laplacian laplacian = Laplacian::kCombinatorial);

// The two solvers behind compute_basis, exposed so that tests and benchmarks can compare them on one level:
// dense (any level up to 6) and Spectra shift-invert (count in [1, nv/2)). Same output conventions.
SpectralBasis compute_basis_dense(int level, int count, Laplacian laplacian = Laplacian::kCombinatorial);
SpectralBasis compute_basis_sparse(int level, int count, Laplacian laplacian = Laplacian::kCombinatorial);

// compute_basis, computed once per (level, count, laplacian) per process and shared (thread-safe).
std::shared_ptr<const SpectralBasis> basis_for_level(int level, int count, Laplacian laplacian = Laplacian::kCombinatorial);

// The patch's own frame, so that a rotation / translation / uniform scale of the mesh does not change the bits.
// Origin = centroid of the patch points; z = the principal axis of least variance (PCA), oriented along the
// patch's mean face normal; x = the direction from the origin to lattice corner 0 projected on the plane ⊥ z
// (PCA's in-plane axes are degenerate for near-equilateral triangles, the corner is not); y = z × x.
struct PatchFrame {
  Vec3 origin = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // rows x, y, z
};
// `corner0` = index of the lattice vertex taken as corner 0 (see rotate_lattice). Throws std::runtime_error when
// that corner projects onto the centroid (degenerate patch), std::invalid_argument for a bad index.
PatchFrame patch_frame(const Mesh& patch, int corner0 = 0);

// Lattice rotation: the regular triangle has a 3-fold symmetry, and which seed is corner 0 is not known to a
// blind detector. rotate_lattice(level, r) returns the permutation `perm` (size nv) that reads the patch as if
// its corner r were corner 0 — the corners cycled r times, corner 0 → 1 → 2 → 0 — r ∈ {0, 1, 2}:
//   rotated.V[v] = patch.V[perm[v]],  rotated.F = patch.F (perm is an orientation-preserving automorphism of
//   regular_triangle(level), so the faces stay faces).
// Lattice vertex (i, j) (weights (n − i − j, i, j)/n on corners 0, 1, 2) reads original vertex (n − i − j, i)
// for r = 1 and (j, n − i − j) for r = 2; perm_2[v] = perm_1[perm_1[v]], and perm_r[0] = corner r
// (index 0, n, nv − 1 for r = 0, 1, 2). Throws std::invalid_argument for r ∉ {0, 1, 2} or a bad level.
std::vector<int> rotate_lattice(int level, int r);

// Which payload bit each triplet carries, under the secret key: triplets [first, first + count) of the basis
// get the payload bits in a key-seeded random order, every bit repeated ⌊count/bits⌋ or ⌈count/bits⌉ times.
struct BitLayout {
  int first = 0;                  // index of the first watermarked eigenvector
  std::vector<int> bit_of;        // size count: payload bit carried by triplet first + j
};
// The order is a Fisher–Yates shuffle (Rng seeded with mix_seed(key, hash_string("bit-layout"))) of
// 0, 1, …, payload_bits − 1, 0, 1, … (length count). Throws std::invalid_argument unless first ≥ 1 (eigenvector
// 0 is constant: it carries only the translation, which the frame removes), count ≥ 1, payload_bits ≥ 1;
// first + count ≤ basis size is checked by embed / read.
BitLayout bit_layout(std::uint64_t key, int first, int count, int payload_bits);

// How the normal-only displacement is found (normal_iterations > 0).
enum class NormalSolver {
  // Minimum-norm normal offsets meeting every failing triplet's margin (linear least squares per round), each
  // triplet free to reach its bit by moving whichever component normal offsets move cheapest; six extra
  // equations hold the patch frame to first order (centroid, tilt of z, corner 0 — which therefore does not
  // move). Default.
  kMinNorm,
  // The plain alternating projections (3D correction of the median, keep its normal part). Kept for
  // comparison: on a curved patch it stalls at BER ≈ 0.3 and the displacement diverges with more rounds,
  // because a median that is an in-plane component can hardly be moved along the normals.
  kAlternating,
};

struct EmbedOptions {
  int first = 20;        // first watermarked eigenvector (skip the lowest ones that carry the shape)
  int count = 200;       // number of triplets K
  double strength = 0.5; // margin: Cinter moved to m ± strength·h, strength ∈ (0, 1]
  // Only displacement along the surface normal survives the transfer to the original mesh (Fig. 8.13: the
  // original points are moved along their normals) and the detector's re-sampling of the surface. With
  // normal_iterations > 0 every lattice vertex moves along its own unit normal only (area-weighted vertex
  // normals of the patch), computed in this many rounds by `normal_solver`. 0: free 3D displacement
  // (E·ΔC, plus up to 3 internal re-read rounds that absorb the frame's drift). Each round re-reads the triplets of the current points (frame recomputed, so the correction targets what
  // `read` will see). A normal displacement changes all three components of a triplet, so Cmin and Cmax move
  // too and the margin m ± strength·h is checked against their current values. kAlternating keeps the sort
  // order of the ORIGINAL coefficients; kMinNorm may change it (e.g. push the normal component past another).
  // Stops early once every triplet meets the margin (kMinNorm: 3–6 rounds on analytic patches, up to ~30 on a
  // few strongly curved real ones; a round costs ~1 ms at level 5).
  int normal_iterations = 32;
  NormalSolver normal_solver = NormalSolver::kMinNorm;
  int rotation = 0;      // lattice rotation (rotate_lattice) in which the bits are written
};

// Spectral coefficients of the patch points in its frame: k × 3 (columns P, Q, R).
Eigen::MatrixX3d coefficients(const SpectralBasis& b, const Mesh& patch, const PatchFrame& f);

// Embeds the payload: returns the new patch point positions (world coordinates, same count and ORIGINAL vertex
// order as patch.V). The triplets written are layout's [first, first + bit_of.size()), which must equal
// (o.first, o.count) (std::invalid_argument otherwise, as for a patch that is not regular_triangle(b.level),
// a band beyond the basis, a payload shorter than the layout's bits or strength ∉ (0, 1]).
std::vector<Vec3> embed(const SpectralBasis& b, const Mesh& patch, const std::vector<std::uint8_t>& payload,
                        const BitLayout& layout, const EmbedOptions& o);

// Reads one patch: per triplet the bit (Cinter > m) and its soft value (Cinter − m)/h ∈ [−1, 1] (0 when h = 0),
// the patch read in lattice rotation `rotation` (rotate_lattice). Invariant to rotation, translation and
// uniform scale of the points.
struct TripletReading {
  std::vector<std::uint8_t> bits;
  std::vector<double> soft;
  std::vector<int> cells;  // per triplet, the cells its median was read in (height triplets; empty otherwise)
};
TripletReading read(const SpectralBasis& b, const Mesh& patch, const BitLayout& layout, int rotation = 0);

// Votes a patch's triplets into payload bits (sum of soft values per payload bit; bit = sum > 0).
struct PatchVote {
  std::vector<double> sum;          // per payload bit
  std::vector<std::uint8_t> bits;   // per payload bit
  double agreement = 0;             // Σ_bits |sum| / Σ_triplets |soft|: 1 when every repetition agrees
};
PatchVote vote(const TripletReading& r, const BitLayout& layout, int payload_bits);

// Payload helpers: hex string (optional 0x, either case) ↔ bits, most significant first.
// bits_from_hex left-pads with zeros to `bits`; throws std::invalid_argument for a non-hex character, no digit,
// or a set bit beyond `bits` (leading zero digits are fine, so hex_from_bits round-trips).
std::vector<std::uint8_t> bits_from_hex(const std::string& hex, int bits);
// Lower-case hex without 0x; the bits are left-padded with zeros to a multiple of 4 ("" for no bits).
std::string hex_from_bits(const std::vector<std::uint8_t>& bits);
// Fraction of positions that differ (0 for two empty vectors); throws std::invalid_argument on a size mismatch.
double bit_error_rate(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);

}  // namespace umbi::spectral
