// The height-triplet rule of one patch (§8.4, Cayre et al. 2003, generalised to finer cells), its guard
// window, and the weighted vote over patches: exact rule identities, the nearest-target property checked by
// brute force, the window's zeros and symmetry, and a guarded embedding read back on its own lattice with the
// low band untouched.
#include "mesh/random.hpp"
#include "remesh/remesh.hpp"
#include "watermark/height.hpp"
#include "watermark/watermark.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>

using namespace umbi;
using namespace umbi::watermark;

namespace {

// Cayre's rule literally: the half of [Cmin, Cmax] holding Cinter, then the side of that half's midpoint.
bool cayre_bit(double lo, double mid, double hi) {
  const double m = 0.5 * (lo + hi);
  const double half_mid = mid < m ? 0.5 * (lo + m) : 0.5 * (m + hi);
  return mid >= half_mid;
}

TEST(CellRule, FourCellsIsCayreAndTwoCellsIsTheChaptersMedianAgainstMean) {
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const double lo = rng.uniform(-0.001, 0.001), hi = lo + rng.uniform(1e-3, 4), mid = rng.uniform(lo, hi);
    const double t = (mid - lo) / (hi - lo);
    EXPECT_EQ(read_cell(4 * t, 4).bit, cayre_bit(lo, mid, hi)) << lo << " " << mid << " " << hi;
    // §8.4 "whether the median of the triplet is inferior or superior to the mean of the two other components"
    EXPECT_EQ(read_cell(2 * t, 2).bit, mid >= 0.5 * (lo + hi)) << lo << " " << mid << " " << hi;
  }
}

TEST(CellRule, SoftValueCarriesTheBitAndItsDistanceToTheBorder) {
  for (int cells : {2, 4, 32}) {
    for (int k = 0; k < cells; ++k) {
      const CellReading centre = read_cell(k + 0.5, cells), near_border = read_cell(k + 0.01, cells);
      EXPECT_EQ(centre.bit, k % 2 == 1);
      EXPECT_NEAR(std::abs(centre.soft), 1.0, 1e-12);
      EXPECT_NEAR(std::abs(near_border.soft), 0.02, 1e-9);
      EXPECT_EQ(centre.soft > 0, centre.bit);
      EXPECT_EQ(near_border.soft > 0, near_border.bit);
    }
  }
}

// target_cell returns a point reading the wanted bit with at least the margin, and no such point is closer
// (brute force on a grid of 1e-4 cells).
TEST(CellRule, TargetIsTheNearestPointWithTheBitAndMargin) {
  Rng rng(5);
  for (int cells : {2, 4, 32}) {
    for (int i = 0; i < 300; ++i) {
      const double x = rng.uniform(0, cells), margin = rng.uniform(0.05, 1.0);
      const bool bit = rng.next() >> 63;
      const double y = target_cell(x, bit, cells, margin);
      const CellReading r = read_cell(y, cells);
      ASSERT_EQ(r.bit, bit) << x << " " << y;
      ASSERT_GE(std::abs(r.soft), margin - 1e-9) << x << " " << y;
      double best = 1e300;
      for (double z = 0; z < cells; z += 1e-4) {
        const CellReading c = read_cell(z, cells);
        if (c.bit == bit && std::abs(c.soft) >= margin) best = std::min(best, std::abs(z - x));
      }
      ASSERT_LE(std::abs(y - x), best + 2e-4) << x << " " << y;
      if (read_cell(x, cells).bit == bit && std::abs(read_cell(x, cells).soft) >= margin) {
        ASSERT_EQ(y, x);
      }
    }
  }
}

TEST(GuardWindow, ZeroAtCornersAndSidesOneInsideAndRotationSymmetric) {
  const int level = 5;
  const Mesh lattice = remesh::regular_triangle(level);
  const auto w = guard_window(level, 0.3, 0.1);
  ASSERT_EQ(w.size(), lattice.nv());
  int ones = 0;
  for (std::size_t v = 0; v < lattice.nv(); ++v) {
    const double a = lattice.V[v].x(), b = lattice.V[v].y(), c = 1 - a - b;
    ASSERT_GE(w[v], 0.0);
    ASSERT_LE(w[v], 1.0);
    if (std::max({a, b, c}) > 0.7 + 1e-12 || std::min({a, b, c}) < 1e-12) {
      EXPECT_EQ(w[v], 0.0) << a << " " << b;
    }
    if (std::max({a, b, c}) <= 0.4 && std::min({a, b, c}) >= 0.1) {
      EXPECT_EQ(w[v], 1.0) << a << " " << b;
    }
    ones += w[v] == 1.0;
  }
  EXPECT_GT(ones, 0);
  for (int r = 1; r < 3; ++r) {
    const auto perm = spectral::rotate_lattice(level, r);
    for (std::size_t v = 0; v < w.size(); ++v) EXPECT_NEAR(w[perm[v]], w[v], 1e-12);
  }
  const auto none = guard_window(level, 0, 0);
  for (double x : none) EXPECT_EQ(x, 1.0);
  EXPECT_THROW(guard_window(level, 0.34, 0), std::invalid_argument);
}

