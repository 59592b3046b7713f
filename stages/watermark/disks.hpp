#pragma once
// Geodesic disks as the watermark's patches (WatermarkOptions::patches = kDisks): one disk of fixed geodesic
// radius around each seed (the selected umbilics, no virtual seed), harmonic-mapped to the unit disk, sampled
// on a polar grid and marked in rotation-invariant spectral features. The chapter's curved triangles (§8.3)
// need three seeds, a Delaunay partition that the seeds' neighbours decide and an orientation rule; a disk
// depends on one seed only, so an attack that moves or removes one seed costs one patch instead of the five or
// six around it, and where its harmonic map starts the boundary (a rotation of the disk) changes nothing.
// Measured in README "Session 18" (prototype) and "Session 19" (this stage).
//
// Features (the spectral decomposition of §8.4 on the disk). The residual heights h(r, θ) — the mesh minus a
// faired copy of itself, along the copy's normals, as the curved triangles read them (residual_fairing) — on
// `rings` × `sectors` points; per ring the DFT over θ, then per angular order k the projection on radial
// functions orthonormal for the weight r (Gram–Schmidt of r^k, r^(k+2), …: discrete Zernike polynomials).
// Rotating the disk by φ multiplies mode (k, n) by e^(−ikφ): its modulus (k ≥ 1) and the real k = 0
// coefficient are invariant. The features, in the order of the Zernike degree k + 2n from `first_degree` on,
// are read and written in consecutive triplets with the curved triangles' cell rule (height.hpp: floor_cells,
// read_cell, target_cell — Cayre's rule on finer cells), one payload bit per triplet, and voted like them.
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"
#include "spectral/spectral.hpp"
#include "umbilics/umbilics.hpp"
#include "watermark/height.hpp"

#include <complex>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

