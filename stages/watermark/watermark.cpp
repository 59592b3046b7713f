#include "watermark/watermark.hpp"

#include "mesh/fairing.hpp"
#include "mesh/random.hpp"
#include "metrics/metrics.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

namespace umbi::watermark {

namespace {

std::shared_ptr<const spectral::SpectralBasis> basis_of(const WatermarkOptions& o) {
  return spectral::basis_for_level(o.level, o.mark.first + 3 * height_triplets(o.mark), o.laplacian);
}

// Seeds given in the input's face order, expressed on the canonical mesh (same points).
std::vector<umbilics::Umbilic> seeds_to_canonical(const CanonicalMesh& c, std::vector<umbilics::Umbilic> seeds) {
  std::vector<int> canonical_face(c.face_original.size());
  for (std::size_t f = 0; f < c.face_original.size(); ++f) canonical_face[c.face_original[f]] = static_cast<int>(f);
  for (auto& u : seeds) {
    if (u.triangle < 0 || u.triangle >= static_cast<int>(canonical_face.size()))
      throw std::invalid_argument("watermark: seed triangle " + std::to_string(u.triangle) + " is not a face of the mesh");
    const int f = canonical_face[u.triangle];
    const Vec3 w = u.barycentric;
    // Canonical corner k is input corner (k + shift) % 3.
    for (int k = 0; k < 3; ++k) u.barycentric[k] = w[(k + c.face_shift[f]) % 3];
    u.triangle = f;
  }
  return seeds;
}


// Lattice cell of barycentric lattice point (a, b) ∈ triangle (corners (0,0), (1,0), (0,1)): three lattice
// indices and their interpolation weights (regular_triangle's row order).
void lattice_weights(double a, double b, int n, std::array<int, 3>& idx, Vec3& w) {
  auto index = [n](int i, int j) { return j * (n + 1) - j * (j - 1) / 2 + i; };
  const double x = std::clamp(a, 0.0, 1.0) * n, y = std::clamp(b, 0.0, 1.0) * n;
  int i = std::min(static_cast<int>(std::floor(x)), n - 1), j = std::min(static_cast<int>(std::floor(y)), n - 1);
  if (i + j > n - 1) {  // beyond the hypotenuse's last cell row (rounding): back into the last lower cell
    const int over = i + j - (n - 1);
    if (i >= over) i -= over; else { j -= over - i; i = 0; }
  }
  const double fx = x - i, fy = y - j;
  if (fx + fy <= 1.0 || i + j + 1 >= n) {
    idx = {index(i, j), index(i + 1, j), index(i, j + 1)};
    w = Vec3(1 - fx - fy, fx, fy);
  } else {
    idx = {index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)};
    w = Vec3(1 - fy, fx + fy - 1, 1 - fx);
  }
}

// The lattice must be the exact image of the regular uv lattice (transfer() inverts that map), so the
// watertight stitching of shared sides and corners is off; the Hausdorff report is not needed.
remesh::RemeshOptions lattice_options(int level) {
  remesh::RemeshOptions ro;
  ro.level = level;
  ro.merge_shared_edges = false;
  ro.merge_corners = false;
  ro.hausdorff = false;
  return ro;
}

}  // namespace

Mesh sync_surface(const Mesh& m, const WatermarkOptions& o) {
  if (o.sync_fairing.wavelength_percent > 0) return implicit_fairing(m, o.sync_fairing);
  if (o.sync_smoothing.iterations > 0) {
    // Swept in the canonical order, so that the smoothed positions do not depend on the vertex order, rounding
    // included: the detector's pipeline nodes smooth the attacked mesh as it comes, detect() its canonical copy.
    const CanonicalMesh c = canonical_order(m);
    return with_canonical_positions(m, c, attacks::smoothing(c.mesh, o.sync_smoothing).mesh.V);
  }
  return m;
}

curvature::SamplingOptions seed_sampling(const WatermarkOptions& o) {
  curvature::SamplingOptions s = o.features.curvature.sampling;
  if (s.spacing < 0) s.spacing = o.patches == Patches::kDisks ? o.disks.seed_sample_spacing : 0.0;
  return s;
}

umbilics::UmbilicsOptions seed_options(const WatermarkOptions& o) {
  umbilics::UmbilicsOptions f = o.features;
  f.curvature.sampling = seed_sampling(o);
  return f;
}

namespace {

// The seeds on the synchronisation surface `geo` (sync_surface of the mesh), in its own canonical order, as the
// pipeline's umbilic nodes run (prepare_mesh): the embedder's check, detect() and the pipeline's detector then
// find bit-identical seeds.
// With o.hypotheses > 0 also the alternative seed sets (umbilics::select_hypotheses), the selection first.
std::vector<std::vector<umbilics::Umbilic>> seed_sets_on(const Mesh& geo, const WatermarkOptions& o) {
  const CanonicalMesh c = canonical_order(geo);
  umbilics::UmbilicsOptions f = seed_options(o);
  f.selection_only = true;  // the seeds are the selection; scales that cannot change it are not estimated
  umbilics::UmbilicsResult r = umbilics::detect_robust_umbilics(c.mesh, f);
  std::vector<std::vector<umbilics::Umbilic>> sets;
  if (o.hypotheses > 0)
    sets = umbilics::select_hypotheses(c.mesh, r.scales, f.select, o.hypotheses);
  else
    sets.push_back(std::move(r.selected));
  for (auto& s : sets) s = umbilics::from_canonical(c, std::move(s));
  return sets;
}

// synchronize() on an already computed synchronisation surface `geo` of m.
Synchronized synchronize_on(const Mesh& m, const Topology& t, const Mesh& geo, const std::vector<std::vector<umbilics::Umbilic>>& sets,
                            const WatermarkOptions& o);

// The surface the partition and its maps are built on: the faired copy (partition_fairing), or the seeds' own
// (sync_surface of m; `seed_surface` when it is already computed).
Mesh partition_surface(const Mesh& m, const WatermarkOptions& o, const Mesh* seed_surface = nullptr) {
  if (o.partition_fairing.wavelength_percent > 0) return implicit_fairing(m, o.partition_fairing);
  return seed_surface ? *seed_surface : sync_surface(m, o);
}

// The blind detector's synchronisation of m from scratch: seeds (and partition) on one smoothed copy.
Synchronized blind_synchronize(const Mesh& m, const Topology& t, const WatermarkOptions& o) {
  const Mesh geo = sync_surface(m, o);
  return synchronize_on(m, t, partition_surface(m, o, &geo), seed_sets_on(geo, o), o);
}

}  // namespace

