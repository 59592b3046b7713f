#pragma once
// Built-in analytic surfaces (no files): the ground truth of the test pyramid. Each shape comes with its
// closed-form differential geometry next to the mesher, so tests compare estimators against exact values.
//
// Config form (engine datasets):  synthetic: {shape: ellipsoid, axes: [a, b, c], vertices: N, sampling: regular|jittered}
//                                 {shape: sphere, radius: R}  {shape: torus, radii: [R, r]}  {shape: blob, seed: s}
//                                 {shape: cylinder, radius: R, height: h}   (open tube, two boundary loops)
//                                 {shape: plane, size: s}                   (square patch z = 0, one boundary loop)
#include "mesh/mesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace umbi::synthetic {

enum class Shape { sphere, ellipsoid, torus, blob, cylinder, plane };
enum class Sampling { regular, jittered };

struct SurfaceOptions {
  Shape shape = Shape::sphere;
  double radius = 1.0;              // sphere and cylinder radius
  Vec3 axes{3.0, 2.0, 1.0};         // ellipsoid semi-axes a, b, c along x, y, z
  double torus_R = 1.0;             // torus: distance from the centre to the tube centre
  double torus_r = 0.4;             // torus: tube radius
  double height = 4.0;              // cylinder length along z (centred on z = 0)
  double size = 2.0;                // plane side length (centred on the origin)
  std::uint64_t blob_seed = 1;      // blob: seeds the harmonic coefficients
  int vertices = 10000;             // approximate vertex count
  Sampling sampling = Sampling::regular;
  std::uint64_t jitter_seed = 1;    // jittered sampling: seeds the tangential moves
  double jitter = 0.35;             // jittered sampling: move amplitude in units of the local edge length
};

// Parses a shape name ("sphere", ...); throws std::invalid_argument on an unknown one.
Shape parse_shape(const std::string& name);
const char* shape_name(Shape s);

// Triangle mesh of the surface, outward oriented. Regular: sphere-like shapes are the frequency-n
// geodesic subdivision of the icosahedron (10n²+2 vertices, n nearest to `vertices`) mapped onto the surface;
// torus and cylinder a regular (u, v) grid with near-square cells and alternating diagonals; plane a regular
// grid. Jittered: each vertex moved in the parameter domain by up to `jitter` edge lengths, then mapped back,
// so it stays exactly on the surface.
//  - ellipsoid: the unit geodesic sphere scaled by (a, b, c). Triangles are therefore not uniform (stretched
//    along the long axis); this is kept on purpose as a genuine "regular" (structured) sampling.
//  - blob: r(u) = 1 + f_2(u) + f_3(u) + f_4(u), f_l a real spherical harmonic of degree l (harmonic
//    homogeneous polynomial) with coefficients from Rng(blob_seed), scaled to max |f_l| = 0.15, 0.12, 0.10:
//    star-shaped (0.63 ≤ r ≤ 1.37), smooth, with both convex and saddle regions.
//  - jitter: one disk sample per vertex in vertex order from Rng(jitter_seed), in the tangent plane of the
//    unit sphere (sphere-like) or in (u, v) (grids; boundary vertices slide along the boundary only). Offsets
//    of vertices around a triangle that would flip are halved until none flips.
// Throws std::invalid_argument on non-positive sizes, vertices < 4, jitter outside [0, 1), torus R <= r.
Mesh make_surface(const SurfaceOptions& o);

// Exact differential geometry at (the closest parameter point to) a point p near the surface: closed forms
// for sphere, cylinder, plane and torus; for ellipsoid and blob the shape operator of the implicit function
// (Hessian projected on the tangent plane over |∇F|), with analytic derivatives (exact to rounding).
struct Curvature {
  double kmin = 0, kmax = 0;        // principal curvatures, kmin <= kmax, sign: positive on convex parts (outward normal)
  Vec3 dmin, dmax;                  // unit principal directions (of kmin, kmax); arbitrary at umbilics
  Vec3 normal;                      // unit outward normal
  double mean() const { return 0.5 * (kmin + kmax); }
  double gaussian() const { return kmin * kmax; }
};
Curvature exact_curvature(const SurfaceOptions& o, const Vec3& p);

// The closest point of the (infinite-resolution) surface to p: closed form for sphere, torus, cylinder (z clamped
// to the tube) and plane (clamped to the patch); ellipsoid by bisection on the Lagrange multiplier, blob by
// Newton on the Lagrange system, both to rounding (≤ 1e-14 near the surface).
Vec3 project_to_surface(const SurfaceOptions& o, const Vec3& p);

// Umbilics of a triaxial ellipsoid a > b > c: y = 0, x = ±a√((a²−b²)/(a²−c²)), z = ±c√((b²−c²)/(a²−c²)),
// all four wedges (index +1/2). Empty for a sphere or a spheroid (where umbilics are not isolated).
std::vector<Vec3> ellipsoid_umbilics(const Vec3& axes);

// Exact geodesic distance where a closed form exists: sphere (great-circle arc), plane (Euclidean),
// cylinder (unrolled). Throws std::invalid_argument for other shapes.
double exact_geodesic(const SurfaceOptions& o, const Vec3& p, const Vec3& q);

// Euler characteristic of the shape: 2 (sphere, ellipsoid, blob), 0 (torus, cylinder), 1 (plane).
int euler_characteristic(Shape s);

}  // namespace umbi::synthetic
