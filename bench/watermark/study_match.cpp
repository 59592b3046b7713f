// study_match MARKED ATTACKED KEY [k=v...]: where an attack costs the disks' vote. Both meshes are read blind
// (their own seeds); each disk of the attacked mesh is matched to the marked mesh's disk whose seed is
// nearest (same type, within match=P % of the diagonal, default 1), and printed with both agreements and BERs,
// so a lost payload can be told apart as new seeds (unmatched disks reading noise) or as matched disks whose
// features the attack moved. Keys: match=P, mslack=N (the marked mesh's seeds selected with score_slack N: is a
// new seed a near miss of its selection?), transport=1 (also read the attacked mesh with the marked mesh's seeds
// carried over by closest point: the attack's cost to the features alone) and those of study_options.hpp.
#include "study_options.hpp"
#include "mesh/io.hpp"
#include "metrics/bvh.hpp"
#include "watermark/watermark.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace umbi;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: study_match MARKED ATTACKED KEY [k=v...]\n");
    return 2;
  }
  watermark::WatermarkOptions o;
  double match = 1.0, mslack = -1, transport = 0;
  std::vector<std::string> rest;
  if (!study::parse_arguments(argc, argv, 4, o, rest, [&](const std::string& k, double v) {
        return (k == "match" && (match = v, true)) || (k == "mslack" && (mslack = v, true)) || (k == "transport" && (transport = v, true));
      }))
    return 2;
  if (!rest.empty()) {
    std::fprintf(stderr, "unexpected argument %s\n", rest.front().c_str());
    return 2;
  }
  const std::uint64_t key = watermark::key_from_string(argv[3]);
  const auto payload = watermark::default_payload(key, o.payload_bits);
  struct Read {
    Mesh m;
    std::vector<umbilics::Umbilic> seeds;
    watermark::Detection d;
  };
  const auto read = [&](const char* path, bool marked) {
    Read r;
    r.m = load_mesh(path).mesh;
    watermark::WatermarkOptions so = o;
    if (marked && mslack >= 0) so.features.select.score_slack = static_cast<int>(mslack);
    r.seeds = watermark::sync_seeds(r.m, so);
    r.d = watermark::detect_with_seeds(r.m, r.seeds, key, o, &payload);
    std::printf("%s: %zu seeds, %zu patches, agreement %.3f, ber %.4f\n", path, r.seeds.size(), r.d.patches.size(), r.d.agreement, r.d.ber);
    return r;
  };
  const Read a = read(argv[1], true), b = read(argv[2], false);
  const double tol = match * 0.01 * bbox_diagonal(a.m);
  std::vector<int> patch_of_seed(a.seeds.size(), -1);
  for (std::size_t k = 0; k < a.d.patches.size(); ++k) patch_of_seed[a.d.patches[k].seeds[0]] = static_cast<int>(k);
  std::printf("%-5s %-9s %5s %8s %8s %7s %8s %7s  bits (payload bit 0 first; x = differs from the payload)\n", "disk", "type", "score",
              "dist%", "agr_att", "ber_att", "agr_mark", "ber_mark");
  int matched = 0;
  for (std::size_t k = 0; k < b.d.patches.size(); ++k) {
    const auto& u = b.seeds[b.d.patches[k].seeds[0]];
    int best = -1;
    double bd = tol;
    for (std::size_t s = 0; s < a.seeds.size(); ++s) {
      const double dist = (a.seeds[s].position - u.position).norm();
      if (a.seeds[s].wedge == u.wedge && dist <= bd) bd = dist, best = static_cast<int>(s);
    }
    const int pa = best >= 0 ? patch_of_seed[best] : -1;
    if (pa >= 0) ++matched;
    std::string bits;
    for (std::size_t i = 0; i < b.d.patches[k].bits.size(); ++i) bits += b.d.patches[k].bits[i] == payload[i] ? '.' : 'x';
    std::printf("%-5zu %-9s %5d %8s %8.3f %7.4f %8s %7s  %s\n", k, u.type_name(), u.score, best >= 0 ? std::to_string(100 * bd / bbox_diagonal(a.m)).substr(0, 6).c_str() : "new",
                b.d.patches[k].agreement, b.d.patches[k].ber, pa >= 0 ? std::to_string(a.d.patches[pa].agreement).substr(0, 6).c_str() : "-",
                pa >= 0 ? std::to_string(a.d.patches[pa].ber).substr(0, 6).c_str() : "-", bits.c_str());
  }
  std::printf("matched %d of %zu attacked disks (%zu marked)\n", matched, b.d.patches.size(), a.d.patches.size());
  if (transport != 0) {
    // The marked mesh's own seeds carried to the attacked mesh (closest point on its synchronisation surface):
    // what the disks read where the seeds did not move — the attack's cost to the features alone.
    const Mesh geo = watermark::sync_surface(b.m, o);
    const metrics::TriangleBVH bvh(geo);
    std::vector<umbilics::Umbilic> carried = a.seeds;
    for (auto& u : carried) {
      const auto h = bvh.closest(u.position);
      u.triangle = h.face;
      u.barycentric = h.barycentric;
      u.position = h.point;
    }
    const auto d = watermark::detect_with_seeds(b.m, carried, key, o, &payload);
    std::printf("with the marked seeds carried over: agreement %.3f, ber %.4f; per disk (marked disk: ber carried / ber marked):", d.agreement,
                d.ber);
    for (std::size_t k = 0; k < d.patches.size(); ++k) std::printf(" %d:%.3f/%.3f", d.patches[k].seeds[0], d.patches[k].ber,
                                                                     a.d.patches[static_cast<std::size_t>(patch_of_seed[d.patches[k].seeds[0]])].ber);
    std::printf("\n");
  }
  return 0;
}