std::vector<umbilics::Umbilic> sync_seeds(const Mesh& m, const WatermarkOptions& o) {
  WatermarkOptions one = o;
  one.hypotheses = 0;
  return std::move(seed_sets_on(sync_surface(m, one), one).front());
}

std::uint64_t key_from_string(const std::string& key) { return hash_string(key); }

std::vector<std::uint8_t> default_payload(std::uint64_t key, int payload_bits) {
  Rng rng(mix_seed(key, hash_string("payload")));
  std::vector<std::uint8_t> bits(static_cast<std::size_t>(std::max(0, payload_bits)));
  for (auto& b : bits) b = static_cast<std::uint8_t>(rng.next() >> 63);
  return bits;
}

const std::vector<Vec3>* patch_reference(const std::vector<std::vector<Vec3>>& references, std::size_t k) {
  return k < references.size() ? &references[k] : nullptr;
}

std::vector<remesh::RemeshedPatch> lattices(const Mesh& m, const partition::Partition& p, int level) {
  return remesh::remesh(m, p, lattice_options(level));
}

namespace {
// The lattice points of p's patches on `faired` (m's faired copy: same connectivity), appended to out.
void append_references(const Mesh& faired, const partition::Partition& p, int level, std::vector<std::vector<Vec3>>& out) {
  for (auto& r : lattices(faired, p, level)) out.push_back(std::move(r.mesh.V));
}
}  // namespace

std::vector<std::vector<Vec3>> reference_lattices(const Mesh& m, const partition::Partition& p, const WatermarkOptions& o) {
  std::vector<std::vector<Vec3>> out;
  if (o.residual_fairing.wavelength_percent > 0) append_references(implicit_fairing(m, o.residual_fairing), p, o.level, out);
  return out;
}

Synchronized synchronize(const Mesh& m, const Topology& t, std::vector<umbilics::Umbilic> seeds, const WatermarkOptions& o) {
  return synchronize(m, t, std::vector<std::vector<umbilics::Umbilic>>{std::move(seeds)}, o);
}

Synchronized synchronize(const Mesh& m, const Topology& t, const std::vector<std::vector<umbilics::Umbilic>>& seed_sets,
                         const WatermarkOptions& o) {
  if (seed_sets.empty()) throw std::invalid_argument("watermark::synchronize: no seed set");
  return synchronize_on(m, t, partition_surface(m, o), seed_sets, o);
}