// A bumpy patch: regular_triangle(5) lifted to z = 0.05·sin(7x)·cos(5y) + 0.1·(x² + y²).
Mesh bumpy_patch() {
  Mesh m = remesh::regular_triangle(5);
  for (Vec3& p : m.V) {
    const double x = p.x() + 0.5 * p.y(), y = std::sqrt(3.0) / 2 * p.y();
    p = Vec3(x, y, 0.05 * std::sin(7 * x) * std::cos(5 * y) + 0.1 * (x * x + y * y));
  }
  return m;
}

// The guarded embedding reads back on its own lattice, does not move the guarded points at all, and leaves
// the coefficients below the band (the shape, and the rotation's pairs) as they were.
// Two-bit symbols (HeightOptions::symbol_bits 2): the Gray code of the cell mod 4, so neighbouring cells differ in
// exactly one bit and each bit sits half a cell from its nearest flip at every cell centre; the target is the
// nearest point reading both bits with the margin (brute force).
TEST(CellRule, GrayPairsChangeOneBitPerCellAndTargetIsNearest) {
  for (int cells : {4, 8, 32}) {
    for (int k = 0; k < cells; ++k) {
      const auto c = read_cell_pair(k + 0.5, cells);
      const int g = k % 4;
      EXPECT_EQ(c[0].bit, g >= 2) << k;
      EXPECT_EQ(c[1].bit, g == 1 || g == 2) << k;
      for (const auto& b : c) {
        EXPECT_NEAR(std::abs(b.soft), 1.0, 1e-12) << k;
        EXPECT_EQ(b.soft > 0, b.bit);
      }
      if (k + 1 < cells) {
        const auto n = read_cell_pair(k + 1.5, cells);
        EXPECT_EQ((n[0].bit != c[0].bit) + (n[1].bit != c[1].bit), 1) << k;
        // At the border between them only the bit that flips there loses its margin.
        const auto at = read_cell_pair(k + 1 + 1e-9, cells);
        const int flips = n[0].bit != c[0].bit ? 0 : 1;
        EXPECT_LT(std::abs(at[flips].soft), 1e-6) << k;
        EXPECT_GT(std::abs(at[1 - flips].soft), 0.99) << k;
      }
    }
  }
  Rng rng(9);
  for (int cells : {4, 8, 32}) {
    for (int i = 0; i < 200; ++i) {
      const double x = rng.uniform(0, cells), margin = rng.uniform(0.05, 1.0);
      const bool hi = rng.next() >> 63, lo = rng.next() >> 63;
      const double y = target_cell_pair(x, hi, lo, cells, margin);
      const auto r = read_cell_pair(y, cells);
      ASSERT_EQ(r[0].bit, hi) << x << " " << y;
      ASSERT_EQ(r[1].bit, lo) << x << " " << y;
      ASSERT_GE(std::min(std::abs(r[0].soft), std::abs(r[1].soft)), margin - 1e-9) << x << " " << y;
      double best = 1e300;
      for (double z = 0; z < cells; z += 1e-4) {
        const auto c = read_cell_pair(z, cells);
        if (c[0].bit == hi && c[1].bit == lo && std::min(std::abs(c[0].soft), std::abs(c[1].soft)) >= margin)
          best = std::min(best, std::abs(z - x));
      }
      ASSERT_LE(std::abs(y - x), best + 2e-4) << x << " " << y;
    }
  }
}

