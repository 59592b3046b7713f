#pragma once
// Naive reference for eq. 8.4 (kept beside the fast MultiScaleEstimator, STYLE habit 10): per scale, a uniform
// grid over the triangles is built for that radius; per vertex, every triangle in the cells the ball touches
// and every interior edge of those triangles is clipped exactly (an element whose corners are all inside
// counts whole) — no hierarchy, no precomputed sums over groups of elements. Same exact clipping primitives as the library (their own correctness is tested
// against closed forms in tests/curvature), so any disagreement points at the hierarchy.
#include "curvature/curvature.hpp"

#include <vector>

namespace umbi::curvature::naive {

// eq. 8.4 at `radius` (mesh units) for the vertices in `subset` (all vertices when empty); the other vertices
// are left with a zero tensor and zero area. Parallel over vertices; each vertex sums its elements in
// a fixed order (grid cells, then faces), so the result does not depend on the thread count.
// `timing`, when given, receives the wall time of the per-scale setup (β, grid) and of the per-vertex loop
// separately, so that a subset run can be extrapolated without multiplying the setup.
struct Timing {
  double setup_s = 0, vertices_s = 0;          // wall
  double setup_cpu_s = 0, vertices_cpu_s = 0;  // process CPU (all threads)
};
CurvatureField estimate(const Mesh& m, const Topology& t, double radius, const std::vector<int>& subset = {},
                        Timing* timing = nullptr);

}  // namespace umbi::curvature::naive
