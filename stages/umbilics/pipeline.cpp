// The estimator-driven one-shot (topology → 15 scales of eq. 8.4 → filter 8.16 → detection) and the
// curvature-index writer; kept apart from umbilics.cpp so that code needing only detection does not pull
// in the estimator.
#include "umbilics/umbilics.hpp"

#include "mesh/ply.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace umbi::umbilics {

ScaleUmbilics umbilics_at_scale(const Mesh& m, const Topology& t, const curvature::MultiScaleEstimator& est,
                                double radius_percent, const curvature::SamplingOptions& sampling,
                                const curvature::FilterOptions& filter, const DetectOptions& detect,
                                long euler_characteristic, const SelectionScales* only) {
  ScaleUmbilics s;
  if (only && !only->used(radius_percent)) {
    s.skipped = true;
  } else {
    curvature::CurvatureField f = est.at_radius(radius_percent / 100.0 * est.diagonal(), sampling);
    if (filter.steps > 0) f = curvature::filter(m, t, std::move(f), filter);
    s = detect_at_scale(m, t, f, detect, euler_characteristic);
  }
  s.radius_percent = radius_percent;
  return s;
}

UmbilicsResult detect_robust_umbilics(const Mesh& m, const UmbilicsOptions& o) {
  if (m.empty()) throw std::invalid_argument("umbilics::detect_robust_umbilics: empty mesh");
  const Topology t = Topology::build(m);
  const long chi = summarize_topology(m, t).euler_characteristic;
  const curvature::MultiScaleEstimator est(m, t);
  const std::vector<double>& sc = o.curvature.scales_percent;
  UmbilicsResult r;
  r.scales.resize(sc.size());
  const SelectionScales roles(m, o.select);
  // One slot per scale: the result of each scale is independent of the others and of the thread count.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sc.size(), 1), [&](const tbb::blocked_range<std::size_t>& br) {
    for (std::size_t s = br.begin(); s != br.end(); ++s)
      r.scales[s] = umbilics_at_scale(m, t, est, sc[s], o.curvature.sampling, o.filter, o.detect, chi, o.selection_only ? &roles : nullptr);
  });
  r.selected = select_robust(m, r.scales, o.select);
  return r;
}

std::vector<Umbilic> from_canonical(const CanonicalMesh& c, std::vector<Umbilic> u) {
  for (auto& x : u) {
    if (x.triangle < 0) continue;
    // Canonical corner k is input corner (k + shift) % 3.
    const int shift = c.face_shift[x.triangle];
    Vec3 b;
    for (int k = 0; k < 3; ++k) b[(k + shift) % 3] = x.barycentric[k];
    x.barycentric = b;
    x.triangle = c.face_original[x.triangle];
  }
  return u;
}

void write_curvature_index_ply(const std::string& path, const Mesh& m, const curvature::CurvatureField& field) {
  if (field.size() != m.nv())
    throw std::invalid_argument("umbilics::write_curvature_index_ply: field size does not match the mesh");
  std::vector<RGB> col(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) col[v] = colormap_diverging(curvature::curvature_index(field.kmin[v], field.kmax[v]));
  write_ply(path, m, col);
}

}  // namespace umbi::umbilics
