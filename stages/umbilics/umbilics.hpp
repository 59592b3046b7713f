#pragma once
// Umbilical points of the curvature tensor field (chapter §8.2.3–8.2.4): per-scale detection and
// classification (eqs. 8.6–8.14), wedge–trisector cancellation, the Poincaré–Hopf self-check (eq. 8.15),
// and the multi-scale robustness score with non-maximum suppression that selects the feature points.
//
// How a triangle is decided to hold an umbilic. The chapter solves eq. 8.6 in each triangle's own frame.
// Done literally, the frames of two neighbouring triangles disagree along their shared edge, so a zero that
// falls on (or very near) an edge is found twice or not at all, and the index sum drifts away from χ. Here
// the *decision* is topological: each vertex expresses its deviator z = (T11 − T22)/2 + i·T12 in its own
// tangent frame, every edge carries one turning angle Δ of z (parallel-transported by the discrete
// Levi-Civita connection of the vertex tangent planes), and a triangle holds an umbilic iff the winding of
// z around it, (ΣΔ + 2Ω_f)/2π with Ω_f the triangle's holonomy, is ±1. Each edge's Δ is shared with
// opposite signs by its two triangles and Σ_f Ω_f = 2πχ (discrete Gauss–Bonnet), so on a closed mesh the
// indices sum to χ exactly (eq. 8.15), whatever the field. The *position* and the gradients a, b, c, d
// then come from the chapter's construction: the three vertex tensors rotated into the triangle's frame
// (normal, edge AB), T11 − T22 and T12 interpolated linearly, their common zero solved (eq. 8.6).
#include "curvature/curvature.hpp"
#include "mesh/mesh.hpp"
#include "mesh/topology.hpp"

#include <functional>
#include <string>
#include <vector>

