#pragma once
// Test helper: a built-in analytic surface (synthetic.hpp) of about `vertices` vertices.
#include "synthetic/synthetic.hpp"

namespace umbi::testing {

inline Mesh analytic_surface(synthetic::Shape shape, int vertices, synthetic::Sampling sampling = synthetic::Sampling::jittered) {
  synthetic::SurfaceOptions o;
  o.shape = shape;
  o.vertices = vertices;
  o.sampling = sampling;
  return synthetic::make_surface(o);
}

}  // namespace umbi::testing
