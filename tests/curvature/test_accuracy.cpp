// Accuracy of eq. 8.4 on the analytic surfaces (~40k vertices), against their closed-form curvature.
// Thresholds are those an exact implementation of eq. 8.4 reaches on regular sampling; jittered figures are
// printed beside them (and held to looser bounds) so that a regression in either shows.
#include "curvature/curvature.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace {

using namespace umbi;
using umbi::curvature::CurvatureField;
namespace syn = umbi::synthetic;

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// Angle between two axes (undirected), degrees.
double axis_angle(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * kDeg;
}

struct Stat {
  double sum = 0, max = 0;
  long n = 0;
  void add(double x) {
    sum += x;
    max = std::max(max, x);
    ++n;
  }
  double mean() const { return n ? sum / n : 0.0; }
};

struct Errors {
  Stat kmin, kmax, k;    // relative errors of κmin, κmax, both together
  Stat dir;              // principal-direction error (degrees), anisotropic vertices only
  Stat normal;           // normal error (degrees)
};

Mesh make(syn::Shape s, syn::Sampling sampling, int nv = 40000) {
  syn::SurfaceOptions o;
  o.shape = s;
  o.vertices = nv;
  o.sampling = sampling;
  return syn::make_surface(o);
}

syn::SurfaceOptions opts(syn::Shape s) {
  syn::SurfaceOptions o;
  o.shape = s;
  return o;
}

// Evaluates the field at `percent` % of the diagonal and compares every vertex for which keep(v) holds.
Errors measure(const Mesh& m, syn::Shape shape, double percent, const std::function<bool(const Vec3&)>& keep) {
  const Topology t = Topology::build(m);
  curvature::MultiScaleEstimator est(m, t);
  const CurvatureField f = est.at_percent(percent);
  const auto o = opts(shape);
  Errors e;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    if (!keep(m.V[v])) continue;
    const syn::Curvature ex = syn::exact_curvature(o, m.V[v]);
    const double ekmin = std::abs(f.kmin[v] - ex.kmin) / std::abs(ex.kmin);
    const double ekmax = std::abs(f.kmax[v] - ex.kmax) / std::abs(ex.kmax);
    e.kmin.add(ekmin);
    e.kmax.add(ekmax);
    e.k.add(ekmin);
    e.k.add(ekmax);
    e.normal.add(std::acos(std::clamp(f.normal[v].dot(ex.normal), -1.0, 1.0)) * kDeg);
    if (std::abs(ex.kmax - ex.kmin) > 0.1 * std::abs(ex.kmax)) e.dir.add(axis_angle(f.dmax[v], ex.dmax));
  }
  return e;
}

void print(const char* what, const Errors& e) {
  std::printf("[curvature] %-34s |dk|/k mean %.4f%% max %.4f%% | dir mean %.3f° max %.3f° (n=%ld) | normal max %.3f°\n",
              what, 100 * e.k.mean(), 100 * e.k.max, e.dir.mean(), e.dir.max, e.dir.n, e.normal.max);
}

bool all(const Vec3&) { return true; }

TEST(CurvatureAccuracy, SphereR5) {
  for (auto s : {syn::Sampling::regular, syn::Sampling::jittered}) {
    const Errors e = measure(make(syn::Shape::sphere, s), syn::Shape::sphere, 5.0, all);
    print(s == syn::Sampling::regular ? "sphere r=5% regular" : "sphere r=5% jittered", e);
    EXPECT_GT(e.k.n, 30000);
    if (s == syn::Sampling::regular) {
      EXPECT_LE(e.kmin.max, 0.02);
      EXPECT_LE(e.kmax.max, 0.02);
      EXPECT_LE(e.k.mean(), 0.01);
    } else {  // regression guards for jittered sampling (measured: mean 0.76 %, max 2.39 %)
      EXPECT_LE(e.k.mean(), 0.012);
      EXPECT_LE(e.k.max, 0.035);
    }
    EXPECT_LE(e.normal.max, 1.0);
  }
}

// The classic level-6 icosphere (recursive midpoint subdivision, 40962 vertices), the mesh the sphere
// figures refer to, checked beside the built-in sphere (an equal-arc geodesic dome of 39692 vertices; the
// former flat-lattice dome, whose triangles vary more in size, gave ≈ 1.7 % at r = 2 % ≈ 3.6 edge lengths).
Mesh icosphere(int levels) {
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  Mesh m;
  m.V = {Vec3(-1, phi, 0), Vec3(1, phi, 0), Vec3(-1, -phi, 0), Vec3(1, -phi, 0), Vec3(0, -1, phi), Vec3(0, 1, phi),
         Vec3(0, -1, -phi), Vec3(0, 1, -phi), Vec3(phi, 0, -1), Vec3(phi, 0, 1), Vec3(-phi, 0, -1), Vec3(-phi, 0, 1)};
  for (auto& v : m.V) v.normalize();
  m.F = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
         {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.V.push_back((m.V[a] + m.V[b]).normalized());
      return mid[key] = static_cast<int>(m.V.size()) - 1;
    };
    std::vector<Face> F;
    for (const auto& f : m.F) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      F.push_back({f[0], a, c});
      F.push_back({a, f[1], b});
      F.push_back({c, b, f[2]});
      F.push_back({a, b, c});
    }
    m.F = std::move(F);
  }
  return m;
}