namespace {

// What makes a circle-map patch's lattice (PartitionOptions::triangle_maps = false): its three seeds (surface points, in sorted
// order), its centroid face and its radius. Two seed sets that agree on these build the same lattice.
using PatchKey = std::vector<double>;
PatchKey patch_key(const partition::Partition& p, const partition::Patch& P) {
  std::array<std::array<double, 4>, 3> s;
  for (int k = 0; k < 3; ++k) {
    const geodesic::SurfacePoint& q = p.seeds[P.seeds[k]];
    s[k] = {static_cast<double>(q.face), q.barycentric[0], q.barycentric[1], q.barycentric[2]};
  }
  std::sort(s.begin(), s.end());
  PatchKey key{static_cast<double>(P.centroid_face), P.radius};
  for (const auto& x : s) key.insert(key.end(), x.begin(), x.end());
  return key;
}

// Patches::kDisks: one disk per seed of the (single) set on geo, and m's faired copy, built alongside.
Synchronized synchronize_disks(const Mesh& m, const Topology& t, const Mesh& geo, const std::vector<std::vector<umbilics::Umbilic>>& sets,
                               const WatermarkOptions& o) {
  if (sets.size() != 1) throw std::invalid_argument("watermark: disks read one seed set (watermark.hypotheses must be 0)");
  if (o.residual_fairing.wavelength_percent <= 0)
    throw std::invalid_argument("watermark: disks read residual heights (watermark.residual_fairing must be > 0)");
  Synchronized s;
  s.seeds = sets.front();
  tbb::task_group faired;
  faired.run([&] {
    s.faired = implicit_fairing(m, o.residual_fairing);
    s.faired_normals = vertex_normals(s.faired);
  });
  const double radius = o.disks.radius_percent / 100 * principal_diagonal(m);
  s.disks.resize(s.seeds.size());
  tbb::parallel_for(std::size_t{0}, s.seeds.size(), [&](std::size_t i) {
    s.disks[i] = build_disk(geo, t, s.seeds[i], radius, o.disks);
    s.disks[i].seed = static_cast<int>(i);
  });
  faired.wait();
  return s;
}

Synchronized synchronize_on(const Mesh& m, const Topology& t, const Mesh& geo, const std::vector<std::vector<umbilics::Umbilic>>& sets,
                            const WatermarkOptions& o) {
  if (o.patches == Patches::kDisks) return synchronize_disks(m, t, geo, sets, o);
  const auto points_of = [&](const std::vector<umbilics::Umbilic>& seeds) {
    std::vector<geodesic::SurfacePoint> points;
    for (const auto& u : seeds) points.push_back({u.triangle, u.barycentric});
    // Without any umbilic the partition has no seed to start from; the farthest-point rule of §8.3.2 then adds
    // virtual seeds from one deterministic start (the lexicographically smallest vertex: index-free).
    if (points.empty()) {
      int v0 = 0;
      for (int v = 1; v < static_cast<int>(geo.nv()); ++v)
        if (partition::position_less(geo.V[v], geo.V[v0])) v0 = v;
      points.push_back(geodesic::vertex_point(geo, t, v0));
    }
    return points;
  };
  const remesh::RemeshOptions ro = lattice_options(o.level);
  Synchronized s;
  s.seeds = sets.front();
  // The faired copy the heights are read from does not depend on the partition: its factorisation (serial)
  // runs beside the first partition (whose per-patch maps are parallel) instead of before it.
  Mesh ref;
  tbb::task_group faired;
  if (o.residual_fairing.wavelength_percent > 0) faired.run([&] { ref = implicit_fairing(m, o.residual_fairing); });
  const auto add_references = [&](const partition::Partition& p) {
    if (ref.nv() > 0) append_references(ref, p, o.level, s.reference);
  };
  if (sets.size() == 1) {
    s.partition = partition::partition(geo, t, points_of(s.seeds), o.partition);
    faired.wait();
    s.patches = remesh::remesh(m, s.partition, ro);
    add_references(s.partition);
    return s;
  }
  // The alternative sets differ from the first by one seed: most circle patches are bit-identical and reused.
  partition::PartitionCache cache;
  s.partition = partition::partition(geo, t, points_of(s.seeds), o.partition, cache);
  faired.wait();
  s.patches = remesh::remesh(m, s.partition, ro);
  add_references(s.partition);
  std::map<PatchKey, int> pooled;
  s.hypothesis_patches.emplace_back();
  for (std::size_t k = 0; k < s.partition.patches.size(); ++k) {
    const int id = pooled.emplace(patch_key(s.partition, s.partition.patches[k]), static_cast<int>(k)).first->second;
    s.hypothesis_patches.back().push_back(id);
  }
  // An alternative set changes one seed; it keeps the first set's virtual seeds and adds none of its own, so
  // that its partition differs from the first one only around that seed (the coverage rounds would otherwise
  // carry the change over the whole mesh, and most circle patches would be new).
  const std::vector<geodesic::SurfacePoint> virtual_seeds(s.partition.seeds.end() - s.partition.virtual_seeds, s.partition.seeds.end());
  partition::PartitionOptions alternative = o.partition;
  alternative.max_virtual_rounds = 0;
  alternative.cover_radius_percent = 0;
  for (std::size_t h = 1; h < sets.size(); ++h) {
    std::vector<geodesic::SurfacePoint> points = points_of(sets[h]);
    points.insert(points.end(), virtual_seeds.begin(), virtual_seeds.end());
    partition::Partition p = partition::partition(geo, t, points, alternative, cache);
    partition::Partition fresh;  // this set's patches no earlier set built
    fresh.seeds = p.seeds;
    auto& mine = s.hypothesis_patches.emplace_back();
    for (auto& P : p.patches) {
      const int next = static_cast<int>(s.patches.size() + s.alternative_patches.size() + fresh.patches.size());
      PatchKey key = patch_key(p, P);
      // A triangle map's lattice depends on the neighbouring patches too: then no patch is shared.
      if (o.partition.triangle_maps) key.push_back(static_cast<double>(h));
      const auto [it, added] = pooled.emplace(std::move(key), next);
      mine.push_back(it->second);
      if (added) fresh.patches.push_back(std::move(P));
    }
    for (auto& r : remesh::remesh(m, fresh, ro)) s.alternative_patches.push_back(std::move(r));
    add_references(fresh);
  }
  return s;
}

}  // namespace

std::vector<std::uint8_t> weighted_majority(const std::vector<spectral::PatchVote>& votes, int bits, std::vector<double>* tally,
                                            bool soft_votes) {
  const auto B = static_cast<std::size_t>(std::max(bits, 0));
  std::vector<double> soft(B, 0.0), count(B, 0.0), weight(votes.size(), 1.0);
  for (const auto& v : votes)
    for (std::size_t b = 0; b < B; ++b) soft[b] += v.sum.at(b);
  std::vector<std::uint8_t> out(B, 0);
  for (int round = 0; round < 4; ++round) {  // plain majority, then three re-weighted rounds
    std::fill(count.begin(), count.end(), 0.0);
    for (std::size_t k = 0; k < votes.size(); ++k)
      for (std::size_t b = 0; b < B; ++b) count[b] += weight[k] * (soft_votes ? votes[k].sum.at(b) : votes[k].bits.at(b) ? 1.0 : -1.0);
    for (std::size_t b = 0; b < B; ++b) out[b] = count[b] > 0 || (count[b] == 0 && soft[b] > 0);
    for (std::size_t k = 0; k < votes.size(); ++k) {
      const double a = std::max(0.0, 1 - 2 * spectral::bit_error_rate(votes[k].bits, out));
      weight[k] = a * a;
    }
  }
  if (tally) *tally = count;
  return out;
}

namespace {

// The disks' votes (Patches::kDisks): one patch per disk whose map exists.
void read_disks(const Mesh& m, const Synchronized& s, std::uint64_t key, const WatermarkOptions& o, Detection& d,
                std::vector<spectral::PatchVote>& votes) {
  const DiskBasis basis(o.disks);
  const auto layout = disk_layout(key, basis, o.payload_bits);
  std::vector<const Disk*> disks;
  for (const Disk& k : s.disks)
    if (!k.samples.empty()) disks.push_back(&k);
  d.patches.resize(disks.size());
  votes.resize(disks.size());
  tbb::parallel_for(std::size_t{0}, disks.size(), [&](std::size_t k) {
    d.patches[k].seeds = {disks[k]->seed, -1, -1};
    d.patches[k].source = static_cast<int>(disks[k] - s.disks.data());
    votes[k] = spectral::vote(read_disk(basis, disk_heights(m, s.faired, s.faired_normals, *disks[k]), o.mark), layout, o.payload_bits);
    d.patches[k].bits = votes[k].bits;
  });
}

// The curved triangles' votes: every patch of every seed set, once (the first set's, then those the
// alternative sets add).
void read_triangles(const Synchronized& s, std::uint64_t key, const WatermarkOptions& o, Detection& d,
                    std::vector<spectral::PatchVote>& votes) {
  const auto basis = basis_of(o);
  const auto layout = height_layout(key, o.mark, o.payload_bits);
  const std::size_t n0 = s.patches.size(), n = n0 + s.alternative_patches.size();
  const auto lattice_of = [&](std::size_t k) -> const remesh::RemeshedPatch& {
    return k < n0 ? s.patches[k] : s.alternative_patches[k - n0];
  };
  d.patches.resize(n);
  votes.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      d.patches[k].seeds = lattice_of(k).seeds;
      d.patches[k].source = static_cast<int>(k);
      const Mesh& lattice = lattice_of(k).mesh;
      d.patches[k].rotation = canonical_rotation(*basis, lattice, o.mark.first);
      votes[k] = spectral::vote(read_heights(*basis, lattice, layout, o.mark, patch_reference(s, k)), layout, o.payload_bits);
      d.patches[k].bits = votes[k].bits;
    }
  });
}

}  // namespace

