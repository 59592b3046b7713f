#pragma once
// The chapter's detection taken literally (§8.2.3): each triangle expresses its three vertex tensors in its
// own frame (normal, edge AB), solves eq. 8.6 and accepts the zero if it lies inside (barycentrics >= 0);
// the type is sign(δ). The reference the winding-based detector is compared against (count, residual).
#include "curvature/curvature.hpp"
#include "mesh/mesh.hpp"

namespace umbi::umbilics::naive {

struct Counts {
  int wedges = 0, trisectors = 0;
  double residual(long chi) const { return 0.5 * (wedges - trisectors) - static_cast<double>(chi); }
};
Counts detect_literal(const Mesh& m, const curvature::CurvatureField& f);

}  // namespace umbi::umbilics::naive
