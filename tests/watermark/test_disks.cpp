// The geodesic disks (watermark/disks.hpp): the discrete Zernike analysis inverts its synthesis, its features
// ignore the disk's rotation, a marked grid reads its payload, and the disk map of a spherical cap is the
// conformal one (closed form).
#include "geodesic/geodesic.hpp"
#include "mesh/mesh.hpp"
#include "mesh/random.hpp"
#include "synthetic/synthetic.hpp"
#include "watermark/disks.hpp"
#include "watermark/watermark.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <complex>
#include <tuple>
#include <vector>

namespace umbi {
namespace {

std::vector<double> random_grid(const watermark::DiskOptions& o, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> h(static_cast<std::size_t>(o.rings * o.sectors));
  for (auto& x : h) x = rng.uniform(-1.0, 1.0);
  return h;
}

// The 20 000-vertex unit sphere and a seed at its vertex 17 (a surface point given as an umbilic), the setup of
// the disk map and disk transfer tests.
struct SphereSeed {
  Mesh m;
  Topology t;
  umbilics::Umbilic u;
  SphereSeed() {
    synthetic::SurfaceOptions so;
    so.shape = synthetic::Shape::sphere;
    so.vertices = 20000;
    m = synthetic::make_surface(so);
    t = Topology::build(m);
    const auto p = geodesic::vertex_point(m, t, 17);
    u.triangle = p.face;
    u.barycentric = p.barycentric;
  }
};

// A disk of radius 0.6 on that sphere and its transfer rows (disk_rows) along the mesh's normals.
struct SphereDiskRows : SphereSeed {
  watermark::DiskOptions o;
  watermark::Disk d;
  std::vector<Vec3> normals;
  std::vector<Eigen::Triplet<double>> rows;
  int nrows = 0;
  SphereDiskRows() {
    d = watermark::build_disk(m, t, u, 0.6, o);
    normals = vertex_normals(m);
    watermark::disk_rows(d, normals, rows, nrows);
  }
};

// With no guard (window 1 everywhere) synthesis then analysis is the identity on the modes (real k = 0 ones included): the radial functions
// are orthonormal for the grid's area weight and the angular orders stay below the sectors' Nyquist limit.
TEST(DiskBasis, AnalysisInvertsSynthesisWithoutGuard) {
  watermark::DiskOptions o;
  o.min_order = 0;  // the radially symmetric (real) modes too
  o.inner_guard = 0;
  o.rim_guard = 0;
  const watermark::DiskBasis b(o);
  ASSERT_EQ(b.triplets(), o.features / 3);
  Rng rng(3);
  std::vector<std::complex<double>> da(static_cast<std::size_t>(o.features));
  for (std::size_t m = 0; m < da.size(); ++m)
    da[m] = b.real_mode(m) ? std::complex<double>(rng.uniform(-1.0, 1.0), 0.0) : std::complex<double>(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
  const auto a = b.analyse(b.synthesise(da));
  for (std::size_t m = 0; m < da.size(); ++m) EXPECT_NEAR(std::abs(a[m] - da[m]), 0.0, 1e-9) << "mode " << m;
}

// Turning the disk by whole sectors (where its harmonic map starts the boundary) changes no feature.
TEST(DiskBasis, FeaturesIgnoreTheDisksRotation) {
  const watermark::DiskOptions o;
  const watermark::DiskBasis b(o);
  const auto h = random_grid(o, 5);
  for (int shift : {1, 7, 30}) {
    std::vector<double> turned(h.size());
    for (int i = 0; i < o.rings; ++i)
      for (int j = 0; j < o.sectors; ++j) turned[i * o.sectors + (j + shift) % o.sectors] = h[i * o.sectors + j];
    const auto a = b.analyse(h), t = b.analyse(turned);
    for (std::size_t m = 0; m < a.size(); ++m) EXPECT_NEAR(b.feature(m, t[m]), b.feature(m, a[m]), 1e-12) << "shift " << shift << " mode " << m;
  }
}

// A grid marked by mark_disk reads its bits: of 12 keys × 16 triplets on white-noise grids (the hardest case:
// every mode as strong as the others, so the window's leakage moves each triplet's Cmin and Cmax too) at most
// 2 % of the triplets stay wrong after the corrections (half of them before). The embedder's rounds re-mark
// those (embed → blind detect → re-embed). The displacement is 0 inside the seed's guard.
TEST(DiskMark, MarkedGridReadsItsBitsAndSparesTheSeed) {
  const watermark::DiskOptions o;
  const watermark::DiskBasis b(o);
  const watermark::HeightOptions mark;
  int wrong_before = 0, wrong_after = 0, triplets = 0;
  for (std::uint64_t key = 1; key <= 12; ++key) {
    const auto layout = watermark::disk_layout(key, b, 16);
    Rng rng(key);
    std::vector<std::uint8_t> payload(16);
    for (auto& x : payload) x = static_cast<std::uint8_t>(rng.next() >> 63);
    const auto h0 = random_grid(o, 10 + key);
    const auto delta = watermark::mark_disk(b, h0, payload, layout, mark);
    std::vector<double> h = h0;
    for (std::size_t q = 0; q < h.size(); ++q) h[q] += delta[q];
    const auto before = watermark::read_disk(b, h0, mark), after = watermark::read_disk(b, h, mark);
    for (std::size_t j = 0; j < after.bits.size(); ++j) {
      const std::uint8_t bit = payload[layout.bit_of[j]];
      wrong_before += before.bits[j] != bit;
      wrong_after += after.bits[j] != bit;
      ++triplets;
    }
    for (int i = 0; i < o.rings; ++i) {
      if ((i + 0.5) / o.rings > o.inner_guard) continue;
      for (int j = 0; j < o.sectors; ++j) EXPECT_EQ(delta[i * o.sectors + j], 0.0) << "ring " << i;
    }
  }
  EXPECT_GT(wrong_before, triplets / 4);
  EXPECT_LE(wrong_after, triplets / 50) << wrong_after << " of " << triplets;
  EXPECT_THROW(watermark::disk_layout(1, b, 17), std::invalid_argument);  // 16 triplets, 17 bits
}

// The disk of geodesic radius R around a point of the unit sphere: every grid point is inside, at the angle of
// the conformal map of the cap onto the unit disk (the harmonic map with an arc-length boundary):
// r = tan(ρ/2) / tan(R/2), i.e. ρ = 2·atan(r·tan(R/2)).
TEST(DiskMap, SphericalCapIsMappedConformally) {
  const SphereSeed sphere;
  const Mesh& m = sphere.m;
  const Topology& t = sphere.t;
  const umbilics::Umbilic& u = sphere.u;
  const watermark::DiskOptions o;
  for (double R : {0.3, 0.6}) {
    const Vec3 c = geodesic::position(m, geodesic::SurfacePoint{u.triangle, u.barycentric}).normalized();
    const watermark::Disk d = watermark::build_disk(m, t, u, R, o);
    ASSERT_EQ(d.samples.size(), static_cast<std::size_t>(o.rings * o.sectors));
    EXPECT_GT(d.vertices, 100);
    double worst = 0;
    for (int i = 0; i < o.rings; ++i) {
      const double r = (i + 0.5) / o.rings, expected = 2 * std::atan(r * std::tan(R / 2));
      for (int j = 0; j < o.sectors; ++j) {
        const auto& w = d.samples[i * o.sectors + j].w;
        ASSERT_FALSE(w.empty()) << "grid point " << i << ", " << j << " outside the map";
        Vec3 x = Vec3::Zero();
        for (const auto& [v, a] : w) x += a * m.V[v];
        worst = std::max(worst, std::abs(std::acos(std::clamp(x.normalized().dot(c), -1.0, 1.0)) - expected));
      }
    }
    EXPECT_LT(worst, 0.03 * R) << "R " << R;  // a few percent of the radius: the mesh's edge is ~0.03
  }
}

// One disk's transfer operator (watermark::NormalTransfer, factorised once per embedding round): a grid
// displacement is reproduced along the normals, and the corrections solved on the same operator — the round's
// later transfer iterations — never leave more than before (the residual map I − B N⁻¹ Bᵀ is a contraction:
// the ridge and bending make one solve fall short). Sphere of 20 000 vertices, disk of radius 0.6.
TEST(DiskTransfer, CorrectionsOnOneOperatorConvergeToTheGridDisplacement) {
  const SphereDiskRows sd;
  const auto& [m, o, d, normals, rows, nrows] = std::tie(sd.m, sd.o, sd.d, sd.normals, sd.rows, sd.nrows);
  ASSERT_FALSE(d.samples.empty());
  ASSERT_GT(nrows, o.rings * o.sectors / 2);
  const watermark::NormalTransfer op(m, normals, rows, nrows, /*bending=*/1.0);
  // The target: a smooth bump field of amplitude 1e-3 over the grid (a mark's order of magnitude, radius 1).
  std::vector<double> target(d.samples.size());
  for (int i = 0; i < o.rings; ++i)
    for (int j = 0; j < o.sectors; ++j)
      target[static_cast<std::size_t>(i * o.sectors + j)] =
          1e-3 * std::cos(3 * 2 * M_PI * j / o.sectors) * std::sin(M_PI * (i + 0.5) / o.rings);
  // What a mesh with positions V carries at the grid points, along the points' normals, against m.
  const auto carried = [&](const std::vector<Vec3>& V) {
    std::vector<double> h(d.samples.size(), 0.0);
    for (std::size_t q = 0; q < d.samples.size(); ++q) {
      Vec3 x = Vec3::Zero(), n = Vec3::Zero();
      for (const auto& [v, a] : d.samples[q].w) {
        x += a * (V[v] - m.V[v]);
        n += a * normals[v];
      }
      if (!d.samples[q].w.empty()) h[q] = x.dot(n.normalized());
    }
    return h;
  };
  std::vector<Vec3> V = m.V;
  std::vector<double> errors;
  for (int it = 0; it < 3; ++it) {
    const auto h = carried(V);
    std::vector<double> residual, rhs;
    for (std::size_t q = 0; q < target.size(); ++q) residual.push_back(target[q] - h[q]);
    watermark::disk_rhs(d, residual, rhs);
    ASSERT_EQ(static_cast<int>(rhs.size()), nrows);
    if (it == 0) {
      double norm = 0;
      for (double x : rhs) norm += x * x;
      errors.push_back(std::sqrt(norm / nrows));
    }
    V = op.displace(V, rhs);
    const auto after = carried(V);
    double e = 0;
    int n = 0;
    for (std::size_t q = 0; q < target.size(); ++q)
      if (!d.samples[q].w.empty()) {
        e += (target[q] - after[q]) * (target[q] - after[q]);
        ++n;
      }
    errors.push_back(std::sqrt(e / n));
  }
  std::printf("rms residual / target rms: %.3f, after 1, 2, 3 transfers on one operator: %.4f %.4f %.4f\n", 1.0, errors[1] / errors[0],
              errors[2] / errors[0], errors[3] / errors[0]);
  // One solve reproduces nearly all of it (measured 0.9 % left: the ridge's share and what the mesh cannot
  // carry); each correction on the same operator leaves no more than before (0.92 → 0.89 → 0.89 %): a sign or
  // normal mix-up between the operator and displace() would make the corrections grow.
  EXPECT_LT(errors[1], 0.05 * errors[0]);
  EXPECT_LE(errors[2], errors[1]);
  EXPECT_LE(errors[3], errors[2] * (1 + 1e-9));
  EXPECT_THROW(op.displace(V, std::vector<double>(static_cast<std::size_t>(nrows) + 1, 0.0)), std::invalid_argument);
}

// The solve restricted to the rows' vertices and a few rings around them (NormalTransfer support_rings, what
// the disks use) is the whole mesh's solve with δ = 0 off the support: the thin-plate term makes the
// displacement decay within a few rings of the last pinned vertex, so the two agree closely, and with rings
// enough to cover the mesh the restriction is the whole system, bit for bit.
TEST(DiskTransfer, SupportRestrictedSolveMatchesTheWholeMesh) {
  const SphereDiskRows sd;
  const auto& [m, d, normals, rows, nrows] = std::tie(sd.m, sd.d, sd.normals, sd.rows, sd.nrows);
  std::vector<double> target(d.samples.size()), rhs;
  for (std::size_t q = 0; q < target.size(); ++q) target[q] = 1e-3 * std::sin(0.37 * static_cast<double>(q));  // rough: the hard case
  watermark::disk_rhs(d, target, rhs);
  const double bending = 1.0;
  const watermark::NormalTransfer whole(m, normals, rows, nrows, bending);
  const auto full = whole.displace(m.V, rhs);
  double full_max = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) full_max = std::max(full_max, (full[v] - m.V[v]).norm());
  ASSERT_GT(full_max, 0.0);
  double prev = 1e300;
  for (int rings : {2, 4, 8, 16}) {
    const watermark::NormalTransfer part(m, normals, rows, nrows, bending, rings);
    const auto got = part.displace(m.V, rhs);
    double diff = 0;
    for (std::size_t v = 0; v < m.nv(); ++v) diff = std::max(diff, (got[v] - full[v]).norm());
    std::printf("support %d rings: %d of %zu vertices move, max |δ − δ_whole| / max |δ_whole| = %.2e\n", rings, part.unknowns(), m.nv(),
                diff / full_max);
    EXPECT_LT(part.unknowns(), static_cast<int>(m.nv()) / 4);
    EXPECT_LT(diff, prev);  // more rings, closer
    prev = diff;
    if (rings == 8) EXPECT_LT(diff, 0.01 * full_max);
  }
  const watermark::NormalTransfer all(m, normals, rows, nrows, bending, 100000);
  EXPECT_EQ(all.unknowns(), static_cast<int>(m.nv()));
  EXPECT_EQ(all.displace(m.V, rhs), full);
}

// The seeds' sampling is the patches' own unless given: band-limited for the disks, exact eq. 8.4 for the curved
// triangles (which lost by it), and an explicit spacing is used as it is for either.
TEST(DiskSeeds, SamplingIsThePatchesOwnUnlessGiven) {
  watermark::WatermarkOptions o;
  ASSERT_LT(o.features.curvature.sampling.spacing, 0);  // left to the patches by default
  o.patches = watermark::Patches::kDisks;
  EXPECT_EQ(watermark::seed_sampling(o).spacing, o.disks.seed_sample_spacing);
  EXPECT_GT(watermark::seed_options(o).curvature.sampling.spacing, 0);
  o.patches = watermark::Patches::kCurvedTriangles;
  EXPECT_EQ(watermark::seed_sampling(o).spacing, 0.0);
  o.features.curvature.sampling.spacing = 0.25;
  EXPECT_EQ(watermark::seed_sampling(o).spacing, 0.25);
  o.patches = watermark::Patches::kDisks;
  o.features.curvature.sampling.spacing = 0;
  EXPECT_EQ(watermark::seed_options(o).curvature.sampling.spacing, 0.0);
}

}  // namespace
}  // namespace umbi
