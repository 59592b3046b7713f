#include "pipelines/datasets.hpp"

#include "engine/params.hpp"
#include "engine/runner.hpp"

namespace umbi::app {

using engine::ConfigNode;
using engine::format_number;

synthetic::SurfaceOptions read_surface(const ConfigNode& n) {
  if (!n.is_map()) n.fail("synthetic expects a map like {shape: ellipsoid, axes: [3, 2, 1], vertices: 10000}");
  synthetic::SurfaceOptions o;
  auto shape = n.required("shape");
  try {
    o.shape = synthetic::parse_shape(shape.as_string());
  } catch (const std::invalid_argument& e) {
    shape.fail(e.what());
  }
  auto positive = [](const ConfigNode& c) {
    const double v = c.as_double();
    if (!(v > 0)) c.fail("must be > 0");
    return v;
  };
  using synthetic::Shape;
  switch (o.shape) {
    case Shape::sphere:
      if (n.has("radius")) o.radius = positive(n["radius"]);
      break;
    case Shape::ellipsoid:
      if (n.has("axes")) {
        auto a = n["axes"];
        const auto v = a.as_double_list();
        if (v.size() != 3) a.fail("axes expects three semi-axes [a, b, c]");
        for (double x : v)
          if (!(x > 0)) a.fail("semi-axes must be > 0");
        o.axes = Vec3(v[0], v[1], v[2]);
      }
      break;
    case Shape::torus:
      if (n.has("radii")) {
        auto a = n["radii"];
        const auto v = a.as_double_list();
        if (v.size() != 2) a.fail("radii expects [R, r] (centre-to-tube, tube)");
        if (!(v[1] > 0) || !(v[0] > v[1])) a.fail("radii need R > r > 0 (a ring torus)");
        o.torus_R = v[0];
        o.torus_r = v[1];
      }
      break;
    case Shape::blob:
      if (n.has("seed")) o.blob_seed = static_cast<std::uint64_t>(n["seed"].as_int());
      break;
    case Shape::cylinder:
      if (n.has("radius")) o.radius = positive(n["radius"]);
      if (n.has("height")) o.height = positive(n["height"]);
      break;
    case Shape::plane:
      if (n.has("size")) o.size = positive(n["size"]);
      break;
  }
  if (n.has("vertices")) {
    auto v = n["vertices"];
    const long long k = v.as_int();
    if (k < 12 || k > 20000000) v.fail("vertices must be between 12 and 20000000");
    o.vertices = static_cast<int>(k);
  }
  if (n.has("sampling")) {
    auto s = n["sampling"];
    const std::string t = s.as_string();
    if (t == "regular") o.sampling = synthetic::Sampling::regular;
    else if (t == "jittered") o.sampling = synthetic::Sampling::jittered;
    else s.fail("sampling must be regular or jittered, got '" + t + "'");
  }
  if (n.has("jitter_seed")) o.jitter_seed = static_cast<std::uint64_t>(n["jitter_seed"].as_int());
  if (n.has("jitter")) {
    auto j = n["jitter"];
    o.jitter = j.as_double();
    if (o.jitter < 0 || o.jitter > 0.5) j.fail("jitter is in edge lengths, within [0, 0.5]");
  }
  n.report_unused();
  return o;
}

std::string surface_identity(const synthetic::SurfaceOptions& o) {
  std::string s = std::string("synthetic:") + synthetic::shape_name(o.shape);
  using synthetic::Shape;
  switch (o.shape) {
    case Shape::sphere: s += "|r=" + format_number(o.radius); break;
    case Shape::ellipsoid:
      s += "|axes=" + format_number(o.axes.x()) + "," + format_number(o.axes.y()) + "," + format_number(o.axes.z());
      break;
    case Shape::torus: s += "|R=" + format_number(o.torus_R) + "|r=" + format_number(o.torus_r); break;
    case Shape::blob: s += "|seed=" + std::to_string(o.blob_seed); break;
    case Shape::cylinder: s += "|r=" + format_number(o.radius) + "|h=" + format_number(o.height); break;
    case Shape::plane: s += "|size=" + format_number(o.size); break;
  }
  s += "|n=" + std::to_string(o.vertices);
  if (o.sampling == synthetic::Sampling::jittered)
    s += "|jittered=" + std::to_string(o.jitter_seed) + "," + format_number(o.jitter);
  return s;
}

engine::DatasetEntry dataset_intake(const ConfigNode& e, const std::string& name) {
  engine::DatasetEntry d;
  DatasetSpec spec;
  const bool has_path = e.has("path"), has_syn = e.has("synthetic");
  if (has_path == has_syn) e.fail("a dataset needs exactly one of 'path' (a mesh file) or 'synthetic' (a built-in surface)");
  if (has_path) {
    spec.path = e["path"].as_string();
    if (spec.path.empty()) e["path"].fail("empty path");
    d.identity = "file:" + spec.path;
  } else {
    spec.surface = read_surface(e["synthetic"]);
    d.identity = surface_identity(*spec.surface);
  }
  e.report_unused();
  d.spec = spec;
  return d;
}

Dataset load_dataset(const DatasetSpec& spec, const std::vector<std::string>& roots) {
  Dataset d;
  if (spec.surface) {
    d.mesh = synthetic::make_surface(*spec.surface);
    d.source = surface_identity(*spec.surface);
  } else {
    const std::string path = engine::resolve_data_path(spec.path, roots);
    auto loaded = load_mesh(path);
    d.mesh = std::move(loaded.mesh);
    d.report = std::move(loaded.report);
    d.source = path;
  }
  d.diagonal = bbox_diagonal(d.mesh);
  return d;
}

}  // namespace umbi::app
