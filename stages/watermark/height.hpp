#pragma once
// Height triplets: the spectral triplet scheme (§8.4, Cayre et al. 2003) applied to the one coordinate of a
// remeshed patch that a blind detector can read back — its height over the patch's own plane, or (the default
// since session 11, WatermarkOptions::residual_fairing) over the same lattice sampled on a faired copy of the
// mesh, which keeps the patch's shape out of the heights and with it most of their sensitivity to where the
// harmonic map puts the lattice points.
//
// Why not Cayre's (P_i, Q_i, R_i) of x, y, z on one eigenvector: the x and y coordinates of a remeshed lattice
// are its parameterization (where the harmonic map puts the lattice points), not the surface's shape. The mark
// reaches the original mesh only as a motion of its vertices along their normals (Fig. 8.13), and the detector
// re-samples the surface, so a change of an in-plane coefficient is lost; realising it through normal motion
// needs displacements many times the mark's size (measured on bunny00: MRMS 0.68 % of the diagonal, BER 0.58
// after re-detection). Here a triplet is the height's coefficients on three consecutive eigenvectors
// (R_i, R_{i+1}, R_{i+2}), sorted; the bit is the parity of the cell holding the median's relative position
// (HeightOptions::cells: 2 cells = the chapter's "median inferior or superior to the mean of the two others",
// 4 = Cayre et al.'s half-then-midpoint rule of the issue, 32 by default — the same invariances at an eighth of
// Cayre's cost, which the low band needs: there the triplets' range is the shape's, far above the noise).
//
// Guard window and exact band writing. The mark vanishes near the corners (the seeds, which must not move) and
// on the sides (where neighbouring patches meet); the windowed displacement that changes exactly the band's
// medians — and nothing else below the band's end — is solved for (embed_heights), not just windowed.
//
// Lattice rotation. Which seed is corner 0 depends on seed indices, which an attack can permute. The height
// field's coefficients on the degenerate eigenvector pairs of the lattice (its 3-fold symmetry) turn by ±120°
// when the corners are cycled; the rotation read is the one maximising Σ_pairs (first coefficient of the pair)
// over the pairs below the watermarked band — the shape's own low frequencies, which the mark does not touch.
#include "spectral/spectral.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace umbi::watermark {

struct HeightOptions {
  // First watermarked eigenvector (Fig. 8.16's "force": 20, 50, 90 — the higher, the less visible). 30 by
  // default, measured with bench_watermark on the 17 closed meshes (blind detection from scratch, no attack;
  // band of 96 then): first 10 / 30 / 50 / 90 read the payload on 8 / 15 / 14 / 10 of them, at MRMS up to
  // 0.21 / 0.065 / 0.034 / 0.038 % of the diagonal. Lower bands cost more, higher ones the transfer and the
  // coarse meshes reproduce less well.
  int first = 30;
  // Eigenvectors used from `first` on: ⌊components/3⌋ triplets; 48 since session 14 (band 30–78: 16 triplets,
  // each bit of the 16-bit payload once). Until then 96 (band 30–126, each bit twice): the upper half of that
  // band holds the shortest wavelengths, which a lattice slid by a re-sampled synchronisation turns into
  // noise, so its repetitions added noise rather than votes. Measured over six keys (configs/sweep_keys.yaml;
  // README "Session 13"): 54 of 72 attacked cells against 53, mean BER 0.052 against 0.055, mean patch
  // agreement 0.342 against 0.277, all 18 closed meshes read, rocker-arm's MRMS 0.029 % instead of 0.059;
  // with WatermarkOptions::target_agreement 0.6 as well (the pair that became the default, after the sliver
  // rule of PartitionOptions::min_claim_share fixed the similarity invariance it had broken), 61 of 72.
  int components = 48;
  // Cells of the median's relative position t = (Cinter − Cmin)/(Cmax − Cmin) ∈ [0, 1]: the bit is
  // ⌊cells·t⌋ mod 2. Cayre et al.'s rule ("the half of [Cmin, Cmax] that holds Cinter, then the side of its
  // midpoint") is cells = 4 exactly. More cells keep the rule's invariance (to scale, and to the smooth gain an
  // attack applies to neighbouring eigenvectors alike) at a fraction of its cost: the median moves by at most
  // one cell, (Cmax − Cmin)/cells, so the distortion falls as 1/cells while the noise a bit survives falls
  // alike — worth it in the low band, where the triplets' range is the shape's and far above the noise.
  int cells = 32;
  // Cells no narrower than a floor (> 0): each triplet uses the largest power of two of cells, from 2 up to
  // `cells`, that are at least `step` × the band's rms coefficient wide. With a fixed count (step = 0) the
  // cells are (Cmax − Cmin)/cells wide, so a triplet of small range has cells below the noise an attack adds
  // to the coefficients (Head, band 30–126: ranges 0.2–0.95 % of the diagonal, noise of 0.02 % changes a
  // coefficient by 0.007–0.009 %, a third of the triplets' half-cells with 32 cells). The floor is relative to
  // the band (RST changes nothing; a smoothing that damps the band scales floor and ranges alike), and the
  // count changes only where an attack moves a range across a factor of 2. Over the plane 0.05, measured
  // (configs/sweep_step.yaml, Bunny / Horse / Head): it keeps the payload after noise 0.01 % of the diagonal
  // on all three, 2 smoothing iterations and 11-bit quantization on Bunny and Head, where 0 keeps it after
  // none of them; MRMS 0.029 / 0.040 / 0.025 % against 0.020 / 0.014 / 0.014 %. Without attack
  // (configs/watermark_closed.yaml and the shared hand.off) it reads the payload on 16 of the 18 closed
  // meshes (one bit missed on elephant and the default hand), 0 on 14 (this key).
  // With the heights read over a faired copy (WatermarkOptions::residual_fairing) the band's rms is the fine
  // relief's, several times smaller than the shape's over a plane, and this floor makes marks that small (MRMS
  // 0.002 % on Head): 0.2, the default since session 11, measured over three keys (configs/sweep_keys.yaml,
  // README "Session 11"): 0.1 / 0.15 / 0.2 recover 13 / 17 / 28 of the 36 attacked cells, at mean MRMS up to
  // 0.014 / 0.023 / 0.029 %; 0.3 recovers 17 and 0.4 15 there, and over keys k4–k6 0.2 and 0.3 recover 18 each
  // (session 12). Over the plane (residual_fairing 0) use 0.05, the value measured above.
  double step = 0.2;
  // Margin, as a fraction of half a cell: the median is moved (if needed) to at least this far inside its
  // cell from the cell's borders. (0, 1]; 1 = the cell's centre.
  double strength = 1.0;
  int iterations = 8;     // correction rounds (re-read, re-target) of the normal-only displacement, ≥ 1
  // Guard window, in barycentric units of the lattice: the displacement is multiplied by a window that is 0
  // where a lattice point is within `corner_guard` of a corner (1 − max barycentric) and rises smoothly to 1
  // at twice that, times one that is 0 on the sides and 1 from `edge_guard` inwards. The corners are the
  // seeds: an umbilic's position comes from the surface around it, so a mark that reaches the seeds moves
  // them and the detector builds other patches. On the sides two patches meet (each drawn in its own map):
  // a mark that vanishes there makes the patches' marks add up continuously on the original mesh.
  // 0 = no guard. (Head: seed motion under the mark, median 0.19 % of the diagonal without guard, 0.03 % with
  // 0.3.)
  double corner_guard = 0.3;
  double edge_guard = 0.1;
  // Payload bits per triplet: 1, or 2 — the cell index mod 4 read as a Gray code (cells 0, 1, 2, 3 → 00, 01, 11,
  // 10), so that a slip by one cell changes one bit of the two. Each bit then flips only at every other cell
  // border (the high bit at the even ones, the low bit at the odd ones), so at a cell's centre either bit is
  // half a cell from its nearest flip, the same margin as the one-bit rule with cells of the same width, for
  // twice the payload in the same band — and a median that may have to move by up to two cells instead of
  // one. Cell counts are then multiples of 4 (from 4 up to `cells`, itself a multiple of 4). 2 lets a 64-bit
  // payload fit the 32 triplets of a band of 96 (watermark.symbol_bits, watermark.components).
  int symbol_bits = 1;
};