Detection read_payload(const Mesh& m, const Synchronized& s, std::uint64_t key, const WatermarkOptions& o,
                       const std::vector<std::uint8_t>* expected) {
  Detection d;
  d.seeds = static_cast<int>(s.seeds.size());
  std::vector<spectral::PatchVote> votes;
  if (o.patches == Patches::kDisks)
    read_disks(m, s, key, o, d, votes);
  else
    read_triangles(s, key, o, d, votes);  // the lattices in s already hold m's points
  const std::size_t n = votes.size();
  // Each seed set decodes its own patches (weighted_majority); the set whose patches agree best with their
  // decoding is the reading (the first on ties). Pooling every set's patches into one vote was measured worse:
  // the wrong sets' patches (noise) outnumber the right ones and the plain first round of the vote drowns.
  std::vector<std::vector<int>> sets = s.hypothesis_patches;
  if (sets.empty()) {
    sets.emplace_back(n);
    for (std::size_t k = 0; k < n; ++k) sets[0][k] = static_cast<int>(k);
  }
  d.hypotheses = static_cast<int>(sets.size());
  std::vector<int> chosen;
  d.agreement = -2;
  for (std::size_t h = 0; h < sets.size(); ++h) {
    std::vector<spectral::PatchVote> mine;
    for (int k : sets[h]) mine.push_back(votes[k]);
    std::vector<double> tally;
    const auto bits = weighted_majority(mine, o.payload_bits, &tally, o.soft_votes);
    double a = 0;
    for (const auto& v : mine) a += 1 - 2 * spectral::bit_error_rate(v.bits, bits);
    a = mine.empty() ? 0.0 : a / static_cast<double>(mine.size());
    if (a > d.agreement) {
      d.agreement = a;
      d.bits = bits;
      d.votes = std::move(tally);
      d.hypothesis = static_cast<int>(h);
      chosen = sets[h];
    }
  }
  std::vector<PatchResult> read;
  for (int k : chosen) {
    PatchResult pr = std::move(d.patches[k]);
    pr.hypothesis = d.hypothesis;
    pr.agreement = 1 - 2 * spectral::bit_error_rate(pr.bits, d.bits);
    if (expected) pr.ber = spectral::bit_error_rate(pr.bits, *expected);
    read.push_back(std::move(pr));
  }
  d.patches = std::move(read);
  d.detected = !d.patches.empty() && d.agreement >= o.detect_agreement;
  if (expected) {
    d.ber = spectral::bit_error_rate(d.bits, *expected);
    d.recovered = d.ber == 0.0;
  }
  return d;
}

Detection detect_with_seeds(const Mesh& m, const std::vector<umbilics::Umbilic>& seeds, std::uint64_t key,
                            const WatermarkOptions& o, const std::vector<std::uint8_t>* expected) {
  const CanonicalMesh c = canonical_order(m);
  const Topology t = Topology::build(c.mesh);
  return read_payload(c.mesh, synchronize(c.mesh, t, seeds_to_canonical(c, seeds), o), key, o, expected);
}

Detection detect_with_seeds(const Mesh& m, const std::vector<std::vector<umbilics::Umbilic>>& seed_sets, std::uint64_t key,
                            const WatermarkOptions& o, const std::vector<std::uint8_t>* expected) {
  if (seed_sets.empty()) throw std::invalid_argument("watermark::detect_with_seeds: no seed set");
  const CanonicalMesh c = canonical_order(m);
  const Topology t = Topology::build(c.mesh);
  std::vector<std::vector<umbilics::Umbilic>> sets;
  for (const auto& seeds : seed_sets) sets.push_back(seeds_to_canonical(c, seeds));
  return read_payload(c.mesh, synchronize(c.mesh, t, sets, o), key, o, expected);
}

Detection detect(const Mesh& m, std::uint64_t key, const WatermarkOptions& o, const std::vector<std::uint8_t>* expected,
                 std::vector<int>* face_patch) {
  const CanonicalMesh c = canonical_order(m);
  const Topology t = Topology::build(c.mesh);
  const Synchronized s = blind_synchronize(c.mesh, t, o);
  Detection d = read_payload(c.mesh, s, key, o, expected);
  if (face_patch) {
    face_patch->assign(m.nf(), -1);
    for (std::size_t k = 0; k < d.patches.size(); ++k) {
      const int src = d.patches[k].source;
      const std::vector<int>* faces = nullptr;
      if (o.patches == Patches::kDisks)
        faces = &s.disks[src].faces;
      else if (src < static_cast<int>(s.partition.patches.size()))
        faces = &s.partition.patches[src].faces;
      if (faces)
        for (int f : *faces) (*face_patch)[c.face_original[f]] = static_cast<int>(k);
    }
  }
  return d;
}

