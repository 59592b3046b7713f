#pragma once
// Watermarking-benchmark attacks (chapter §8.5, Figs 8.14–8.15; protocol of Wang, Lavoué, Denis, Baskurt,
// "A benchmark for 3D mesh watermarking", SMI 2010, and MEPP's Various_Processing component).
//
// Every attack is a pure function (mesh, options[, seed]) → AttackResult: the same input and seed give
// bit-identical output on every platform and at every thread count (all randomness comes from umbi::Rng,
// streams derived from the seed only). The dispatcher apply_attack() maps the engine's flat
// AttackOptions (one `strength` sweep axis per type) onto the per-attack Options structs.
#include "mesh/mesh.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace umbi::attacks {

// p' = s·R·p + t: a similarity of R³ (rotation, uniform scale, translation).
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // proper rotation (det +1)
  double s = 1.0;                                    // uniform scale factor, > 0
  Vec3 t = Vec3::Zero();                             // translation, mesh units
  Vec3 apply(const Vec3& p) const { return s * (R * p) + t; }
  // Maps an attacked point back to the original frame: R^T (p' − t) / s.
  Vec3 inverse(const Vec3& q) const { return R.transpose() * (q - t) / s; }
  Eigen::Matrix4d matrix() const;  // the homogeneous 4×4 form of apply()
};

struct AttackResult {
  Mesh mesh;
  // Set by rst only: how the original frame maps to the attacked one.
  std::optional<Similarity> transform;
  // vertex_map[old] = index of the same vertex in `mesh`, −1 when the attack removed it. Every attack here
  // keeps the identity of the vertices it does not remove (subdivision keeps the original vertices first,
  // decimation keeps survivors where they were), so every attack here fills it with one entry per input
  // vertex; consumers should still accept an empty map (a future attack that cannot say).
  std::vector<int> vertex_map;
};

// ---------------------------------------------------------------------------------------------------------
// noise: uniform additive noise, each coordinate of each vertex moved by an independent draw in [−a, a].
enum class NoiseUnit { diagonal, mean_edge };
struct NoiseOptions {
  double strength = 0.25;                 // a, in % of the unit below (Fig 8.14: 0.25 % of the diagonal for the Bunny)
  NoiseUnit relative_to = NoiseUnit::diagonal;  // diagonal: the chapter's unit (bounding-box diagonal);
                                          // mean_edge: the benchmark's (a = strength % × mean edge length)
};
AttackResult noise(const Mesh& m, const NoiseOptions& o, std::uint64_t seed);

// ---------------------------------------------------------------------------------------------------------
// smoothing: umbrella-operator Laplacian smoothing, Jacobi updates v ← v + λ (mean of 1-ring − v).
// Fig 8.14's "130" (Bunny) is read as 130 such iterations at λ ≈ 0.1 (MEPP's Laplacian smoothing with the
// benchmark's default deformation factor 0.1). Boundary vertices are kept fixed so open meshes do not shrink
// from their rims. With taubin_mu ≠ 0 each iteration is a λ step followed by a μ step (Taubin's λ|μ filter,
// which smooths without shrinking).
struct SmoothingOptions {
  int iterations = 10;      // number of sweeps (one λ step, plus one μ step with Taubin); ≥ 0
  double lambda = 0.1;      // λ, dimensionless, in [0, 1]
  double taubin_mu = 0.0;   // μ, dimensionless, in (−1, 0]; 0 = plain Laplacian; typical Taubin value −0.53
};
AttackResult smoothing(const Mesh& m, const SmoothingOptions& o);

// ---------------------------------------------------------------------------------------------------------
// decimation: quadric-error edge collapses (OpenMesh DecimaterT + ModQuadricT) until the requested fraction
// of vertices is gone. ModNormalFlippingT forbids fold-overs and ModAspectRatioT slivers; OpenMesh's
// is_collapse_ok() refuses every collapse that would break manifoldness. Surviving vertices keep their
// positions (half-edge collapses onto an existing vertex). If the aspect-ratio constraint stalls the run
// before the target, a second pass without it finishes; if even that cannot reach the target within 1 %,
// the attack throws std::runtime_error.
struct DecimationOptions {
  double strength = 15.0;                // % of the vertices removed, in [0, 100)
  double max_normal_deviation = 60.0;    // degrees a face normal may turn in one collapse
  double max_aspect_ratio = 10.0;        // longest edge / height of a new triangle (first pass only); ≤ 0: off
};
AttackResult decimation(const Mesh& m, const DecimationOptions& o);

// ---------------------------------------------------------------------------------------------------------
// subdivision: `iterations` uniform 1-to-4 refinements. Per iteration on a closed manifold mesh
// V' = V + E and F' = 4F; the original vertices keep their indices and new (edge) vertices follow.
enum class SubdivisionScheme { loop, midpoint };
struct SubdivisionOptions {
  SubdivisionScheme scheme = SubdivisionScheme::loop;  // loop: OpenMesh LoopT (approximating, moves vertices);
                                                       // midpoint: 1-to-4 split at edge midpoints, nothing moves
  int iterations = 1;                                  // ≥ 0; the mesh grows ×4 per iteration, so ≤ 6
};
AttackResult subdivision(const Mesh& m, const SubdivisionOptions& o);