// 64 bits in the band 30–126 of 32 triplets, two per triplet: read back on the patch's own lattice, every
// triplet read in a multiple of 4 cells.
TEST(GuardedEmbedding, SixtyFourBitsInNinetySixComponentsWithTwoBitSymbols) {
  HeightOptions o;
  o.components = 96;
  o.symbol_bits = 2;
  const int bits = 64;
  const auto basis = spectral::basis_for_level(5, o.first + 3 * height_triplets(o));
  const auto layout = height_layout(42, o, bits);
  ASSERT_EQ(layout.bit_of.size(), 64u);
  const auto payload = default_payload(42, bits);
  const Mesh patch = bumpy_patch();
  const auto marked = embed_heights(*basis, patch, payload, layout, o);
  const auto r = read_heights(*basis, Mesh{marked, patch.F}, layout, o);
  ASSERT_EQ(r.bits.size(), 64u);
  int wrong = 0;
  for (std::size_t j = 0; j < r.bits.size(); ++j) wrong += r.bits[j] != payload[layout.bit_of[j]];
  // Each bit is carried once, so a triplet the guarded solve cannot write (as in the one-bit test) is a wrong
  // bit of the patch; the vote across patches is what reads the payload.
  std::printf("64 bits, two a triplet: %d of 64 read wrong on the marked lattice\n", wrong);
  EXPECT_LE(wrong, 2) << "of 64 triplet bits";
  EXPECT_LE(spectral::bit_error_rate(spectral::vote(r, layout, bits).bits, payload), 2.0 / 64);
  for (int c : r.cells) EXPECT_TRUE(c >= 4 && c <= o.cells && (c & (c - 1)) == 0) << c;
  // Unmarked, the same patch reads something else (the rule is not vacuous).
  const auto before = read_heights(*basis, patch, layout, o);
  int differ = 0;
  for (std::size_t j = 0; j < before.bits.size(); ++j) differ += before.bits[j] != payload[layout.bit_of[j]];
  EXPECT_GE(differ, 16);
  o.cells = 30;  // not a multiple of 4
  EXPECT_THROW(read_heights(*basis, patch, layout, o), std::invalid_argument);
}

TEST(GuardedEmbedding, ReadsBackMovesNothingInTheGuardAndKeepsTheLowBand) {
  HeightOptions o;  // defaults: band 30–126, 32 cells, guards 0.3 / 0.1
  const int bits = 16;
  const auto basis = spectral::basis_for_level(5, o.first + 3 * height_triplets(o));
  const auto layout = height_layout(42, o, bits);
  const auto payload = default_payload(42, bits);
  const Mesh patch = bumpy_patch();
  const auto marked = embed_heights(*basis, patch, payload, layout, o);
  const Mesh out{marked, patch.F};
  const auto r = read_heights(*basis, out, layout, o);
  int wrong = 0;
  for (std::size_t j = 0; j < r.bits.size(); ++j) wrong += r.bits[j] != payload[layout.bit_of[j]];
  EXPECT_LE(wrong, 1) << "of " << r.bits.size() << " triplets";
  EXPECT_EQ(spectral::vote(r, layout, bits).bits, payload);
  // The cell count each triplet was read in (study_sync counts the flips where an attack changed it): a power
  // of two in [2, cells], and the floor (step) gives triplets of different ranges different counts.
  ASSERT_EQ(r.cells.size(), r.bits.size());
  std::set<int> counts(r.cells.begin(), r.cells.end());
  for (int c : counts) EXPECT_TRUE(c >= 2 && c <= o.cells && (c & (c - 1)) == 0) << c;
  EXPECT_GE(counts.size(), 2u);
  const auto w = guard_window(5, o.corner_guard, o.edge_guard);
  double moved = 0;
  for (std::size_t v = 0; v < patch.nv(); ++v) {
    if (w[v] == 0) {
      EXPECT_EQ(marked[v], patch.V[v]) << v;
    }
    moved = std::max(moved, (marked[v] - patch.V[v]).norm());
  }
  EXPECT_GT(moved, 0.0);
  // Low band, in the patch's own frame and rotation.
  auto low = [&](const Mesh& m) {
    const auto perm = spectral::rotate_lattice(5, canonical_rotation(*basis, m, o.first));
    const auto f = spectral::patch_frame(m, 0);
    const Vec3 z = f.axes.row(2).transpose();
    Eigen::VectorXd h(m.nv());
    for (std::size_t v = 0; v < m.nv(); ++v) h[v] = z.dot(m.V[perm[v]] - f.origin);
    return Eigen::VectorXd(basis->analysis.topRows(o.first) * h);
  };
  const Eigen::VectorXd a = low(patch), b = low(out);
  EXPECT_LT((a - b).norm(), 0.02 * a.norm()) << (a - b).norm() << " of " << a.norm();
  EXPECT_EQ(canonical_rotation(*basis, patch, o.first), canonical_rotation(*basis, out, o.first));
}

