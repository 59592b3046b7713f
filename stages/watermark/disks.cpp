#include "watermark/disks.hpp"

#include "geodesic/geodesic.hpp"
#include "partition/harmonic.hpp"
#include "partition/partition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace umbi::watermark {

namespace {
double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
}  // namespace

DiskBasis::DiskBasis(const DiskOptions& o) : o_(o) {
  if (o.rings < 2 || o.sectors < 4) throw std::invalid_argument("watermark: a disk grid needs >= 2 rings and >= 4 sectors");
  if (o.features < 3) throw std::invalid_argument("watermark: disks need >= 3 features (one triplet)");
  if (o.first_degree < 0) throw std::invalid_argument("watermark: disk first degree must be >= 0");
  if (o.iterations < 1) throw std::invalid_argument("watermark: disk iterations must be >= 1");
  for (int i = 0; i < o.rings; ++i) r_.push_back((i + 0.5) / o.rings);
  const int kmax = o.sectors / 2 - 1;  // beyond, the sectors alias the angular order
  const int max_degree = kmax + 2 * (o.rings - 1);
  const auto full = [&] { return static_cast<int>(modes_.size()) >= o.features; };
  for (int deg = o.first_degree; !full() && deg <= max_degree; ++deg)
    for (int k = deg; k >= 0 && !full(); k -= 2) {
      const int n = (deg - k) / 2;
      if (k <= kmax && n < o.rings && k >= o.min_order) modes_.push_back({k, n});
    }
  if (!full())
    throw std::invalid_argument("watermark: a " + std::to_string(o.rings) + " x " + std::to_string(o.sectors) + " disk grid holds only " +
                                std::to_string(modes_.size()) + " modes from degree " + std::to_string(o.first_degree) + ", " +
                                std::to_string(o.features) + " features asked");
  // Radial functions: Gram–Schmidt of r^k, r^(k+2), … for the inner product Σ_i r_i f(r_i) g(r_i) (the polar
  // grid's area weight), so that the analysis below is a projection.
  for (const Mode& m : modes_) {
    std::vector<std::vector<double>> q;
    for (int j = 0; j <= m.n; ++j) {
      std::vector<double> f(r_.size());
      for (std::size_t i = 0; i < r_.size(); ++i) f[i] = std::pow(r_[i], m.k + 2 * j);
      for (const auto& g : q) {
        double d = 0;
        for (std::size_t i = 0; i < r_.size(); ++i) d += r_[i] * f[i] * g[i];
        for (std::size_t i = 0; i < r_.size(); ++i) f[i] -= d * g[i];
      }
      double nn = 0;
      for (std::size_t i = 0; i < r_.size(); ++i) nn += r_[i] * f[i] * f[i];
      nn = std::sqrt(nn);
      for (double& x : f) x /= nn;
      q.push_back(std::move(f));
    }
    phi_.push_back(std::move(q.back()));
    std::vector<std::complex<double>> tw(static_cast<std::size_t>(o.sectors));
    for (int j = 0; j < o.sectors; ++j) tw[j] = std::polar(1.0, -m.k * 2 * std::numbers::pi * j / o.sectors);
    twiddle_.push_back(std::move(tw));
  }
  for (double x : r_) window_.push_back(smoothstep((x - o.inner_guard) / std::max(o.inner_guard, 1e-9)) * smoothstep((1 - x) / std::max(o.rim_guard, 1e-9)));
}

std::vector<std::complex<double>> DiskBasis::analyse(const std::vector<double>& h) const {
  const int R = o_.rings, S = o_.sectors;
  std::vector<std::complex<double>> a(modes_.size());
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    std::complex<double> acc = 0;
    for (int i = 0; i < R; ++i) {
      std::complex<double> c = 0;
      for (int j = 0; j < S; ++j) c += h[i * S + j] * twiddle_[m][j];
      acc += r_[i] * phi_[m][i] * c / static_cast<double>(S);
    }
    a[m] = acc;
  }
  return a;
}

std::vector<double> DiskBasis::synthesise(const std::vector<std::complex<double>>& da) const {
  const int R = o_.rings, S = o_.sectors;
  std::vector<double> h(static_cast<std::size_t>(R * S), 0.0);
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    if (da[m] == 0.0) continue;
    // A real field holds mode k and −k; the coefficient of k ≥ 1 is then half the cosine's amplitude.
    const std::complex<double> A = modes_[m].k == 0 ? da[m] : 2.0 * da[m];
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < S; ++j) h[i * S + j] += (A * std::conj(twiddle_[m][j])).real() * phi_[m][i];
  }
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < S; ++j) h[i * S + j] *= window_[i];
  return h;
}

