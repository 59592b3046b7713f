// Pipeline `watermark_cho`: the classic blind peer, the vertex-norm histogram watermark of Cho, Prost and
// Jung (IEEE TSP 2007, method I, area centroid), under exactly the attacks of `watermark`, at a calibrated
// distortion (cho.mrms, % of the diagonal). Same columns and tables as `watermark`, so the two read side by side.
#include "cho/cho.hpp"
#include "engine/tables.hpp"
#include "pipelines/nodes.hpp"
#include "pipelines/pipelines.hpp"
#include "pipelines/watermark_params.hpp"

namespace umbi::app {

using engine::NodeContext;
using engine::NodeInputs;

namespace {

struct ChoEmbedded {
  Mesh mesh;
  std::vector<std::uint8_t> payload;
  std::uint64_t key = 0;
  cho::ChoOptions options;
  cho::ChoCalibration calibration;
  double hausdorff_percent = 0, max_displacement_percent = 0;
};

}  // namespace

engine::PipelineDecl watermark_cho_pipeline() {
  engine::PipelineDecl p;
  p.name = "watermark_cho";
  p.doc = "peer: Cho-Prost-Jung vertex-norm histogram watermark (method I) under the same attacks";
  for (auto& s : watermark_params())
    if (s.name == "watermark.key" || s.name == "watermark.payload" || s.name == "watermark.bits") {
      // The peer is measured as published and as the issue asks: 64 bits (one histogram bin per bit); the
      // umbilic scheme's default is 16 (its capacity per patch, stages/watermark/watermark.hpp).
      if (s.name == "watermark.bits") s.fallback = 64LL;
      p.parameters.push_back(std::move(s));
    }
  p.parameters.push_back({"cho.mrms", engine::Kind::number, 0.05, "target MRMS distortion of the embedding, % of the diagonal", 1e-4, 10.0, {}});
  p.parameters.push_back({"cho.iterations", engine::Kind::integer, static_cast<long long>(cho::ChoOptions{}.iterations),
                          "embedding passes about the re-computed centroid", 1.0, 100.0, {}});
  p.parameters.push_back(ber_threshold_param());
  p.nodes = {load_node()};
  p.nodes.push_back({.name = "embed",
                     .inputs = {"load"},
                     .scope = engine::kDataset,
                     .params = {"watermark.", "cho."},
                     .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
                       const Mesh& m = in.get<Dataset>("load").mesh;
                       ChoEmbedded e;
                       e.key = watermark_key(c.params);
                       e.payload = watermark_payload(c.params);
                       e.options.bins = static_cast<int>(e.payload.size());
                       e.options.iterations = static_cast<int>(c.params.integer("cho.iterations"));
                       e.calibration = cho::calibrate_strength(m, e.key, e.payload, c.params.number("cho.mrms"), e.options);
                       e.options.strength = e.calibration.strength;
                       e.mesh = cho::embed(m, e.key, e.payload, e.options);
                       const auto d = metrics::surface_distance(m, e.mesh);
                       e.hausdorff_percent = d.hausdorff_diag;
                       double mx = 0;
                       for (std::size_t v = 0; v < m.nv(); ++v) mx = std::max(mx, (e.mesh.V[v] - m.V[v]).norm());
                       e.max_displacement_percent = 100 * mx / d.diag;
                       return e;
                     }),
                     .cost = 10.0});
  p.nodes.push_back(attack_node("embed", [](const NodeInputs& in) -> const Mesh& { return in.get<ChoEmbedded>("embed").mesh; }));
  p.nodes.push_back({.name = "detect",
                     .inputs = {"embed", "attack"},
                     .scope = engine::kNone,
                     .run = engine::typed([](const NodeContext&, const NodeInputs& in) {
                       const auto& e = in.get<ChoEmbedded>("embed");
                       return cho::detect(in.get<attacks::AttackResult>("attack").mesh, e.key, e.options);
                     })});
  p.result_inputs = {"load", "embed", "attack", "detect"};
  p.columns = {"ber", "recovered", "cho_strength", "mrms_diag", "hausdorff_diag", "max_displacement_diag", "vertices_in", "vertices_out"};
  p.row = [](const NodeContext&, const NodeInputs& in) {
    const auto& e = in.get<ChoEmbedded>("embed");
    const double ber = cho::bit_error_rate(in.get<cho::ChoDetection>("detect").bits, e.payload);
    using engine::format_number;
    std::map<std::string, std::string> row{{"ber", format_number(ber)},
                                           {"recovered", ber == 0.0 ? "1" : "0"},
                                           {"cho_strength", format_number(e.calibration.strength)}};
    add_distortion_cells(row, in, e.calibration.mrms_percent, e.hausdorff_percent, e.max_displacement_percent);
    return row;
  };
  add_robustness_tables(p, "fig8_15");
  return p;
}

}  // namespace umbi::app