// Heights from a reference (WatermarkOptions::residual_fairing) against heights from the patch's plane, under a
// non-uniform tangential slide of the lattice (what re-sampling the surface does to the harmonic maps): on a bowl
// of slope up to ~0.5 with a fine relief, the plane's heights change by slope · slide, which the band sees;
// the residual over the bowl (sampled at the same parameters, as the faired copy is) changes only by the
// relief's own gradient. Payload-free: bits of the band read before and after the slide.
TEST(ResidualHeights, SlidingTheLatticeFlipsFewerTripletsThanHeightsOverThePlane) {
  HeightOptions o;
  o.step = 0.05;       // the plane's floor (HeightOptions::step), used for both readings
  o.components = 96;   // the band 30–126 it was measured on (with 48: 18 flips over the plane, 11 over the reference)
  const int bits = 16;
  const auto basis = spectral::basis_for_level(5, o.first + 3 * height_triplets(o));
  const auto layout = height_layout(42, o, bits);
  const auto bowl = [](double x, double y) { return 0.5 * (x * x + y * y); };
  const auto relief = [](double x, double y) { return 0.004 * std::sin(23 * x + 1) * std::cos(19 * y) + 0.003 * std::cos(17 * x - 29 * y); };
  // The lattice at parameters (x, y) + slide · (sin(45y + φ), cos(41x + φ)): 0.02 lattice spacings at most,
  // varying over a few of them (a discrete map's error varies from mesh triangle to triangle); four phases φ.
  const auto sample = [&](double slide, double phase, bool with_relief) {
    Mesh m = remesh::regular_triangle(5);
    for (Vec3& p : m.V) {
      double x = p.x() + 0.5 * p.y(), y = std::sqrt(3.0) / 2 * p.y();
      x += slide * std::sin(45 * y + phase);
      y += slide * std::cos(41 * x + phase);
      p = Vec3(x, y, bowl(x, y) + (with_relief ? relief(x, y) : 0.0));
    }
    return m;
  };
  const auto flips = [&](const spectral::TripletReading& x, const spectral::TripletReading& y) {
    int n = 0;
    for (std::size_t j = 0; j < x.bits.size(); ++j) n += x.bits[j] != y.bits[j];
    return n;
  };
  const Mesh a = sample(0, 0, true), ra = sample(0, 0, false);
  int plane = 0, residual = 0;
  for (int phase = 0; phase < 4; ++phase) {
    const Mesh b = sample(0.02 / 32, phase, true), rb = sample(0.02 / 32, phase, false);
    plane += flips(read_heights(*basis, a, layout, o), read_heights(*basis, b, layout, o));
    residual += flips(read_heights(*basis, a, layout, o, &ra.V), read_heights(*basis, b, layout, o, &rb.V));
  }
  std::printf("triplets flipped by the slides: %d over the plane, %d over the reference (of 4 x %zu)\n", plane, residual,
              layout.bit_of.size());
  EXPECT_GT(plane, 16);
  EXPECT_LT(2 * residual, plane);
  // The embedding over a reference reads back over the same reference; a reference of another size is refused.
  const auto payload = default_payload(42, bits);
  const auto marked = embed_heights(*basis, a, payload, layout, o, &ra.V);
  EXPECT_EQ(spectral::vote(read_heights(*basis, Mesh{marked, a.F}, layout, o, &ra.V), layout, bits).bits, payload);
  const std::vector<Vec3> short_reference(3);
  EXPECT_THROW(read_heights(*basis, a, layout, o, &short_reference), std::invalid_argument);
}