Disk build_disk(const Mesh& geo, const Topology& t, const umbilics::Umbilic& u, double radius, const DiskOptions& o) {
  Disk d;
  geodesic::GeodesicOptions go;
  go.max_distance = 1.5 * radius;  // the circle and the faces cut by it
  const auto field = geodesic::propagate(geo, t, {geodesic::SurfacePoint{u.triangle, u.barycentric}}, go);
  const std::vector<int> faces = partition::faces_within(geo, t, field.distance, radius, u.triangle);
  partition::DiskMap map = partition::harmonic_clipped_disk_map(geo, t, faces, field.distance, radius);
  if (!map.bijective()) map = partition::harmonic_disk_map(geo, faces);
  if (!map.ok) return d;
  for (int v : map.vertices) d.vertices += v >= 0;
  d.faces = map.faces;
  d.faces.erase(std::unique(d.faces.begin(), d.faces.end()), d.faces.end());  // a clipped face once per piece
  // The grid's angular origin. The map starts its rim at the loop's smallest vertex by position, which a
  // rotation of the mesh changes: the grid would then sample other points, and the features, invariant only to
  // whole-sector turns (DiskBasis), would change by the interpolation's error. The origin is instead the phase
  // of the first angular harmonic of the rim's chord profile |p(θ) − seed| (rim points weighted by the arc
  // length they stand for — the map places the rim by arc length): a rotation, scaling or vertex order of the
  // mesh turns the uv and that phase alike, so the grid samples the same surface points.
  const Vec3 centre = geodesic::position(geo, geodesic::SurfacePoint{u.triangle, u.barycentric});
  std::vector<std::pair<double, int>> rim;
  for (std::size_t i = 0; i < map.uv.size(); ++i)
    if (map.uv[i].norm() > 1 - 1e-9) rim.push_back({std::atan2(map.uv[i].y(), map.uv[i].x()), static_cast<int>(i)});
  std::sort(rim.begin(), rim.end());
  std::complex<double> first_harmonic = 0;
  for (std::size_t i = 0; i < rim.size(); ++i) {
    const double before = rim[(i + rim.size() - 1) % rim.size()].first, after = rim[(i + 1) % rim.size()].first;
    const double arc = std::remainder(after - before, 2 * std::numbers::pi);  // the gap across ±π wraps
    const double chord = (map.point(geo, rim[i].second) - centre).norm();
    first_harmonic += 0.5 * std::abs(arc) * chord * std::polar(1.0, -rim[i].first);
  }
  const double origin = std::abs(first_harmonic) > 0 ? std::arg(first_harmonic) : 0.0;
  const partition::UVLocator locate(map);
  d.samples.resize(static_cast<std::size_t>(o.rings * o.sectors));
  for (int i = 0; i < o.rings; ++i) {
    const double r = (i + 0.5) / o.rings;
    for (int j = 0; j < o.sectors; ++j) {
      const double th = origin + 2 * std::numbers::pi * j / o.sectors;
      Eigen::Vector3d w;
      const int lf = locate.locate(Eigen::Vector2d(r * std::cos(th), r * std::sin(th)), w);
      if (lf < 0) continue;
      auto& s = d.samples[i * o.sectors + j].w;
      for (int c = 0; c < 3; ++c) {
        const int lv = map.local_faces[lf][c];
        if (const int v = map.vertices[lv]; v >= 0) {
          s.push_back({v, w[c]});
        } else {  // a point the cut put on an edge
          const auto& e = map.edge_points[lv];
          s.push_back({e.a, (1 - e.t) * w[c]});
          s.push_back({e.b, e.t * w[c]});
        }
      }
    }
  }
  return d;
}

std::vector<double> disk_heights(const Mesh& m, const Mesh& ref, const std::vector<Vec3>& ref_normals, const Disk& d) {
  std::vector<double> h(d.samples.size(), 0.0);
  for (std::size_t q = 0; q < d.samples.size(); ++q) {
    const auto& w = d.samples[q].w;
    if (w.empty()) continue;
    Vec3 p = Vec3::Zero(), pr = Vec3::Zero(), n = Vec3::Zero();
    for (const auto& [v, x] : w) p += x * m.V[v], pr += x * ref.V[v], n += x * ref_normals[v];
    h[q] = (p - pr).dot(n.normalized());
  }
  return h;
}

spectral::BitLayout disk_layout(std::uint64_t key, const DiskBasis& b, int payload_bits) {
  if (b.triplets() < payload_bits)
    throw std::invalid_argument("watermark: " + std::to_string(b.triplets()) + " disk triplets cannot carry a " + std::to_string(payload_bits) +
                                "-bit payload (raise watermark.disk_features to at least " + std::to_string(3 * payload_bits) + ")");
  return spectral::bit_layout(key, 1, b.triplets(), payload_bits);
}

