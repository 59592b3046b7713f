// Geometry subcommands of umbibatch: one mesh at a time, for trying a stage by hand.
#include "attacks/attacks.hpp"
#include "engine/cli.hpp"
#include "mesh/ply.hpp"
#include "metrics/metrics.hpp"
#include "pipelines/attack_schema.hpp"
#include "pipelines/commands.hpp"
#include "pipelines/datasets.hpp"
#include "pipelines/nodes.hpp"
#include "pipelines/umbilic_nodes.hpp"
#include "pipelines/watermark_params.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"

#include <filesystem>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <iostream>

namespace umbi::app {

namespace {

struct AttackCmd {
  std::string in, out, type;
  double strength = 0;
  bool has_strength = false;
  std::uint64_t seed = 1;
  std::vector<std::string> sets;
};

int run_attack(const AttackCmd& a) {
  // Reuse the config intake so that the command accepts exactly what a config accepts.
  const engine::AttackSchema* schema = nullptr;
  for (const auto& s : attack_schemas())
    if (s.type == a.type) schema = &s;
  if (!schema) {
    std::cerr << "unknown attack type '" << a.type << "'; known:";
    for (const auto& s : attack_schemas()) std::cerr << " " << s.type;
    std::cerr << "\n";
    return 2;
  }
  std::string yaml = "{type: " + a.type;
  if (!schema->sweep_key.empty()) {
    if (!a.has_strength) {
      std::cerr << "attack " << a.type << " needs --strength (its " << schema->sweep_key << ")\n";
      return 2;
    }
    yaml += ", " + schema->sweep_key + ": " + engine::format_number(a.strength);
  }
  for (const auto& s : a.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      std::cerr << "--set expects key=value, got '" << s << "'\n";
      return 2;
    }
    yaml += ", " + s.substr(0, eq) + ": " + s.substr(eq + 1);
  }
  yaml += "}";
  engine::Schema sch;
  sch.attacks = attack_schemas();
  sch.dataset_intake = dataset_intake;
  sch.pipeline_names = {"distortion"};
  sch.pipeline_parameters = [](const std::string&) { return nullptr; };
  sch.validate_attack = [](const engine::AttackInstance& i) { attacks::validate_attack_options(to_attack_options(i)); };
  const auto cfg = engine::ConfigNode::load_string("{name: attack, pipeline: distortion, datasets: [{name: in, path: " + a.in +
                                                       "}], attacks: [" + yaml + "]}",
                                                   "attack options");
  const auto x = engine::load_experiment(cfg, sch);
  const auto loaded = load_mesh(a.in);
  const auto result = attacks::apply_attack(loaded.mesh, to_attack_options(x.attacks.front()), a.seed);
  save_mesh(a.out, result.mesh);
  const auto d = attacked_distance(loaded.mesh, result, [] {
    engine::ParamSet p;
    p.set("metrics.samples", 200000LL);
    return p;
  }());
  std::cout << a.in << " -> " << a.out << ": " << a.type;
  if (!schema->sweep_key.empty()) std::cout << " " << schema->sweep_key << "=" << engine::format_number(a.strength);
  std::cout << " seed=" << a.seed << "\n";
  if (result.transform) {
    const auto& T = *result.transform;
    std::cout << "transform: scale " << T.s << ", translation " << T.t.transpose() << ", rotation rows " << T.R.row(0) << " | "
              << T.R.row(1) << " | " << T.R.row(2) << "\n";
  }
  std::cout << "vertices " << loaded.mesh.nv() << " -> " << result.mesh.nv() << ", faces " << loaded.mesh.nf() << " -> "
            << result.mesh.nf() << "\n";
  std::cout << "rms_diag=" << engine::format_number(d.rms_diag) << "% hausdorff_diag=" << engine::format_number(d.hausdorff_diag)
            << "%\n";
  return 0;
}

// Parameters from their defaults and --set key=value overrides (checked against their specs).
engine::ParamSet params_with_overrides(const std::vector<engine::ParamSpec>& specs, const std::vector<std::string>& sets) {
  engine::ParamSet p;
  for (const auto& sp : specs) p.set(sp.name, sp.fallback);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    const std::string key = s.substr(0, eq);
    const engine::ParamSpec* spec = nullptr;
    for (const auto& sp : specs)
      if (sp.name == key) spec = &sp;
    if (eq == std::string::npos || !spec) {
      std::string known;
      for (const auto& sp : specs) known += " " + sp.name;
      throw std::invalid_argument("--set " + s + ": expected key=value with key one of" + known);
    }
    p.set(key, engine::parse_value(s.substr(eq + 1), *spec));
  }
  return p;
}

