// Geometric attacks that need no OpenMesh algorithm: noise, smoothing, rst, cropping, quantization, reorder,
// plus the engine-facing dispatch and validation. Decimation and subdivision live in remeshing.cpp.
#include "attacks/attacks.hpp"

#include "mesh/random.hpp"
#include "mesh/topology.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace umbi::attacks {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Each attack draws from its own stream, so the same cell seed given to two attacks gives unrelated draws.
Rng stream(std::uint64_t seed, const char* attack) { return Rng(mix_seed(seed, hash_string(attack))); }

std::vector<int> identity_map(std::size_t n) {
  std::vector<int> map(n);
  std::iota(map.begin(), map.end(), 0);
  return map;
}

// Fisher–Yates with the portable generator: p is a uniformly random permutation of 0..n−1.
std::vector<int> random_permutation(std::size_t n, Rng& rng) {
  std::vector<int> p = identity_map(n);
  for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[rng.below(i)]);
  return p;
}

// One Jacobi sweep of the umbrella operator with factor w on the interior vertices.
void umbrella_step(const std::vector<Vec3>& in, std::vector<Vec3>& out, const Topology& t,
                   const std::vector<char>& fixed, double w) {
  for (std::size_t v = 0; v < in.size(); ++v) {
    const int b = t.vv_offset[v], e = t.vv_offset[v + 1];
    if (fixed[v] || e == b) {
      out[v] = in[v];
      continue;
    }
    Vec3 mean = Vec3::Zero();
    for (int k = b; k < e; ++k) mean += in[t.vv[k]];
    mean /= static_cast<double>(e - b);
    out[v] = in[v] + w * (mean - in[v]);
  }
}

bool is_whole(double x) { return std::isfinite(x) && x == std::floor(x); }

}  // namespace

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = s * R;
  M.topRightCorner<3, 1>() = t;
  return M;
}

// ---------------------------------------------------------------------------------------------------------
AttackResult noise(const Mesh& m, const NoiseOptions& o, std::uint64_t seed) {
  if (!(o.strength >= 0) || !std::isfinite(o.strength))
    throw std::invalid_argument("noise: strength must be a finite value >= 0 (got " + std::to_string(o.strength) + ")");
  const double unit = o.relative_to == NoiseUnit::diagonal ? bbox_diagonal(m) : mean_edge_length(m);
  const double a = o.strength / 100.0 * unit;
  AttackResult r{m, std::nullopt, identity_map(m.nv())};
  // One sequential stream in vertex order: the draws depend on the seed only, never on scheduling.
  Rng rng = stream(seed, "noise");
  for (auto& p : r.mesh.V)
    for (int k = 0; k < 3; ++k) p[k] += rng.uniform(-a, a);
  return r;
}

// ---------------------------------------------------------------------------------------------------------
AttackResult smoothing(const Mesh& m, const SmoothingOptions& o) {
  if (o.iterations < 0) throw std::invalid_argument("smoothing: iterations must be >= 0");
  if (!(o.lambda >= 0 && o.lambda <= 1)) throw std::invalid_argument("smoothing: lambda must be in [0, 1]");
  if (!(o.taubin_mu > -1 && o.taubin_mu <= 0)) throw std::invalid_argument("smoothing: taubin_mu must be in (-1, 0]");
  AttackResult r{m, std::nullopt, identity_map(m.nv())};
  if (o.iterations == 0 || m.empty()) return r;
  const Topology t = Topology::build(m);
  // Boundary vertices (on an edge with a single face) stay fixed: the umbrella operator would otherwise pull
  // each rim inward along the surface and the attack would double as a crop.
  const std::vector<char> fixed = t.boundary_vertices();
  std::vector<Vec3> a = m.V, b(m.nv());
  for (int it = 0; it < o.iterations; ++it) {
    umbrella_step(a, b, t, fixed, o.lambda);
    std::swap(a, b);
    if (o.taubin_mu != 0) {  // Taubin: the negative μ step re-inflates what the λ step shrank
      umbrella_step(a, b, t, fixed, o.taubin_mu);
      std::swap(a, b);
    }
  }
  r.mesh.V = std::move(a);
  return r;
}

// ---------------------------------------------------------------------------------------------------------
Similarity random_similarity(const RstOptions& o, double diagonal, std::uint64_t seed) {
  if (!(o.scale_min > 0) || !(o.scale_max >= o.scale_min) || !std::isfinite(o.scale_max))
    throw std::invalid_argument("rst: need 0 < scale_min <= scale_max");
  if (!(o.translation >= 0) || !std::isfinite(o.translation)) throw std::invalid_argument("rst: translation must be >= 0");
  Rng rng = stream(seed, "rst");
  // Shoemake's uniform unit quaternion: uniform on S³, hence R uniform on SO(3) (Haar measure).
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double s1 = std::sqrt(1 - u1), s2 = std::sqrt(u1);
  const Eigen::Quaterniond q(s2 * std::cos(2 * kPi * u3), s1 * std::sin(2 * kPi * u2), s1 * std::cos(2 * kPi * u2),
                             s2 * std::sin(2 * kPi * u3));
  Similarity T;
  T.R = q.normalized().toRotationMatrix();
  T.s = rng.uniform(o.scale_min, o.scale_max);
  for (int k = 0; k < 3; ++k) T.t[k] = rng.uniform(-o.translation, o.translation) * diagonal;
  return T;
}

