// study_sync MESH [perturbation] [level]: how well the detector's synchronisation survives a small change of
// the surface, measured in the quantity the watermark reads — the height coefficients of each patch.
//   perturbation: "mark" (the default embedding, one round), "noise:P" (uniform noise, P % of the diagonal, on
//   the unmarked mesh), or "mark+TYPE:S" (embed with `rounds`, then attack the marked mesh: noise, smoothing or
//   quantization, or decimation, subdivision, midpoint and cropping, which change the connectivity; "same seeds"
//   and "blind" then read the payload from the attacked marked mesh).
// Reports, for the original mesh's seeds (selected umbilics): how far the nearest re-detected seed is; how many
// patches (seed triples) are found again; and per eigenvector band the coefficient change of the matched
// patches relative to the band's rms coefficient — separately for the embedder's own seeds re-partitioned on
// the changed surface ("same seeds": partition + remesh noise) and for the re-detected seeds ("blind").
#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "metrics/bvh.hpp"
#include "metrics/metrics.hpp"
#include "study_options.hpp"
#include "watermark/watermark.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

using namespace umbi;

namespace {

struct PatchKey {
  std::array<int, 3> s;
  bool operator<(const PatchKey& o) const { return s < o.s; }
};

// Height coefficients 0..count of every patch, in its canonical rotation.
std::vector<Eigen::VectorXd> height_coefficients(const spectral::SpectralBasis& b, const std::vector<remesh::RemeshedPatch>& patches,
                                                 int first) {
  std::vector<Eigen::VectorXd> out;
  for (const auto& p : patches) {
    const auto perm = spectral::rotate_lattice(b.level, watermark::canonical_rotation(b, p.mesh, first));
    const auto f = spectral::patch_frame(p.mesh, 0);
    const Vec3 z = f.axes.row(2).transpose();
    Eigen::VectorXd h(p.mesh.nv());
    for (std::size_t v = 0; v < p.mesh.nv(); ++v) h[v] = z.dot(p.mesh.V[perm[v]] - f.origin);
    out.push_back(b.analysis * h);
  }
  return out;
}

void compare(const char* what, const spectral::SpectralBasis& b, const watermark::Synchronized& a, const watermark::Synchronized& c,
             const std::vector<int>& seed_map, int first) {
  // seed_map: a's seed index → c's seed index (−1: lost)
  std::map<PatchKey, int> cp;
  for (std::size_t k = 0; k < c.patches.size(); ++k) {
    auto s = c.partition.patches[k].seeds;
    std::sort(s.begin(), s.end());
    cp[{s}] = static_cast<int>(k);
  }
  const auto ca = height_coefficients(b, a.patches, first), cc = height_coefficients(b, c.patches, first);
  const std::vector<int> edges = {1, 10, 20, 50, 100, 150, 250, 350, 450};
  std::vector<std::vector<double>> rel(edges.size() - 1);
  int matched = 0, rot = 0, unmapped = 0;
  for (std::size_t k = 0; k < a.patches.size(); ++k) {
    std::array<int, 3> s = a.partition.patches[k].seeds;
    bool ok = true;
    for (int& x : s) {
      if (x >= static_cast<int>(seed_map.size()) || seed_map[x] < 0) { ok = false; ++unmapped; break; }
      x = seed_map[x];
    }
    if (!ok) continue;
    std::sort(s.begin(), s.end());
    auto it = cp.find({s});
    if (it == cp.end()) continue;
    ++matched;
    const int j = it->second;
    rot += watermark::canonical_rotation(b, a.patches[k].mesh, first) != watermark::canonical_rotation(b, c.patches[j].mesh, first);
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
      const int lo = edges[e], hi = std::min<int>(edges[e + 1], b.size());
      if (lo >= hi) continue;
      const double ref = ca[k].segment(lo, hi - lo).norm() / std::sqrt(hi - lo);
      for (int i = lo; i < hi; ++i) rel[e].push_back(std::abs(ca[k][i] - cc[j][i]) / ref);
    }
  }
  std::printf("%-10s patches %zu → matched %d, lost seed %d, other triangulation %d (rotation changed on %d); median |Δc|/rms(c) per band:", what, a.patches.size(), matched, unmapped,
              static_cast<int>(a.patches.size()) - matched - unmapped, rot);
  for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
    if (rel[e].empty()) continue;
    std::sort(rel[e].begin(), rel[e].end());
    std::printf("  [%d,%d) %.3f", edges[e], edges[e + 1], rel[e][rel[e].size() / 2]);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: study_sync MESH [mark|noise:P|mark+TYPE:S, TYPE noise|smoothing|quantization|decimation|subdivision|midpoint|cropping] [name=value...: study_options.hpp, subdiv=N]\n");
    return 2;
  }
  const std::string pert = argc > 2 ? argv[2] : "mark";
  watermark::WatermarkOptions o;
  o.patches = watermark::Patches::kCurvedTriangles;  // a study of the curved triangles' lattices
  int refine = 0;
  o.rounds = 1;
  // Further arguments: name=value, the keys of study_options.hpp, and subdiv=N (below).
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string k = a.substr(0, eq);
    const double v = std::atof(a.c_str() + eq + 1);
    if (k == "subdiv") refine = static_cast<int>(v);
    else if (!study::set_watermark_option(o, k, v)) { std::fprintf(stderr, "unknown option %s\n", k.c_str()); return 2; }
  }
  const Mesh in = load_mesh(argv[1]).mesh;
  const auto c0 = canonical_order(in);
  Mesh m0 = c0.mesh;
  const double diag = bbox_diagonal(m0);
  Mesh m1;
  const std::uint64_t key = 7;
  const auto payload = watermark::default_payload(key, o.payload_bits);
  // "mark+TYPE:S": the perturbation is an attack on the marked mesh. The reference is then the marked mesh: its
  // seeds, lattices and the payload it carries. Where the attack keeps the connectivity (noise, smoothing,
  // quantization) the marked mesh's own seeds are re-used as they are; where it re-samples the surface
  // (decimation, subdivision) they are carried over by their closest point on the attacked surface.
  const bool attacked = pert.rfind("mark+", 0) == 0;
  if (attacked) {
    const auto e = watermark::embed(m0, key, payload, o);
    std::printf("embedded (%d rounds, kept %d): MRMS %.4f %%, blind BER / agreement before each round:", o.rounds, e.rounds, e.mrms_percent);
    for (std::size_t r = 0; r < e.round_ber.size(); ++r) std::printf(" %.3f/%.2f", e.round_ber[r], e.round_agreement[r]);
    std::printf("\n");
    m0 = e.mesh;
    // "midpoint": 1-to-4 subdivision that keeps the surface exactly (only the sampling changes).
    const attacks::AttackOptions a = study::parse_attack(pert.substr(5));
    if (a.type != "noise" && a.type != "smoothing" && a.type != "quantization" && a.type != "decimation" && a.type != "subdivision" &&
        a.type != "cropping") {
      std::fprintf(stderr, "mark+TYPE: noise, smoothing, quantization, decimation, subdivision, midpoint or cropping\n");
      return 2;
    }
    m1 = attacks::apply_attack(m0, a, 11).mesh;
  } else if (pert == "mark") {
    const auto e = watermark::embed(m0, key, payload, o);
    m1 = e.mesh;
    std::printf("embedded: MRMS %.4f %% Hausdorff %.4f %%; blind BER before each round:", e.mrms_percent, e.hausdorff_percent);
    for (double x : e.round_ber) std::printf(" %.3f", x);
    std::printf("\n");
  } else if (pert.rfind("noise:", 0) == 0) {
    attacks::AttackOptions a;
    a.type = "noise";
    a.strength = std::atof(pert.c_str() + 6);
    m1 = attacks::apply_attack(m0, a, 11).mesh;
  } else {
    std::fprintf(stderr, "unknown perturbation %s\n", pert.c_str());
    return 2;
  }
  // subdiv=N: both meshes midpoint-subdivided N times before the synchronisation (the same surfaces, finer
  // sampling: how much of the lattice motion is the discretisation of the maps).
  for (int r = 0; r < refine; ++r) {
    attacks::AttackOptions a;
    a.type = "subdivision";
    a.scheme = "midpoint";
    a.strength = 1;
    m0 = attacks::apply_attack(m0, a, 0).mesh;
    m1 = attacks::apply_attack(m1, a, 0).mesh;
  }
  const bool same_connectivity = m1.F == m0.F;
  double ms = 0;
  if (same_connectivity)
    for (std::size_t v = 0; v < m0.nv(); ++v) ms += (m1.V[v] - m0.V[v]).squaredNorm();
  std::printf("%s: %zu vertices, perturbation %s, vertex rms %.4f %% of the diagonal, level %d\n", argv[1], m0.nv(), pert.c_str(),
              100 * std::sqrt(ms / m0.nv()) / diag, o.level);
  const Topology t0 = Topology::build(m0);
  const auto S0 = watermark::sync_seeds(m0, o);
  const auto S1 = watermark::sync_seeds(m1, o);
  // Seed motion: nearest re-detected seed of the same type.
  std::vector<int> map(S0.size(), -1);
  std::vector<double> dist;
  for (std::size_t i = 0; i < S0.size(); ++i) {
    double best = 1e300;
    for (std::size_t j = 0; j < S1.size(); ++j)
      if (S1[j].wedge == S0[i].wedge) {
        const double d = (S0[i].position - S1[j].position).norm();
        if (d < best) { best = d; if (d < 0.01 * diag) map[i] = static_cast<int>(j); }
      }
    dist.push_back(100 * best / diag);
  }
  if (std::getenv("STUDY_VERBOSE")) {
    // The selection's near misses (points a single-decision alternative adds): is a seed the mark or the
    // attack brings in one of them?
    std::vector<umbilics::Umbilic> near;
    const auto cg = canonical_order(watermark::sync_surface(m0, o));
    auto f = watermark::seed_options(o);
    f.selection_only = true;
    const auto r = umbilics::detect_robust_umbilics(cg.mesh, f);
    const auto sets = umbilics::select_hypotheses(cg.mesh, r.scales, f.select, 80);
    for (const auto& st : sets)
      for (const auto& u : st) {
        bool in = false;
        for (const auto& v : sets.front()) in |= (u.position - v.position).norm() < 1e-12;
        if (!in) near.push_back(u);
      }
    std::printf("near misses: %zu (from %zu sets)\n", near.size(), sets.size());
    for (std::size_t i = 0; i < S0.size(); ++i)
      std::printf("  seed %2zu %s score %d scale %d |H| %.3g → nearest %.3f %%\n", i, S0[i].wedge ? "W" : "T", S0[i].score, S0[i].scale,
                  std::abs(S0[i].H), dist[i]);
    for (std::size_t j = 0; j < S1.size(); ++j) {
      bool used = false;
      for (int x : map) used |= x == static_cast<int>(j);
      if (!used) {
        double best = 1e300;
        for (const auto& u : S0) best = std::min(best, (u.position - S1[j].position).norm());
        double nm = 1e300;
        for (const auto& u : near) nm = std::min(nm, (u.position - S1[j].position).norm());
        std::printf("  new  %2zu %s score %d scale %d |H| %.3g, nearest old %.3f %%, nearest near miss %.3f %%\n", j, S1[j].wedge ? "W" : "T", S1[j].score, S1[j].scale,
                    std::abs(S1[j].H), 100 * best / diag, 100 * nm / diag);
      }
    }
  }
  std::sort(dist.begin(), dist.end());
  std::printf("seeds %zu → %zu; nearest same-type distance %% diag: min %.3f q1 %.3f median %.3f q3 %.3f max %.3f\n", S0.size(), S1.size(),
              dist.front(), dist[dist.size() / 4], dist[dist.size() / 2], dist[3 * dist.size() / 4], dist.back());
  const auto b = spectral::basis_for_level(o.level, 0, o.laplacian);
  const auto s0 = watermark::synchronize(m0, t0, S0, o);
  const auto layout = watermark::height_layout(key, o.mark, o.payload_bits);
  const auto bb = spectral::basis_for_level(o.level, o.mark.first + 3 * watermark::height_triplets(o.mark), o.laplacian);
  if (!attacked) {
    // The spectral step alone (own lattice) and the transfer alone (re-sampled at the very same uv).
    std::vector<std::vector<Vec3>> marked(s0.patches.size());
    int wrong = 0, total = 0;
    double lat = 0;
    std::size_t nl = 0;
    for (std::size_t k = 0; k < s0.patches.size(); ++k) {
      marked[k] = watermark::embed_heights(*bb, s0.patches[k].mesh, payload, layout, o.mark, watermark::patch_reference(s0, k));
      const auto r = watermark::read_heights(*bb, Mesh{marked[k], s0.patches[k].mesh.F}, layout, o.mark, watermark::patch_reference(s0, k));
      for (std::size_t j = 0; j < r.bits.size(); ++j) wrong += r.bits[j] != payload[layout.bit_of[j]], ++total;
      for (std::size_t v = 0; v < marked[k].size(); ++v) lat += (marked[k][v] - s0.patches[k].mesh.V[v]).squaredNorm(), ++nl;
    }
    std::printf("one round: wrong triplets on the own lattices %d / %d (lattice rms %.4f %%)\n", wrong, total,
                100 * std::sqrt(lat / nl) / diag);
    // The transfer, then (transfer_iterations) re-sampling at the same uv, re-marking and transferring the
    // correction, as watermark::embed does: wrong triplets and their depth in their cells (mean |soft|, 1 =
    // every median at its cell's centre) after each.
    Mesh cm = m0;
    cm.V = watermark::transfer(m0, s0, marked, o.level, o.transfer, o.transfer_bending);
    watermark::Synchronized su = s0;
    for (int it = 1;; ++it) {
      su.patches = watermark::lattices(cm, s0.partition, o.level);
      su.reference = watermark::reference_lattices(cm, s0.partition, o);
      int wrong_uv = 0;
      double depth = 0;
      for (std::size_t k = 0; k < su.patches.size(); ++k) {
        const auto r = watermark::read_heights(*bb, su.patches[k].mesh, layout, o.mark, watermark::patch_reference(su, k));
        for (std::size_t j = 0; j < r.bits.size(); ++j) wrong_uv += r.bits[j] != payload[layout.bit_of[j]], depth += std::abs(r.soft[j]);
      }
      const auto d = metrics::surface_distance(m0, cm);
      std::printf("after transfer %d at the same uv: wrong triplets %d / %d, depth %.3f, MRMS %.4f %%\n", it, wrong_uv, total,
                  depth / total, d.rms_diag);
      if (it >= o.transfer_iterations) break;
      std::vector<std::vector<Vec3>> again(su.patches.size());
      for (std::size_t k = 0; k < su.patches.size(); ++k)
        again[k] = watermark::embed_heights(*bb, su.patches[k].mesh, payload, layout, o.mark, watermark::patch_reference(su, k));
      cm.V = watermark::transfer(cm, su, again, o.level, o.transfer, o.transfer_bending);
    }
  }
  // The embedder's seeds on the attacked surface: as they are, or by their closest point where the attack
  // changed the connectivity (their faces and barycentric coordinates then refer to the attacked mesh).
  const Topology t1 = same_connectivity ? t0 : Topology::build(m1);
  const std::optional<metrics::TriangleBVH> bvh1 = same_connectivity ? std::nullopt : std::optional<metrics::TriangleBVH>(std::in_place, m1);
  const auto carry_over = [&](umbilics::Umbilic u) {
    if (bvh1) {
      const auto h = bvh1->closest(u.position);
      u.triangle = h.face;
      u.barycentric = h.barycentric;
      u.position = h.point;
    }
    return u;
  };
  std::vector<umbilics::Umbilic> S0_on_m1;
  for (const auto& u : S0) S0_on_m1.push_back(carry_over(u));
  const auto s_same = watermark::synchronize(m1, t1, S0_on_m1, o);
  std::vector<int> id(s0.partition.seeds.size());
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<int>(i);
  compare("same seeds", *b, s0, s_same, id, o.mark.first);
  auto report = [&](const char* what, const watermark::Synchronized& s) {
    const auto d = watermark::read_payload(m1, s, key, o, &payload);
    std::vector<double> pb;
    for (const auto& p : d.patches) pb.push_back(p.ber);
    std::sort(pb.begin(), pb.end());
    std::printf("%-10s read: BER %.3f, agreement %.3f, patch BER min %.3f median %.3f\n", what, d.ber, d.agreement, pb.empty() ? -1 : pb.front(),
                pb.empty() ? -1 : pb[pb.size() / 2]);
  };
  report("same seeds", s_same);
  {
    // Every partition seed of the marked mesh (umbilics and the virtual ones) carried over the same way, with
    // no coverage round on the attacked mesh: the partition the embedder marked, rebuilt on the attacked
    // surface. What it reads beyond "same seeds" is what the virtual seeds' placement loses.
    std::vector<umbilics::Umbilic> all;
    for (const auto& p : s0.partition.seeds) {
      umbilics::Umbilic u;
      u.position = geodesic::position(m0, p);
      u.triangle = p.face;
      u.barycentric = p.barycentric;
      all.push_back(carry_over(u));
    }
    watermark::WatermarkOptions fixed = o;
    fixed.partition.max_virtual_rounds = 0;
    fixed.partition.cover_radius_percent = 0;
    const auto s_all = watermark::synchronize(m1, t1, all, fixed);
    compare("all seeds", *b, s0, s_all, id, o.mark.first);
    report("all seeds", s_all);
  }
  if (attacked) {
    // Per triplet: does the attack flip what the marked mesh's own lattices (same seeds) read, and how far does
    // the median move in cells (x = cells·t)? Split by whether the lattice rotation read changed. (m0 is the
    // marked mesh here, so s0 holds its own lattices.)
    const watermark::Synchronized& s_m = s0;
    std::map<PatchKey, int> idx;
    for (std::size_t k = 0; k < s_same.patches.size(); ++k) {
      auto q = s_same.partition.patches[k].seeds;
      std::sort(q.begin(), q.end());
      idx[{q}] = static_cast<int>(k);
    }
    int flips = 0, total = 0, rot_changed = 0, matched = 0, wrong_m = 0, recount = 0, recount_flips = 0;
    for (std::size_t k = 0; k < s_m.patches.size(); ++k) {
      auto q = s_m.partition.patches[k].seeds;
      std::sort(q.begin(), q.end());
      const auto it = idx.find({q});
      if (it == idx.end()) continue;
      ++matched;
      const Mesh& A = s_m.patches[k].mesh;
      const Mesh& B = s_same.patches[it->second].mesh;
      const bool rc = watermark::canonical_rotation(*bb, A, o.mark.first) != watermark::canonical_rotation(*bb, B, o.mark.first);
      rot_changed += rc;
      const auto ra = watermark::read_heights(*bb, A, layout, o.mark, watermark::patch_reference(s_m, k)),
                 rb = watermark::read_heights(*bb, B, layout, o.mark, watermark::patch_reference(s_same, static_cast<std::size_t>(it->second)));
      double lat = 0;
      for (std::size_t v = 0; v < A.nv(); ++v) lat += (A.V[v] - B.V[v]).squaredNorm();
      int f = 0;
      for (std::size_t j = 0; j < ra.bits.size(); ++j) {
        f += ra.bits[j] != rb.bits[j];
        if (ra.cells[j] != rb.cells[j]) {
          ++recount;
          recount_flips += ra.bits[j] != rb.bits[j];
        }
        wrong_m += ra.bits[j] != payload[layout.bit_of[j]];
      }
      flips += f;
      total += static_cast<int>(ra.bits.size());
      if (std::getenv("STUDY_VERBOSE"))
        std::printf("  patch %zu: rotation %s, lattice moved rms %.4f %%, %d of %zu triplets flipped\n", k, rc ? "CHANGED" : "same",
                    100 * std::sqrt(lat / A.nv()) / diag, f, ra.bits.size());
    }
    std::printf("same seeds, marked vs attacked lattices: %d patches matched, rotation changed on %d; triplets wrong on the "
                "marked lattices %d / %d, flipped by the attack %d / %d; cell count changed on %d of them, %d flipped\n", matched, rot_changed,
                wrong_m, total, flips, total, recount, recount_flips);
    // The same partition and maps as on the marked mesh, only the heights re-sampled on the attacked surface (same
    // connectivity: the lattice points keep their faces and barycentric coordinates): what the attack does to
    // the coefficients without moving the lattice.
    if (same_connectivity) {
      // Sampled as the detector samples (watermark::lattices: no side stitching), each over its own mesh's copy.
      const auto ra_m = watermark::lattices(m0, s_m.partition, o.level), ra_a = watermark::lattices(m1, s_m.partition, o.level);
      const auto ref_m = watermark::reference_lattices(m0, s_m.partition, o), ref_a = watermark::reference_lattices(m1, s_m.partition, o);
      int fl = 0, tot = 0;
      for (std::size_t k = 0; k < ra_m.size(); ++k) {
        const auto x = watermark::read_heights(*bb, ra_m[k].mesh, layout, o.mark, watermark::patch_reference(ref_m, k)),
                   y = watermark::read_heights(*bb, ra_a[k].mesh, layout, o.mark, watermark::patch_reference(ref_a, k));
        for (std::size_t j = 0; j < x.bits.size(); ++j) fl += x.bits[j] != y.bits[j], ++tot;
      }
      std::printf("same partition and maps, heights re-sampled on the attacked mesh: flipped %d / %d\n", fl, tot);
      // Magnitudes, % of the diagonal: band coefficients, triplet ranges, and the attack's change, per band third.
      std::vector<double> mag[3], rng[3], dch[3];
      const int T = watermark::height_triplets(o.mark);
      const auto cm = height_coefficients(*bb, ra_m, o.mark.first), cx = height_coefficients(*bb, ra_a, o.mark.first);
      for (std::size_t k = 0; k < ra_m.size(); ++k) {
        const Eigen::VectorXd a = cm[k].segment(o.mark.first, 3 * T), c = cx[k].segment(o.mark.first, 3 * T);
        for (int j = 0; j < T; ++j) {
          const int g = 3 * j / T;
          const double lo = std::min({a[3 * j], a[3 * j + 1], a[3 * j + 2]}), hi = std::max({a[3 * j], a[3 * j + 1], a[3 * j + 2]});
          rng[g].push_back(100 * (hi - lo) / diag);
          for (int i = 0; i < 3; ++i) mag[g].push_back(100 * std::abs(a[3 * j + i]) / diag), dch[g].push_back(100 * std::abs(c[3 * j + i] - a[3 * j + i]) / diag);
        }
      }
      for (int g = 0; g < 3; ++g) {
        auto med = [](std::vector<double> v) { std::sort(v.begin(), v.end()); return v.empty() ? 0.0 : v[v.size() / 2]; };
        std::printf("  band third %d (heights over the plane): median |c| %.4f %%, triplet range %.4f %%, |dc| from the attack %.4f %% of the diagonal\n", g,
                    med(mag[g]), med(rng[g]), med(dch[g]));
      }
    }
  }
  const auto s1 = watermark::synchronize(m1, t1, S1, o);
  // Every partition seed (umbilics and the virtual ones) to the nearest of the detector's within 1 %.
  std::vector<int> pmap(s0.partition.seeds.size(), -1);
  int virt_lost = 0;
  for (std::size_t i = 0; i < pmap.size(); ++i) {
    const Vec3 p = geodesic::position(m0, s0.partition.seeds[i]);
    double best = 0.01 * diag;
    for (std::size_t j = 0; j < s1.partition.seeds.size(); ++j) {
      const double d = (p - geodesic::position(m1, s1.partition.seeds[j])).norm();
      if (d < best) { best = d; pmap[i] = static_cast<int>(j); }
    }
    virt_lost += i >= S0.size() && pmap[i] < 0;
  }
  std::printf("virtual seeds %d → %d, lost %d\n", s0.partition.virtual_seeds, s1.partition.virtual_seeds, virt_lost);
  if (std::getenv("STUDY_VERBOSE")) {
    // Each virtual seed of the attacked mesh: its nearest reference seed, and its distance to the attacked
    // mesh's border (cropping), so that a cascade far from the cut shows.
    std::vector<Vec3> border;
    for (std::size_t e = 0; e < t1.num_edges(); ++e)
      if (t1.is_boundary_edge(e)) border.push_back(m1.V[t1.edges[e][0]]);
    for (std::size_t j = S1.size(); j < s1.partition.seeds.size(); ++j) {
      const Vec3 p = geodesic::position(m1, s1.partition.seeds[j]);
      double near = 1e300, edge = 1e300;
      for (std::size_t i = 0; i < s0.partition.seeds.size(); ++i)
        near = std::min(near, (p - geodesic::position(m0, s0.partition.seeds[i])).norm());
      for (const Vec3& q : border) edge = std::min(edge, (p - q).norm());
      std::printf("  virtual %2zu: nearest reference seed %.3f %%, border %s\n", j, 100 * near / diag,
                  border.empty() ? "none" : (std::to_string(100 * edge / diag) + " %").c_str());
    }
  }
  compare("blind", *b, s0, s1, pmap, o.mark.first);
  report("blind", s1);
}