TEST(CurvatureAccuracy, SphereR2) {
  {
    const Errors e = measure(icosphere(6), syn::Shape::sphere, 2.0, all);
    print("sphere r=2% icosphere L6 (40962)", e);
    EXPECT_EQ(e.kmin.n, 40962);
    EXPECT_LE(e.k.mean(), 0.015);
  }
  for (auto s : {syn::Sampling::regular, syn::Sampling::jittered}) {
    const Errors e = measure(make(syn::Shape::sphere, s), syn::Shape::sphere, 2.0, all);
    print(s == syn::Sampling::regular ? "sphere r=2% regular (dome)" : "sphere r=2% jittered", e);
    // The figure on the built-in (equal-arc dome) sphere: measured 1.22 % regular (1.66 % with the
    // former flat dome) and 1.38 % jittered (reported; guarded at 2 %).
    EXPECT_LE(e.k.mean(), s == syn::Sampling::regular ? 0.015 : 0.02);
  }
}

TEST(CurvatureAccuracy, EllipsoidR2) {
  for (auto s : {syn::Sampling::regular, syn::Sampling::jittered}) {
    const Errors e = measure(make(syn::Shape::ellipsoid, s), syn::Shape::ellipsoid, 2.0, all);
    print(s == syn::Sampling::regular ? "ellipsoid(3,2,1) r=2% regular" : "ellipsoid(3,2,1) r=2% jittered", e);
    if (s == syn::Sampling::regular) {
      EXPECT_LE(e.k.mean(), 0.02);
      EXPECT_LE(e.k.max, 0.10);
      EXPECT_LE(e.dir.mean(), 1.0);
      EXPECT_LE(e.dir.max, 8.0);
    } else {  // regression guards (measured: mean 1.71 %, max 8.9 %, directions 0.65° / 9.8°)
      EXPECT_LE(e.k.mean(), 0.025);
      EXPECT_LE(e.k.max, 0.13);
      EXPECT_LE(e.dir.mean(), 1.5);
      EXPECT_LE(e.dir.max, 15.0);
    }
  }
}

TEST(CurvatureAccuracy, CylinderR2) {
  for (auto s : {syn::Sampling::regular, syn::Sampling::jittered}) {
    const Mesh m = make(syn::Shape::cylinder, s);
    const Topology t = Topology::build(m);
    curvature::MultiScaleEstimator est(m, t);
    const CurvatureField f = est.at_percent(2.0);
    const double h = mean_edge_length(m);
    const double R = 1.0, H = 4.0;
    const auto o = opts(syn::Shape::cylinder);
    Stat along, around, nerr, derr;
    for (std::size_t v = 0; v < m.nv(); ++v) {
      if (std::abs(m.V[v].z()) > 0.5 * H - (f.radius + 2 * h)) continue;
      const syn::Curvature ex = syn::exact_curvature(o, m.V[v]);
      along.add(std::abs(f.kmin[v]) * R);
      around.add(std::abs(f.kmax[v] * R - 1.0));
      nerr.add(std::acos(std::clamp(f.normal[v].dot(ex.normal), -1.0, 1.0)) * kDeg);
      derr.add(std::max(axis_angle(f.dmin[v], Vec3::UnitZ()), axis_angle(f.dmax[v], ex.dmax)));
    }
    std::printf("[curvature] cylinder r=2%% %-9s |k_along|·R max %.2e | k_around err max %.4f%% | normal max %.4f° | dir max %.4f° (n=%ld)\n",
                s == syn::Sampling::regular ? "regular" : "jittered", along.max, 100 * around.max, nerr.max, derr.max,
                along.n);
    EXPECT_GT(along.n, 20000);
    if (s == syn::Sampling::regular) {
      EXPECT_LE(along.max, 1e-3);
      EXPECT_LE(around.max, 0.05);
      EXPECT_LE(nerr.max, 1.0);
      EXPECT_LE(derr.max, 1.0);
    } else {  // regression guards (measured: 2.6e-2, 6.4 %, 0.93°, 1.6°)
      EXPECT_LE(along.max, 0.05);
      EXPECT_LE(around.max, 0.10);
      EXPECT_LE(nerr.max, 2.0);
      EXPECT_LE(derr.max, 3.0);
    }
  }
}

}  // namespace