namespace umbi::watermark {

struct DiskOptions {
  // Geodesic radius, % of the principal diagonal. 8, measured with the prototype over keys 1–3 × Bunny, Horse,
  // Head × ten attacks (README "Session 18"): 7 / 8 / 9 recover 48 / 54 / 48 of 90 attacked cells, at MRMS up
  // to 0.031 / 0.045 / 0.049 %. Smaller disks hold fewer vertices (Head: 160–230 at 8 %) and read worse; larger
  // ones overlap more and cost distortion.
  double radius_percent = 8;
  // Polar grid (sectors / 2 − 1 bounds the angular order). 24 × 96, measured on Bunny and Head × keys k1–k3 ×
  // ten attacks (60 attacked cells, README "Session 19"): 12 × 48 (the prototype's) 41, 24 × 96 43 (mean BER
  // 0.043 against 0.033); before min_order = 1, 12 × 48 / 12 × 96 / 24 × 48 / 24 × 96 / 36 × 96 recovered 24 /
  // 25 / 19 / 35 / 33 — one key's lost bit swung those, but the finer radial sampling helped throughout.
  int rings = 24, sectors = 96;
  // Features: `features` Zernike moduli from degree `first_degree` on (⌊features/3⌋ triplets). 4 and 48: from
  // degree 2 on, 27 of 90 cells and more distortion (the low degrees are the disk's bowl and tilt, which the
  // faired copy does not fully remove); 96 features, 32 of 90 (the high degrees are the first a re-sampling
  // turns into noise, as the upper band was for the curved triangles).
  int first_degree = 4;
  int features = 48;
  // Lowest angular order k of a feature. 1: the radially symmetric modes (k = 0, whose feature is the signed
  // coefficient rather than a modulus) are left out. With them (bunny00, key "k1", ten attacks), one triplet
  // — degree 10: (4, 3), (2, 4), (0, 5) — was read wrong on 7 of the 19 disks of the marked mesh itself and on
  // 10–13 of ~18 after every attack, so the bit it carried was lost in every column whatever the key (the
  // layout puts some bit there); without them no triplet is wrong on more than 3 disks unattacked, and the
  // errors after an attack spread over the triplets, which the vote then outvotes (README "Session 19").
  int min_order = 1;
  // Window of the written displacement (radius fraction): 0 up to inner_guard (the seed: a mark there moves
  // it), rising smoothly to 1 at twice that, falling smoothly to 0 over the last rim_guard (the disk's border,
  // where its map is the least stable under an attack).
  double inner_guard = 0.3, rim_guard = 0.15;
  int iterations = 10;  // synthesis corrections (re-analyse, re-target) per disk and transfer, ≥ 1
  // Cell width floor, × the disk's rms feature (HeightOptions::step for the curved triangles, whose 0.2 is
  // measured on the band's coefficients, not on moduli). 0.8 recovered 28 of 90 cells against 32 at 0.5.
  double step = 0.5;
  // The rms the floor refers to: that of the features whose Zernike degree lies within `floor_degrees` of the
  // triplet's own degrees, instead of the whole disk's (< 0). A smoothing or a re-sampling damps the high
  // degrees more than the low ones, so against the whole disk's rms a high triplet's range shrinks, its cell
  // count halves at a floor crossing (2 ↔ 4 cells) and its bit is read in other cells; against its neighbours
  // in degree, damped alike, the count stays. 1, measured on the ten-attack protocol (configs/sweep_attacks.yaml,
  // 90 attacked cells, README "Session 21"): 69 cells against 67 with the whole disk's rms (mean BER 0.034
  // against 0.046); with the band-limited seeds (seed_sample_spacing) 73 against 70.
  int floor_degrees = 1;
  // The embedding rounds' aim and transfers a round for the disks (WatermarkOptions::target_agreement and
  // transfer_iterations are the curved triangles', tuned at 0.6 and 1 on their protocols). Measured with the
  // session-18 prototype over three keys × Bunny, Horse, Head × ten attacks (90 attacked cells, README
  // "Session 18"): 3 transfers and target 0.8 recovered 48 against 32 with the triangles' 1 and 0.6; on the
  // stage, 0.9 against 0.8 recovered 43 of 60 against 41 (Bunny and Head, README "Session 19"). The
  // distortion budget (WatermarkOptions::max_mrms_percent) still ends the rounds that only raise the agreement.
  // Since session 22 a round's transfers all solve on one factorised operator (the round's mesh and normals;
  // watermark::NormalTransfer): 72 of 90 against 73 when each refactorised on the moved mesh, 71 with 4
  // transfers, and horse's embedding 12.5 s instead of 20.1 s.
  double target_agreement = 0.9;
  int transfer_iterations = 3;
  // The transfers' unknowns: the vertices of the disks' faces and this many rings of faces around them, δ = 0
  // beyond (NormalTransfer support_rings; −1 = every vertex). The thin-plate term lets the displacement die
  // out within a few rings (test DiskTransfer.SupportRestrictedSolveMatchesTheWholeMesh: 4e-3 of its maximum
  // at 8 rings, 2e-5 at 16); the factorisation, most of a round's transfer time, then covers only the disks.
  int transfer_support_rings = 16;
  // The seeds' large curvature scales band-limited at this spacing (curvature::SamplingOptions, fraction of the
  // radius) when WatermarkOptions::features leaves it to the patches (spacing −1, the default). Measured on the
  // ten-attack protocol (configs/sweep_attacks.yaml, 90 attacked cells, README "Session 21"): the disks read
  // 70 cells against 67 with the exact eq. 8.4, 73 with floor_degrees 1, and a synchronisation's seeds take
  // half the time. The curved triangles had lost by it (session 13: 46 of 72 six-key cells against 53), so
  // they keep the exact scales.
  double seed_sample_spacing = 0.125;
};

// The Zernike modes of the polar grid and their analysis / synthesis.
class DiskBasis {
 public:
  explicit DiskBasis(const DiskOptions& o);
  int triplets() const { return static_cast<int>(modes_.size()) / 3; }
  // Lowest and highest Zernike degree of the features (for the logs).
  int first_degree() const { return degree(0); }
  int last_degree() const { return degree(modes_.size() - 1); }
  // Complex coefficients of the modes of grid heights h (ring-major, rings × sectors).
  std::vector<std::complex<double>> analyse(const std::vector<double>& h) const;
  // The rotation-invariant feature of mode m: |a| for k ≥ 1, Re a for k = 0.
  double feature(std::size_t m, const std::complex<double>& a) const { return real_mode(m) ? a.real() : std::abs(a); }
  bool real_mode(std::size_t m) const { return modes_[m].k == 0; }
  // Angular order k and radial index n of feature m (Zernike degree k + 2n).
  std::pair<int, int> mode(std::size_t m) const { return {modes_[m].k, modes_[m].n}; }
  int degree(std::size_t m) const { return modes_[m].k + 2 * modes_[m].n; }  // its Zernike degree
  // Grid heights that change the modes' coefficients by da, times the guard window.
  std::vector<double> synthesise(const std::vector<std::complex<double>>& da) const;
  const DiskOptions& options() const { return o_; }

