// Pipeline `features` (Fig 8.14): selected umbilics of the original → attack → selected umbilics of the
// attacked mesh → repeatability. The original's chain is shared by every attack of a dataset.
#include "engine/runner.hpp"
#include "engine/tables.hpp"
#include "pipelines/attack_schema.hpp"
#include "pipelines/nodes.hpp"
#include "pipelines/pipelines.hpp"
#include "pipelines/umbilic_nodes.hpp"

#include <filesystem>

namespace umbi::app {

using engine::NodeContext;
using engine::NodeInputs;

std::string attack_label(const std::string& type) {
  if (type == "noise") return "noise (% diag)";
  if (type == "smoothing") return "smoothing (iterations)";
  if (type == "decimation") return "decimation (% vertices)";
  if (type == "subdivision") return "subdivision (iterations)";
  if (type == "cropping") return "cropping (% area)";
  if (type == "quantization") return "quantization (bits)";
  if (type == "rst") return "RST";
  return type;
}

engine::PipelineDecl features_pipeline() {
  engine::PipelineDecl p;
  p.name = "features";
  p.doc = "Fig 8.14: repeatability of the selected umbilics under each attack";
  p.parameters = umbilic_params();
  p.parameters.push_back({"features.threshold", engine::Kind::number, 0.75,
                          "repeatability a cell needs to count as robust in fig8_14.csv", 0.0, 1.0, {}});
  auto mesh_of_load = [](const NodeInputs& in) -> const Mesh& { return in.get<Dataset>("load").mesh; };
  auto mesh_of_attack = [](const NodeInputs& in) -> const Mesh& { return in.get<attacks::AttackResult>("attack").mesh; };
  p.parameters.push_back(metrics_samples_param());
  p.nodes = {load_node(), attack_node("load"), distance_node()};
  for (auto& n : umbilic_nodes("orig_", "load", engine::kDataset, mesh_of_load)) p.nodes.push_back(std::move(n));
  for (auto& n : umbilic_nodes("att_", "attack", engine::kAttack, mesh_of_attack)) p.nodes.push_back(std::move(n));
  // What a user opens in MeshLab: the original's selected umbilics and its curvature index (Fig 8.2).
  p.nodes.push_back(
      {.name = "export",
       .inputs = {"orig_prep", "orig_select"},
       .scope = engine::kDataset,
       .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
         const auto& pm = in.get<PreparedMesh>("orig_prep");
         const auto& sel = in.get<SelectedUmbilics>("orig_select");
         const auto dir = std::filesystem::path(engine::output_folder(*c.experiment, *c.settings)) / "artefacts" /
                          (c.dataset->name + "-" + c.key.substr(0, 6));
         std::filesystem::create_directories(dir);
         umbilics::write_umbilics_csv((dir / "umbilics.csv").string(), in_input_order(pm, sel.selected));
         umbilics::write_umbilics_raw_csv((dir / "umbilics_raw.csv").string(), in_input_order(pm, sel.scales));
         umbilics::write_umbilics_ply((dir / "umbilics.ply").string(), sel.selected);
         const auto field = pm.estimator->at_radius(0.01 * pm.diagonal);
         umbilics::write_curvature_index_ply((dir / "curvature_index.ply").string(), *pm.mesh, field);
         return dir.string();
       })});
  p.result_inputs = {"load", "attack", "distance", "orig_select", "att_select", "export"};
  p.columns = {"repeatability", "umbilics_original", "umbilics_attacked", "ph_residual_original", "ph_residual_attacked",
               "rms_diag", "hausdorff_diag", "vertices_in", "vertices_out"};
  p.row = [](const NodeContext& c, const NodeInputs& in) {
    const auto& o = in.get<SelectedUmbilics>("orig_select");
    const auto& a = in.get<SelectedUmbilics>("att_select");
    const auto& atk = in.get<attacks::AttackResult>("attack");
    std::function<Vec3(const Vec3&)> map;
    if (atk.transform) map = [T = *atk.transform](const Vec3& x) { return T.apply(x); };
    // The same matching distance as between scales (select_robust): % of the diagonal, at least
    // umbilics.match_edges mean edges of the original.
    const double match = std::max(c.params.number("umbilics.match") / 100.0 * a.diagonal,
                                  c.params.number("umbilics.match_edges") * mean_edge_length(in.get<Dataset>("load").mesh));
    const double rep = umbilics::repeatability(o.selected, a.selected, match, map);
    return std::map<std::string, std::string>{{"repeatability", engine::format_number(rep)},
                                              {"umbilics_original", std::to_string(o.selected.size())},
                                              {"umbilics_attacked", std::to_string(a.selected.size())},
                                              {"ph_residual_original", engine::format_number(o.max_abs_residual())},
                                              {"ph_residual_attacked", engine::format_number(a.max_abs_residual())},
                                              {"rms_diag", engine::format_number(in.get<metrics::DistanceResult>("distance").rms_diag)},
                                              {"hausdorff_diag", engine::format_number(in.get<metrics::DistanceResult>("distance").hausdorff_diag)},
                                              {"vertices_in", std::to_string(in.get<Dataset>("load").mesh.nv())},
                                              {"vertices_out", std::to_string(atk.mesh.nv())}};
  };
  p.tables = [](const engine::Experiment& x, const std::vector<engine::CellRecord>& recs, const std::string& out) {
    engine::ThresholdTableOptions to;
    to.passes = [](const engine::CellRecord& r) {
      return std::stod(r.values.at("repeatability")) >= r.cell->parameters.number("features.threshold");
    };
    to.label = attack_label;
    to.descending = [](const std::string& t) { return t == "quantization"; };
    engine::write_file_atomic(out + "/fig8_14.csv", engine::threshold_table(x, recs, to).to_csv());
  };
  return p;
}

}  // namespace umbi::app