struct UmbilicsCmd {
  std::string mesh, out;
  std::vector<std::string> sets;
};

int run_umbilics(const UmbilicsCmd& c) {
  const auto params = params_with_overrides(umbilic_params(), c.sets);
  const auto o = umbilic_options(params);
  const auto loaded = load_mesh(c.mesh);
  const auto pm = prepare_mesh(loaded.mesh);
  std::vector<umbilics::ScaleUmbilics> scales(o.curvature.scales_percent.size());
  std::vector<curvature::CurvatureField> fields(scales.size());
  tbb::parallel_for(std::size_t(0), scales.size(), [&](std::size_t i) {
    const double pct = o.curvature.scales_percent[i];
    fields[i] = pm.estimator->at_radius(pct / 100.0 * pm.diagonal, o.curvature.sampling);
    if (o.filter.steps > 0) fields[i] = curvature::filter(*pm.mesh, *pm.topology, std::move(fields[i]), o.filter);
    scales[i] = umbilics::detect_at_scale(*pm.mesh, *pm.topology, fields[i], o.detect, pm.euler);
    scales[i].radius_percent = pct;
  });
  const auto selected = umbilics::select_robust(*pm.mesh, scales, o.select);
  std::filesystem::create_directories(c.out);
  const std::string dir = c.out + "/";
  umbilics::write_umbilics_csv(dir + "umbilics.csv", in_input_order(pm, selected));
  umbilics::write_umbilics_raw_csv(dir + "umbilics_raw.csv", in_input_order(pm, scales));
  umbilics::write_umbilics_ply(dir + "umbilics.ply", selected);
  // Curvature index (Fig 8.2) at the scale closest to 1 % of the diagonal.
  std::size_t best = 0;
  for (std::size_t i = 0; i < scales.size(); ++i)
    if (std::abs(std::log(o.curvature.scales_percent[i])) < std::abs(std::log(o.curvature.scales_percent[best]))) best = i;
  umbilics::write_curvature_index_ply(dir + "curvature_index.ply", *pm.mesh, fields[best]);
  std::cout << c.mesh << ": " << loaded.mesh.nv() << " vertices, chi=" << pm.euler << "\n";
  for (const auto& s : scales)
    std::cout << "scale=" << engine::format_number(s.radius_percent) << " raw=" << s.raw.size() << " simplified=" << s.simplified.size()
              << " residual=" << engine::format_number(s.residual) << "\n";
  std::size_t w = 0;
  for (const auto& u : selected) w += u.wedge;
  std::cout << "selected=" << selected.size() << " wedges=" << w << " trisectors=" << selected.size() - w << " -> " << dir
            << "umbilics.csv, umbilics_raw.csv, umbilics.ply, curvature_index.ply\n";
  return 0;
}

struct PartitionCmd {
  std::string mesh, out;
  int farthest = 0;  // > 0: that many farthest-point seeds instead of the selected umbilics
  int level = 4;
  double tolerance = 0;  // > 0: accuracy seeds until every patch is within this Hausdorff, % of the diagonal
  std::vector<std::string> sets;
};

