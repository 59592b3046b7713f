#include "pipelines/umbilic_nodes.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace umbi::app {

using engine::Kind;
using engine::NodeContext;
using engine::NodeInputs;
using engine::ParamSpec;

std::vector<ParamSpec> umbilic_params(const umbilics::UmbilicsOptions& d) {
  return {
      {"curvature.scales", Kind::number_list, curvature::CurvatureOptions::default_scales(),
       "radii of the normal-cycle ball, % of the bounding-box diagonal (default: t*2^i*0.01, i=1..5, t=1,10,100)", 1e-6, 100.0, {}},
      {"curvature.sample_spacing", Kind::number, d.curvature.sampling.spacing,
       d.curvature.sampling.spacing < 0
           ? "band-limited large scales: exact samples this fraction of the radius apart, the rest interpolated (0 = exact at every vertex; "
             "-1 = the patches': 1/8 for the disks, exact for the curved triangles)"
           : "band-limited large scales: exact samples this fraction of the radius apart, the rest interpolated (0 = exact at every vertex)",
       std::min(0.0, d.curvature.sampling.spacing), 1.0, {}},
      {"filter.steps", Kind::integer, static_cast<long long>(d.filter.steps), "tensor filtering steps (eq. 8.16; Fig 8.6 uses 2)", 0.0, 100.0, {}},
      {"filter.nu", Kind::number, d.filter.nu, "smoothing weight nu of eq. 8.16", 0.0, 10.0, {}},
      {"umbilics.match", Kind::number, d.select.match_percent,
       "matching distance between scales and for repeatability, % of the diagonal", 1e-6, 100.0, {}},
      {"umbilics.match_edges", Kind::number, d.select.match_edges,
       "lower bound of the matching distance, in mean edge lengths (coarse meshes)", 0.0, 1000.0, {}},
      {"umbilics.min_score", Kind::integer, static_cast<long long>(d.select.min_score), "minimum multi-scale score kept", 1.0, 1000.0, {}},
      {"umbilics.score_slack", Kind::integer, static_cast<long long>(d.select.score_slack),
       "keep scores >= best - slack (the most robust)", 0.0, 1000.0, {}},
      {"umbilics.nms", Kind::number, d.select.nms_percent, "non-maximum suppression neighbourhood N, % of the diagonal", 0.0, 100.0, {}},
      {"umbilics.candidate_min_edges", Kind::number, d.select.candidate_min_edges,
       "smallest scale whose umbilics are candidates, in mean edge lengths", 0.0, 1000.0, {}},
      {"umbilics.candidate_min", Kind::number, d.select.candidate_min_percent,
       "smallest scale whose umbilics are candidates, % of the diagonal (beside candidate_min_edges)", 0.0, 100.0, {}},
      {"umbilics.candidate_max", Kind::number, std::min(d.select.candidate_max_percent, 100.0),
       "largest scale whose umbilics are candidates, % of the diagonal", 0.0, 100.0, {}},
      {"umbilics.vote_min_edges", Kind::number, d.select.vote_min_edges,
       "smallest scale that votes in the multi-scale score, in mean edge lengths", 0.0, 1000.0, {}},
      {"umbilics.vote_min", Kind::number, d.select.vote_min_percent,
       "smallest scale that votes in the multi-scale score, % of the diagonal", 0.0, 100.0, {}},
      {"umbilics.rank_by_score", Kind::boolean, d.select.rank_by_score,
       "non-maximum suppression order: score then |H| (true) or |H| only (false, the chapter's literal rule)", {}, {}, {}},
      {"umbilics.track_down", Kind::boolean, d.select.track_down,
       "move each selected point down the candidate scales to the finest one that still shows it (false: keep the NMS winner's scale)", {}, {}, {}},
      {"umbilics.max_selected", Kind::integer, static_cast<long long>(d.select.max_selected),
       "cap on the number of selected umbilics, first in NMS order (0 = none)", 0.0, 1e6, {}},
      {"umbilics.refine_edges", Kind::number, d.select.refine_edges,
       "radius of the final sub-vertex polynomial fit, mean edge lengths (0 = off)", 0.0, 100.0, {}},
      {"umbilics.refine_noisy_max_ratio", Kind::number, d.select.refine_noisy_max_ratio,
       "on noisy meshes the larger fit is kept only if its residual is at most this times the smaller one's (0 = always)",
       0.0, 1000.0, {}},
  };
}

curvature::SamplingOptions sampling_options(const engine::ParamSet& p) {
  curvature::SamplingOptions o;
  o.spacing = p.number("curvature.sample_spacing");
  return o;
}

curvature::FilterOptions filter_options(const engine::ParamSet& p) {
  curvature::FilterOptions o;
  o.steps = static_cast<int>(p.integer("filter.steps"));
  o.nu = p.number("filter.nu");
  return o;
}

