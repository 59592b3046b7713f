#pragma once
// Height triplets: the spectral triplet scheme (§8.4, Cayre et al. 2003) applied to the one coordinate of a
// remeshed patch that a blind detector can read back — its height over the patch's own plane.
//
// Why not Cayre's (P_i, Q_i, R_i) of x, y, z on one eigenvector: the x and y coordinates of a remeshed lattice
// are its parameterization (where the harmonic map puts the lattice points), not the surface's shape. The mark
// reaches the original mesh only as a motion of its vertices along their normals (Fig. 8.13), and the detector
// re-samples the surface, so a change of an in-plane coefficient is lost; realising it through normal motion
// needs displacements many times the mark's size (measured on bunny00: MRMS 0.68 % of the diagonal, BER 0.58
// after re-detection). Here a triplet is the height's coefficients on three consecutive eigenvectors
// (R_i, R_{i+1}, R_{i+2}); "sort, and move the median to one side of the mean of the two others" is unchanged.
//
// Lattice rotation. Which seed is corner 0 depends on seed indices, which an attack can permute. The height
// field's coefficients on the degenerate eigenvector pairs of the lattice (its 3-fold symmetry) turn by ±120°
// when the corners are cycled; the rotation read is the one maximising Σ_pairs (first coefficient of the pair)
// over the pairs below the watermarked band — the shape's own low frequencies, which the mark does not touch.
#include "spectral/spectral.hpp"

#include <cstdint>
#include <vector>

namespace umbi::watermark {

struct HeightOptions {
  // First watermarked eigenvector (Fig. 8.16's "force": 20, 50, 90 — the higher, the less visible). 150 by
  // default: at 20 the mark costs MRMS 1.1 % of the diagonal on bunny00 and horse, at 150 about 0.04 %.
  int first = 150;
  int components = 200;   // eigenvectors used from `first` on: ⌊components/3⌋ triplets
  double strength = 0.3;  // margin: the median moves to m ± strength·h, h = half the triplet's range, (0, 1]
  int iterations = 4;     // correction rounds (re-read, re-target) of the normal-only displacement, ≥ 1
};

int height_triplets(const HeightOptions& o);
// The bit layout of the height triplets (spectral::bit_layout over ⌊components/3⌋ triplets).
spectral::BitLayout height_layout(std::uint64_t key, const HeightOptions& o, int payload_bits);

// Rotation (0..2, spectral::rotate_lattice) in which a patch is read and written.
int canonical_rotation(const spectral::SpectralBasis& b, const Mesh& patch, int first);

// Reads the height triplets of a patch (in its canonical rotation).
spectral::TripletReading read_heights(const spectral::SpectralBasis& b, const Mesh& patch, const spectral::BitLayout& layout,
                                      const HeightOptions& o);

// Marks the patch: returns new lattice positions (patch order), each moved along its own vertex normal.
std::vector<Vec3> embed_heights(const spectral::SpectralBasis& b, const Mesh& patch, const std::vector<std::uint8_t>& payload,
                                const spectral::BitLayout& layout, const HeightOptions& o);

}  // namespace umbi::watermark