namespace {

// Fig. 8.13 read as an interpolation: every original vertex inside a patch's uv triangle moves along its own
// normal by the lattice's displacement at its uv (piecewise linear over the lattice cells), so the original
// surface follows the marked lattice surface wherever the mesh is finer than the lattice. Contributions of
// patches that overlap (each is drawn in its own map) add up; with the guard window (HeightOptions) a mark
// vanishes on its patch's sides, so the sum is continuous.
std::vector<Vec3> transfer_interpolate(const Mesh& m, const Synchronized& s, const std::vector<std::vector<Vec3>>& marked, int level) {
  const int n = 1 << level;
  const auto normals = vertex_normals(m);
  std::vector<double> delta(m.nv(), 0.0);
  for (std::size_t k = 0; k < s.patches.size(); ++k) {
    const partition::Patch& P = s.partition.patches[k];
    const auto& L = s.patches[k].mesh;
    if (marked[k].size() != L.nv()) throw std::invalid_argument("watermark::transfer: lattice size mismatch");
    const auto ln = vertex_normals(L);
    const Eigen::Vector2d c0 = P.corners[P.corner[0]], c1 = P.corners[P.corner[1]], c2 = P.corners[P.corner[2]];
    Eigen::Matrix2d E;
    E.col(0) = c1 - c0;
    E.col(1) = c2 - c0;
    if (std::abs(E.determinant()) < 1e-300) continue;
    const Eigen::Matrix2d Ei = E.inverse();
    for (std::size_t lv = 0; lv < P.disk.vertices.size(); ++lv) {
      const Eigen::Vector2d ab = Ei * (P.disk.uv[lv] - c0);
      constexpr double kTol = -1e-9;
      if (ab.x() < kTol || ab.y() < kTol || 1 - ab.x() - ab.y() < kTol) continue;
      std::array<int, 3> idx;
      Vec3 w;
      lattice_weights(ab.x(), ab.y(), n, idx, w);
      Vec3 d = Vec3::Zero(), nl = Vec3::Zero();
      for (int j = 0; j < 3; ++j) {
        d += w[j] * (marked[k][idx[j]] - L.V[idx[j]]);
        nl += w[j] * ln[idx[j]];
      }
      const int v = P.disk.vertices[lv];
      if (v < 0) continue;  // a rim point of a clipped circle map: no vertex to move
      const double nn = nl.norm();
      if (nn == 0) continue;
      nl /= nn;
      // Along the vertex normal to the marked surface: the lattice moved by d (along its normals).
      delta[v] += d.dot(nl) / std::max(normals[v].dot(nl), 0.3);
    }
  }
  std::vector<Vec3> out = m.V;
  for (std::size_t v = 0; v < m.nv(); ++v) out[v] += delta[v] * normals[v];
  return out;
}

}  // namespace

std::vector<Vec3> transfer(const Mesh& m, const Synchronized& s, const std::vector<std::vector<Vec3>>& marked, int level, Transfer mode,
                           double bending) {
  if (!(bending >= 0) || !std::isfinite(bending)) throw std::invalid_argument("watermark::transfer: bending must be a finite number >= 0");
  if (marked.size() != s.patches.size()) throw std::invalid_argument("watermark::transfer: one marked lattice per patch expected");
  if (mode == Transfer::kInterpolate) return transfer_interpolate(m, s, marked, level);
  const Mesh lattice = remesh::regular_triangle(level);
  const auto normals = vertex_normals(m);
  // One row per lattice point of every patch: the point is the barycentric mix of three original vertices
  // (its uv located in the patch's disk map, exactly as remesh::remesh placed it); moving those vertices
  // along their normals by δ moves it along its own normal by Σ w_i (n_i · n_q) δ_i, and that must equal the
  // mark's normal component there. Rows are assembled in patch, then lattice order (a fixed order).
  std::vector<Eigen::Triplet<double>> rows;
  std::vector<double> rhs;
  for (std::size_t k = 0; k < s.patches.size(); ++k) {
    const partition::Patch& P = s.partition.patches[k];
    const auto& L = s.patches[k].mesh;
    if (marked[k].size() != L.nv()) throw std::invalid_argument("watermark::transfer: lattice size mismatch");
    const auto ln = vertex_normals(L);
    const partition::UVLocator loc(P.disk);
    const Eigen::Vector2d c0 = P.corners[P.corner[0]], c1 = P.corners[P.corner[1]], c2 = P.corners[P.corner[2]];
    for (std::size_t q = 0; q < L.nv(); ++q) {
      const double a = lattice.V[q].x(), b = lattice.V[q].y();
      Eigen::Vector3d w;
      const int lf = loc.locate((1 - a - b) * c0 + a * c1 + b * c2, w);
      if (lf < 0) continue;
      const int row = static_cast<int>(rhs.size());
      for (int j = 0; j < 3; ++j) {
        const int lv = P.disk.local_faces[lf][j];
        const int v = P.disk.vertices[lv];
        if (v >= 0) {
          rows.emplace_back(row, v, w[j] * normals[v].dot(ln[q]));
          continue;
        }
        // A rim point of a clipped circle map: the mix of its edge's two vertices.
        const partition::EdgePoint& e = P.disk.edge_points[lv];
        rows.emplace_back(row, e.a, (1 - e.t) * w[j] * normals[e.a].dot(ln[q]));
        rows.emplace_back(row, e.b, e.t * w[j] * normals[e.b].dot(ln[q]));
      }
      rhs.push_back((marked[k][q] - L.V[q]).dot(ln[q]));
    }
  }
  return transfer_rows(m, normals, rows, rhs, bending);
}

struct NormalTransfer::Impl {
  std::vector<Vec3> normals;
  std::vector<int> active;  // the unknowns' vertices (support_rings); empty: every vertex
  Eigen::SparseMatrix<double> B;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
};

namespace {
// The vertices the rows reference, grown by `rings` rings of faces; ascending.
std::vector<int> row_support(const Mesh& m, const std::vector<Eigen::Triplet<double>>& rows, int rings) {
  std::vector<char> in(m.nv(), 0);
  for (const auto& r : rows) in[static_cast<std::size_t>(r.col())] = 1;
  for (int k = 0; k < rings; ++k) {
    std::vector<char> next = in;
    for (const Face& f : m.F)
      if (in[f[0]] || in[f[1]] || in[f[2]]) next[f[0]] = next[f[1]] = next[f[2]] = 1;
    in = std::move(next);
  }
  std::vector<int> out;
  for (std::size_t v = 0; v < in.size(); ++v)
    if (in[v]) out.push_back(static_cast<int>(v));
  return out;
}
}  // namespace

