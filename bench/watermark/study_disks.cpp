// study_disks MESH [k=v…] [TEST…]: a prototype of the next lever of the README (session 16, "patches that
// depend on one seed each"): one geodesic disk of fixed radius around each seed (the watermark's selected
// umbilics, no virtual seed), harmonic-mapped to the unit disk, sampled on a polar grid, and marked in
// rotation-invariant spectral features, so that no partition, no coverage round and no orientation rule is
// needed: an attack that changes one seed costs one patch, and the disk's own rotation (where its harmonic
// map starts the boundary) changes nothing.
//
// Features. The residual heights h(r, θ) (mesh minus its faired copy, along the copy's normals, as the
// default scheme reads them) on rings × sectors; per ring the DFT over θ, then per angular order k the
// projection on radial functions orthonormal for the weight r on the rings (Gram–Schmidt of r^k, r^(k+2), …:
// discrete Zernike). A rotation by φ multiplies mode (k, n) by e^(−ikφ): its modulus (k ≥ 1) and the real
// k = 0 coefficient are invariant. The features, in order of Zernike degree k + 2n from `deg` on, are read and
// written in consecutive triplets with the scheme's own cell rule (height.hpp: floor_cells, read_cell,
// target_cell), one payload bit per triplet (spectral::bit_layout), votes as the default detector
// (weighted_majority).
//
// Embedding: the features' target moduli are written by a windowed synthesis on the grid (zero near the
// centre — the seed — and at the rim), corrected over `iterations`, then moved onto the mesh by the default
// least-squares transfer (watermark::transfer_rows); embed → blind re-detect → re-embed rounds as the default
// embedder, until the blind reading has BER 0 and agreement ≥ target, within the MRMS budget.
// Then each TEST attack (TYPE:S, seed 11) on both the disk-marked and the default-marked mesh (same key and
// payload), read blind.
#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "metrics/metrics.hpp"
#include "partition/harmonic.hpp"
#include "partition/partition.hpp"
#include "study_options.hpp"
#include "watermark/watermark.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <complex>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

using namespace umbi;

