#pragma once
// The robust-umbilics chain of §8.2 as task-graph nodes: prepare (topology + neighbourhood hierarchy, once per
// mesh) → one node per curvature scale (eq. 8.4 → filter 8.16 → detection 8.6–8.14) → multi-scale selection.
// Declared once here and instantiated for the original and the attacked mesh (and, later, the detector).
#include "curvature/curvature.hpp"
#include "engine/pipeline.hpp"
#include "umbilics/umbilics.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace umbi::app {

// The parameters of the chain (curvature.scales, filter.steps, filter.nu, umbilics.*), with the defaults of
// `d` (the watermark's seeds use other defaults than Fig 8.14's feature points).
std::vector<engine::ParamSpec> umbilic_params(const umbilics::UmbilicsOptions& d = {});
// The stage options from a parameter set holding umbilic_params() (each reads only its own group).
umbilics::UmbilicsOptions umbilic_options(const engine::ParamSet& p);
curvature::SamplingOptions sampling_options(const engine::ParamSet& p);  // curvature.sample_spacing
curvature::FilterOptions filter_options(const engine::ParamSet& p);  // filter.*
umbilics::SelectOptions select_options(const engine::ParamSet& p);   // umbilics.*

// Per-mesh state shared by the scale nodes. The chain runs on the mesh in canonical order (mesh.hpp:
// canonical_order), so that its results do not depend on the input's vertex and face order at all.
struct PreparedMesh {
  std::shared_ptr<const Mesh> mesh;  // canonical order
  std::shared_ptr<const CanonicalMesh> order;
  std::shared_ptr<const Topology> topology;
  std::shared_ptr<const curvature::MultiScaleEstimator> estimator;
  long euler = 0;
  double diagonal = 0;
};
PreparedMesh prepare_mesh(const Mesh& m);
// Umbilics of the chain with their triangle and barycentric coordinates in the input mesh's order.
std::vector<umbilics::Umbilic> in_input_order(const PreparedMesh& pm, std::vector<umbilics::Umbilic> u);
std::vector<umbilics::ScaleUmbilics> in_input_order(const PreparedMesh& pm, std::vector<umbilics::ScaleUmbilics> s);

struct SelectedUmbilics {
  std::vector<umbilics::ScaleUmbilics> scales;
  std::vector<umbilics::Umbilic> selected;
  double diagonal = 0;
  double max_abs_residual() const;
};

// Nodes "<prefix>prep", "<prefix>scale" (replicated per scale) and "<prefix>select". `mesh_of` extracts the
// mesh from the input node's artefact. selection_only: the scale nodes that cannot change the selection
// (umbilics::SelectionScales) return at once, `skipped` (the watermark's detector needs the selection only;
// Fig 8.14's chain writes every scale). sampling: how the scale nodes evaluate the large scales, from their
// parameters (the watermark's depends on its patches, whose key `sampling_keys` then adds to the scale nodes').
using SamplingOf = std::function<curvature::SamplingOptions(const engine::ParamSet&)>;
std::vector<engine::NodeDecl> umbilic_nodes(const std::string& prefix, const std::string& input, unsigned scope,
                                            std::function<const Mesh&(const engine::NodeInputs&)> mesh_of,
                                            bool selection_only = false, SamplingOf sampling = sampling_options,
                                            std::vector<std::string> sampling_keys = {});

}  // namespace umbi::app