// ---------------------------------------------------------------------------------------------------------
// rst: a random similarity p' = s R p + t. R is uniform on SO(3) (a uniform random unit quaternion,
// Shoemake's method), s uniform in [scale_min, scale_max], each component of t uniform in
// [−translation, translation]·diagonal. The transform is returned so features can be mapped back.
struct RstOptions {
  double scale_min = 0.5;    // smallest scale factor, > 0
  double scale_max = 2.0;    // largest scale factor, ≥ scale_min
  double translation = 1.0;  // translation range per axis, in bounding-box diagonals
};
Similarity random_similarity(const RstOptions& o, double diagonal, std::uint64_t seed);
AttackResult rst(const Mesh& m, const RstOptions& o, std::uint64_t seed);
// Applies a given similarity (vertex order and faces unchanged).
AttackResult apply_similarity(const Mesh& m, const Similarity& T);

// ---------------------------------------------------------------------------------------------------------
// cropping: a plane perpendicular to an axis cuts off `strength` % of the surface AREA. Whole faces are
// removed by centroid (no face is split: the cut stays on the original vertices, as in MEPP), then the
// unreferenced vertices are dropped. The plane offset is found by sorting the face centroids along the axis
// and accumulating face areas from the cut side; the cut is placed between two distinct centroid values at
// the one whose removed fraction is closest to the target (faces with equal centroid coordinate are removed
// together, so on very regular meshes the attainable fractions are quantised by rings of faces).
enum class CropAxis { x, y, z, random };
enum class CropSide { high, low, random };
struct CroppingOptions {
  double strength = 10.0;             // % of the surface area removed, in [0, 100)
  CropAxis axis = CropAxis::random;   // normal of the cutting plane; random: drawn from the seed
  CropSide side = CropSide::random;   // high: remove the faces of largest coordinate; random: from the seed
};
AttackResult cropping(const Mesh& m, const CroppingOptions& o, std::uint64_t seed);

// ---------------------------------------------------------------------------------------------------------
// quantization: `bits` per axis on the bounding-box grid: x ← lo + round((x − lo)/step)·step with
// step = (hi − lo)/(2^bits − 1), per axis (an axis of zero extent is left untouched).
struct QuantizationOptions {
  int bits = 10;  // bits per coordinate, in [1, 30]
};
AttackResult quantization(const Mesh& m, const QuantizationOptions& o);

// ---------------------------------------------------------------------------------------------------------
// reorder: random permutation of the vertices and of the faces, and a random cyclic rotation of each face's
// corners (orientation kept). Geometry is unchanged; vertex_map is the permutation old → new.
AttackResult reorder(const Mesh& m, std::uint64_t seed);

// ---------------------------------------------------------------------------------------------------------
// Engine-facing dispatch: one flat options struct per attack cell, `strength` being the sweep axis.
struct AttackOptions {
  // none | noise | smoothing | decimation | subdivision | rst | cropping | quantization | reorder
  std::string type = "none";
  // noise: amplitude a in % of `relative_to`; decimation: % of vertices removed; cropping: % of area removed;
  // smoothing, subdivision: iterations (a whole number); quantization: bits (a whole number in [1, 30]);
  // ignored by rst, reorder and none.
  double strength = 0.0;
  std::string relative_to = "diagonal";  // noise: diagonal | mean_edge
  double lambda = 0.1;                   // smoothing: λ in [0, 1]
  double taubin_mu = 0.0;                // smoothing: μ in (−1, 0]; 0 = plain Laplacian, −0.53 typical Taubin
  std::string scheme = "loop";           // subdivision: loop | midpoint
  std::string axis = "random";           // cropping: x | y | z | random
  std::string side = "random";           // cropping: high | low | random
  double max_normal_deviation = 60.0;    // decimation: degrees (see DecimationOptions)
  double max_aspect_ratio = 10.0;        // decimation: see DecimationOptions; ≤ 0 disables the module
  double scale_min = 0.5;                // rst: smallest scale factor, > 0
  double scale_max = 2.0;                // rst: largest scale factor
  double translation = 1.0;              // rst: translation range per axis, in bounding-box diagonals
};

// The accepted `type` names, in a fixed order.
std::vector<std::string> attack_types();
// Throws std::invalid_argument with a plain message naming the field for impossible values (unknown type,
// scheme, unit or axis; negative or non-finite strength; decimation or cropping ≥ 100 %; fractional
// iteration or bit counts; bits outside [1, 30]; λ or μ out of range; bad scale range).
void validate_attack_options(const AttackOptions& o);
// Validates, then runs the attack. `seed` is used by noise, rst, cropping and reorder; the others are
// deterministic functions of the mesh.
AttackResult apply_attack(const Mesh& m, const AttackOptions& o, std::uint64_t seed);

}  // namespace umbi::attacks
