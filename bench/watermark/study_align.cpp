// study_align MESH ATTACK [key]: can the detector re-align each patch's lattice by itself? After the blind
// synchronisation of the attacked marked mesh, each patch's lattice triangle (its corners in the patch's disk
// map) is perturbed by small in-plane moves and re-sampled; the payload-blind criterion is the mean |soft| of
// the patch's triplets (a marked triplet read where it was written sits at its cell's centre, |soft| ≈ 1;
// read elsewhere it is uniform, mean 0.5). Reports per patch the BER against the payload at the synchronised
// lattice, at the criterion's best lattice, and the best BER any tried lattice gives (an oracle bound).
//   ATTACK: none | TYPE:S (noise, smoothing, decimation, subdivision, midpoint, cropping, quantization)
#include "attacks/attacks.hpp"
#include "mesh/fairing.hpp"
#include "mesh/io.hpp"
#include "remesh/remesh.hpp"
#include "watermark/watermark.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace umbi;
namespace wm = umbi::watermark;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: study_align MESH ATTACK [key]\n");
    return 2;
  }
  const std::string path = argv[1], attack = argv[2], keytext = argc > 3 ? argv[3] : "k4";
  wm::WatermarkOptions o;
  o.patches = wm::Patches::kCurvedTriangles;  // a study of the curved triangles' alignment
  const std::uint64_t key = wm::key_from_string(keytext);
  const auto payload = wm::default_payload(key, o.payload_bits);
  const std::string cache = "/tmp/study_align_" + std::filesystem::path(path).stem().string() + "_" + keytext + ".off";
  Mesh marked;
  if (std::filesystem::exists(cache)) {
    marked = load_mesh(cache).mesh;
  } else {
    const Mesh in = load_mesh(path).mesh;
    const auto e = wm::embed(in, key, payload, o);
    std::printf("embedded: %d rounds, MRMS %.4f %%, agreement %.3f\n", e.rounds, e.mrms_percent, e.check.agreement);
    marked = e.mesh;
    save_mesh(cache, marked);
  }
  Mesh att = marked;
  if (attack != "none") {
    attacks::AttackOptions a;
    const auto colon = attack.find(':');
    a.type = attack.substr(0, colon);
    a.strength = colon == std::string::npos ? 0.0 : std::atof(attack.c_str() + colon + 1);
    if (a.type == "midpoint") a.type = "subdivision", a.scheme = "midpoint";
    if (a.type == "smoothing") a.lambda = 0.1;
    att = attacks::apply_attack(marked, a, 11).mesh;
  }
  const CanonicalMesh c = canonical_order(att);
  const Topology t = Topology::build(c.mesh);
  const wm::Synchronized s = wm::synchronize(c.mesh, t, wm::sync_seeds(c.mesh, o), o);
  const wm::Detection d0 = wm::read_payload(c.mesh, s, key, o, &payload);
  std::printf("%s %s: %zu patches, blind BER %.3f agreement %.3f\n", path.c_str(), attack.c_str(), s.patches.size(), d0.ber,
              d0.agreement);
  const Mesh faired = implicit_fairing(c.mesh, o.residual_fairing);
  const auto basis = spectral::basis_for_level(o.level, o.mark.first + 3 * wm::height_triplets(o.mark), o.laplacian);
  const auto layout = wm::height_layout(key, o.mark, o.payload_bits);
  const Mesh lattice = remesh::regular_triangle(o.level);
  const int n = 1 << o.level;

  struct Eval {
    bool ok = false;
    double soft = 0, ber = 1;
    std::vector<spectral::PatchVote> vote;
  };
  double sum_base = 0, sum_crit = 0, sum_oracle = 0;
  int better = 0, worse = 0;
  std::vector<spectral::PatchVote> votes_base, votes_crit;
  for (std::size_t k = 0; k < s.patches.size(); ++k) {
    const partition::Patch& P = s.partition.patches[k];
    const partition::UVLocator loc(P.disk);
    const Eigen::Vector2d c0 = P.corners[P.corner[0]], c1 = P.corners[P.corner[1]], c2 = P.corners[P.corner[2]];
    const double side = ((c1 - c0).norm() + (c2 - c1).norm() + (c0 - c2).norm()) / 3;
    const double spacing = side / n;
    auto eval = [&](const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& a2) {
      Eval e;
      Mesh L;
      L.F = lattice.F;
      L.V.resize(lattice.V.size());
      std::vector<Vec3> ref(lattice.V.size());
      for (std::size_t v = 0; v < lattice.V.size(); ++v) {
        const double a = lattice.V[v].x(), b = lattice.V[v].y();
        const Eigen::Vector2d uv = (1 - a - b) * a0 + a * a1 + b * a2;
        Eigen::Vector3d w;
        if (loc.locate(uv, w) < 0) return e;
        L.V[v] = partition::map_to_surface(c.mesh, P.disk, loc, uv);
        ref[v] = partition::map_to_surface(faired, P.disk, loc, uv);
      }
      const auto r = wm::read_heights(*basis, L, layout, o.mark, &ref);
      double sm = 0;
      for (double x : r.soft) sm += std::abs(x);
      e.soft = r.soft.empty() ? 0 : sm / static_cast<double>(r.soft.size());
      e.vote = {spectral::vote(r, layout, o.payload_bits)};
      e.ber = spectral::bit_error_rate(e.vote[0].bits, payload);
      e.ok = true;
      return e;
    };
    const Eval base = eval(c0, c1, c2);
    if (!base.ok) continue;
    // Coordinate search over the six corner coordinates, steps of a quarter spacing halving down to 1/16.
    Eigen::Vector2d a[3] = {c0, c1, c2};
    Eval best = base;
    double oracle = base.ber;
    for (double step = 0.5 * spacing; step >= spacing / 16; step *= 0.5) {
      bool moved = true;
      for (int pass = 0; pass < 4 && moved; ++pass) {
        moved = false;
        for (int corner = 0; corner < 3; ++corner)
          for (int axis = 0; axis < 2; ++axis)
            for (double sg : {1.0, -1.0}) {
              Eigen::Vector2d b[3] = {a[0], a[1], a[2]};
              b[corner][axis] += sg * step;
              const Eval e = eval(b[0], b[1], b[2]);
              if (!e.ok) continue;
              oracle = std::min(oracle, e.ber);
              if (e.soft > best.soft) {
                best = e;
                a[0] = b[0], a[1] = b[1], a[2] = b[2];
                moved = true;
              }
            }
      }
    }
    const double shift = ((a[0] - c0).norm() + (a[1] - c1).norm() + (a[2] - c2).norm()) / 3 / spacing;
    std::printf("patch %2zu: soft %.3f → %.3f, BER %.3f → %.3f (oracle %.3f), mean corner move %.2f spacings\n", k, base.soft,
                best.soft, base.ber, best.ber, oracle, shift);
    sum_base += base.ber, sum_crit += best.ber, sum_oracle += oracle;
    better += best.ber < base.ber, worse += best.ber > base.ber;
    votes_base.push_back(base.vote[0]);
    votes_crit.push_back(best.vote[0]);
  }
  const double np = std::max<double>(1, votes_base.size());
  const auto bits_base = wm::weighted_majority(votes_base, o.payload_bits);
  const auto bits_crit = wm::weighted_majority(votes_crit, o.payload_bits);
  std::printf("mean patch BER: synchronised %.3f, re-aligned %.3f, oracle %.3f; re-alignment better on %d, worse on %d\n",
              sum_base / np, sum_crit / np, sum_oracle / np, better, worse);
  std::printf("payload BER: synchronised %.3f, re-aligned %.3f\n", spectral::bit_error_rate(bits_base, payload),
              spectral::bit_error_rate(bits_crit, payload));
}
