// Accuracy of the fronts against closed-form geodesics (sphere: great-circle arc, plane: Euclidean, cylinder:
// unrolled), and sampling independence of the Voronoi labelling (same analytic surface, two samplings).
//
// The measured table (max / mean relative error per method, shape and sampling) is printed by the test and copied
// into stages/geodesic/geodesic.hpp; the bounds below sit slightly above its worst fast-marching entries.
#include "helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace {

using namespace geo_test;

struct Case {
  syn::Shape shape;
  Vec3 seed;  // a point of the analytic surface, not a vertex
};

std::vector<Case> cases() {
  return {{syn::Shape::sphere, Vec3(0.3, 0.2, 0.93).normalized()},
          {syn::Shape::plane, Vec3(-0.37, -0.21, 0.0)},
          {syn::Shape::cylinder, Vec3(std::cos(0.3), std::sin(0.3), -0.45)}};
}

struct Bound {
  double fmm_max, fmm_mean;
};
// Asserted bounds for the fast-marching estimate, slightly above the measured worst case over the four
// samplings (10k/40k × regular/jittered) of each shape.
Bound bound(syn::Shape s) {
  switch (s) {
    case syn::Shape::sphere: return {9e-3, 1.7e-3};   // measured 7.4e-3 / 1.4e-3 (10k jittered)
    case syn::Shape::plane: return {1e-9, 1e-10};     // exact to rounding: measured ≤ 3.0e-11 / 1e-13
    default: return {3.5e-3, 1e-4};                   // cylinder: measured 2.8e-3 / 7e-5 (10k jittered)
  }
}

TEST(GeodesicAccuracy, ClosedFormsBeatDijkstra) {
  // The fourth column is fast marching without re-opening (GeodesicOptions::reopen = false), for the report.
  const geo::Method methods[4] = {geo::Method::fast_marching, geo::Method::dijkstra, geo::Method::bottleneck_chord,
                                  geo::Method::fast_marching};
  std::printf("%-9s %6s %-9s | %-19s | %-19s | %-19s | %-19s\n", "shape", "nv", "sampling", "fast_marching",
              "dijkstra", "bottleneck_chord", "fmm, no reopen");
  for (const Case& c : cases()) {
    for (int nv : {10000, 40000})
      for (syn::Sampling sampling : {syn::Sampling::regular, syn::Sampling::jittered}) {
        const syn::SurfaceOptions so = shape_options(c.shape, nv, sampling);
        const Mesh m = syn::make_surface(so);
        const Topology t = Topology::build(m);
        const geo::SurfacePoint sp = geo::closest_surface_point(m, c.seed);
        const Vec3 seed = geo::position(m, sp);
        ErrorStats st[4];
        for (int k = 0; k < 4; ++k) {
          geo::GeodesicOptions o;
          o.method = methods[k];
          o.reopen = k != 3;
          st[k] = error_stats(so, m, geo::propagate(m, t, {sp}, o), seed, 0.1);
        }
        std::printf("%-9s %6zu %-9s | %9.2e %9.2e | %9.2e %9.2e | %9.2e %9.2e | %9.2e %9.2e\n",
                    syn::shape_name(c.shape), m.nv(), sampling == syn::Sampling::regular ? "regular" : "jittered",
                    st[0].max_rel, st[0].mean_rel, st[1].max_rel, st[1].mean_rel, st[2].max_rel, st[2].mean_rel,
                    st[3].max_rel, st[3].mean_rel);
        const std::string where = std::string(syn::shape_name(c.shape)) + " " + std::to_string(m.nv()) +
                                  (sampling == syn::Sampling::regular ? " regular" : " jittered");
        ASSERT_GT(st[0].count, m.nv() / 2) << where;
        EXPECT_LT(st[0].max_rel, bound(c.shape).fmm_max) << where;
        EXPECT_LT(st[0].mean_rel, bound(c.shape).fmm_mean) << where;
        // Fig. 8.8: the sampling-independent front is clearly better than Dijkstra on edges.
        EXPECT_LT(st[0].max_rel, st[1].max_rel) << where;
        EXPECT_LT(3 * st[0].mean_rel, st[1].mean_rel) << where;
      }
  }
}

// Voronoi labels of k seeds (fixed points of the analytic surface, located on each mesh) at two samplings agree on
// most of the area: regular vs jittered at 10k, and 10k vs 40k.
TEST(GeodesicSampling, VoronoiLabelsAgreeAcrossSamplings) {
  const int k = 12;
  std::printf("%-10s %-22s | %13s %9s %11s\n", "shape", "pair", "fast_marching", "dijkstra", "bottleneck");
  for (syn::Shape shape : {syn::Shape::ellipsoid, syn::Shape::blob}) {
    // Seeds: a fixed spiral of directions, projected onto the surface (identical for every sampling).
    const syn::SurfaceOptions base = shape_options(shape, 10000, syn::Sampling::regular);
    std::vector<Vec3> pts;
    for (int i = 0; i < k; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / k, r = std::sqrt(1 - z * z), phi = 2.39996322972865332 * i + 0.3;
      pts.push_back(syn::project_to_surface(base, 3.0 * Vec3(r * std::cos(phi), r * std::sin(phi), z)));
    }
    struct Sampled {
      syn::SurfaceOptions so;
      Mesh m;
      std::vector<int> labels[3];
    };
    auto run = [&](int nv, syn::Sampling s) {
      Sampled r;
      r.so = shape_options(shape, nv, s);
      r.m = syn::make_surface(r.so);
      const Topology t = Topology::build(r.m);
      std::vector<geo::SurfacePoint> seeds;
      for (const Vec3& p : pts) seeds.push_back(geo::closest_surface_point(r.m, p));
      const geo::Method methods[3] = {geo::Method::fast_marching, geo::Method::dijkstra, geo::Method::bottleneck_chord};
      for (int j = 0; j < 3; ++j) {
        geo::GeodesicOptions o;
        o.method = methods[j];
        r.labels[j] = geo::propagate(r.m, t, seeds, o).face_seed;
      }
      return r;
    };
    const Sampled reg10 = run(10000, syn::Sampling::regular), jit10 = run(10000, syn::Sampling::jittered),
                  reg40 = run(40000, syn::Sampling::regular);
    const std::pair<const Sampled*, const Sampled*> pairs[2] = {{&reg10, &jit10}, {&reg10, &reg40}};
    const char* names[2] = {"10k regular/jittered", "10k/40k regular"};
    for (int p = 0; p < 2; ++p) {
      double agree[3];
      for (int j = 0; j < 3; ++j)
        agree[j] = label_agreement(base, pairs[p].first->m, pairs[p].first->labels[j], pairs[p].second->m,
                                   pairs[p].second->labels[j]);
      std::printf("%-10s %-22s | %12.2f%% %8.2f%% %10.2f%%\n", syn::shape_name(shape), names[p], 100 * agree[0],
                  100 * agree[1], 100 * agree[2]);
      EXPECT_GE(agree[0], 0.95) << syn::shape_name(shape) << " " << names[p];
      // Regular vs jittered is where edge paths betray the mesh (Fig. 8.8); two regular icospheres share their
      // edge directions, so there Dijkstra is about as stable and only the 95 % bound is asserted.
      if (p == 0) {
        EXPECT_GT(agree[0], agree[1] + 0.01) << syn::shape_name(shape) << " " << names[p];
      }
    }
  }
}

}  // namespace