NormalTransfer::NormalTransfer(const Mesh& m, std::vector<Vec3> normals, const std::vector<Eigen::Triplet<double>>& rows, int nrows,
                               double bending, int support_rings)
    : impl_(std::make_unique<Impl>()) {
  // Tikhonov weight relative to the mean diagonal of BᵀB: small enough to reproduce the mark where the mesh
  // resolves it, large enough that a vertex only weakly tied to the lattice (grazing normals) is not thrown.
  constexpr double kRidge = 0.05;
  const int nv = static_cast<int>(m.nv());
  if (normals.size() != m.nv()) throw std::invalid_argument("watermark::transfer: one normal per vertex expected");
  impl_->normals = std::move(normals);
  if (support_rings >= 0) {
    impl_->active = row_support(m, rows, support_rings);
    if (static_cast<int>(impl_->active.size()) == nv) impl_->active.clear();
  }
  const std::vector<int>& active = impl_->active;
  // Unknown j: vertex active[j] (all vertices when `active` is empty). The weights below are those of the
  // whole mesh's system, so that the restricted one is exactly it with δ = 0 off the support.
  const int na = active.empty() ? nv : static_cast<int>(active.size());
  std::vector<int> local;
  if (!active.empty()) {
    local.assign(m.nv(), -1);
    for (int j = 0; j < na; ++j) local[static_cast<std::size_t>(active[j])] = j;
  }
  Eigen::SparseMatrix<double>& B = impl_->B;
  B.resize(nrows, na);
  if (active.empty()) {
    B.setFromTriplets(rows.begin(), rows.end());
  } else {
    std::vector<Eigen::Triplet<double>> mapped;
    mapped.reserve(rows.size());
    for (const auto& r : rows) mapped.emplace_back(r.row(), local[static_cast<std::size_t>(r.col())], r.value());
    B.setFromTriplets(mapped.begin(), mapped.end());
  }
  Eigen::SparseMatrix<double> N = B.transpose() * B;
  double mean_diag = 0;
  for (int v = 0; v < na; ++v) mean_diag += N.coeff(v, v);
  mean_diag = std::max(mean_diag / std::max(nv, 1), 1e-30);
  Eigen::SparseMatrix<double> I(na, na);
  I.setIdentity();
  // Only the vertices in excess of the lattice points need it: on a mesh coarser than its lattices every
  // vertex is pinned, and smoothness would only fight the fit (the band's shortest wavelengths are a few
  // edges of such a mesh; the coarsest closed meshes, hand and hand-small, then no longer read).
  const double excess = 1.0 - static_cast<double>(nrows) / std::max(nv, 1);
  if (bending > 0 && excess > 0) {
    // Thin-plate energy ∫|Δδ|² ≈ δᵀ L M⁻¹ L δ: the vertices no lattice point pins follow their neighbours
    // smoothly instead of staying put (spikes); scaled so that its trace is bending × excess times the data
    // term's.
    const CotanLaplacian op = cotan_laplacian(m);
    // Two paths for one K: the whole mesh's keeps its own operation order, so the curved triangles' transfers
    // (whose rows cover the mesh) stay bit for bit what they were; the support's avoids forming all of K.
    if (active.empty()) {
      const Eigen::SparseMatrix<double> K =
          Eigen::SparseMatrix<double>(op.stiffness.transpose()) * (op.mass.cwiseInverse().asDiagonal() * op.stiffness);
      double trace_k = 0;
      for (int v = 0; v < nv; ++v) trace_k += K.coeff(v, v);
      if (trace_k > 0) N += (bending * excess * mean_diag * nv / trace_k) * K;
    } else {
      // K restricted to the support, K_AA = L_Aᵀ M⁻¹ L_A with L_A the support's columns of L; the whole
      // trace of K (the weight's reference) is Σ L_iv² / m_i over every entry of L.
      double trace_k = 0;
      std::vector<Eigen::Triplet<double>> cols;
      for (int c = 0; c < op.stiffness.outerSize(); ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(op.stiffness, c); it; ++it) {
          trace_k += it.value() * it.value() / op.mass[it.row()];
          if (local[static_cast<std::size_t>(c)] >= 0) cols.emplace_back(static_cast<int>(it.row()), local[static_cast<std::size_t>(c)], it.value());
        }
      Eigen::SparseMatrix<double> LA(nv, na);
      LA.setFromTriplets(cols.begin(), cols.end());
      const Eigen::SparseMatrix<double> K = Eigen::SparseMatrix<double>(LA.transpose()) * (op.mass.cwiseInverse().asDiagonal() * LA);
      if (trace_k > 0) N += (bending * excess * mean_diag * nv / trace_k) * K;
    }
  }
  N += (kRidge * mean_diag) * I;
  impl_->solver.compute(N);
  if (impl_->solver.info() != Eigen::Success) throw std::runtime_error("watermark::transfer: normal equations could not be factorised");
}

NormalTransfer::~NormalTransfer() = default;
NormalTransfer::NormalTransfer(NormalTransfer&&) noexcept = default;

int NormalTransfer::unknowns() const { return static_cast<int>(impl_->B.cols()); }

std::vector<Vec3> NormalTransfer::displace(const std::vector<Vec3>& V, const std::vector<double>& rhs) const {
  const Impl& I = *impl_;
  if (static_cast<Eigen::Index>(rhs.size()) != I.B.rows() || V.size() != I.normals.size())
    throw std::invalid_argument("watermark::transfer: right-hand side or vertex count does not match the operator");
  const Eigen::Map<const Eigen::VectorXd> t(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
  const Eigen::VectorXd delta = I.solver.solve(I.B.transpose() * t);
  std::vector<Vec3> out = V;
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    const std::size_t v = I.active.empty() ? static_cast<std::size_t>(j) : static_cast<std::size_t>(I.active[static_cast<std::size_t>(j)]);
    out[v] += delta[j] * I.normals[v];
  }
  return out;
}

std::vector<Vec3> transfer_rows(const Mesh& m, const std::vector<Vec3>& normals, const std::vector<Eigen::Triplet<double>>& rows,
                                const std::vector<double>& rhs, double bending) {
  return NormalTransfer(m, normals, rows, static_cast<int>(rhs.size()), bending).displace(m.V, rhs);
}

