// bench_watermark [--triangles] [MESH ...]: for each mesh (default: bunny00 and horse), the blind scheme end to end
// with the default options (geodesic disks; --triangles: the chapter's curved triangles) — embed (umbilics,
// patches, heights, features, transfer, re-embedding rounds),
// then the blind detector from scratch — with wall seconds and peak resident memory of each, the distortion,
// the blind BER before each re-embedding round and the detector's final BER. Where the mark is lost (own
// lattice, transfer, re-partition, seeds) is study_sync's business.
// Curved triangles: the basis is computed once per level (spectral::basis_for_level); the first embed pays for it,
// reported apart.
// After each mesh, one blind synchronisation of the unmarked mesh split into its phases (the embedder runs one
// per round plus one; the detector one): seeds (smoothed copy, multi-scale curvature, selection), then the
// patches (disks, or partition, lattices and faired-copy references: watermark::synchronize) — where the
// embedding time goes.
#include "bench/proc_stats.hpp"
#include "mesh/io.hpp"
#include "watermark/watermark.hpp"

#include <cstdio>
#include <string>
#include <vector>

using namespace umbi;

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  watermark::WatermarkOptions o;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--triangles") {
      o.patches = watermark::Patches::kCurvedTriangles;
    } else {
      meshes.push_back(argv[i]);
    }
  }
  if (meshes.empty()) meshes = {std::string(UMBI_DEFAULT_DATA_DIR) + "/bunny00.off", std::string(UMBI_SHARED_DATA) + "/horse.off"};
  const std::uint64_t key = 0x5eed;
  const auto payload = watermark::default_payload(key, o.payload_bits);
  double t = bench::now();
  if (o.patches == watermark::Patches::kCurvedTriangles) {
    (void)spectral::basis_for_level(o.level, o.mark.first + 3 * watermark::height_triplets(o.mark), o.laplacian);
    std::printf("basis L=%d: %.3f s (once per process; cached afterwards: %.2e s)\n", o.level, bench::now() - t,
                [&] { const double t0 = bench::now(); (void)spectral::basis_for_level(o.level, o.mark.first + 3 * watermark::height_triplets(o.mark), o.laplacian); return bench::now() - t0; }());
  }
  std::printf("%-14s %8s %6s %8s %9s %8s %9s %8s %8s %9s %9s\n", "mesh", "vertices", "seeds", "patches", "embed_s", "embed_MB",
              "detect_s", "det_MB", "mrms_%", "rounds", "blind_ber");
  for (const auto& path : meshes) {
    const Mesh m = load_mesh(path).mesh;
    bench::reset_peak();
    t = bench::now();
    const auto e = watermark::embed(m, key, payload, o);
    const double te = bench::now() - t;
    const long me = bench::status_kb("VmHWM");
    bench::reset_peak();
    t = bench::now();
    const auto d = watermark::detect(e.mesh, key, o, &payload);
    const double td = bench::now() - t;
    const long md = bench::status_kb("VmHWM");
    std::string name = path.substr(path.find_last_of('/') + 1);
    std::printf("%-14s %8zu %6d %8d %9.2f %8.0f %9.2f %8.0f %8.4f %9d %9.3f\n", name.c_str(), m.nv(), e.seeds, e.patches, te, me / 1024.0,
                td, md / 1024.0, e.mrms_percent, e.rounds, d.ber);
    std::printf("  BER before each re-embedding round:");
    for (double b : e.round_ber) std::printf(" %.3f", b);
    std::printf("; detector: %zu patches, agreement %.3f, recovered %d\n", d.patches.size(), d.agreement, d.recovered ? 1 : 0);
    {
      const CanonicalMesh c = canonical_order(m);
      const Topology topo = Topology::build(c.mesh);
      double t0 = bench::now(), c0 = bench::cpu_now();
      const auto seeds = watermark::sync_seeds(c.mesh, o);
      const double ts = bench::now() - t0, cs = bench::cpu_now() - c0;
      t0 = bench::now(), c0 = bench::cpu_now();
      const auto s = watermark::synchronize(c.mesh, topo, seeds, o);
      const double tp = bench::now() - t0, cp = bench::cpu_now() - c0;
      std::printf("  one synchronisation of the unmarked mesh (the embedding ran %zu): seeds %.2f s wall / %.2f s CPU (%zu), "
                  "partition + lattices + references %.2f s / %.2f s CPU (%zu patches)\n", e.round_ber.size(), ts, cs, seeds.size(), tp, cp,
                  o.patches == watermark::Patches::kDisks ? s.disks.size() : s.patches.size());
    }
  }
}