umbilics::SelectOptions select_options(const engine::ParamSet& p) {
  umbilics::SelectOptions o;
  o.match_percent = p.number("umbilics.match");
  o.match_edges = p.number("umbilics.match_edges");
  o.min_score = static_cast<int>(p.integer("umbilics.min_score"));
  o.score_slack = static_cast<int>(p.integer("umbilics.score_slack"));
  o.nms_percent = p.number("umbilics.nms");
  o.candidate_min_edges = p.number("umbilics.candidate_min_edges");
  o.refine_edges = p.number("umbilics.refine_edges");
  o.refine_noisy_max_ratio = p.number("umbilics.refine_noisy_max_ratio");
  o.candidate_max_percent = p.number("umbilics.candidate_max");
  o.candidate_min_percent = p.number("umbilics.candidate_min");
  o.vote_min_edges = p.number("umbilics.vote_min_edges");
  o.vote_min_percent = p.number("umbilics.vote_min");
  o.rank_by_score = p.boolean("umbilics.rank_by_score");
  o.max_selected = static_cast<int>(p.integer("umbilics.max_selected"));
  o.track_down = p.boolean("umbilics.track_down");
  return o;
}

umbilics::UmbilicsOptions umbilic_options(const engine::ParamSet& p) {
  umbilics::UmbilicsOptions o;
  o.curvature.scales_percent = p.list("curvature.scales");
  o.curvature.sampling = sampling_options(p);
  o.filter = filter_options(p);
  o.select = select_options(p);
  return o;
}

PreparedMesh prepare_mesh(const Mesh& m) {
  PreparedMesh p;
  auto canonical = std::make_shared<CanonicalMesh>(canonical_order(m));
  p.mesh = std::make_shared<const Mesh>(std::move(canonical->mesh));
  canonical->mesh = Mesh{};
  p.order = std::move(canonical);
  p.topology = std::make_shared<const Topology>(Topology::build(*p.mesh));
  p.euler = summarize_topology(*p.mesh, *p.topology).euler_characteristic;
  p.estimator = std::make_shared<const curvature::MultiScaleEstimator>(*p.mesh, *p.topology);
  p.diagonal = p.estimator->diagonal();
  return p;
}

std::vector<umbilics::Umbilic> in_input_order(const PreparedMesh& pm, std::vector<umbilics::Umbilic> u) {
  return umbilics::from_canonical(*pm.order, std::move(u));
}

std::vector<umbilics::ScaleUmbilics> in_input_order(const PreparedMesh& pm, std::vector<umbilics::ScaleUmbilics> s) {
  for (auto& x : s) {
    x.raw = in_input_order(pm, std::move(x.raw));
    x.simplified = in_input_order(pm, std::move(x.simplified));
  }
  return s;
}

double SelectedUmbilics::max_abs_residual() const {
  double r = 0;
  for (const auto& s : scales) r = std::max(r, std::abs(s.residual));
  return r;
}

std::vector<engine::NodeDecl> umbilic_nodes(const std::string& prefix, const std::string& input, unsigned scope,
                                            std::function<const Mesh&(const NodeInputs&)> mesh_of, bool selection_only,
                                            SamplingOf sampling, std::vector<std::string> sampling_keys) {
  const std::string prep = prefix + "prep", scale = prefix + "scale", select = prefix + "select";
  std::vector<std::string> scale_keys = selection_only ? std::vector<std::string>{"curvature.", "filter.", "umbilics."}
                                                       : std::vector<std::string>{"curvature.", "filter."};
  scale_keys.insert(scale_keys.end(), sampling_keys.begin(), sampling_keys.end());
  return {
      {.name = prep,
       .inputs = {input},
       .scope = engine::kNone,
       .run = engine::typed([mesh_of](const NodeContext&, const NodeInputs& in) { return prepare_mesh(mesh_of(in)); }),
       .cost = 2.0},
      // One node per (mesh, scale), as §8.2.4's scales are independent given the shared hierarchy.
      {.name = scale,
       .inputs = {prep},
       .scope = engine::kNone,
       .params = scale_keys,
       .replicas = [](const engine::ParamSet& p) { return static_cast<int>(p.list("curvature.scales").size()); },
       .run = engine::typed([prep, selection_only, sampling](const NodeContext& c, const NodeInputs& in) {
         const auto& pm = in.get<PreparedMesh>(prep);
         const double pct = c.params.list("curvature.scales")[static_cast<std::size_t>(c.replica)];
         std::optional<umbilics::SelectionScales> only;
         if (selection_only) only.emplace(*pm.mesh, select_options(c.params));
         return umbilics::umbilics_at_scale(*pm.mesh, *pm.topology, *pm.estimator, pct, sampling(c.params), filter_options(c.params),
                                            umbilics::DetectOptions{}, pm.euler, only ? &*only : nullptr);
       }),
       .cost = 3.0},
      {.name = select,
       .inputs = {prep, scale},
       .scope = engine::kNone,
       .params = {"umbilics."},
       .run = engine::typed([prep, scale](const NodeContext& c, const NodeInputs& in) {
         const auto& pm = in.get<PreparedMesh>(prep);
         SelectedUmbilics r;
         for (const auto* s : in.all<umbilics::ScaleUmbilics>(scale)) r.scales.push_back(*s);
         r.selected = umbilics::select_robust(*pm.mesh, r.scales, select_options(c.params));
         r.diagonal = pm.diagonal;
         return r;
       })},
  };
}

}  // namespace umbi::app