// A patch folded over itself in its middle: the cross-section along x is the curve (x − 0.25 sin 2π(x − ½),
// 0.3 cos 2π(x − ½)), which runs backwards around x = ½, so there the normals turn away from the patch plane
// (cos(n, z) < 0) and a motion along +n lowers the height. The embedding must still write the payload, and
// without spikes (the former clamp max(cos, 0.3) moved those points the wrong way by 3.3× the height change).
TEST(GuardedEmbedding, FoldedPatchIsMarkedWithoutSpikes) {
  Mesh patch = remesh::regular_triangle(5);
  for (Vec3& p : patch.V) {
    const double x = p.x() + 0.5 * p.y(), y = std::sqrt(3.0) / 2 * p.y(), a = 2 * std::numbers::pi * (x - 0.5);
    p = Vec3(x - 0.25 * std::sin(a), y, 0.3 * std::cos(a) + 0.02 * std::sin(9 * x) * std::cos(7 * y));
  }
  {
    const auto n = vertex_normals(patch);
    const Vec3 z = spectral::patch_frame(patch, 0).axes.row(2).transpose();
    int turned = 0;
    for (const Vec3& v : n) turned += v.dot(z) * (n[patch.nv() / 2].dot(z) > 0 ? 1 : -1) < 0;
    ASSERT_GT(turned, 20);  // the fold is there
  }
  HeightOptions o;
  o.step = 0.05;  // heights over the plane, with the plane's floor (the bounds below were measured with it)
  o.components = 96;  // ... and with the band 30–126 (with 48 the rms motion is 0.0016)
  const int bits = 16;
  const auto basis = spectral::basis_for_level(5, o.first + 3 * height_triplets(o));
  const auto layout = height_layout(7, o, bits);
  const auto payload = default_payload(7, bits);
  const auto marked = embed_heights(*basis, patch, payload, layout, o);
  const auto r = read_heights(*basis, Mesh{marked, patch.F}, layout, o);
  EXPECT_EQ(spectral::vote(r, layout, bits).bits, payload);
  double mx = 0, ss = 0;
  for (std::size_t v = 0; v < patch.nv(); ++v) {
    const double d = (marked[v] - patch.V[v]).norm();
    mx = std::max(mx, d);
    ss += d * d;
  }
  const double rms = std::sqrt(ss / patch.nv());
  std::printf("folded patch: max motion %.3g, rms %.3g\n", mx, rms);
  // Measured on this patch (1 unit wide): max 0.0057, rms 0.00088; with the former clamp the payload was not
  // written (vote wrong) at max 0.019, rms 0.0035.
  EXPECT_LT(rms, 1.5e-3);
  EXPECT_LT(mx, 1e-2);
}

// The cell floor: a power of two in [2, cells], no cell narrower than the floor unless there are only two,
// the largest such count, and a function of range/floor only (RST scales both).
// Every patch carries the whole payload: a band with fewer triplets than payload bits is refused, naming the
// parameter to change (it used to write only the first bits of the permutation and leave the rest unread).
TEST(HeightLayout, RefusesABandTooNarrowForThePayload) {
  HeightOptions o;
  o.components = 96;  // 32 triplets
  EXPECT_NO_THROW(height_layout(42, o, 32));
  try {
    height_layout(42, o, 64);
    FAIL() << "64 bits on 32 triplets accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("watermark.components >= 192"), std::string::npos) << e.what();
  }
  o.components = 192;
  EXPECT_EQ(height_layout(42, o, 64).bit_of.size(), 64u);
  o.components = 96;
  o.symbol_bits = 2;  // two bits a triplet: 64 slots in 96 components
  EXPECT_EQ(height_layout(42, o, 64).bit_of.size(), 64u);
  EXPECT_THROW(height_layout(42, o, 65), std::invalid_argument);
}

TEST(CellFloor, LargestPowerOfTwoOfCellsAtLeastTheFloorWide) {
  for (const int cells : {2, 8, 32})
    for (double range : {0.01, 0.3, 1.0, 1.9, 2.0, 7.5, 31.0, 64.0, 1e3}) {
      const int n = floor_cells(range, 1.0, cells);
      EXPECT_GE(n, 2);
      EXPECT_LE(n, cells);
      EXPECT_EQ(n & (n - 1), 0) << n;
      if (n > 2) {
        EXPECT_GE(range / n, 1.0) << range;
      }
      if (n < cells) {
        EXPECT_LT(range / (2 * n), 1.0) << range;
      }
      EXPECT_EQ(floor_cells(range * 3.7, 3.7, cells), n);
    }
}

