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
  // Residual passes (≥ 1), Tukey's "twicing" generalised: pass p adds the fairing F of what the previous passes
  // left, y_p = y_{p−1} + F(x − y_{p−1}), so a mode that one pass keeps by a factor f is kept by 1 − (1 − f)^p.
  // The heat flow shrinks a thin limb of radius ρ like a mode of wavenumber 1/ρ (a cylinder's coordinates are
  // Laplace–Beltrami eigenfunctions with eigenvalue 1/ρ²): with one pass at 5 % of the diagonal a limb of
  // radius 2.5 % loses 7 % of its radius, with two passes (at the same half-wavelength, below) under 2 %, while
  // the short wavelengths are still damped. τ is set so that the passes together halve `wavelength_percent`.
  // Same factorisation for every pass: only back-substitutions are added. 1 = plain implicit fairing.
  int passes = 1;
  // Keep the boundary vertices where they are (a Dirichlet condition; as a mass 1e8 times theirs, which keeps the
  // system symmetric). Free, the boundary of a cropped surface shrinks like a curve under curvature flow and
  // drags the surface beside it over a whole wavelength; pinned, only the interior is smoothed. No effect on a
  // closed mesh.
  bool pin_boundary = false;
};

// The faired copy of m (same connectivity and vertex order). Deterministic: one sparse LDLᵀ factorisation,
// assembled in face order. Throws std::invalid_argument on a bad option, std::runtime_error if the
// factorisation fails.
Mesh implicit_fairing(const Mesh& m, const FairingOptions& o);

}  // namespace umbi
