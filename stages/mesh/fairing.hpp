#pragma once
// Implicit fairing (Desbrun, Meyer, Schröder and Barr, SIGGRAPH 1999): backward-Euler steps of the heat flow
// of the coordinates, (M + τL) x' = M x, with L the cotangent stiffness matrix and M the lumped (barycentric)
// mass matrix of the mesh. Unlike iterated umbrella (Laplacian or Taubin) sweeps, whose reach is a number of
// edges, this is the P1 finite-element discretisation of one continuous operator: it damps a given surface
// wavelength by the same factor whatever the sampling, so a re-sampled copy of a surface (subdivision,
// decimation) is smoothed into (nearly) the same smooth surface. The watermark's synchronisation needs exactly
// that (watermark.hpp, WatermarkOptions::sync_fairing).
#include "mesh/mesh.hpp"

#include <Eigen/Sparse>

namespace umbi {

// The P1 finite-element Laplacian of a mesh: the cotangent stiffness matrix L (edge (i, j) opposite corner c
// weighs cot(angle at c)/2; positive semi-definite for any triangulation) and the lumped (barycentric) mass
// matrix M (a third of the adjacent faces' area per vertex). Assembled in face order (deterministic). A
// degenerate face contributes neither; a vertex with no mass gets mass 1 (no stiffness ties it).
struct CotanLaplacian {
  Eigen::SparseMatrix<double> stiffness;
  Eigen::VectorXd mass;
};
CotanLaplacian cotan_laplacian(const Mesh& m);

struct FairingOptions {
  // Surface wavelength damped to half, % of the bounding-box diagonal: the `steps` steps together damp a
  // sinusoidal bump of this wavelength by 1/2 (longer ones less, shorter ones more). 0 = no fairing.
  double wavelength_percent = 0;
  int steps = 4;  // backward-Euler steps (≥ 1): the more, the sharper the cut-off, at the same half-wavelength
};

// The faired copy of m (same connectivity and vertex order). Deterministic: one sparse LDLᵀ factorisation,
// assembled in face order. Throws std::invalid_argument on a bad option, std::runtime_error if the
// factorisation fails.
Mesh implicit_fairing(const Mesh& m, const FairingOptions& o);

}  // namespace umbi
