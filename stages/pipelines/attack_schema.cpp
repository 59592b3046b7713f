#include "pipelines/attack_schema.hpp"

namespace umbi::app {

using engine::Kind;
using engine::ParamSpec;

const std::vector<engine::AttackSchema>& attack_schemas() {
  static const std::vector<engine::AttackSchema> s = [] {
    auto num = [](const char* n, double def, std::optional<double> lo, std::optional<double> hi, const char* doc) {
      ParamSpec p;
      p.name = n;
      p.kind = Kind::number;
      p.fallback = def;
      p.min = lo;
      p.max = hi;
      p.doc = doc;
      return p;
    };
    auto integer = [](const char* n, long long def, double lo, double hi, const char* doc) {
      ParamSpec p;
      p.name = n;
      p.kind = Kind::integer;
      p.fallback = def;
      p.min = lo;
      p.max = hi;
      p.doc = doc;
      return p;
    };
    auto choice = [](const char* n, const char* def, std::vector<std::string> c, const char* doc) {
      ParamSpec p;
      p.name = n;
      p.kind = Kind::string;
      p.fallback = std::string(def);
      p.choices = std::move(c);
      p.doc = doc;
      return p;
    };
    std::vector<engine::AttackSchema> v;
    v.push_back({"none", "", {}, "no attack: the baseline"});
    v.push_back({"noise", "strength",
                 {num("strength", 0.1, 0.0, std::nullopt, "amplitude a of uniform noise in [-a, a] per coordinate, % of relative_to"),
                  choice("relative_to", "diagonal", {"diagonal", "mean_edge"}, "unit of strength: bounding-box diagonal (paper) or mean edge (benchmark)")},
                 "uniform additive noise"});
    v.push_back({"smoothing", "iterations",
                 {integer("iterations", 10, 0, 100000, "Laplacian sweeps"),
                  num("lambda", 0.1, 0.0, 1.0, "umbrella step lambda"),
                  num("taubin_mu", 0.0, -1.0, 0.0, "Taubin mu step (0 = plain Laplacian, -0.53 typical)")},
                 "umbrella Laplacian smoothing (Jacobi)"});
    v.push_back({"decimation", "strength",
                 {num("strength", 15.0, 0.0, 99.0, "% of vertices removed"),
                  num("max_normal_deviation", 60.0, 1e-6, 180.0, "degrees a face normal may turn per collapse"),
                  num("max_aspect_ratio", 10.0, std::nullopt, std::nullopt, "aspect-ratio limit of new triangles (<= 0: off)")},
                 "quadric edge-collapse decimation"});
    v.push_back({"subdivision", "iterations",
                 {integer("iterations", 1, 0, 6, "1-to-4 refinements"), choice("scheme", "loop", {"loop", "midpoint"}, "subdivision scheme")},
                 "uniform subdivision"});
    v.push_back({"rst", "",
                 {num("scale_min", 0.5, 1e-6, std::nullopt, "smallest scale factor"),
                  num("scale_max", 2.0, 1e-6, std::nullopt, "largest scale factor"),
                  num("translation", 1.0, 0.0, std::nullopt, "translation range per axis, in diagonals")},
                 "random rotation, uniform scale and translation"});
    v.push_back({"cropping", "strength",
                 {num("strength", 10.0, 0.0, 99.0, "% of the surface area cut off"),
                  choice("axis", "random", {"x", "y", "z", "random"}, "normal of the cutting plane"),
                  choice("side", "random", {"high", "low", "random"}, "which side is removed")},
                 "plane cut"});
    v.push_back({"quantization", "bits", {integer("bits", 10, 1, 30, "bits per coordinate on the bounding-box grid")}, "coordinate quantization"});
    v.push_back({"reorder", "", {}, "random permutation of vertices and faces"});
    return v;
  }();
  return s;
}

attacks::AttackOptions to_attack_options(const engine::AttackInstance& a) {
  attacks::AttackOptions o;
  o.type = a.type;
  const auto& p = a.params;
  if (!a.param.empty()) o.strength = p.number(a.param);
  if (a.type == "noise") o.relative_to = p.string("relative_to");
  if (a.type == "smoothing") {
    o.lambda = p.number("lambda");
    o.taubin_mu = p.number("taubin_mu");
  }
  if (a.type == "decimation") {
    o.max_normal_deviation = p.number("max_normal_deviation");
    o.max_aspect_ratio = p.number("max_aspect_ratio");
  }
  if (a.type == "subdivision") o.scheme = p.string("scheme");
  if (a.type == "rst") {
    o.scale_min = p.number("scale_min");
    o.scale_max = p.number("scale_max");
    o.translation = p.number("translation");
  }
  if (a.type == "cropping") {
    o.axis = p.string("axis");
    o.side = p.string("side");
  }
  return o;
}

}  // namespace umbi::app