int run_partition(const PartitionCmd& c) {
  const auto loaded = load_mesh(c.mesh);
  const Mesh& m = loaded.mesh;
  const Topology t = Topology::build(m);
  std::vector<geodesic::SurfacePoint> seeds;
  if (c.farthest > 0) {
    seeds = geodesic::farthest_point_samples(m, t, c.farthest, geodesic::vertex_point(m, t, 0));
  } else {
    // The seeds of §8.3 are the robust umbilics of §8.2, inside their triangles.
    const auto sel = umbilics::detect_robust_umbilics(m, umbilic_options(params_with_overrides(umbilic_params(), c.sets))).selected;
    for (const auto& u : sel) seeds.push_back({u.triangle, u.barycentric});
    if (seeds.empty()) seeds.push_back(geodesic::vertex_point(m, t, 0));
  }
  remesh::RemeshOptions ro;
  ro.level = c.level;
  partition::Partition p;
  std::vector<remesh::RemeshedPatch> r;
  int accuracy_seeds = -1, rounds = 0;  // −1: not asked for (no tolerance)
  if (c.tolerance > 0) {
    remesh::ToleranceOptions to;
    to.hausdorff_percent = c.tolerance;
    auto tr = remesh::remesh_to_tolerance(m, t, seeds, {}, ro, to);
    if (!tr.within)
      std::cerr << "warning: " << tr.rounds << " rounds left patches above " << engine::format_number(c.tolerance)
                << " % (worst " << engine::format_number(100 * tr.max_hausdorff / bbox_diagonal(m)) << " %)\n";
    p = std::move(tr.partition);
    r = std::move(tr.patches);
    accuracy_seeds = tr.accuracy_seeds;
    rounds = tr.rounds;
  } else {
    p = partition::partition(m, t, seeds);
    r = remesh::remesh(m, p, ro);
  }
  remesh::write_outputs(c.out, m, p, r);
  std::size_t uncovered = 0;
  for (int f : p.face_patch) uncovered += f < 0;
  double worst = 0;
  for (const auto& x : r) worst = std::max(worst, x.hausdorff);
  std::cout << "seeds=" << seeds.size() << " virtual=" << p.virtual_seeds;
  if (accuracy_seeds >= 0) std::cout << " accuracy_seeds=" << accuracy_seeds << " rounds=" << rounds;
  std::cout << " patches=" << p.patches.size() << " uncovered_faces=" << uncovered
            << " max_hausdorff=" << engine::format_number(100 * worst / bbox_diagonal(m)) << "% -> " << c.out
            << "/{patches.ply, delaunay_edges.ply, remeshed.ply, patches.csv, remesh.csv, summary.txt}\n";
  return 0;
}

// The parameters of `embed` / `detect`: the umbilic chain's and the watermark's, with --key/--payload/--strength
// as shorthands for watermark.key / watermark.payload / watermark.strength.
struct WatermarkCmd {
  std::string in, out, key, payload;
  std::string ply;  // detect: the mesh coloured by the patches read
  double strength = -1;
  std::vector<std::string> sets;
};

engine::ParamSet watermark_cmd_params(const WatermarkCmd& c) {
  auto specs = umbilic_params(watermark::WatermarkOptions{}.features);  // the seeds' defaults, as in the pipeline
  for (auto& s : watermark_params()) specs.push_back(std::move(s));
  auto sets = c.sets;
  sets.push_back("watermark.key=" + c.key);
  if (!c.payload.empty()) sets.push_back("watermark.payload=" + c.payload);
  if (c.strength >= 0) sets.push_back("watermark.strength=" + engine::format_number(c.strength));
  return params_with_overrides(specs, sets);
}

watermark::WatermarkOptions cmd_options(const engine::ParamSet& p) {
  auto o = watermark_options(p);
  o.features = umbilic_options(p);
  return o;
}

void print_detection(const watermark::Detection& d, const std::vector<std::uint8_t>& payload) {
  std::size_t exact = 0;
  for (const auto& pr : d.patches) exact += pr.ber == 0.0;
  std::cout << "seeds=" << d.seeds << " patches=" << d.patches.size() << " exact_patches=" << exact
            << " agreement=" << engine::format_number(d.agreement) << " detected=" << (d.detected ? 1 : 0);
  if (d.hypotheses > 1) std::cout << " seed_set=" << d.hypothesis << "/" << d.hypotheses;
  std::cout << "\n";
  std::cout << "decoded=" << spectral::hex_from_bits(d.bits) << " expected=" << spectral::hex_from_bits(payload) << "\n";
}