AttackResult apply_similarity(const Mesh& m, const Similarity& T) {
  AttackResult r{m, T, identity_map(m.nv())};
  for (auto& p : r.mesh.V) p = T.apply(p);
  return r;
}

AttackResult rst(const Mesh& m, const RstOptions& o, std::uint64_t seed) {
  return apply_similarity(m, random_similarity(o, bbox_diagonal(m), seed));
}

// ---------------------------------------------------------------------------------------------------------
AttackResult cropping(const Mesh& m, const CroppingOptions& o, std::uint64_t seed) {
  if (!(o.strength >= 0 && o.strength < 100))
    throw std::invalid_argument("cropping: strength (% of area removed) must be in [0, 100)");
  Rng rng = stream(seed, "cropping");
  // Always draw both, so the side does not depend on whether the axis was random.
  const int random_axis = static_cast<int>(rng.below(3));
  const bool random_high = rng.below(2) == 1;
  const int axis = o.axis == CropAxis::random ? random_axis : static_cast<int>(o.axis);
  const bool high = o.side == CropSide::random ? random_high : o.side == CropSide::high;

  const std::size_t nf = m.nf();
  std::vector<double> key(nf), area(nf);
  double total = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = m.F[f];
    const double c = (m.V[t[0]][axis] + m.V[t[1]][axis] + m.V[t[2]][axis]) / 3.0;
    key[f] = high ? c : -c;  // faces are removed from the largest key down
    area[f] = face_area(m, f);
    total += area[f];
  }
  std::vector<int> order = identity_map(nf);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] > key[b]; });
  // Candidate cuts lie between distinct keys (a plane cannot separate faces with equal centroid coordinate);
  // keep the one whose removed fraction is closest to the target. Never remove every face.
  const double target = o.strength / 100.0 * total;
  std::size_t best = 0;
  double best_err = target, removed = 0;
  for (std::size_t i = 0; i + 1 < nf; ++i) {
    removed += area[order[i]];
    if (key[order[i]] == key[order[i + 1]]) continue;
    const double err = std::abs(removed - target);
    if (err < best_err) best_err = err, best = i + 1;
    if (removed > target) break;
  }
  std::vector<char> drop(nf, 0);
  for (std::size_t i = 0; i < best; ++i) drop[order[i]] = 1;

  AttackResult r;
  r.vertex_map.assign(m.nv(), -1);
  for (std::size_t f = 0; f < nf; ++f)
    if (!drop[f])
      for (int v : m.F[f]) r.vertex_map[v] = 0;
  int next = 0;
  for (std::size_t v = 0; v < m.nv(); ++v)
    if (r.vertex_map[v] == 0) {
      r.vertex_map[v] = next++;
      r.mesh.V.push_back(m.V[v]);
    }
  for (std::size_t f = 0; f < nf; ++f)
    if (!drop[f]) r.mesh.F.push_back({r.vertex_map[m.F[f][0]], r.vertex_map[m.F[f][1]], r.vertex_map[m.F[f][2]]});
  return r;
}

