#include "metrics/metrics.hpp"

#include "mesh/random.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace umbi::metrics {

namespace {

constexpr std::size_t kFaceChunk = 1024;    // faces per task: fixed so the reduction order is fixed
constexpr std::size_t kPointChunk = 4096;   // points per task

// Partial sums of chunk i in parts[i]; combined in index order (deterministic whatever the scheduling).
template <class Body>
OneSided chunked(std::size_t n, std::size_t chunk, Body body) {
  const std::size_t nchunks = (n + chunk - 1) / chunk;
  std::vector<OneSided> parts(nchunks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nchunks, 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t c = r.begin(); c != r.end(); ++c)
                        parts[c] = body(c * chunk, std::min(n, (c + 1) * chunk));
                    },
                    tbb::simple_partitioner());
  OneSided total;
  for (const auto& p : parts) {
    total.sum_sq += p.sum_sq;
    total.max = std::max(total.max, p.max);
    total.count += p.count;
  }
  return total;
}

}  // namespace

OneSided one_sided_distance(const Mesh& a, const TriangleBVH& b, const DistanceOptions& o) {
  if (a.F.empty()) throw std::invalid_argument("one_sided_distance: sampled mesh has no faces");
  if (b.empty()) throw std::invalid_argument("one_sided_distance: target surface has no faces");
  const std::size_t nf = a.nf();
  // Area-weighted allocation without rounding drift: face f gets ⌊N·C_f/A⌋ − ⌊N·C_{f−1}/A⌋ samples, C the
  // running area sum (serial, fixed order), so the counts sum to exactly N.
  std::vector<double> area(nf);
  double total_area = 0;
  for (std::size_t f = 0; f < nf; ++f) total_area += (area[f] = face_area(a, f));
  if (!(total_area > 0)) throw std::invalid_argument("one_sided_distance: sampled mesh has zero area");
  const double want = std::max({static_cast<double>(o.min_samples), o.samples_per_face * static_cast<double>(nf),
                                o.samples_per_area * total_area});
  const std::size_t N = static_cast<std::size_t>(std::ceil(want));
  std::vector<std::size_t> first(nf + 1, 0);
  double cum = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    cum += area[f];
    first[f + 1] = f + 1 == nf ? N : std::min(N, static_cast<std::size_t>(std::floor(static_cast<double>(N) * (cum / total_area))));
    first[f + 1] = std::max(first[f + 1], first[f]);
  }
  // Stratified samples inside a face: the R2 low-discrepancy sequence (additive recurrence on the plastic
  // number) with a random per-face offset, folded into the triangle. Each sample depends on (face, index)
  // only, never on which thread draws it.
  constexpr double g = 1.32471795724474602596;
  constexpr double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  OneSided faces = chunked(nf, kFaceChunk, [&](std::size_t f0, std::size_t f1) {
    OneSided s;
    for (std::size_t f = f0; f < f1; ++f) {
      const std::size_t k = first[f + 1] - first[f];
      if (k == 0) continue;
      Rng rng(mix_seed(o.seed, f));
      const double u0 = rng.uniform(), v0 = rng.uniform();
      const Vec3& p0 = a.V[a.F[f][0]];
      const Vec3 e1 = a.V[a.F[f][1]] - p0, e2 = a.V[a.F[f][2]] - p0;
      for (std::size_t j = 0; j < k; ++j) {
        double u = u0 + a1 * (static_cast<double>(j) + 0.5), v = v0 + a2 * (static_cast<double>(j) + 0.5);
        u -= std::floor(u), v -= std::floor(v);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        const double d = b.closest(p0 + u * e1 + v * e2).dist;
        s.sum_sq += d * d;
        s.max = std::max(s.max, d);
        ++s.count;
      }
    }
    return s;
  });
  if (!o.include_vertices) return faces;
  OneSided verts = chunked(a.nv(), kPointChunk, [&](std::size_t v0, std::size_t v1) {
    OneSided s;
    for (std::size_t v = v0; v < v1; ++v) {
      const double d = b.closest(a.V[v]).dist;
      s.sum_sq += d * d;
      s.max = std::max(s.max, d);
      ++s.count;
    }
    return s;
  });
  faces.sum_sq += verts.sum_sq;
  faces.max = std::max(faces.max, verts.max);
  faces.count += verts.count;
  return faces;
}

DistanceResult surface_distance(const Mesh& original, const Mesh& attacked, const DistanceOptions& o) {
  if (original.F.empty()) throw std::invalid_argument("surface_distance: original mesh has no faces");
  if (attacked.F.empty()) throw std::invalid_argument("surface_distance: attacked mesh has no faces");
  const TriangleBVH bo(original), ba(attacked);
  const OneSided ab = one_sided_distance(original, ba, o);
  const OneSided bb = one_sided_distance(attacked, bo, o);
  DistanceResult r;
  r.rms_ab = ab.rms(), r.rms_ba = bb.rms();
  r.hausdorff_ab = ab.max, r.hausdorff_ba = bb.max;
  r.rms = std::max(r.rms_ab, r.rms_ba);
  r.hausdorff = std::max(r.hausdorff_ab, r.hausdorff_ba);
  r.diag = bbox_diagonal(original);
  r.rms_diag = r.diag > 0 ? 100.0 * r.rms / r.diag : 0.0;
  r.hausdorff_diag = r.diag > 0 ? 100.0 * r.hausdorff / r.diag : 0.0;
  r.samples_ab = ab.count, r.samples_ba = bb.count, r.samples = ab.count + bb.count;
  if (!std::isfinite(r.rms) || !std::isfinite(r.hausdorff))
    throw std::runtime_error("surface_distance: non-finite distance (NaN/Inf vertex coordinates?)");
  return r;
}

std::vector<double> point_distances(const std::vector<Vec3>& points, const TriangleBVH& surface) {
  if (surface.empty()) throw std::invalid_argument("point_distances: surface has no faces");
  std::vector<double> d(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), kPointChunk),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) d[i] = surface.closest(points[i]).dist;
                    });
  return d;
}

}  // namespace umbi::metrics