namespace {

struct DiskOptions {
  // Defaults: the best variant of the README's session-18 table (R 8, 3 transfers a round, target 0.8).
  double radius_percent = 8;  // geodesic radius, % of the principal diagonal
  int rings = 12, sectors = 48;
  int first_degree = 4;       // lowest Zernike degree read
  int features = 48;          // features read (⌊features/3⌋ triplets)
  double inner_guard = 0.3, rim_guard = 0.15;  // window: 0 below inner_guard·R, 0 at the rim
  int iterations = 10;
  int rounds = 10;
  int transfers = 3;  // transfers per round (see main)
  double target = 0.8;
  double budget = 0.05;
  double strength = 1.0;
  double step = 0.5;          // cell width floor, × the features' rms (HeightOptions::step for the default scheme)
  std::uint64_t key = 7;
  bool plain = true;          // also run the default scheme
};

struct Sample {
  std::vector<std::pair<int, double>> w;  // mesh vertex, weight
  bool ok = false;
};
struct Disk {
  std::vector<Sample> s;  // ring-major
  int vertices = 0;
};

struct Mode {
  int k, n;
};

// Radial functions φ_{k,n}(r_i) orthonormal for Σ_i r_i φ φ', and the feature modes in degree order.
struct Basis {
  DiskOptions o;
  std::vector<double> r;
  std::vector<Mode> modes;
  std::vector<std::vector<double>> phi;  // per mode, per ring
  explicit Basis(const DiskOptions& d) : o(d) {
    for (int i = 0; i < o.rings; ++i) r.push_back((i + 0.5) / o.rings);
    std::vector<std::vector<std::vector<double>>> per_k;  // [k][n][ring]
    const int kmax = o.sectors / 2 - 1;
    for (int deg = o.first_degree; static_cast<int>(modes.size()) < o.features && deg < 64; ++deg) {
      for (int k = deg; k >= 0; k -= 2) {
        const int n = (deg - k) / 2;
        if (k > kmax || n >= o.rings) continue;
        modes.push_back({k, n});
        if (static_cast<int>(modes.size()) >= o.features) break;
      }
    }
    for (const Mode& m : modes) phi.push_back(radial(m.k, m.n));
  }
  std::vector<double> radial(int k, int n) const {
    std::vector<std::vector<double>> q;
    for (int j = 0; j <= n; ++j) {
      std::vector<double> f(r.size());
      for (std::size_t i = 0; i < r.size(); ++i) f[i] = std::pow(r[i], k + 2 * j);
      for (const auto& g : q) {
        double d = 0;
        for (std::size_t i = 0; i < r.size(); ++i) d += r[i] * f[i] * g[i];
        for (std::size_t i = 0; i < r.size(); ++i) f[i] -= d * g[i];
      }
      double nn = 0;
      for (std::size_t i = 0; i < r.size(); ++i) nn += r[i] * f[i] * f[i];
      nn = std::sqrt(nn);
      for (double& x : f) x /= nn;
      q.push_back(f);
    }
    return q.back();
  }
  // Complex mode coefficients of grid heights h (ring-major).
  std::vector<std::complex<double>> analyse(const std::vector<double>& h) const {
    const int R = o.rings, S = o.sectors;
    std::vector<std::complex<double>> a(modes.size());
    for (std::size_t m = 0; m < modes.size(); ++m) {
      const int k = modes[m].k;
      std::complex<double> acc = 0;
      for (int i = 0; i < R; ++i) {
        std::complex<double> c = 0;
        for (int j = 0; j < S; ++j) c += h[i * S + j] * std::polar(1.0, -k * 2 * std::numbers::pi * j / S);
        acc += r[i] * phi[m][i] * c / static_cast<double>(S);
      }
      a[m] = acc;
    }
    return a;
  }
  double window(double x) const {
    auto smooth = [](double t) { t = std::clamp(t, 0.0, 1.0); return t * t * (3 - 2 * t); };
    return smooth((x - o.inner_guard) / o.inner_guard) * smooth((1 - x) / o.rim_guard);
  }
  // Grid heights whose coefficients change by da (before the window), times the window.
  std::vector<double> synthesise(const std::vector<std::complex<double>>& da) const {
    const int R = o.rings, S = o.sectors;
    std::vector<double> h(static_cast<std::size_t>(R * S), 0.0);
    for (std::size_t m = 0; m < modes.size(); ++m) {
      if (da[m] == 0.0) continue;
      const int k = modes[m].k;
      const std::complex<double> A = k == 0 ? da[m] : 2.0 * da[m];
      for (int i = 0; i < R; ++i)
        for (int j = 0; j < S; ++j) h[i * S + j] += (A * std::polar(1.0, k * 2 * std::numbers::pi * j / S)).real() * phi[m][i];
    }
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < S; ++j) h[i * S + j] *= window(r[i]);
    return h;
  }
};

double feature(const Basis& b, std::size_t m, const std::complex<double>& a) { return b.modes[m].k == 0 ? a.real() : std::abs(a); }

struct Sync {
  std::vector<umbilics::Umbilic> seeds;
  Mesh ref;  // faired copy
  std::vector<Vec3> nref, nm;
  std::vector<Disk> disks;
};

Disk build_disk(const Mesh& geo, const Topology& t, const umbilics::Umbilic& u, double R, const DiskOptions& o) {
  Disk d;
  geodesic::GeodesicOptions go;
  go.max_distance = 1.5 * R;
  const auto f = geodesic::propagate(geo, t, {geodesic::SurfacePoint{u.triangle, u.barycentric}}, go);
  const std::vector<int> comp = partition::faces_within(geo, t, f.distance, R, u.triangle);
  partition::DiskMap map = partition::harmonic_clipped_disk_map(geo, t, comp, f.distance, R);
  if (!map.bijective()) map = partition::harmonic_disk_map(geo, comp);
  if (!map.ok) return d;
  for (int v : map.vertices) d.vertices += v >= 0;
  const partition::UVLocator loc(map);
  for (int i = 0; i < o.rings; ++i) {
    const double r = (i + 0.5) / o.rings;
    for (int j = 0; j < o.sectors; ++j) {
      const double th = 2 * std::numbers::pi * j / o.sectors;
      Eigen::Vector3d w;
      Sample s;
      const int lf = loc.locate(Eigen::Vector2d(r * std::cos(th), r * std::sin(th)), w);
      if (lf >= 0) {
        s.ok = true;
        for (int c = 0; c < 3; ++c) {
          const int lv = map.local_faces[lf][c];
          const int v = map.vertices[lv];
          if (v >= 0) {
            s.w.push_back({v, w[c]});
          } else {
            const auto& e = map.edge_points[lv];
            s.w.push_back({e.a, (1 - e.t) * w[c]});
            s.w.push_back({e.b, e.t * w[c]});
          }
        }
      }
      d.s.push_back(std::move(s));
    }
  }
  return d;
}