// ---------------------------------------------------------------------------------------------------------
AttackResult quantization(const Mesh& m, const QuantizationOptions& o) {
  if (o.bits < 1 || o.bits > 30) throw std::invalid_argument("quantization: bits must be in [1, 30]");
  AttackResult r{m, std::nullopt, identity_map(m.nv())};
  const BBox box = bounding_box(m);
  const double levels = std::ldexp(1.0, o.bits) - 1.0;  // 2^bits − 1 steps between lo and hi
  for (int k = 0; k < 3; ++k) {
    const double lo = box.lo[k], step = (box.hi[k] - box.lo[k]) / levels;
    if (!(step > 0)) continue;  // flat axis: every coordinate already equals lo
    for (auto& p : r.mesh.V) p[k] = lo + std::round((p[k] - lo) / step) * step;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------------------
AttackResult reorder(const Mesh& m, std::uint64_t seed) {
  Rng rng = stream(seed, "reorder");
  AttackResult r;
  r.vertex_map = random_permutation(m.nv(), rng);
  const std::vector<int> face_map = random_permutation(m.nf(), rng);
  r.mesh.V.resize(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) r.mesh.V[r.vertex_map[v]] = m.V[v];
  r.mesh.F.resize(m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const int k = static_cast<int>(rng.below(3));  // cyclic rotation keeps the orientation
    Face g;
    for (int c = 0; c < 3; ++c) g[c] = r.vertex_map[m.F[f][(c + k) % 3]];
    r.mesh.F[face_map[f]] = g;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------------------
std::vector<std::string> attack_types() {
  return {"none", "noise", "smoothing", "decimation", "subdivision", "rst", "cropping", "quantization", "reorder"};
}

namespace {
[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("attack options: " + what); }

NoiseUnit parse_unit(const std::string& s) {
  if (s == "diagonal") return NoiseUnit::diagonal;
  if (s == "mean_edge") return NoiseUnit::mean_edge;
  bad("unknown relative_to '" + s + "' (expected diagonal or mean_edge)");
}
SubdivisionScheme parse_scheme(const std::string& s) {
  if (s == "loop") return SubdivisionScheme::loop;
  if (s == "midpoint") return SubdivisionScheme::midpoint;
  bad("unknown subdivision scheme '" + s + "' (expected loop or midpoint)");
}
CropAxis parse_axis(const std::string& s) {
  if (s == "x") return CropAxis::x;
  if (s == "y") return CropAxis::y;
  if (s == "z") return CropAxis::z;
  if (s == "random") return CropAxis::random;
  bad("unknown cropping axis '" + s + "' (expected x, y, z or random)");
}
CropSide parse_side(const std::string& s) {
  if (s == "high") return CropSide::high;
  if (s == "low") return CropSide::low;
  if (s == "random") return CropSide::random;
  bad("unknown cropping side '" + s + "' (expected high, low or random)");
}
}  // namespace

void validate_attack_options(const AttackOptions& o) {
  const auto types = attack_types();
  if (std::find(types.begin(), types.end(), o.type) == types.end()) bad("unknown attack type '" + o.type + "'");
  const double s = o.strength;
  const std::string st = "strength " + std::to_string(s) + " for " + o.type;
  const bool uses_strength = o.type != "none" && o.type != "rst" && o.type != "reorder";
  if (uses_strength && !(std::isfinite(s) && s >= 0)) bad(st + ": must be a finite value >= 0");
  if (o.type == "noise") parse_unit(o.relative_to);
  if (o.type == "decimation") {
    if (s >= 100) bad(st + ": cannot remove 100 % or more of the vertices");
    if (!(o.max_normal_deviation > 0 && o.max_normal_deviation <= 180)) bad("max_normal_deviation must be in (0, 180] degrees");
    if (!std::isfinite(o.max_aspect_ratio)) bad("max_aspect_ratio must be finite");
  }
  if (o.type == "cropping") {
    if (s >= 100) bad(st + ": cannot remove 100 % or more of the area");
    parse_axis(o.axis);
    parse_side(o.side);
  }
  if (o.type == "smoothing") {
    if (!is_whole(s)) bad(st + ": the number of iterations must be a whole number");
    if (s > 1e6) bad(st + ": more than 10^6 iterations");
    if (!(o.lambda >= 0 && o.lambda <= 1)) bad("lambda " + std::to_string(o.lambda) + " must be in [0, 1]");
    if (!(o.taubin_mu > -1 && o.taubin_mu <= 0)) bad("taubin_mu " + std::to_string(o.taubin_mu) + " must be in (-1, 0]");
  }
  if (o.type == "subdivision") {
    if (!is_whole(s)) bad(st + ": the number of iterations must be a whole number");
    if (s > 6) bad(st + ": more than 6 iterations multiplies the face count by more than 4^6");
    parse_scheme(o.scheme);
  }
  if (o.type == "quantization" && !(is_whole(s) && s >= 1 && s <= 30)) bad(st + ": bits must be a whole number in [1, 30]");
  if (o.type == "rst") {
    if (!(o.scale_min > 0 && o.scale_max >= o.scale_min && std::isfinite(o.scale_max)))
      bad("rst needs 0 < scale_min <= scale_max");
    if (!(o.translation >= 0 && std::isfinite(o.translation))) bad("rst translation must be a finite value >= 0");
  }
}

AttackResult apply_attack(const Mesh& m, const AttackOptions& o, std::uint64_t seed) {
  validate_attack_options(o);
  const std::string& t = o.type;
  if (t == "none") return AttackResult{m, std::nullopt, identity_map(m.nv())};
  if (t == "noise") return noise(m, NoiseOptions{o.strength, parse_unit(o.relative_to)}, seed);
  if (t == "smoothing") return smoothing(m, SmoothingOptions{static_cast<int>(o.strength), o.lambda, o.taubin_mu});
  if (t == "decimation") return decimation(m, DecimationOptions{o.strength, o.max_normal_deviation, o.max_aspect_ratio});
  if (t == "subdivision") return subdivision(m, SubdivisionOptions{parse_scheme(o.scheme), static_cast<int>(o.strength)});
  if (t == "rst") return rst(m, RstOptions{o.scale_min, o.scale_max, o.translation}, seed);
  if (t == "cropping") return cropping(m, CroppingOptions{o.strength, parse_axis(o.axis), parse_side(o.side)}, seed);
  if (t == "quantization") return quantization(m, QuantizationOptions{static_cast<int>(o.strength)});
  if (t == "reorder") return reorder(m, seed);
  bad("unknown attack type '" + t + "'");  // unreachable after validation
}

}  // namespace umbi::attacks