namespace umbi::umbilics {

struct Umbilic {
  Vec3 position{Vec3::Zero()};     // point inside the triangle (never exactly a vertex), mesh units
  int triangle = -1;               // face index
  Vec3 barycentric{Vec3::Zero()};  // of position w.r.t. F[triangle][0..2], each > 0, summing to 1
  bool wedge = true;               // true: wedge (index +1/2, one hyperbolic sector); false: trisector (−1/2)
  double kappa = 0;                // common curvature κ (eq. 8.5): interpolated (T11 + T22)/2 at position
  double a = 0, b = 0, c = 0, d = 0;  // eqs. 8.7–8.8 in the triangle frame, curvature per mesh unit
  double delta = 0;                // δ = ad − bc (eq. 8.10)
  double H = 0;                    // mean curvature (κmin + κmax)/2 of the field, interpolated at position
  std::vector<double> separatrix_angles;  // radians in [−π/2, π/2) from the triangle's u-axis (edge AB), eq. 8.12
  int scale = -1;                  // index of the scale it was detected at (-1: not set)
  int score = 0;                   // number of voting scales (SelectOptions) showing the same type within the matching distance
  double index() const { return wedge ? 0.5 : -0.5; }  // eq. 8.11
  const char* type_name() const { return wedge ? "wedge" : "trisector"; }
};

struct DetectOptions {
  // Cancel wedge–trisector pairs whose triangles share a vertex or an edge (§8.2.3, "Tensor Topology
  // Simplification"). Cancelling a pair leaves (w − t) unchanged, hence also the Poincaré–Hopf residual.
  bool simplify = true;
  // Compute the separatrix directions (roots of eq. 8.12) for every umbilic.
  bool separatrices = true;
  // Sub-vertex refinement of the simplified umbilics: the deviator (T11 − T22)/2, T12 of every vertex within
  // R of the triangle's zero is rotated into the triangle's frame and fitted by least squares with a
  // quadratic in the tangent coordinates; the fit's zero (Newton from the triangle's) becomes the position,
  // re-projected onto the mesh (triangle and barycentric updated; a, b, c, d, δ from the fit's gradient).
  // R = max(refine_edges × mean edge length, refine_ball × ball radius of the field). The per-triangle
  // linear zero inherits the estimator's vertex-to-vertex scatter; the fit averages it over the disc.
  // refine_edges = 0 and refine_ball = 0: no refinement (the triangle's zero of eq. 8.6 is kept).
  double refine_edges = 3.0;        // multiples of the mean edge length
  double refine_ball = 1.0;         // multiples of CurvatureField::radius
  double refine_max_percent = 3.0;  // cap on R, % of the bounding-box diagonal (large balls would span the shape)
};

struct ScaleUmbilics {
  double radius_percent = 0;       // radius of the estimation ball, % of the bounding-box diagonal
  std::vector<Umbilic> raw;        // every triangle with winding ±1, sorted by triangle
  std::vector<Umbilic> simplified; // raw minus the cancelled wedge–trisector pairs, then refined (DetectOptions)
  std::vector<int> kept;           // simplified[i] comes from raw[kept[i]]
  int wedges = 0, trisectors = 0;  // counts in `simplified`
  long euler_characteristic = 0;   // χ the residual is measured against
  double residual = 0;             // (w − t)/2 − χ of the simplified set (eq. 8.15); 0 expected on closed meshes
  // Diagnostics. Vertices whose one-ring, projected into the tangent plane of the area-weighted normal, folds
  // over (corner angles not summing to 2π); they use intrinsic rescaled angles instead. Those where even
  // that fails (non-manifold fan) are unresolved: the only way the residual can be non-zero on a closed mesh.
  int folded_vertices = 0;
  int unresolved_folds = 0;
  int sign_mismatches = 0;         // umbilics whose δ (triangle frame) disagrees in sign with the winding
  int clamped = 0;                 // umbilics whose eq. 8.6 zero fell outside the triangle and was clamped in
  int multiple_windings = 0;       // triangles with winding ±2 (listed twice in raw, same position)
  // Not estimated (UmbilicsOptions::selection_only): the scale can neither vote nor hold candidates, so its
  // umbilics could not change select_robust's output; the lists are empty and the residual is not measured.
  bool skipped = false;
};

// Detects, classifies and simplifies the umbilics of one curvature field (one scale). The field must have
// one entry per vertex of m; its kmin/kmax/dmin/dmax/normal are used (not `tensor`), so a filtered field
// (eq. 8.16) works the same. χ is the Euler characteristic the Poincaré–Hopf residual is measured against.
ScaleUmbilics detect_at_scale(const Mesh& m, const Topology& t, const curvature::CurvatureField& field,
                              const DetectOptions& o, long euler_characteristic);

// Real roots u_k = tan θ_k of d·u³ + (c + 2b)·u² + (2a − d)·u − c = 0 (eq. 8.12), returned as the angles
// θ_k ∈ [−π/2, π/2), ascending. A vanishing leading coefficient (d ≈ 0) contributes the root θ = −π/2
// (u = ∞). Solved in homogeneous form, so it is well-conditioned near vertical separatrices.
std::vector<double> separatrix_angles(double a, double b, double c, double d);

// Cancels wedge–trisector pairs whose triangles share a vertex (hence also those sharing an edge).
// Pairs are taken greedily by increasing distance (ties by triangle index), each umbilic in at most one
// pair, so the result is deterministic.
std::vector<Umbilic> cancel_pairs(const Mesh& m, const std::vector<Umbilic>& raw);

struct SelectOptions {
  // Two umbilics of the same type at two scales are "the same" when closer than this, % of the
  // bounding-box diagonal (§8.2.4: "the same type of umbilical point at the same position"). The
  // position of one umbilic drifts by ~1 % of the diagonal across the 15 scales on a 10k-vertex mesh.
  double match_percent = 2.5;
  // ... and at least this many mean edge lengths: the drift is set by the sampling on coarse meshes
  // (~2 edges at 2.5k vertices), so the distance must not fall below the resolution.
  double match_edges = 2.5;
  // Scales that vote in the score (§8.2.4's robustness across scales): ball radius at least vote_min_edges
  // mean edge lengths and at least vote_min_percent % of the diagonal. Below an edge the ball holds part of
  // the 1-ring only and eq. 8.4 sees the triangulation, not the surface (the t = 1 family, 0.02–0.32 %, is
  // below the edge length of bunny00 and horse); those scales show hundreds of sampling-noise umbilics, so
  // within the matching distance they "confirm" any point and no attack preserves them. The default keeps
  // the t = 10 and t = 100 families from 0.4 % up (9 of the 15 scales). 0 and 0 = every scale votes.
  double vote_min_edges = 1.0;
  double vote_min_percent = 0.4;
  // Keep rule: candidates need score >= max(min(min_score, voting scales), best score over the mesh −
  // score_slack), so the "most robust" are kept whatever the number of scales. Measured with
  // bench/umbilics/tune_selection (noise 0.1/0.25 %, smoothing 10/30, decimation 15/30 %, loop
  // subdivision, 10-bit quantization, 5 % cropping on bunny00, horse, max-planck-remesh10k): slack 2 keeps
  // 31 / 13 / 18 points with mean repeatability 0.80 / 0.81 / 0.81; slack 3 keeps 68 / 23 / 67 at about the
  // same repeatability, slack 1 keeps 14 / 10 / 3.
  int min_score = 3;
  int score_slack = 2;
  // Non-maximum suppression radius N, % of the bounding-box diagonal: among kept candidates, one survives
  // per neighbourhood (§8.2.4), the first in rank order (rank_by_score). N sets the spacing of the seeds,
  // hence the geodesic partition and the embedding capacity; 8 % instead of 5 % drops a quarter of the
  // points and loses repeatability under noise (the survivor of a larger neighbourhood is less stable).
  double nms_percent = 5.0;
  // NMS order: true = highest score first, |H| breaking ties; false = largest |H| first (§8.2.4 literally).
  // |H| alone lets an attack swap the winner of a neighbourhood between two nearly equal candidates; the
  // integer score is stabler (mean repeatability +0.05 to +0.1 in the measurements above).
  bool rank_by_score = true;
  // Candidates (not voters) are drawn from scales whose ball radius is at least candidate_min_edges mean
  // edge lengths and candidate_min_percent % of the diagonal, and at most candidate_max_percent %: below a
  // few edges the zero inherits the sampling (and under noise of a fraction of an edge it is lost), above
  // ~20 % the ball averages the field over a large part of the shape. The positions of large-scale zeros are
  // dragged (∝ r²), which the final fit (refine_edges) undoes.
  double candidate_min_edges = 1.0;
  double candidate_min_percent = 1.6;
  double candidate_max_percent = 16.0;
  // Final sub-vertex position of each selected umbilic from a local degree-4 polynomial fit of the surface
  // (height over the umbilic's tangent plane, vertices within refine_edges mean edge lengths): the zero of
  // the fitted surface's curvature deviator, found by Newton from the detected position. Every scale's
  // normal-cycle estimate is biased, by discretisation at small radii and by averaging (∝ r²) at large ones,
  // so no single scale is accurate to better than ~0.2 % of the diagonal at 10k vertices; the fit on the
  // vertices themselves is. 0 = off (keep the detected position). The fit is discarded if its zero falls
  // farther than half the fit radius or has the other type.
  double refine_edges = 6.0;
  // ... unless the fit's RMS height residual exceeds refine_noise_edges mean edge lengths (mesh noise rather
  // than the fit's bias: measured on the ellipsoids at 10k vertices, 0.0005–0.0013 edges clean, 0.006–0.007
  // with 1 % noise along the normals, 0.02 with 3 %); then the fit is redone over refine_noisy_edges. On the
  // (1.6, 1.2, 1) ellipsoid with 3 % noise the 6-edge fit puts three of the four 1.9–3.8 % off, the 10-edge fit
  // all within 0.43 %; without noise the 10-edge fit's bias (0.49 % on (3, 2, 1)) exceeds the 6-edge one's
  // (0.05 %). 0 = always refine_edges.
  double refine_noise_edges = 0.004;
  double refine_noisy_edges = 10.0;
  // ... but only where the larger disc fits as well as the smaller one: its RMS residual at most
  // refine_noisy_max_ratio × the refine_edges fit's, so that the residual is the noise's and not the shape's;
  // otherwise the refine_edges fit is finished instead. Measured: on the noisy ellipsoids the ratio is
  // 0.88–1.05 (3 % noise) and 1.2–6.4 (1 %: there the shape's own misfit is comparable); on the noisy real
  // meshes 1.1–4.8 (Head: a 10-edge disc spans 10 % of its diagonal, across the features), where the 10-edge
  // fit moved points by several % of the diagonal and cost repeatability (tune_selection, noise 0.05 / 0.1 /
  // 0.15 %: Head 0.78 / 0.83 / 0.67 → 1.00 / 0.89 / 0.67, mean over the eleven attacks 0.77 → 0.82; bunny00
  // and horse 0.77 → 0.78, 0.81 → 0.82). Keeping the detected position instead of the 6-edge fit gains more on
  // Head (0.85) but puts one umbilic of the 2.5k jittered (1.6, 1.2, 1) ellipsoid 2.0 % off. 0 = no check.
  double refine_noisy_max_ratio = 1.25;
  // Before the fit: move each selected point down the scales (decreasing radius, not below the candidates'
  // smallest scale) to the nearest umbilic of the same type within the matching distance, so its position
  // comes from the finest candidate scale that still shows it (large balls drag the zero ∝ r²).
  bool track_down = true;
  // ... stopping at the first scale where λ = n·π·match²/A, the number of umbilics of that type expected
  // within the matching distance by chance (n of them at that scale, A the surface area), exceeds this: there
  // the nearest one is as likely another point (noisy meshes). 0 = no such stop. Measured: 0.1 keeps the
  // repeatabilities of no tracking at all (bunny00 / horse / max-planck mean 0.80 / 0.80 / 0.81) while the
  // sparse ellipsoid scales are still tracked; 0.5 or more costs bunny00 0.05 (noise 0.25 %: 0.39 → 0.19).
  double track_max_chance = 0.1;
  // At most this many selected points (the first ones in NMS order); 0 = no cap.
  int max_selected = 0;
};

// What a scale of a given radius (%) does in select_robust on mesh m: it votes in the scores and/or holds
// candidates (track_down visits candidate scales only). A scale that does neither cannot change the
// selection — by default the t = 1 family and 0.2 %, 6 of the 15 scales on bunny00 and horse, a tenth of the
// stage's time — so callers that want only the selection need not estimate it.
struct SelectionScales {
  SelectionScales(const Mesh& m, const SelectOptions& o);
  bool votes(double radius_percent) const;
  bool candidate(double radius_percent) const;
  bool used(double radius_percent) const { return votes(radius_percent) || candidate(radius_percent); }
  double diagonal = 0;          // principal_diagonal(m): the scales' and distances' unit
  double mean_edge = 0;         // mean_edge_length(m), 0 on a mesh without faces
  double candidate_min = 0;     // smallest candidate radius, % (candidate_min_percent or _edges, the larger)
  double candidate_max = 0;     // largest, %
  double vote_min_edges = 0, vote_min_percent = 0;
};

// Scores every simplified umbilic of every scale (number of voting scales, its own included when it votes,
// with an umbilic of the same type within match distance) and selects the robust ones (keep rule, then NMS
// in rank order). Output is in rank order (score, then |H|, decreasing; |H| only when !rank_by_score);
// each carries its scale and score.
std::vector<Umbilic> select_robust(const Mesh& m, const std::vector<ScaleUmbilics>& scales, const SelectOptions& o);

// Alternative selections, for a detector that re-synchronises on points (the watermark, §8.4): the selection
// itself first (bit for bit select_robust), then at most `alternatives` others, each the selection with one
// discrete decision undone — one selected point excluded, with every candidate of its type within the
// matching distance (the same umbilic at other scales), so that its neighbourhood's runner-up wins or nobody
// does; then one near miss added (score one short of the keep rule, outside every selected point's
// suppression radius). An attack that lifts a candidate over the keep threshold or over the winner of its
// neighbourhood, or drops a selected one below, changes exactly one such decision (README, "hypotheses").
// Duplicate sets are dropped. Deterministic: a function of the scales only.
std::vector<std::vector<Umbilic>> select_hypotheses(const Mesh& m, const std::vector<ScaleUmbilics>& scales, const SelectOptions& o,
                                                    int alternatives);

struct UmbilicsOptions {
  curvature::CurvatureOptions curvature;  // the 15 scales of §8.2.4
  curvature::FilterOptions filter;        // eq. 8.16, applied at every scale (steps = 0: none)
  DetectOptions detect;
  SelectOptions select;
  // Estimate only the scales the selection uses (SelectionScales::used); the others come back `skipped`.
  // The selected points are the same, bit for bit (the watermark's seeds need nothing else).
  bool selection_only = false;
};

struct UmbilicsResult {
  std::vector<ScaleUmbilics> scales;  // one per curvature.scales_percent, in that order
  std::vector<Umbilic> selected;
};

// One scale of the chain: eq. 8.4 at radius_percent % of the estimator's diagonal → filter 8.16 (steps > 0) →
// detection. With `only` given, a scale that selection cannot use (SelectionScales::used) comes back `skipped`
// without being estimated. Shared by detect_robust_umbilics and the task graph's per-scale nodes.
ScaleUmbilics umbilics_at_scale(const Mesh& m, const Topology& t, const curvature::MultiScaleEstimator& est,
                                double radius_percent, const curvature::SamplingOptions& sampling,
                                const curvature::FilterOptions& filter, const DetectOptions& detect,
                                long euler_characteristic, const SelectionScales* only = nullptr);

// One shot: topology, multi-scale estimator, for each scale (in parallel, one slot each) estimate →
// filter → detect, then select_robust. Deterministic whatever the thread count.
UmbilicsResult detect_robust_umbilics(const Mesh& m, const UmbilicsOptions& o);

// Fig 8.14: fraction of `original` for which `attacked` holds an umbilic of the same type within
// match_distance (absolute, mesh units) of map(original.position) (identity when map is empty).
// Each attacked umbilic is matched at most once (greedy by distance). Returns 1 when original is empty.
double repeatability(const std::vector<Umbilic>& original, const std::vector<Umbilic>& attacked,
                     double match_distance, const std::function<Vec3(const Vec3&)>& map_original_to_attacked = {});

// CSV with header x,y,z,triangle,type,index,score,H,kappa,scale,delta,a,b,c,d (full double precision).
// Umbilics found on c.mesh (a canonical order, mesh.hpp) with their triangle and barycentric coordinates in the
// order of the mesh c was made from (positions unchanged).
std::vector<Umbilic> from_canonical(const CanonicalMesh& c, std::vector<Umbilic> u);

void write_umbilics_csv(const std::string& path, const std::vector<Umbilic>& u);
// All scales before selection: header radius_percent,simplified,x,y,z,...,scale,... (one row per raw
// umbilic, at its unrefined position; simplified = 1 when it survived the wedge–trisector cancellation).
void write_umbilics_raw_csv(const std::string& path, const std::vector<ScaleUmbilics>& scales);
// Points coloured by type (wedge red, trisector blue), for MeshLab.
void write_umbilics_ply(const std::string& path, const std::vector<Umbilic>& u);
// The mesh coloured per vertex by the curvature index of Fig 8.2 (colormap_diverging).
void write_curvature_index_ply(const std::string& path, const Mesh& m, const curvature::CurvatureField& field);

}  // namespace umbi::umbilics
