// study_anticipate MESH ANTICIPATE TEST... [k=v…]: does an embedder that also writes into the patches the
// detector would find after an anticipated perturbation read better after other, held-out attacks?
//
//   ANTICIPATE: comma-separated TYPE:S attacks applied to the marked mesh by the embedder (seed 101, never the
//   test seed); "none" = the plain embedding only. TEST: TYPE:S attacks applied (seed 11) to both marked meshes.
//
// The blind detector loses re-sampled meshes in the synchronisation, not in the coefficients (README "Session
// 16": with the embedder's whole seed set carried over, Horse reads decimation 10 % and a Loop subdivision).
// Here the embedder runs the blind synchronisation on each anticipated copy of its marked mesh, carries that
// partition's seeds (umbilics and virtual ones) back to the marked mesh by closest point, partitions there
// with them (no coverage round) and writes the payload into those patches too, jointly with its own in one
// least-squares transfer; then checks the unattacked blind reading, the distortion, and each test attack.
#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "metrics/bvh.hpp"
#include "metrics/metrics.hpp"
#include "study_options.hpp"
#include "watermark/watermark.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace umbi;

namespace {

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b <= s.size()) {
    const auto e = s.find(c, b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

// The blind synchronisation of `a` (an attacked copy of m), its partition seeds carried to m by closest point
// and partitioned on m with no coverage round.
watermark::Synchronized carried_back(const Mesh& m, const Topology& t, const metrics::TriangleBVH& bvh, const Mesh& a,
                                     const watermark::WatermarkOptions& o) {
  const Topology ta = Topology::build(a);
  const auto sa = watermark::synchronize(a, ta, watermark::sync_seeds(a, o), o);
  std::vector<umbilics::Umbilic> all;
  for (const auto& p : sa.partition.seeds) {
    const auto h = bvh.closest(geodesic::position(a, p));
    umbilics::Umbilic u;
    u.triangle = h.face;
    u.barycentric = h.barycentric;
    u.position = h.point;
    all.push_back(u);
  }
  watermark::WatermarkOptions fixed = o;
  fixed.partition.max_virtual_rounds = 0;
  fixed.partition.cover_radius_percent = 0;
  return watermark::synchronize(m, t, all, fixed);
}

void append(watermark::Synchronized& to, watermark::Synchronized&& from) {
  for (auto& P : from.partition.patches) to.partition.patches.push_back(std::move(P));
  for (auto& r : from.patches) to.patches.push_back(std::move(r));
  for (auto& r : from.reference) to.reference.push_back(std::move(r));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: study_anticipate MESH ANTICIPATE TEST... [k=v…]\n");
    return 2;
  }
  watermark::WatermarkOptions o;
  o.patches = watermark::Patches::kCurvedTriangles;  // measured on the curved triangles (README "Session 18")
  std::vector<std::string> tests;
  int joint_rounds = 1;
  if (!study::parse_arguments(argc, argv, 3, o, tests, [&](const std::string& k, double v) {
        if (k != "joint") return false;
        joint_rounds = static_cast<int>(v);
        return true;
      }))
    return 2;
  const Mesh in = canonical_order(load_mesh(argv[1]).mesh).mesh;
  const std::uint64_t key = 7;
  const auto payload = watermark::default_payload(key, o.payload_bits);
  const auto basis = spectral::basis_for_level(o.level, o.mark.first + 3 * watermark::height_triplets(o.mark), o.laplacian);
  const auto layout = watermark::height_layout(key, o.mark, o.payload_bits);
  const auto e = watermark::embed(in, key, payload, o);
  const Mesh plain = canonical_order(e.mesh).mesh;
  std::printf("%s: plain embedding, %d rounds kept, MRMS %.4f %%\n", argv[1], e.rounds, e.mrms_percent);

  Mesh joint = plain;
  const std::string anticipate = argv[2];
  for (int jr = 0; jr < joint_rounds && anticipate != "none"; ++jr) {
    const Topology t = Topology::build(joint);
    const metrics::TriangleBVH bvh(joint);
    watermark::Synchronized s = watermark::synchronize(joint, t, watermark::sync_seeds(joint, o), o);
    const std::size_t own = s.patches.size();
    for (const auto& an : split(anticipate, ',')) {
      const Mesh a = attacks::apply_attack(joint, study::parse_attack(an), 101).mesh;
      auto c = carried_back(joint, t, bvh, a, o);
      std::printf("  anticipated %s: %zu patches\n", an.c_str(), c.patches.size());
      append(s, std::move(c));
    }
    std::vector<std::vector<Vec3>> marked(s.patches.size());
    for (std::size_t k = 0; k < s.patches.size(); ++k)
      marked[k] = watermark::embed_heights(*basis, s.patches[k].mesh, payload, layout, o.mark, watermark::patch_reference(s, k));
    joint.V = watermark::transfer(joint, s, marked, o.level, o.transfer, o.transfer_bending);
    const auto d = watermark::detect(joint, key, o, &payload);
    std::printf("  joint round %d: %zu own + %zu anticipated patches; blind BER %.3f agreement %.3f, MRMS %.4f %%\n", jr + 1, own,
                s.patches.size() - own, d.ber, d.agreement, metrics::surface_distance(in, joint).rms_diag);
  }

  std::printf("%-18s %22s %22s\n", "test attack", "plain BER/agree/patch", "joint BER/agree/patch");
  for (const auto& ts : tests) {
    const auto a = study::parse_attack(ts);
    const auto dp = watermark::detect(attacks::apply_attack(plain, a, 11).mesh, key, o, &payload);
    const auto dj = watermark::detect(attacks::apply_attack(joint, a, 11).mesh, key, o, &payload);
    std::printf("%-18s %8.3f %6.3f %6zu %8.3f %6.3f %6zu\n", ts.c_str(), dp.ber, dp.agreement, dp.patches.size(), dj.ber, dj.agreement,
                dj.patches.size());
    std::fflush(stdout);
  }
  return 0;
}