namespace {

// The cell reading of every triplet; with a payload, also each triplet's median and the value it must reach.
struct DiskReading {
  spectral::TripletReading r;
  std::vector<int> median;      // per triplet, the mode index of its median feature
  std::vector<double> target;   // per triplet, that feature's target (payload given)
};

DiskReading read_triplets(const DiskBasis& b, const std::vector<std::complex<double>>& a, const HeightOptions& mark,
                          const spectral::BitLayout* layout, const std::vector<std::uint8_t>* payload) {
  DiskReading out;
  const std::size_t nt = static_cast<std::size_t>(b.triplets());
  // The floor of the cell width is relative to the disk's own features (scale-free, as HeightOptions::step):
  // all of them, or those near the triplet in degree (DiskOptions::floor_degrees).
  const int span = b.options().floor_degrees;
  std::vector<double> sq(3 * nt);
  for (std::size_t m = 0; m < sq.size(); ++m) sq[m] = std::norm(b.feature(m, a[m]));
  const auto rms_of = [&](int lo, int hi) {
    double s = 0;
    int n = 0;
    for (std::size_t m = 0; m < sq.size(); ++m)
      if (b.degree(m) >= lo && b.degree(m) <= hi) s += sq[m], ++n;
    return std::sqrt(s / std::max(1, n));
  };
  const double rms_all = rms_of(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  for (std::size_t j = 0; j < nt; ++j) {
    // The modes are in ascending degree, so a triplet spans the degrees of its first and last feature.
    const double rms = span < 0 ? rms_all : rms_of(b.degree(3 * j) - span, b.degree(3 * j + 2) + span);
    std::array<std::pair<double, int>, 3> f;
    for (int c = 0; c < 3; ++c) f[c] = {b.feature(3 * j + c, a[3 * j + c]), static_cast<int>(3 * j + c)};
    std::sort(f.begin(), f.end());
    const double range = f[2].first - f[0].first;
    const int cells = range > 0 ? floor_cells(range, b.options().step * rms, mark.cells) : 2;
    const double x = range > 0 ? cells * (f[1].first - f[0].first) / range : 0.5 * cells;
    const CellReading c = read_cell(x, cells);
    out.r.bits.push_back(c.bit);
    out.r.soft.push_back(c.soft);
    out.r.cells.push_back(cells);
    out.median.push_back(f[1].second);
    if (payload) {
      const bool bit = (*payload)[layout->bit_of[j]];
      out.target.push_back(f[0].first + target_cell(x, bit, cells, mark.strength) * range / cells);
    }
  }
  return out;
}

}  // namespace

spectral::TripletReading read_disk(const DiskBasis& b, const std::vector<double>& h, const HeightOptions& mark) {
  return read_triplets(b, b.analyse(h), mark, nullptr, nullptr).r;
}

std::vector<double> mark_disk(const DiskBasis& b, const std::vector<double>& h0, const std::vector<std::uint8_t>& payload,
                              const spectral::BitLayout& layout, const HeightOptions& mark) {
  std::vector<double> delta(h0.size(), 0.0), h = h0;
  for (int it = 0; it < b.options().iterations; ++it) {
    for (std::size_t q = 0; q < h.size(); ++q) h[q] = h0[q] + delta[q];
    const auto a = b.analyse(h);
    const DiskReading r = read_triplets(b, a, mark, &layout, &payload);
    // Only each triplet's median moves (Cayre: Cmin and Cmax stay), by scaling its mode: the phase, which the
    // detector does not read, is kept, so the displacement is the smallest one with that modulus.
    std::vector<std::complex<double>> da(a.size(), 0.0);
    for (std::size_t j = 0; j < r.median.size(); ++j) {
      const int m = r.median[j];
      const double t = r.target[j];
      if (b.real_mode(m))
        da[m] = t - a[m].real();
      else if (std::abs(a[m]) > 0)
        da[m] = a[m] * (t / std::abs(a[m]) - 1);
      else
        da[m] = t;
    }
    const auto dh = b.synthesise(da);
    for (std::size_t q = 0; q < delta.size(); ++q) delta[q] += dh[q];
  }
  return delta;
}

void disk_rows(const Disk& d, const std::vector<Vec3>& normals, std::vector<Eigen::Triplet<double>>& rows, int& nrows) {
  for (const auto& sample : d.samples) {
    const auto& w = sample.w;
    if (w.empty()) continue;
    Vec3 n = Vec3::Zero();
    for (const auto& [v, x] : w) n += x * normals[v];
    n.normalize();
    for (const auto& [v, x] : w) rows.emplace_back(nrows, v, x * normals[v].dot(n));
    ++nrows;
  }
}

void disk_rhs(const Disk& d, const std::vector<double>& delta, std::vector<double>& rhs) {
  if (delta.size() != d.samples.size()) throw std::invalid_argument("watermark: one displacement per disk grid point expected");
  for (std::size_t q = 0; q < d.samples.size(); ++q)
    if (!d.samples[q].w.empty()) rhs.push_back(delta[q]);
}

}  // namespace umbi::watermark