// With the floor, the same payload still reads back on the patch's own lattice, and the triplets of small
// range get wider cells: white height noise flips fewer of them than with 32 cells everywhere.
TEST(CellFloor, ReadsBackAndFewerTripletsFlipUnderNoise) {
  const int bits = 16;
  const Mesh patch = bumpy_patch();
  std::map<double, int> flipped;
  // Noise along z of ±0.02 % of the patch size, 50 draws: where cells of small-range triplets are narrower
  // than the noise (measured 685 flips of 1600 with 32 cells, 251 with the floor; at ±0.1 % both read ~half
  // the triplets wrong, the noise then exceeds every cell).
  const double A = 0.0002;
  for (const double step : {0.0, 0.1}) {
    HeightOptions o;
    o.step = step;
    const auto basis = spectral::basis_for_level(5, o.first + 3 * height_triplets(o));
    const auto layout = height_layout(42, o, bits);
    const auto payload = default_payload(42, bits);
    const auto marked = embed_heights(*basis, patch, payload, layout, o);
    const auto r = read_heights(*basis, Mesh{marked, patch.F}, layout, o);
    int wrong = 0;
    for (std::size_t j = 0; j < r.bits.size(); ++j) wrong += r.bits[j] != payload[layout.bit_of[j]];
    EXPECT_LE(wrong, 1) << "step " << step;
    Rng rng(mix_seed(5, hash_string("cell-floor-noise")));
    int f = 0;
    for (int draw = 0; draw < 50; ++draw) {
      std::vector<Vec3> noisy = marked;
      for (Vec3& p : noisy) p.z() += rng.uniform(-A, A);
      const auto n = read_heights(*basis, Mesh{noisy, patch.F}, layout, o);
      for (std::size_t j = 0; j < n.bits.size(); ++j) f += n.bits[j] != r.bits[j];
    }
    flipped[step] = f;
  }
  std::printf("triplets flipped by the noise (50 draws): 32 cells %d, cell floor 0.1 %d (of 1600)\n", flipped[0.0], flipped[0.1]);
  EXPECT_LT(flipped[0.1], 0.6 * flipped[0.0]);
}

// Ten patches that read the payload with a few errors each, and twenty-five that read noise (patches built
// from other seeds): the re-weighted majority recovers the payload and gives the noise almost no weight.
TEST(WeightedMajority, NoisePatchesLoseTheirVote) {
  const int bits = 16;
  const auto payload = default_payload(3, bits);
  Rng rng(8);
  std::vector<spectral::PatchVote> votes;
  for (int k = 0; k < 35; ++k) {
    spectral::PatchVote v;
    v.bits.resize(bits);
    v.sum.resize(bits);
    for (int b = 0; b < bits; ++b) {
      const bool good = k < 10;
      v.bits[b] = good ? payload[b] ^ (rng.uniform() < 0.2) : static_cast<std::uint8_t>(rng.next() >> 63);
      v.sum[b] = v.bits[b] ? 1.0 : -1.0;
    }
    votes.push_back(v);
  }
  std::vector<double> tally;
  const auto decoded = weighted_majority(votes, bits, &tally);
  EXPECT_EQ(decoded, payload);
  ASSERT_EQ(tally.size(), static_cast<std::size_t>(bits));
  for (int b = 0; b < bits; ++b) EXPECT_EQ(tally[b] > 0, payload[b] != 0) << b;
  // A plain majority of the same votes is wrong somewhere (this draw): the weighting is what recovers it.
  std::vector<std::uint8_t> plain(bits);
  for (int b = 0; b < bits; ++b) {
    int c = 0;
    for (const auto& v : votes) c += v.bits[b] ? 1 : -1;
    plain[b] = c > 0;
  }
  EXPECT_NE(plain, payload);
}

// Soft votes: per bit, two patches whose repetitions sit near their cell borders (soft sums ±0.1) outvote one
// that reads the bit firmly (−0.9) with hard bits, not with soft sums.
TEST(WeightedMajority, SoftVotesWeighTheMarginOfEachPatch) {
  const int bits = 4;
  const std::vector<std::uint8_t> payload = {0, 1, 0, 1};
  std::vector<spectral::PatchVote> votes(3);
  for (int k = 0; k < 3; ++k) {
    votes[k].bits = payload;
    votes[k].sum = {-1.0, 1.0, -1.0, 1.0};
  }
  // Bit 0: the two weak patches read 1 by a hair, the firm one reads 0.
  votes[0].bits[0] = votes[1].bits[0] = 1;
  votes[0].sum[0] = votes[1].sum[0] = 0.1;
  votes[2].sum[0] = -0.9;
  EXPECT_EQ(weighted_majority(votes, bits, nullptr, false)[0], 1);
  EXPECT_EQ(weighted_majority(votes, bits, nullptr, true), payload);
}

}  // namespace
