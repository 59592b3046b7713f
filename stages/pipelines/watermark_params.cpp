#include "pipelines/watermark_params.hpp"

#include <stdexcept>

namespace umbi::app {

using engine::Kind;
using engine::ParamSpec;

std::vector<ParamSpec> watermark_params() {
  const watermark::WatermarkOptions d;
  return {
      {"watermark.key", Kind::string, std::string("umbibatch"), "secret key (any text): bit layout over the triplets", {}, {}, {}},
      {"watermark.payload", Kind::string, std::string(""), "payload in hex, most significant bit first (empty: drawn from the key)", {}, {}, {}},
      {"watermark.bits", Kind::integer, static_cast<long long>(d.payload_bits), "payload length in bits", 1.0, 4096.0, {}},
      {"watermark.level", Kind::integer, static_cast<long long>(d.level), "remesh level L of every curved triangle", 1.0, 8.0, {}},
      {"watermark.first", Kind::integer, static_cast<long long>(d.mark.first),
       "first watermarked eigenvector (the lowest carry the shape; Fig 8.16's 'force')", 1.0, 100000.0, {}},
      {"watermark.components", Kind::integer, static_cast<long long>(d.mark.components),
       "eigenvectors used from watermark.first on (components/3 height triplets)", 3.0, 100000.0, {}},
      {"watermark.cells", Kind::integer, static_cast<long long>(d.mark.cells),
       "cells of the median's relative position in [Cmin, Cmax] (bit = cell parity; 4 = Cayre et al., 2 = median vs mean)", 2.0, 4096.0, {}},
      {"watermark.symbol_bits", Kind::integer, static_cast<long long>(d.mark.symbol_bits),
       "payload bits per triplet: 1 (cell parity) or 2 (Gray code of the cell mod 4: twice the payload in the same band; cells a multiple of 4)",
       1.0, 2.0, {}},
      {"watermark.step", Kind::number, d.mark.step,
       "floor of the cell width, times the band's rms coefficient: each triplet uses the largest power of two of cells (2..cells) that wide (0: always `cells`)", 0.0, 10.0, {}},
      {"watermark.target_agreement", Kind::number, d.target_agreement,
       "triangles: embedding rounds go on until the blind detector reads the payload with this mean patch agreement (0: first exact reading)", 0.0, 1.0, {}},
      {"watermark.target_patience", Kind::integer, static_cast<long long>(d.target_patience),
       "rounds after the first exact reading that may pass without a better reading before the rounds stop (-1: no limit)", -1.0, 1000.0, {}},
      {"watermark.budget_retries", Kind::integer, static_cast<long long>(d.budget_retries),
       "embeddings again at strength x retry_factor while the result is over watermark.max_mrms (0: none)", 0.0, 20.0, {}},
      {"watermark.retry_factor", Kind::number, d.retry_strength_factor,
       "strength factor of each budget retry (watermark.budget_retries)", 0.05, 1.0, {}},
      {"watermark.budget_scaling", Kind::boolean, d.budget_scaling,
       "still over watermark.max_mrms after the retries: the displacement scaled to meet it, kept when the blind detector still reads the payload", {}, {}, {}},
      {"watermark.max_mrms", Kind::number, d.max_mrms_percent,
       "distortion budget (MRMS, % of the diagonal) of the rounds that only raise the agreement (watermark.target_agreement) and of the embedding (watermark.budget_retries; 0: none)", 0.0, 100.0, {}},
      {"watermark.strength", Kind::number, d.mark.strength,
       "margin: the median is moved at least strength half-cells inside its cell (1 = the cell's centre)", 1e-6, 1.0, {}},
      {"watermark.corner_guard", Kind::number, d.mark.corner_guard,
       "no mark within this barycentric distance of a patch corner (a seed), full from twice it", 0.0, 0.333, {}},
      {"watermark.edge_guard", Kind::number, d.mark.edge_guard, "the mark fades to 0 on the patch sides over this barycentric width", 0.0, 0.333, {}},
      {"watermark.transfer", Kind::string, std::string(d.transfer == watermark::Transfer::kLeastSquares ? "least_squares" : "interpolate"),
       "marked lattices to the original vertices: least_squares or interpolate", {}, {}, {"least_squares", "interpolate"}},
      {"watermark.transfer_bending", Kind::number, d.transfer_bending,
       "least_squares: weight of the thin-plate energy of the vertex displacement (spreads the mark between the pinned vertices; 0: none)",
       0.0, 1e6, {}},
      {"watermark.sync_smoothing", Kind::integer, static_cast<long long>(d.sync_smoothing.iterations),
       "Taubin iterations of the copy the seeds and partition are computed on (0: the mesh itself)", 0.0, 10000.0, {}},
      {"watermark.sync_fairing", Kind::number, d.sync_fairing.wavelength_percent,
       "instead of the Taubin copy (when > 0): implicit fairing halving this wavelength, % of the diagonal", 0.0, 100.0, {}},
      {"watermark.sync_fairing_passes", Kind::integer, static_cast<long long>(d.sync_fairing.passes),
       "residual passes of that fairing (2: twicing, which shrinks thin parts far less; 1: plain)", 1.0, 10.0, {}},
      {"watermark.partition_fairing", Kind::number, d.partition_fairing.wavelength_percent,
       "partition and maps on an implicitly faired copy halving this wavelength, % of the diagonal (0: on the seeds' copy)", 0.0, 100.0, {}},
      {"watermark.iterations", Kind::integer, static_cast<long long>(d.mark.iterations),
       "correction rounds of the normal-only displacement per patch", 1.0, 1000.0, {}},
      {"watermark.rounds", Kind::integer, static_cast<long long>(d.rounds), "embed -> blind detect -> re-embed rounds (stops at the first exact reading)", 1.0, 100.0, {}},
      {"watermark.laplacian", Kind::string, std::string("combinatorial"), "spectral basis: combinatorial (D - A) or normalized (I - D^-1 A)",
       {}, {}, {"combinatorial", "normalized"}},
      {"watermark.detect_agreement", Kind::number, d.detect_agreement,
       "mean patch agreement from which a watermark is declared present", 0.0, 1.0, {}},
      {"watermark.transfer_iterations", Kind::integer, static_cast<long long>(d.transfer_iterations),
       "triangles: transfers per embedding round: re-sample at the same uv, re-mark, transfer the correction", 1.0, 100.0, {}},
      {"watermark.soft_votes", Kind::boolean, d.soft_votes,
       "vote across patches with the soft sums (distance of each triplet to its cell border) instead of hard bits", {}, {}, {}},
      {"watermark.hypotheses", Kind::integer, static_cast<long long>(d.hypotheses),
       "alternative seed sets the detector also reads (each the selection with one seed out or one near miss in; 0: none)", 0.0, 1000.0, {}},
      {"watermark.residual_fairing", Kind::number, d.residual_fairing.wavelength_percent,
       "heights read from a copy faired at this wavelength, % of the diagonal, instead of from each patch's plane (0: the plane)", 0.0, 100.0, {}},
      {"watermark.residual_fairing_pin", Kind::boolean, d.residual_fairing.pin_boundary,
       "that copy keeps the mesh's boundary vertices in place (a cropped border does not shrink into the heights)", {}, {}, {}},
      {"watermark.patches", Kind::string, std::string(d.patches == watermark::Patches::kDisks ? "disks" : "triangles"),
       "patches the mark is written in: triangles (the chapter's curved triangles of the geodesic Delaunay partition) or disks (one geodesic disk per seed, rotation-invariant Zernike features)",
       {}, {}, {"triangles", "disks"}},
      {"watermark.disk_radius", Kind::number, d.disks.radius_percent, "disks: geodesic radius, % of the diagonal", 0.5, 50.0, {}},
      {"watermark.disk_rings", Kind::integer, static_cast<long long>(d.disks.rings), "disks: rings of the polar grid", 2.0, 256.0, {}},
      {"watermark.disk_sectors", Kind::integer, static_cast<long long>(d.disks.sectors), "disks: sectors of the polar grid", 4.0, 1024.0, {}},
      {"watermark.disk_first_degree", Kind::integer, static_cast<long long>(d.disks.first_degree),
       "disks: lowest Zernike degree of the features (the lower ones are the disk's bowl and tilt)", 0.0, 200.0, {}},
      {"watermark.disk_features", Kind::integer, static_cast<long long>(d.disks.features),
       "disks: Zernike moduli read (features/3 triplets, at least 3 x watermark.bits)", 3.0, 3000.0, {}},
      {"watermark.disk_min_order", Kind::integer, static_cast<long long>(d.disks.min_order),
       "disks: lowest angular order k of a Zernike feature (0: the radially symmetric modes too)", 0.0, 100.0, {}},
      {"watermark.disk_step", Kind::number, d.disks.step, "disks: floor of the cell width, times the disk's rms feature", 0.0, 10.0, {}},
      {"watermark.disk_floor_degrees", Kind::integer, static_cast<long long>(d.disks.floor_degrees),
       "disks: the floor's rms over the features within this many Zernike degrees of the triplet's (-1: the whole disk's)", -1.0, 100.0, {}},
      {"watermark.disk_inner_guard", Kind::number, d.disks.inner_guard,
       "disks: no mark within this fraction of the radius from the seed, full from twice it", 0.0, 0.5, {}},
      {"watermark.disk_rim_guard", Kind::number, d.disks.rim_guard, "disks: the mark fades to 0 over this fraction of the radius at the rim", 0.0, 0.5, {}},
      {"watermark.disk_iterations", Kind::integer, static_cast<long long>(d.disks.iterations),
       "disks: synthesis corrections per disk and transfer", 1.0, 1000.0, {}},
      {"watermark.disk_target_agreement", Kind::number, d.disks.target_agreement,
       "disks: embedding rounds go on until the blind detector reads the payload with this mean disk agreement (0: first exact reading)", 0.0, 1.0, {}},
      {"watermark.disk_transfer_iterations", Kind::integer, static_cast<long long>(d.disks.transfer_iterations),
       "disks: transfers per embedding round: re-sample the same grids, re-mark, transfer the correction", 1.0, 100.0, {}},
      {"watermark.disk_transfer_support_rings", Kind::integer, static_cast<long long>(d.disks.transfer_support_rings),
       "disks: the transfers move the disks' vertices and this many rings of faces around them (-1: every vertex)", -1.0, 1000.0, {}},
      {"partition.circle_margin", Kind::number, d.partition.circle_margin,
       "geodesic circle radius around a centroid, multiple of its farthest seed's distance", 1.0, 10.0, {}},
      {"partition.cover_radius", Kind::number, d.partition.cover_radius_percent,
       "virtual seeds first by farthest points from the seeds until all is within this geodesic radius, % of the diagonal (0: none)",
       0.0, 100.0, {}},
      {"partition.virtual_rounds", Kind::integer, static_cast<long long>(d.partition.max_virtual_rounds),
       "rounds adding a virtual seed in the largest uncovered region", 0.0, 100.0, {}},
      {"partition.clip_circles", Kind::boolean, d.partition.clip_circles,
       "cut each circle patch exactly at its geodesic circle (a lattice that follows the surface, not its sampling)", {}, {}, {}},
      {"partition.drop_remnants", Kind::boolean, d.partition.drop_remnants,
       "drop curved triangles left as remnants by the merge (faces farther from a seed than they are wide)", {}, {}, {}},
      {"partition.min_claim_share", Kind::number, d.partition.min_claim_share,
       "drop curved triangles whose claim covers less than this share of their own circle patch (slivers between near-cocircular seeds; 0: keep all)",
       0.0, 1.0, {}},
  };
}

std::vector<std::string> sync_surface_keys() {
  return {"watermark.sync_smoothing", "watermark.sync_fairing", "watermark.sync_fairing_passes"};
}

void set_sync_surface_options(const engine::ParamSet& p, watermark::WatermarkOptions& o) {
  o.sync_smoothing.iterations = static_cast<int>(p.integer("watermark.sync_smoothing"));
  o.sync_fairing.wavelength_percent = p.number("watermark.sync_fairing");
  o.sync_fairing.passes = static_cast<int>(p.integer("watermark.sync_fairing_passes"));
}

watermark::Patches patches_option(const engine::ParamSet& p) {
  return p.string("watermark.patches") == "disks" ? watermark::Patches::kDisks : watermark::Patches::kCurvedTriangles;
}

watermark::WatermarkOptions watermark_options(const engine::ParamSet& p) {
  watermark::WatermarkOptions o;
  o.payload_bits = static_cast<int>(p.integer("watermark.bits"));
  o.level = static_cast<int>(p.integer("watermark.level"));
  o.mark.first = static_cast<int>(p.integer("watermark.first"));
  o.mark.components = static_cast<int>(p.integer("watermark.components"));
  o.mark.cells = static_cast<int>(p.integer("watermark.cells"));
  o.mark.symbol_bits = static_cast<int>(p.integer("watermark.symbol_bits"));
  if (o.mark.cells % (2 * o.mark.symbol_bits) != 0)
    throw std::invalid_argument(o.mark.symbol_bits == 2 ? "watermark.cells must be a multiple of 4 with watermark.symbol_bits 2"
                                                        : "watermark.cells must be even");
  o.mark.strength = p.number("watermark.strength");
  o.mark.step = p.number("watermark.step");
  o.target_agreement = p.number("watermark.target_agreement");
  o.target_patience = static_cast<int>(p.integer("watermark.target_patience"));
  o.budget_retries = static_cast<int>(p.integer("watermark.budget_retries"));
  o.retry_strength_factor = p.number("watermark.retry_factor");
  o.budget_scaling = p.boolean("watermark.budget_scaling");
  o.max_mrms_percent = p.number("watermark.max_mrms");
  o.mark.corner_guard = p.number("watermark.corner_guard");
  o.mark.edge_guard = p.number("watermark.edge_guard");
  o.transfer = p.string("watermark.transfer") == "interpolate" ? watermark::Transfer::kInterpolate : watermark::Transfer::kLeastSquares;
  o.transfer_bending = p.number("watermark.transfer_bending");
  o.transfer_iterations = static_cast<int>(p.integer("watermark.transfer_iterations"));
  set_sync_surface_options(p, o);
  o.partition_fairing.wavelength_percent = p.number("watermark.partition_fairing");
  o.mark.iterations = static_cast<int>(p.integer("watermark.iterations"));
  o.rounds = static_cast<int>(p.integer("watermark.rounds"));
  o.laplacian = p.string("watermark.laplacian") == "normalized" ? spectral::Laplacian::kNormalized : spectral::Laplacian::kCombinatorial;
  o.detect_agreement = p.number("watermark.detect_agreement");
  o.soft_votes = p.boolean("watermark.soft_votes");
  o.hypotheses = static_cast<int>(p.integer("watermark.hypotheses"));
  o.residual_fairing.wavelength_percent = p.number("watermark.residual_fairing");
  o.residual_fairing.pin_boundary = p.boolean("watermark.residual_fairing_pin");
  o.patches = patches_option(p);
  o.disks.radius_percent = p.number("watermark.disk_radius");
  o.disks.rings = static_cast<int>(p.integer("watermark.disk_rings"));
  o.disks.sectors = static_cast<int>(p.integer("watermark.disk_sectors"));
  o.disks.first_degree = static_cast<int>(p.integer("watermark.disk_first_degree"));
  o.disks.features = static_cast<int>(p.integer("watermark.disk_features"));
  o.disks.step = p.number("watermark.disk_step");
  o.disks.floor_degrees = static_cast<int>(p.integer("watermark.disk_floor_degrees"));
  o.disks.min_order = static_cast<int>(p.integer("watermark.disk_min_order"));
  o.disks.inner_guard = p.number("watermark.disk_inner_guard");
  o.disks.rim_guard = p.number("watermark.disk_rim_guard");
  o.disks.iterations = static_cast<int>(p.integer("watermark.disk_iterations"));
  o.disks.target_agreement = p.number("watermark.disk_target_agreement");
  o.disks.transfer_iterations = static_cast<int>(p.integer("watermark.disk_transfer_iterations"));
  o.disks.transfer_support_rings = static_cast<int>(p.integer("watermark.disk_transfer_support_rings"));
  o.partition.circle_margin = p.number("partition.circle_margin");
  o.partition.cover_radius_percent = p.number("partition.cover_radius");
  o.partition.max_virtual_rounds = static_cast<int>(p.integer("partition.virtual_rounds"));
  o.partition.drop_remnants = p.boolean("partition.drop_remnants");
  o.partition.clip_circles = p.boolean("partition.clip_circles");
  o.partition.min_claim_share = p.number("partition.min_claim_share");
  return o;
}

std::uint64_t watermark_key(const engine::ParamSet& p) { return watermark::key_from_string(p.string("watermark.key")); }

std::vector<std::uint8_t> watermark_payload(const engine::ParamSet& p) {
  const int bits = static_cast<int>(p.integer("watermark.bits"));
  const auto& hex = p.string("watermark.payload");
  if (hex.empty()) return watermark::default_payload(watermark_key(p), bits);
  return spectral::bits_from_hex(hex, bits);
}

}  // namespace umbi::app