// The guard window of every lattice point of `level` (lattice order), see HeightOptions::corner_guard.
std::vector<double> guard_window(int level, double corner_guard, double edge_guard);

// The triplet rule on the median's cell coordinate x = cells·t, t = (Cinter − Cmin)/(Cmax − Cmin) ∈ [0, 1]:
// bit ⌊x⌋ mod 2 and a soft value in [−1, 1], the signed distance to the nearest cell border in half cells
// (+ for bit 1, − for bit 0).
struct CellReading {
  bool bit = false;
  double soft = 0;
};
CellReading read_cell(double x, int cells);
// With symbol_bits 2 (HeightOptions::symbol_bits): the high and the low bit of the Gray code of ⌊x⌋ mod 4, each
// with its soft value, the signed distance in half cells (at most 1) to the nearest border where that bit
// flips or to an end of [0, cells].
std::array<CellReading, 2> read_cell_pair(double x, int cells);
// The nearest cell coordinate to x that reads `bit` at least `margin` half cells inside its cell.
double target_cell(double x, bool bit, int cells, double margin);
// ... that reads the Gray-coded pair (high, low).
double target_cell_pair(double x, bool high, bool low, int cells, double margin);

// HeightOptions::step: the cell count of a triplet of range Cmax − Cmin = `range` when the floor of the cell
// width is `floor_width` (> 0): the largest power of two from `least` (2, or 4 for two-bit symbols) to `cells`
// with range/count ≥ floor_width (`least` when even that many cells are narrower).
int floor_cells(double range, double floor_width, int cells, int least = 2);

int height_triplets(const HeightOptions& o);
// The bit layout of the height triplets: spectral::bit_layout over symbol_bits slots per triplet (bit_of[s·j + i]
// is the payload bit of bit i of triplet j, high bit first), ⌊components/3⌋ triplets.
spectral::BitLayout height_layout(std::uint64_t key, const HeightOptions& o, int payload_bits);

// Rotation (0..2, spectral::rotate_lattice) in which a patch is read and written.
int canonical_rotation(const spectral::SpectralBasis& b, const Mesh& patch, int first);

// Reads the height triplets of a patch (in its canonical rotation). With `reference` (the same lattice sampled on
// a faired copy, patch order: WatermarkOptions::residual_fairing) the heights are measured from it instead of
// from the patch's plane. One entry of bits, soft and cells per slot of the layout (symbol_bits per triplet).
spectral::TripletReading read_heights(const spectral::SpectralBasis& b, const Mesh& patch, const spectral::BitLayout& layout,
                                      const HeightOptions& o, const std::vector<Vec3>* reference = nullptr);

// Marks the patch: returns new lattice positions (patch order), each moved along its own vertex normal.
std::vector<Vec3> embed_heights(const spectral::SpectralBasis& b, const Mesh& patch, const std::vector<std::uint8_t>& payload,
                                const spectral::BitLayout& layout, const HeightOptions& o, const std::vector<Vec3>* reference = nullptr);

}  // namespace umbi::watermark
