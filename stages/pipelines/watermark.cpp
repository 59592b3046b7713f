// Pipeline `watermark` (Fig 8.15): embed once per dataset and watermark setting (a shared artefact) → attack →
// blind detection (the attacked mesh's umbilics as one node per scale, then partition, remesh, read, vote)
// → bit error rate. fig8_15.csv: per model and attack, the largest strength at which the payload is recovered
// exactly; fig8_15_ber10.csv: the same with BER ≤ watermark.ber_threshold.
#include "engine/runner.hpp"
#include "engine/tables.hpp"
#include "pipelines/nodes.hpp"
#include "pipelines/pipelines.hpp"
#include "pipelines/umbilic_nodes.hpp"
#include "pipelines/watermark_params.hpp"

#include <filesystem>

namespace umbi::app {

using engine::NodeContext;
using engine::NodeInputs;

namespace {

// Mark-specific state shared by every attack of one embedding.
struct Embedded {
  watermark::Embedding e;
  std::uint64_t key = 0;
};

}  // namespace

void add_robustness_tables(engine::PipelineDecl& p, const std::string& stem) {
  p.tables = [stem](const engine::Experiment& x, const std::vector<engine::CellRecord>& recs, const std::string& out) {
    engine::ThresholdTableOptions to;
    to.label = attack_label;
    to.descending = [](const std::string& t) { return t == "quantization"; };
    to.passes = [](const engine::CellRecord& r) { return r.values.at("recovered") == "1"; };
    engine::write_file_atomic(out + "/" + stem + ".csv", engine::threshold_table(x, recs, to).to_csv());
    to.passes = [](const engine::CellRecord& r) {
      return std::stod(r.values.at("ber")) <= r.cell->parameters.number("watermark.ber_threshold");
    };
    engine::write_file_atomic(out + "/" + stem + "_ber10.csv", engine::threshold_table(x, recs, to).to_csv());
  };
}

void add_distortion_cells(std::map<std::string, std::string>& row, const NodeInputs& in, double mrms, double hausdorff,
                          double max_displacement) {
  row["mrms_diag"] = engine::format_number(mrms);
  row["hausdorff_diag"] = engine::format_number(hausdorff);
  row["max_displacement_diag"] = engine::format_number(max_displacement);
  row["vertices_in"] = std::to_string(in.get<Dataset>("load").mesh.nv());
  row["vertices_out"] = std::to_string(in.get<attacks::AttackResult>("attack").mesh.nv());
}

engine::ParamSpec ber_threshold_param() {
  return {"watermark.ber_threshold", engine::Kind::number, 0.1, "BER a cell may reach in the second table (fig8_15_ber10.csv)", 0.0, 1.0, {}};
}

engine::PipelineDecl watermark_pipeline() {
  engine::PipelineDecl p;
  p.name = "watermark";
  p.doc = "Fig 8.15: blind spectral watermark per umbilic patch, bit error rate after each attack";
  p.parameters = umbilic_params(watermark::WatermarkOptions{}.features);
  for (auto& s : watermark_params()) p.parameters.push_back(std::move(s));
  p.parameters.push_back(ber_threshold_param());
  const std::vector<std::string> scheme_params = {"watermark.", "partition."};
  // The detector re-runs the selection for its alternative seed sets (watermark.hypotheses).
  std::vector<std::string> detect_params = scheme_params;
  detect_params.push_back("umbilics.");
  std::vector<std::string> embed_params = {"curvature.", "filter.", "umbilics."};
  embed_params.insert(embed_params.end(), scheme_params.begin(), scheme_params.end());
  p.nodes = {load_node()};
  p.nodes.push_back({.name = "embed",
                     .inputs = {"load"},
                     .scope = engine::kDataset,
                     .params = embed_params,
                     .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
                       auto o = watermark_options(c.params);
                       o.features = umbilic_options(c.params);
                       Embedded e;
                       e.key = watermark_key(c.params);
                       e.e = watermark::embed(in.get<Dataset>("load").mesh, e.key, watermark_payload(c.params), o);
                       return e;
                     }),
                     .cost = 60.0});
  auto marked = [](const NodeInputs& in) -> const Mesh& { return in.get<Embedded>("embed").e.mesh; };
  p.nodes.push_back(attack_node("embed", marked));
  // The detector's seeds come from the smoothed copy of the attacked mesh (watermark::sync_surface), exactly as
  // watermark::detect finds them; same connectivity, so they refer to the attacked mesh's faces.
  p.nodes.push_back({.name = "att_smooth",
                     .inputs = {"attack"},
                     .scope = engine::kAttack,
                     .params = sync_surface_keys(),
                     .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
                       watermark::WatermarkOptions o;  // λ, μ and the fairing steps: the scheme's
                       set_sync_surface_options(c.params, o);
                       return watermark::sync_surface(in.get<attacks::AttackResult>("attack").mesh, o);
                     }),
                     .cost = 0.5});
  auto smoothed = [](const NodeInputs& in) -> const Mesh& { return in.get<Mesh>("att_smooth"); };
  // The scale nodes sample as watermark::detect does (watermark::seed_sampling: the patches decide).
  const auto seed_sampling = [](const engine::ParamSet& p) {
    watermark::WatermarkOptions o;
    o.features.curvature.sampling = sampling_options(p);
    o.patches = patches_option(p);
    return watermark::seed_sampling(o);
  };
  for (auto& n : umbilic_nodes("att_", "att_smooth", engine::kAttack, smoothed, /*selection_only=*/true, seed_sampling, {"watermark.patches"}))
    p.nodes.push_back(std::move(n));
  p.nodes.push_back({.name = "detect",
                     .inputs = {"embed", "attack", "att_prep", "att_select"},
                     .scope = engine::kNone,
                     .params = detect_params,
                     .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
                       const auto& e = in.get<Embedded>("embed");
                       const auto& pm = in.get<PreparedMesh>("att_prep");
                       const auto& sel = in.get<SelectedUmbilics>("att_select");
                       const auto o = watermark_options(c.params);
                       std::vector<std::vector<umbilics::Umbilic>> sets;
                       if (o.hypotheses > 0)  // the scales are in the prepared (canonical) order, as the selection
                         sets = umbilics::select_hypotheses(*pm.mesh, sel.scales, select_options(c.params), o.hypotheses);
                       else
                         sets.push_back(sel.selected);
                       for (auto& s : sets) s = in_input_order(pm, std::move(s));
                       return watermark::detect_with_seeds(in.get<attacks::AttackResult>("attack").mesh, sets, e.key, o,
                                                           &e.e.payload);
                     }),
                     .cost = 10.0});
  p.result_inputs = {"load", "embed", "attack", "detect"};
  p.columns = {"ber", "recovered", "detected", "agreement", "hypotheses", "patches", "patches_exact", "seeds", "embed_seeds", "embed_patches",
               "embed_rounds", "embed_ber", "mrms_diag", "hausdorff_diag", "max_displacement_diag", "vertices_in", "vertices_out"};
  p.row = [](const NodeContext&, const NodeInputs& in) {
    const auto& e = in.get<Embedded>("embed").e;
    const auto& d = in.get<watermark::Detection>("detect");
    std::size_t exact = 0;
    for (const auto& pr : d.patches) exact += pr.ber == 0.0;
    using engine::format_number;
    std::map<std::string, std::string> row{
        {"ber", format_number(d.ber)},
        {"recovered", d.recovered ? "1" : "0"},
        {"detected", d.detected ? "1" : "0"},
        {"agreement", format_number(d.agreement)},
        {"hypotheses", std::to_string(d.hypotheses)},
        {"patches", std::to_string(d.patches.size())},
        {"patches_exact", std::to_string(exact)},
        {"seeds", std::to_string(d.seeds)},
        {"embed_seeds", std::to_string(e.seeds)},
        {"embed_patches", std::to_string(e.patches)},
        {"embed_rounds", std::to_string(e.rounds)},
        {"embed_ber", format_number(e.check.ber)}};
    add_distortion_cells(row, in, e.mrms_percent, e.hausdorff_percent, e.max_displacement_percent);
    return row;
  };
  add_robustness_tables(p, "fig8_15");
  return p;
}

}  // namespace umbi::app