int run_embed(const WatermarkCmd& c) {
  const auto p = watermark_cmd_params(c);
  const auto loaded = load_mesh(c.in);
  const auto payload = watermark_payload(p);
  const auto e = watermark::embed(loaded.mesh, watermark_key(p), payload, cmd_options(p));
  save_mesh(c.out, e.mesh);
  std::cout << c.in << ": " << loaded.mesh.nv() << " vertices, seeds=" << e.seeds << " patches=" << e.patches
            << " rounds=" << e.rounds << " (kept) of " << e.rounds_run << " (run)";
  if (e.strength_retries > 0)
    std::cout << " strength=" << engine::format_number(e.strength) << " (after " << e.strength_retries
              << " embedding(s) again over watermark.max_mrms)";
  if (e.displacement_scale != 1)
    std::cout << " displacement_scale=" << engine::format_number(e.displacement_scale) << " (watermark.budget_scaling)";
  std::cout << "\n";
  // The blind reading before each round (round 0: the unmarked input) and of the last state: where the rounds'
  // time went, and why the kept one was kept (lowest BER, then highest agreement within watermark.max_mrms).
  std::cout << "readings ber/agreement:";
  for (std::size_t r = 0; r < e.round_ber.size(); ++r) {
    char agreement[32];
    std::snprintf(agreement, sizeof agreement, "%.3f", e.round_agreement[r]);
    std::cout << ' ' << engine::format_number(e.round_ber[r]) << '/' << agreement;
  }
  std::cout << "\n";
  print_detection(e.check, payload);
  std::cout << "mrms=" << engine::format_number(e.mrms_percent) << "% hausdorff=" << engine::format_number(e.hausdorff_percent)
            << "% max_displacement=" << engine::format_number(e.max_displacement_percent) << "% (of the diagonal) ber="
            << engine::format_number(e.check.ber) << " -> " << c.out << "\n";
  return 0;
}

int run_detect(const WatermarkCmd& c) {
  const auto p = watermark_cmd_params(c);
  const auto loaded = load_mesh(c.in);
  const auto payload = watermark_payload(p);
  std::vector<int> face_patch;
  const auto d = watermark::detect(loaded.mesh, watermark_key(p), cmd_options(p), &payload, c.ply.empty() ? nullptr : &face_patch);
  print_detection(d, payload);
  if (!c.ply.empty()) {
    // Each patch in its own colour where it read the whole payload, the same colour dimmed to a third where it
    // read some bits wrong; white where no patch was read.
    std::vector<RGB> colours(loaded.mesh.nf(), RGB{255, 255, 255});
    for (std::size_t f = 0; f < colours.size(); ++f) {
      const int k = face_patch[f];
      if (k < 0) continue;
      RGB colour = colormap_category(k);
      if (d.patches[k].ber != 0.0)
        for (auto& x : colour) x = static_cast<unsigned char>(x / 3);
      colours[f] = colour;
    }
    write_ply(c.ply, loaded.mesh, {}, colours);
    std::cout << "patches coloured (bright: read exactly, dark: bits wrong, white: none) -> " << c.ply << "\n";
  }
  std::cout << "ber=" << engine::format_number(d.ber) << " recovered=" << (d.recovered ? 1 : 0) << " patches=" << d.patches.size() << "\n";
  return 0;
}

}  // namespace