 private:
  struct Mode {
    int k, n;
  };
  DiskOptions o_;
  std::vector<double> r_;                   // ring radii, (i + ½) / rings
  std::vector<Mode> modes_;
  std::vector<std::vector<double>> phi_;    // per mode, the radial function on the rings
  std::vector<double> window_;              // per ring
  std::vector<std::vector<std::complex<double>>> twiddle_;  // per mode, e^(−ikθ_j) over the sectors
};

// One disk: per grid point (ring-major), the mesh vertices and weights of its surface point, or none outside
// the map.
struct Disk {
  int seed = -1;  // index into the seeds it was built around
  struct Sample {
    std::vector<std::pair<int, double>> w;
  };
  std::vector<Sample> samples;  // empty: no disk (its map failed)
  std::vector<int> faces;       // mesh faces of the map (those cut by the rim included)
  int vertices = 0;             // mesh vertices inside the geodesic circle
};

// The disk of geodesic radius `radius` around seed u on `geo` (the synchronisation surface; weights refer to its
// vertices, so to any mesh of the same connectivity): the faces within the geodesic circle
// (partition::faces_within), cut at it and mapped harmonically to the unit disk
// (partition::harmonic_clipped_disk_map; the uncut disk map when that one folds), sampled at the polar grid.
Disk build_disk(const Mesh& geo, const Topology& t, const umbilics::Umbilic& u, double radius, const DiskOptions& o);

// The residual heights of m at a disk's grid points over its faired copy `ref` (same connectivity), along the
// copy's interpolated normals; 0 outside the map.
std::vector<double> disk_heights(const Mesh& m, const Mesh& ref, const std::vector<Vec3>& ref_normals, const Disk& d);

// Bit layout of the disks: consecutive feature triplets, spectral::bit_layout (key-seeded) over the payload.
spectral::BitLayout disk_layout(std::uint64_t key, const DiskBasis& b, int payload_bits);

// The bits of a disk's heights (cell rule of HeightOptions `mark`: its cells; the floor is DiskOptions::step).
spectral::TripletReading read_disk(const DiskBasis& b, const std::vector<double>& h, const HeightOptions& mark);

// Grid displacement (along the normals) that writes `payload` into a disk whose heights are h, with margin
// mark.strength: each triplet's median feature moved to its target cell by windowed synthesis, re-analysed and
// re-targeted over DiskOptions::iterations.
std::vector<double> mark_disk(const DiskBasis& b, const std::vector<double>& h, const std::vector<std::uint8_t>& payload,
                              const spectral::BitLayout& layout, const HeightOptions& mark);

// The least-squares rows (watermark::NormalTransfer) that make m's vertices, moved along `normals`, carry a grid
// displacement of disk d: one row per grid point inside the map, numbered from `nrows` on, appended to rows;
// nrows is advanced past them. They depend on the grid points and the normals only, not on the displacement.
void disk_rows(const Disk& d, const std::vector<Vec3>& normals, std::vector<Eigen::Triplet<double>>& rows, int& nrows);
// The right-hand sides of those rows for the grid displacement `delta` of d (mark_disk), appended to rhs.
void disk_rhs(const Disk& d, const std::vector<double>& delta, std::vector<double>& rhs);

}  // namespace umbi::watermark
