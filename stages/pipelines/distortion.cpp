// Pipeline `distortion`: dataset → attack → surface distance to the original (METRO-style MRMS, Hausdorff).
#include "attacks/attacks.hpp"
#include "metrics/metrics.hpp"
#include "pipelines/attack_schema.hpp"
#include "pipelines/datasets.hpp"
#include "pipelines/nodes.hpp"
#include "pipelines/pipelines.hpp"

namespace umbi::app {

using engine::NodeContext;
using engine::NodeInputs;

engine::PipelineDecl distortion_pipeline() {
  engine::PipelineDecl p;
  p.name = "distortion";
  p.doc = "attack each dataset and measure the symmetric surface distance to the original";
  p.parameters = {metrics_samples_param()};
  p.nodes = {load_node(), attack_node("load"), distance_node()};
  p.result_inputs = {"load", "attack", "distance"};
  p.columns = {"rms_diag", "hausdorff_diag", "vertices_in", "vertices_out", "faces_in", "faces_out"};
  p.row = [](const NodeContext&, const NodeInputs& in) {
    const auto& d = in.get<Dataset>("load");
    const auto& a = in.get<attacks::AttackResult>("attack");
    const auto& m = in.get<metrics::DistanceResult>("distance");
    return std::map<std::string, std::string>{{"rms_diag", engine::format_number(m.rms_diag)},
                                              {"hausdorff_diag", engine::format_number(m.hausdorff_diag)},
                                              {"vertices_in", std::to_string(d.mesh.nv())},
                                              {"vertices_out", std::to_string(a.mesh.nv())},
                                              {"faces_in", std::to_string(d.mesh.nf())},
                                              {"faces_out", std::to_string(a.mesh.nf())}};
  };
  return p;
}

}  // namespace umbi::app