Sync synchronise(const Mesh& m, const watermark::WatermarkOptions& wo, const DiskOptions& o) {
  Sync s;
  s.seeds = watermark::sync_seeds(m, wo);
  const Mesh geo = watermark::sync_surface(m, wo);
  const Topology t = Topology::build(geo);
  s.ref = implicit_fairing(m, wo.residual_fairing);
  s.nref = vertex_normals(s.ref);
  s.nm = vertex_normals(m);
  const double R = o.radius_percent / 100 * principal_diagonal(m);
  s.disks.resize(s.seeds.size());
  tbb::parallel_for(std::size_t{0}, s.seeds.size(), [&](std::size_t i) { s.disks[i] = build_disk(geo, t, s.seeds[i], R, o); });
  return s;
}

std::vector<double> heights(const Mesh& m, const Sync& s, const Disk& d) {
  std::vector<double> h(d.s.size(), 0.0);
  for (std::size_t q = 0; q < d.s.size(); ++q) {
    if (!d.s[q].ok) continue;
    Vec3 p = Vec3::Zero(), pr = Vec3::Zero(), n = Vec3::Zero();
    for (const auto& [v, w] : d.s[q].w) p += w * m.V[v], pr += w * s.ref.V[v], n += w * s.nref[v];
    h[q] = (p - pr).dot(n.normalized());
  }
  return h;
}

struct Reading {
  spectral::TripletReading r;
  std::vector<double> targets;  // per triplet the median's target value (embedding)
  std::vector<int> mid;         // per triplet, the mode index of its median
};

Reading read_features(const Basis& b, const std::vector<std::complex<double>>& a, const spectral::BitLayout& layout,
                      const watermark::HeightOptions& ho, const std::vector<std::uint8_t>* payload, double strength, double step) {
  Reading out;
  const std::size_t nt = b.modes.size() / 3;
  double rms = 0;
  for (std::size_t m = 0; m < 3 * nt; ++m) rms += std::norm(feature(b, m, a[m]));
  rms = std::sqrt(rms / std::max<std::size_t>(1, 3 * nt));
  for (std::size_t j = 0; j < nt; ++j) {
    std::array<std::pair<double, int>, 3> f;
    for (int c = 0; c < 3; ++c) f[c] = {feature(b, 3 * j + c, a[3 * j + c]), static_cast<int>(3 * j + c)};
    std::sort(f.begin(), f.end());
    const double range = f[2].first - f[0].first;
    const int cells = range > 0 ? watermark::floor_cells(range, step * rms, ho.cells) : 2;
    const double x = range > 0 ? cells * (f[1].first - f[0].first) / range : 0.5 * cells;
    const auto c = watermark::read_cell(x, cells);
    out.r.bits.push_back(c.bit);
    out.r.soft.push_back(c.soft);
    out.r.cells.push_back(cells);
    out.mid.push_back(f[1].second);
    if (payload) {
      const bool bit = (*payload)[layout.bit_of[j]];
      out.targets.push_back(f[0].first + watermark::target_cell(x, bit, cells, strength) * range / cells);
    }
  }
  return out;
}

struct Read {
  double ber = 1, agreement = 0;
  int disks = 0;
};