void add_geometry_commands(CLI::App& cli, int& exit_code, std::vector<std::string>& roots) {
  auto a = std::make_shared<AttackCmd>();
  auto* attack = cli.add_subcommand("attack", "apply one attack to one mesh file and report its distortion");
  attack->add_option("in", a->in, "input mesh (.off .obj .ply .stl)")->required()->check(CLI::ExistingFile);
  attack->add_option("out", a->out, "output mesh (format by extension)")->required();
  attack->add_option("--type", a->type, "none noise smoothing decimation subdivision rst cropping quantization reorder")->required();
  attack->add_option("--strength", a->strength,
                     "sweep value: % for noise, decimation and cropping; iterations for smoothing and subdivision; bits for "
                     "quantization; ignored by rst and reorder")
      ->each([a](const std::string&) { a->has_strength = true; });
  attack->add_option("--seed", a->seed, "random seed (noise, rst, cropping, reorder)");
  attack->add_option("--set", a->sets, "other attack option key=value, as in a config (e.g. lambda=0.2, scheme=midpoint)");
  attack->callback([a, &exit_code] {
    try {
      exit_code = run_attack(*a);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = 2;
    }
  });

  auto info_path = std::make_shared<std::string>();
  auto* info = cli.add_subcommand("info", "load a mesh and print its loading report (exit 1 if it cannot be loaded)");
  info->add_option("mesh", *info_path, "mesh file")->required();
  info->callback([info_path, &exit_code] {
    try {
      const auto loaded = load_mesh(*info_path);
      std::cout << format_report(loaded.report);
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = 1;
    }
  });
  auto u = std::make_shared<UmbilicsCmd>();
  auto* umb = cli.add_subcommand("umbilics", "robust umbilics of one mesh (section 8.2): CSVs, PLYs and a per-scale line");
  umb->add_option("mesh", u->mesh, "mesh file")->required()->check(CLI::ExistingFile);
  umb->add_option("--out", u->out, "output folder")->required();
  umb->add_option("--set", u->sets, "parameter key=value (curvature.scales, filter.steps, umbilics.match, ...)");
  umb->callback([u, &exit_code] {
    try {
      exit_code = run_umbilics(*u);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
  auto pc = std::make_shared<PartitionCmd>();
  auto* part = cli.add_subcommand("partition", "geodesic Delaunay partition of one mesh and its regular remesh (section 8.3)");
  part->add_option("mesh", pc->mesh, "mesh file")->required()->check(CLI::ExistingFile);
  part->add_option("--out", pc->out, "output folder")->required();
  part->add_option("--farthest", pc->farthest, "use K farthest-point seeds instead of the selected umbilics");
  part->add_option("--level", pc->level, "regular remesh level L ((2^L+1)(2^L+2)/2 vertices per patch)");
  part->add_option("--tolerance", pc->tolerance,
                   "add accuracy seeds until every remeshed patch is within this Hausdorff distance, % of the diagonal "
                   "(e.g. 0.2; default 0: the seeds as given)")
      ->check(CLI::Range(0.0, 100.0));
  part->add_option("--set", pc->sets, "umbilic parameter key=value (as for `umbilics`)");
  part->callback([pc, &exit_code] {
    try {
      exit_code = run_partition(*pc);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
  auto wm = std::make_shared<WatermarkCmd>();
  auto* emb = cli.add_subcommand("embed", "embed the blind watermark in one mesh (section 8.4); prints its distortion");
  emb->add_option("in", wm->in, "input mesh")->required()->check(CLI::ExistingFile);
  emb->add_option("out", wm->out, "watermarked mesh (format by extension)")->required();
  emb->add_option("--key", wm->key, "secret key (any text)")->required();
  emb->add_option("--payload", wm->payload, "payload in hex (default: drawn from the key; watermark.bits long)");
  emb->add_option("--strength", wm->strength, "watermark.strength, margin in (0, 1]");
  emb->add_option("--set", wm->sets, "parameter key=value (watermark.*, partition.*, umbilics.*, ...)");
  emb->callback([wm, &exit_code] {
    try {
      exit_code = run_embed(*wm);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
  auto dt = std::make_shared<WatermarkCmd>();
  auto* det = cli.add_subcommand("detect", "blind detection of the watermark in one mesh; last line ber=.. recovered=.. patches=..");
  det->add_option("mesh", dt->in, "possibly attacked mesh")->required()->check(CLI::ExistingFile);
  det->add_option("--key", dt->key, "secret key (any text)")->required();
  det->add_option("--payload", dt->payload, "expected payload in hex (default: drawn from the key)");
  det->add_option("--set", dt->sets, "parameter key=value (as for embed)");
  det->add_option("--ply", dt->ply, "also write the mesh with the patches read coloured (PLY, for MeshLab)");
  det->callback([dt, &exit_code] {
    try {
      exit_code = run_detect(*dt);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = 2;
    }
  });
  (void)roots;
}

}  // namespace umbi::app