namespace {
// The disks' transfer operator of one embedding round (Patches::kDisks): the least-squares rows of every disk's
// grid points on m along m's normals (disk_rows), factorised once. The rows do not depend on the mark, so the
// round's transfer_iterations all solve on it: the later ones correct the residual of the moved mesh along the
// round's normals — a fixed-point iteration on the same operator, whose change with the moved mesh (a mark of
// 0.05 % of the diagonal) is of second order. One factorisation instead of three a round: the transfers were
// 28 % of horse's embedding CPU (README "Session 22").
NormalTransfer disk_transfer(const Mesh& m, const Synchronized& s, double bending, int support_rings) {
  const std::vector<Vec3> normals = vertex_normals(m);
  std::vector<Eigen::Triplet<double>> rows;
  int nrows = 0;
  for (const Disk& d : s.disks) disk_rows(d, normals, rows, nrows);
  return NormalTransfer(m, normals, rows, nrows, bending, support_rings);
}

// The disks' marks of m (its residual heights over s.faired, m's faired copy) as the right-hand sides of
// disk_transfer's rows: each disk's grid displacement (mark_disk), disk by disk.
std::vector<double> disk_marks(const Mesh& m, const Synchronized& s, const DiskBasis& basis, const std::vector<std::uint8_t>& payload,
                               const spectral::BitLayout& layout, const WatermarkOptions& o) {
  std::vector<std::vector<double>> delta(s.disks.size());
  tbb::parallel_for(std::size_t{0}, s.disks.size(), [&](std::size_t k) {
    if (!s.disks[k].samples.empty())
      delta[k] = mark_disk(basis, disk_heights(m, s.faired, s.faired_normals, s.disks[k]), payload, layout, o.mark);
  });
  std::vector<double> rhs;
  for (std::size_t k = 0; k < s.disks.size(); ++k) disk_rhs(s.disks[k], delta[k], rhs);
  return rhs;
}

// The blind synchronisation of the unmarked input (round 0), which does not depend on the strength: the budget
// retries (embed) start from it instead of computing it again.
struct RoundZero {
  bool ready = false;
  CanonicalMesh c;
  Topology t;
  Synchronized s;
};

Embedding embed_once(const Mesh& input, std::uint64_t key, const std::vector<std::uint8_t>& payload, const WatermarkOptions& o,
                     RoundZero& zero) {
  if (static_cast<int>(payload.size()) != o.payload_bits)
    throw std::invalid_argument("watermark::embed: payload has " + std::to_string(payload.size()) + " bits, payload_bits is " +
                                std::to_string(o.payload_bits));
  if (o.rounds < 1) throw std::invalid_argument("watermark::embed: rounds must be >= 1");
  const bool disks = o.patches == Patches::kDisks;
  const double target_agreement = disks ? o.disks.target_agreement : o.target_agreement;
  const int transfer_iterations = disks ? o.disks.transfer_iterations : o.transfer_iterations;
  if (transfer_iterations < 1) throw std::invalid_argument("watermark::embed: transfer_iterations must be >= 1");
  const auto basis = disks ? nullptr : basis_of(o);
  const auto layout = disks ? spectral::BitLayout{} : height_layout(key, o.mark, o.payload_bits);
  // The disks' basis only for the disks: the curved triangles do not read (or check) the disk options.
  const std::optional<DiskBasis> disk_basis = disks ? std::optional<DiskBasis>(o.disks) : std::nullopt;
  const auto disk_bits = disks ? disk_layout(key, *disk_basis, o.payload_bits) : spectral::BitLayout{};
  // Every round works on the current (marked) mesh in its own canonical order, exactly as detect() will read
  // it: the reading that decides the rounds is then the blind detector's, bit for bit, not one on the
  // unmarked input's vertex order (the mark moves vertices, and the order by position with them).
  Mesh cur = input;
  CanonicalMesh c;
  Topology t;
  Synchronized s;
  auto resynchronize = [&] {
    c = canonical_order(cur);
    t = Topology::build(c.mesh);
    s = blind_synchronize(c.mesh, t, o);
  };
  if (zero.ready) {
    c = zero.c;
    t = zero.t;
    s = zero.s;
  } else {
    resynchronize();
    zero = {true, c, t, s};
  }
  Embedding e;
  e.payload = payload;
  e.seeds = static_cast<int>(s.seeds.size());
  e.patches = static_cast<int>(disks ? std::count_if(s.disks.begin(), s.disks.end(), [](const Disk& d) { return !d.samples.empty(); })
                                     : s.patches.size());
  // Each round re-embeds into the patches the detector finds, which can also overwrite a state it read well
  // (the seeds move again): the marked state the blind detector reads best is kept — lowest BER, then the
  // highest agreement (the margin left for an attack), then the earliest (the least distortion).
  std::vector<Vec3> best_V;
  double best_ber = 2, best_agreement = -1;
  // The distortion of the current state when the budget check measured it, and of the state kept: the final
  // report reuses it instead of measuring the same mesh again (a METRO pass each way).
  // next_dist: that of the state a round has just marked, measured before its synchronisation (below).
  std::optional<metrics::DistanceResult> cur_dist, best_dist, next_dist;
  const bool budgeted = target_agreement > 0 && o.max_mrms_percent > 0;
  int stale = 0;  // rounds since the best state, once the payload has been read (target_patience)
  for (int round = 0;; ++round) {
    const Detection d = read_payload(c.mesh, s, key, o, &payload);
    e.round_ber.push_back(d.ber);
    e.round_agreement.push_back(d.agreement);
    // Rounds after the first exact reading only raise the agreement (target_agreement): they stop at the
    // distortion budget, whether or not this one reads the payload.
    const bool read_before = best_ber == 0 || (round > 0 && d.recovered);
    cur_dist = std::move(next_dist);
    next_dist.reset();
    if (!cur_dist && round > 0 && read_before && budgeted) cur_dist = metrics::surface_distance(input, cur);
    const bool over_budget = cur_dist && cur_dist->rms_diag > o.max_mrms_percent;
    const bool better = round > 0 && (d.ber < best_ber || (d.ber == best_ber && d.agreement > best_agreement && !over_budget));
    if (!better && best_ber == 0) ++stale;
    if (better) {
      stale = 0;
      best_ber = d.ber;
      best_agreement = d.agreement;
      best_V = cur.V;
      best_dist = cur_dist;
      e.check = d;
      e.rounds = round;
    }
    // Stop once the blind detector reads the payload from a marked mesh (with the agreement asked for).
    if ((round > 0 && d.recovered && d.agreement >= target_agreement) || over_budget || round == o.rounds ||
        (o.target_patience >= 0 && stale > o.target_patience)) {
      cur.V = best_V;
      break;
    }
    // Embed into the patches the detector finds on the current mesh, then transfer_iterations − 1 more
    // transfers into the same patches. The transfer reproduces the marked lattices only approximately
    // (bunny00: 114 of 1248 triplets read wrong at the embedder's own uv, against 16 on the marked lattices):
    // re-sample the moved mesh at the same uv (same partition and maps, or the same disks' grid samples), re-mark
    // what it reads over its own faired copy and transfer the correction, along the moved mesh's normals.
    // (s is re-synchronised below, so its lattices and faired copy can be replaced by the moved mesh's.)
    Mesh moved = c.mesh;
    if (disks) {
      const NormalTransfer op = disk_transfer(c.mesh, s, o.transfer_bending, o.disks.transfer_support_rings);
      moved.V = op.displace(c.mesh.V, disk_marks(c.mesh, s, *disk_basis, payload, disk_bits, o));
      for (int it = 1; it < transfer_iterations; ++it) {
        s.faired = implicit_fairing(moved, o.residual_fairing);
        s.faired_normals = vertex_normals(s.faired);
        moved.V = op.displace(moved.V, disk_marks(moved, s, *disk_basis, payload, disk_bits, o));
      }
    } else {
      const auto mark_patches = [&](const Synchronized& on) {
        std::vector<std::vector<Vec3>> marked(on.patches.size());
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, on.patches.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t k = r.begin(); k < r.end(); ++k)
            marked[k] = embed_heights(*basis, on.patches[k].mesh, payload, layout, o.mark, patch_reference(on, k));
        });
        return marked;
      };
      moved.V = transfer(c.mesh, s, mark_patches(s), o.level, o.transfer, o.transfer_bending);
      for (int it = 1; it < transfer_iterations; ++it) {
        s.patches = lattices(moved, s.partition, o.level);
        s.reference = reference_lattices(moved, s.partition, o);
        moved.V = transfer(moved, s, mark_patches(s), o.level, o.transfer, o.transfer_bending);
      }
    }
    cur = with_canonical_positions(cur, c, moved.V);
    ++e.rounds_run;
    // Once the payload has been read (best_ber 0), a state over the budget can never be kept — it cannot read
    // fewer wrong bits — and the rounds end at it: measured now, it needs no synchronisation (the seeds, most of
    // a round; bunny00's embedding ends so). Within the budget the measure is the next reading's own.
    if (best_ber == 0 && budgeted) {
      next_dist = metrics::surface_distance(input, cur);
      if (next_dist->rms_diag > o.max_mrms_percent) {
        cur.V = best_V;
        break;
      }
    }
    resynchronize();
  }
  e.mesh = std::move(cur);  // the input's vertex order and connectivity
  const auto dist = best_dist ? *best_dist : metrics::surface_distance(input, e.mesh);
  e.mrms_percent = dist.rms_diag;
  e.hausdorff_percent = dist.hausdorff_diag;
  double mx = 0;
  for (std::size_t v = 0; v < input.nv(); ++v) mx = std::max(mx, (e.mesh.V[v] - input.V[v]).norm());
  e.max_displacement_percent = 100.0 * mx / dist.diag;
  return e;
}
}  // namespace