Read detect(const Mesh& m, const Basis& b, const spectral::BitLayout& layout, const watermark::WatermarkOptions& wo, const DiskOptions& o,
            const std::vector<std::uint8_t>& payload, const Sync* given = nullptr) {
  std::optional<Sync> own;
  if (!given) own = synchronise(m, wo, o);
  const Sync& s = given ? *given : *own;
  std::vector<spectral::PatchVote> votes;
  for (const Disk& d : s.disks) {
    if (d.s.empty()) continue;
    const auto r = read_features(b, b.analyse(heights(m, s, d)), layout, wo.mark, nullptr, 1, o.step);
    votes.push_back(spectral::vote(r.r, layout, wo.payload_bits));
  }
  Read out;
  out.disks = static_cast<int>(votes.size());
  if (votes.empty()) return out;
  const auto bits = watermark::weighted_majority(votes, wo.payload_bits);
  out.ber = spectral::bit_error_rate(bits, payload);
  for (const auto& v : votes) out.agreement += 1 - 2 * spectral::bit_error_rate(v.bits, bits);
  out.agreement /= votes.size();
  if (std::getenv("DISKS_VERBOSE")) {
    std::printf("    per-disk BER:");
    for (std::size_t k = 0; k < votes.size(); ++k) std::printf(" %.2f", spectral::bit_error_rate(votes[k].bits, payload));
    std::printf("\n    seeds:");
    for (const auto& u : s.seeds) std::printf(" (%.4f %.4f %.4f)", u.position.x(), u.position.y(), u.position.z());
    std::printf("\n");
  }
  return out;
}

