#pragma once
// Normal-cycle curvature tensor (chapter §8.2.2, eq. 8.4), at several scales, and its filtering (eq. 8.16).
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"

#include <Eigen/Core>
#include <vector>

namespace umbi::curvature {

struct CurvatureOptions {
  // Radii of the ball B, in % of the bounding-box diagonal. Default: s(t)_i = t·2^i·s0 with s0 = 0.01 %,
  // i = 1..5, t ∈ {1, 10, 100} (15 scales, §8.2.4), sorted ascending.
  std::vector<double> scales_percent = default_scales();
  static std::vector<double> default_scales();
};

// Per-vertex result at one scale.
struct CurvatureField {
  double radius = 0;                    // absolute radius of B (mesh units)
  std::vector<Eigen::Matrix3d> tensor;  // T'(v), eq. 8.4 (symmetric 3×3)
  std::vector<double> kmin, kmax;       // principal curvatures, kmin <= kmax, positive on convex parts
  std::vector<Vec3> dmin, dmax;         // unit principal directions
  std::vector<Vec3> normal;             // unit normal, oriented like the area-weighted face normal
  std::size_t size() const { return kmin.size(); }
  double mean(std::size_t v) const { return 0.5 * (kmin[v] + kmax[v]); }
};

// Curvature index of Fig 8.2: 1/2 − (1/π)·atan((κmin + κmax)/(κmax − κmin)), in [0, 1].
double curvature_index(double kmin, double kmax);

// eq. 8.4 at one absolute radius, for every vertex.
CurvatureField estimate(const Mesh& m, const Topology& t, double radius);

// Reusable multi-scale estimator: the neighbourhood structure is built once per mesh and each scale is
// then one call (each scale is its own task-graph node in the engine).
class MultiScaleEstimator {
 public:
  MultiScaleEstimator(const Mesh& m, const Topology& t);
  ~MultiScaleEstimator();
  MultiScaleEstimator(const MultiScaleEstimator&) = delete;
  MultiScaleEstimator& operator=(const MultiScaleEstimator&) = delete;
  CurvatureField at_radius(double radius) const;  // thread-safe
  double diagonal() const;

 private:
  struct Impl;
  Impl* impl_;
};

struct FilterOptions {
  int steps = 2;      // Fig 8.6 uses two steps
  double nu = 0.5;    // ν of eq. 8.16
};
// eq. 8.16: smooth normals over the 1-ring (weights w_ij = distance ratios), then the principal directions the
// same way, then rebuild the tensor from the smoothed frame and the original principal curvatures.
CurvatureField filter(const Mesh& m, const Topology& t, const CurvatureField& in, const FilterOptions& o);

}  // namespace umbi::curvature