Embedding embed(const Mesh& input, std::uint64_t key, const std::vector<std::uint8_t>& payload, const WatermarkOptions& o) {
  RoundZero zero;
  Embedding e = embed_once(input, key, payload, o, zero);
  e.strength = o.mark.strength;
  // Over the budget (budget_retries): again from the input with a smaller margin. The detector does not need
  // the strength (it reads cells, whose widths the step fixes), so this stays blind. Kept: the first embedding
  // read exactly within the budget, else the least distorted one read exactly, else the first.
  WatermarkOptions r = o;
  int retries = 0;
  while (retries < o.budget_retries && o.max_mrms_percent > 0 && e.mrms_percent > o.max_mrms_percent) {
    ++retries;
    r.mark.strength *= o.retry_strength_factor;
    Embedding t = embed_once(input, key, payload, r, zero);
    t.strength = r.mark.strength;
    if (t.check.ber == 0 && (e.check.ber > 0 || t.mrms_percent < e.mrms_percent)) e = std::move(t);
  }
  e.strength_retries = retries;
  if (o.budget_scaling && o.max_mrms_percent > 0 && e.mrms_percent > o.max_mrms_percent && e.check.ber == 0) {
    constexpr double kScaleMargin = 0.98;
    const double alpha = kScaleMargin * o.max_mrms_percent / e.mrms_percent;
    Mesh scaled = input;
    for (std::size_t v = 0; v < input.nv(); ++v) scaled.V[v] = input.V[v] + alpha * (e.mesh.V[v] - input.V[v]);
    const metrics::DistanceResult dist = metrics::surface_distance(input, scaled);
    if (dist.rms_diag <= o.max_mrms_percent) {
      Detection d = detect(scaled, key, o, &payload);
      if (d.ber == 0) {
        e.mesh = std::move(scaled);
        e.check = std::move(d);
        e.displacement_scale = alpha;
        e.mrms_percent = dist.rms_diag;
        e.hausdorff_percent = dist.hausdorff_diag;
        e.max_displacement_percent *= alpha;
      }
    }
  }
  return e;
}

}  // namespace umbi::watermark