// One embedding round into the disks of s: grid displacement per disk, then the least-squares transfer.
std::vector<Vec3> embed_round(const Mesh& m, const Sync& s, const Basis& b, const spectral::BitLayout& layout,
                              const watermark::WatermarkOptions& wo, const DiskOptions& o, const std::vector<std::uint8_t>& payload) {
  std::vector<Eigen::Triplet<double>> rows;
  std::vector<double> rhs;
  for (const Disk& d : s.disks) {
    if (d.s.empty()) continue;
    const std::vector<double> h0 = heights(m, s, d);
    std::vector<double> delta(h0.size(), 0.0);
    for (int it = 0; it < o.iterations; ++it) {
      std::vector<double> h = h0;
      for (std::size_t q = 0; q < h.size(); ++q) h[q] += delta[q];
      const auto a = b.analyse(h);
      const Reading r = read_features(b, a, layout, wo.mark, &payload, o.strength, o.step);
      std::vector<std::complex<double>> da(a.size(), 0.0);
      for (std::size_t j = 0; j < r.mid.size(); ++j) {
        const int mm = r.mid[j];
        const double t = r.targets[j];
        if (b.modes[mm].k == 0) da[mm] = t - a[mm].real();
        else da[mm] = std::abs(a[mm]) > 0 ? a[mm] * (t / std::abs(a[mm]) - 1) : std::complex<double>(t, 0);
      }
      const auto dh = b.synthesise(da);
      for (std::size_t q = 0; q < delta.size(); ++q) delta[q] += dh[q];
    }
    for (std::size_t q = 0; q < d.s.size(); ++q) {
      if (!d.s[q].ok) continue;
      Vec3 n = Vec3::Zero();
      for (const auto& [v, w] : d.s[q].w) n += w * s.nm[v];
      n.normalize();
      const int row = static_cast<int>(rhs.size());
      for (const auto& [v, w] : d.s[q].w) rows.emplace_back(row, v, w * s.nm[v].dot(n));
      rhs.push_back(delta[q]);
    }
  }
  return watermark::transfer_rows(m, s.nm, rows, rhs, wo.transfer_bending);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: study_disks MESH [k=v…] [TYPE:S…]\n");
    return 2;
  }
  watermark::WatermarkOptions wo;
  DiskOptions o;
  std::vector<std::string> tests;
  const bool args_ok = study::parse_arguments(argc, argv, 2, wo, tests, [&](const std::string& k, double v) {
    if (k == "R") o.radius_percent = v;
    else if (k == "rings") o.rings = static_cast<int>(v);
    else if (k == "sectors") o.sectors = static_cast<int>(v);
    else if (k == "deg") o.first_degree = static_cast<int>(v);
    else if (k == "features") o.features = static_cast<int>(v);
    else if (k == "inner") o.inner_guard = v;
    else if (k == "rim") o.rim_guard = v;
    else if (k == "iters") o.iterations = static_cast<int>(v);
    else if (k == "drounds") o.rounds = static_cast<int>(v);
    else if (k == "target") o.target = v;
    else if (k == "budget") o.budget = v;
    else if (k == "dstrength") o.strength = v;
    else if (k == "plain") o.plain = v != 0;
    else if (k == "dstep") o.step = v;
    else if (k == "dxfer") o.transfers = static_cast<int>(v);
    else if (k == "key") o.key = static_cast<std::uint64_t>(v);
    else return false;
    return true;
  });
  if (!args_ok) return 2;
  const Mesh in = canonical_order(load_mesh(argv[1]).mesh).mesh;
  const std::uint64_t key = o.key;
  const auto payload = watermark::default_payload(key, wo.payload_bits);
  const Basis b(o);
  const int nt = static_cast<int>(b.modes.size()) / 3;
  const auto layout = spectral::bit_layout(key, 1, nt, wo.payload_bits);
  std::printf("%s: %zu vertices; disks R %.1f %%, %d x %d grid, %zu features (degree %d..%d), %d triplets\n", argv[1], in.nv(),
              o.radius_percent, o.rings, o.sectors, b.modes.size(), o.first_degree, b.modes.back().k + 2 * b.modes.back().n, nt);

  Mesh cur = in, best = in;
  double best_ber = 2, best_agree = -1, best_mrms = 0;
  for (int round = 0; round <= o.rounds; ++round) {
    const Sync s = synchronise(cur, wo, o);
    const Read r = detect(cur, b, layout, wo, o, payload, &s);
    const double mrms = round > 0 ? metrics::surface_distance(in, cur).rms_diag : 0;
    int dv = 0, nd = 0;
    for (const auto& d : s.disks) if (!d.s.empty()) dv += d.vertices, ++nd;
    std::printf("  round %d: %zu seeds, %d disks (mean %d vertices), blind BER %.3f agreement %.3f, MRMS %.4f %%\n", round, s.seeds.size(), nd,
                nd ? dv / nd : 0, r.ber, r.agreement, mrms);
    std::fflush(stdout);
    if (round > 0 && mrms <= o.budget && (r.ber < best_ber || (r.ber == best_ber && r.agreement > best_agree))) {
      best = cur, best_ber = r.ber, best_agree = r.agreement, best_mrms = mrms;
    }
    if (round > 0 && ((r.ber == 0 && r.agreement >= o.target) || mrms > o.budget)) break;
    if (round == o.rounds) break;
    cur.V = embed_round(cur, s, b, layout, wo, o, payload);
    // Transfer iterations: the same disks (samples), the heights re-read on the moved mesh over its own faired
    // copy, re-targeted and transferred again, so that the mesh — not only the grid — carries the mark.
    for (int it = 1; it < o.transfers; ++it) {
      Sync again = s;
      again.ref = implicit_fairing(cur, wo.residual_fairing);
      again.nref = vertex_normals(again.ref);
      again.nm = vertex_normals(cur);
      cur.V = embed_round(cur, again, b, layout, wo, o, payload);
    }
  }
  std::printf("disk embedding kept: BER %.3f agreement %.3f MRMS %.4f %%\n", best_ber, best_agree, best_mrms);
  Mesh plain;
  if (o.plain) {
    const auto e = watermark::embed(in, key, payload, wo);
    plain = e.mesh;
    std::printf("default embedding: %d rounds, MRMS %.4f %%\n", e.rounds, e.mrms_percent);
  }
  std::printf("%-16s %24s %24s\n", "test attack", "disks BER/agree/n", "default BER/agree/n");
  for (const auto& ts : tests) {
    const auto a = study::parse_attack(ts);
    const Read dr = detect(attacks::apply_attack(best, a, 11).mesh, b, layout, wo, o, payload);
    std::printf("%-16s %10.3f %6.3f %5d", ts.c_str(), dr.ber, dr.agreement, dr.disks);
    if (o.plain) {
      const auto dp = watermark::detect(attacks::apply_attack(plain, a, 11).mesh, key, wo, &payload);
      std::printf(" %10.3f %6.3f %5zu", dp.ber, dp.agreement, dp.patches.size());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
