#include "watermark/height.hpp"

#include "remesh/remesh.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace umbi::watermark {

namespace {

// Height of every lattice point over the frame's plane, or (R given, patch order) over its point of the reference
// lattice along the frame's normal, in rotated lattice order (perm: rotate_lattice).
Eigen::VectorXd heights(const std::vector<Vec3>& V, const std::vector<Vec3>* R, const std::vector<int>& perm, const spectral::PatchFrame& f) {
  if (R && R->size() != V.size())
    throw std::invalid_argument("height triplets: reference lattice has " + std::to_string(R->size()) + " points, the patch " +
                                std::to_string(V.size()));
  Eigen::VectorXd h(static_cast<Eigen::Index>(V.size()));
  const Vec3 z = f.axes.row(2).transpose();
  for (std::size_t v = 0; v < V.size(); ++v) h[static_cast<Eigen::Index>(v)] = z.dot(V[perm[v]] - (R ? (*R)[perm[v]] : f.origin));
  return h;
}

void check_symbol_bits(const HeightOptions& o, const std::string& where) {
  if (o.symbol_bits != 1 && o.symbol_bits != 2) throw std::invalid_argument(where + ": symbol_bits must be 1 or 2");
}

// Checks the patch, the layout and the options; returns the number of triplets the layout covers.
int check(const spectral::SpectralBasis& b, const Mesh& patch, const spectral::BitLayout& layout, const HeightOptions& o,
          const char* where) {
  if (static_cast<int>(patch.nv()) != b.vertices())
    throw std::invalid_argument(std::string(where) + ": patch has " + std::to_string(patch.nv()) + " points, the level-" +
                                std::to_string(b.level) + " basis " + std::to_string(b.vertices()));
  check_symbol_bits(o, where);
  const int step = 2 * o.symbol_bits;  // cell counts: even, or multiples of 4 for two-bit symbols
  if (o.cells < step || o.cells % step != 0)
    throw std::invalid_argument(std::string(where) + ": cells must be a multiple of " + std::to_string(step) + " and >= " + std::to_string(step));
  if (layout.bit_of.size() % static_cast<std::size_t>(o.symbol_bits) != 0)
    throw std::invalid_argument(std::string(where) + ": layout has " + std::to_string(layout.bit_of.size()) + " slots, not a multiple of " +
                                std::to_string(o.symbol_bits) + " bits per triplet");
  const int triplets = static_cast<int>(layout.bit_of.size()) / o.symbol_bits;
  const int end = layout.first + 3 * triplets;
  if (layout.first < 1 || end > b.size())
    throw std::invalid_argument(std::string(where) + ": eigenvectors [" + std::to_string(layout.first) + ", " + std::to_string(end) +
                                ") exceed the basis (" + std::to_string(b.size()) + " eigenvectors)");
  return triplets;
}

struct Triplet {
  std::array<int, 3> order;  // rows of C sorted by value: min, inter, max
  double lo = 0, range = 0;  // Cmin and Cmax − Cmin
};
Triplet sort_triplet(const Eigen::VectorXd& C, int row) {
  Triplet t;
  t.order = {row, row + 1, row + 2};
  std::sort(t.order.begin(), t.order.end(), [&](int a, int b) { return C[a] < C[b] || (C[a] == C[b] && a < b); });
  t.lo = C[t.order[0]];
  t.range = C[t.order[2]] - C[t.order[0]];
  return t;
}

// The cells a triplet's median is read in (HeightOptions::cells and ::step): the median's cell coordinate
// x = (Cinter − Cmin)/unit and the number of cells.
struct MedianCells {
  double x = 0, unit = 1;
  int cells = 2;
};
MedianCells median_cells(const Eigen::VectorXd& C, const Triplet& t, double delta, const HeightOptions& o) {
  MedianCells m;
  m.cells = o.step > 0 ? floor_cells(t.range, delta, o.cells, 2 * o.symbol_bits) : o.cells;
  m.unit = t.range / m.cells;
  m.x = t.range > 0 ? (C[t.order[1]] - t.lo) / m.unit : 0.0;
  return m;
}

// HeightOptions::step: the absolute cell width of a patch, step × the band's rms coefficient.
double band_step(const Eigen::VectorXd& C, const HeightOptions& o) {
  return o.step > 0 && C.size() > 0 ? o.step * C.norm() / std::sqrt(static_cast<double>(C.size())) : 0.0;
}

}  // namespace

std::vector<double> guard_window(int level, double corner_guard, double edge_guard) {
  if (!(corner_guard >= 0 && corner_guard < 1.0 / 3)) throw std::invalid_argument("guard_window: corner_guard must be in [0, 1/3)");
  if (!(edge_guard >= 0 && edge_guard < 1.0 / 3)) throw std::invalid_argument("guard_window: edge_guard must be in [0, 1/3)");
  const Mesh lattice = remesh::regular_triangle(level);
  auto smooth = [](double s) {  // smoothstep: no kink where a guard ends
    s = std::clamp(s, 0.0, 1.0);
    return s * s * (3 - 2 * s);
  };
  std::vector<double> w(lattice.nv(), 1.0);
  for (std::size_t v = 0; v < lattice.nv(); ++v) {
    const double a = lattice.V[v].x(), b = lattice.V[v].y(), c = 1 - a - b;
    if (corner_guard > 0) w[v] *= smooth((1 - std::max({a, b, c}) - corner_guard) / corner_guard);
    if (edge_guard > 0) w[v] *= smooth(std::min({a, b, c}) / edge_guard);
  }
  return w;
}

// The median's cell coordinate x = cells·t (t its relative position in [Cmin, Cmax]): bit ⌊x⌋ mod 2, and a
// soft value in [−1, 1] — the signed distance to the nearest cell border in half cells (+ for bit 1).
CellReading read_cell(double x, int cells) {
  x = std::clamp(x, 0.0, static_cast<double>(cells) - 1e-12);
  const double k = std::floor(x), f = x - k;
  CellReading r;
  r.bit = static_cast<long>(k) % 2 == 1;
  const double conf = 1 - std::abs(2 * f - 1);  // 0 on a border, 1 at the centre
  r.soft = r.bit ? conf : -conf;
  return r;
}

namespace {
// Gray code of cell k's position mod 4 as (high, low) bits: 0 → 00, 1 → 01, 2 → 11, 3 → 10.
std::array<bool, 2> gray_pair(long k) {
  const long g = k % 4;
  return {g >= 2, g == 1 || g == 2};
}
// Distance from x to the nearest integer of the given parity (0 even, 1 odd) in [0, cells], or to an end.
double parity_border_distance(double x, int parity, int cells) {
  const double below = std::floor((x - parity) / 2) * 2 + parity, above = below + 2;
  double d = std::min(x, cells - x);
  if (below >= 0) d = std::min(d, x - below);
  if (above <= cells) d = std::min(d, above - x);
  return d;
}
// The cell coordinate nearest to x in a cell k with wanted(k), at least `margin` half cells inside it.
template <class Wanted>
double nearest_cell(double x, int cells, double margin, Wanted wanted) {
  const double half = 0.5 * margin;  // in cells
  double best = x, dist = 1e300;
  for (int k = 0; k < cells; ++k) {
    if (!wanted(k)) continue;
    const double lo = k + half, hi = k + 1 - half;
    const double y = std::clamp(x, lo, hi);
    if (std::abs(y - x) < dist) {
      dist = std::abs(y - x);
      best = y;
    }
  }
  return best;
}
}  // namespace

std::array<CellReading, 2> read_cell_pair(double x, int cells) {
  x = std::clamp(x, 0.0, static_cast<double>(cells) - 1e-12);
  const auto bits = gray_pair(static_cast<long>(std::floor(x)));
  std::array<CellReading, 2> r;
  // The high bit flips at the even borders, the low bit at the odd ones (the ends count for both).
  for (int i = 0; i < 2; ++i) {
    const double conf = std::min(1.0, 2 * parity_border_distance(x, i == 0 ? 0 : 1, cells));
    r[i].bit = bits[i];
    r[i].soft = bits[i] ? conf : -conf;
  }
  return r;
}

double target_cell_pair(double x, bool high, bool low, int cells, double margin) {
  return nearest_cell(x, cells, margin, [&](int k) { return gray_pair(k) == std::array<bool, 2>{high, low}; });
}

// Nearest cell coordinate to x with the wanted bit and at least `margin` half cells inside its cell.
double target_cell(double x, bool bit, int cells, double margin) {
  return nearest_cell(x, cells, margin, [&](int k) { return (k % 2 == 1) == bit; });
}

// A power of two, so that the count changes only where an attack moves the range across a factor of 2.
int floor_cells(double range, double floor_width, int cells, int least) {
  int n = least;
  while (2 * n <= cells && 2 * n * floor_width <= range) n *= 2;
  return n;
}

int height_triplets(const HeightOptions& o) { return o.components / 3; }

spectral::BitLayout height_layout(std::uint64_t key, const HeightOptions& o, int payload_bits) {
  if (height_triplets(o) < 1) throw std::invalid_argument("height triplets: components must be >= 3");
  check_symbol_bits(o, "height triplets");
  const int slots = height_triplets(o) * o.symbol_bits;
  if (slots < payload_bits)
    throw std::invalid_argument("watermark: every patch carries the whole payload, so watermark.bits = " + std::to_string(payload_bits) +
                                " needs at least " + std::to_string(payload_bits) + " triplet bits, i.e. watermark.components >= " +
                                std::to_string(3 * ((payload_bits + o.symbol_bits - 1) / o.symbol_bits)) + " with watermark.symbol_bits " +
                                std::to_string(o.symbol_bits) + " (components is " + std::to_string(o.components) + ")");
  return spectral::bit_layout(key, o.first, slots, payload_bits);
}

int canonical_rotation(const spectral::SpectralBasis& b, const Mesh& patch, int first) {
  const auto f = spectral::patch_frame(patch, 0);  // origin and z do not depend on the corner
  std::vector<int> pairs;
  for (int i = 1; i + 1 < std::min(first, b.size()); ++i)
    if (b.eigenvalues[i + 1] - b.eigenvalues[i] <= 1e-8 * std::max(1.0, b.eigenvalues[i + 1])) pairs.push_back(i++);
  int best = 0;
  double best_score = 0;
  for (int r = 0; r < 3; ++r) {
    const Eigen::VectorXd h = heights(patch.V, nullptr, spectral::rotate_lattice(b.level, r), f);
    double score = 0;
    for (int i : pairs) score += b.analysis.row(i).dot(h);
    if (r == 0 || score > best_score) {
      best = r;
      best_score = score;
    }
  }
  return best;
}

spectral::TripletReading read_heights(const spectral::SpectralBasis& b, const Mesh& patch, const spectral::BitLayout& layout,
                                      const HeightOptions& o, const std::vector<Vec3>* reference) {
  const int T = check(b, patch, layout, o, "read_heights");
  const auto perm = spectral::rotate_lattice(b.level, canonical_rotation(b, patch, layout.first));
  const Eigen::VectorXd C = b.analysis.middleRows(layout.first, 3 * T) * heights(patch.V, reference, perm, spectral::patch_frame(patch, 0));
  spectral::TripletReading r;
  const std::size_t slots = layout.bit_of.size();
  r.bits.resize(slots);
  r.soft.resize(slots);
  r.cells.resize(slots);
  const double delta = band_step(C, o);
  for (int j = 0; j < T; ++j) {
    const Triplet t = sort_triplet(C, 3 * j);
    const MedianCells mc = median_cells(C, t, delta, o);
    std::array<CellReading, 2> c;
    if (o.symbol_bits == 2) c = read_cell_pair(mc.x, mc.cells);
    else c[0] = read_cell(mc.x, mc.cells);
    for (int i = 0; i < o.symbol_bits; ++i) {
      const std::size_t s = static_cast<std::size_t>(o.symbol_bits * j + i);
      r.bits[s] = c[i].bit;
      r.soft[s] = c[i].soft;
      r.cells[s] = mc.cells;
    }
  }
  return r;
}

std::vector<Vec3> embed_heights(const spectral::SpectralBasis& b, const Mesh& patch, const std::vector<std::uint8_t>& payload,
                                const spectral::BitLayout& layout, const HeightOptions& o, const std::vector<Vec3>* reference) {
  const int T = check(b, patch, layout, o, "embed_heights");
  if (!(o.strength > 0 && o.strength <= 1)) throw std::invalid_argument("embed_heights: strength must be in (0, 1]");
  if (o.iterations < 1) throw std::invalid_argument("embed_heights: iterations must be >= 1");
  const int nv = static_cast<int>(patch.nv());
  // The rotation and the normals are those of the unmarked patch: the band below `first` (which decides the
  // rotation) is not written, and the motion stays along the surface's own normals.
  const auto perm = spectral::rotate_lattice(b.level, canonical_rotation(b, patch, layout.first));
  const auto normals = vertex_normals(patch);
  // Every coefficient below the band's end is held: the band's medians move to their targets, its extremes
  // and the low band (the shape, and the rotation's pairs) stay. With a guard window the displacement is
  // W·Φ·α, and α solves (A W Φ) α = ΔC over those rows (A the analysis rows, Φ the eigenvectors): the exact
  // change of the read coefficients, which plain W·Φ·ΔC would blur across the band (and into the low band).
  const int end = layout.first + 3 * T;
  const auto rows = b.analysis.topRows(end);
  const auto cols = b.eigenvectors.leftCols(end);
  // The window is symmetric under the lattice rotations, so it applies in rotated order as well.
  const std::vector<double> window = guard_window(b.level, o.corner_guard, o.edge_guard);
  const Eigen::Map<const Eigen::VectorXd> Wv(window.data(), static_cast<Eigen::Index>(window.size()));
  const Eigen::MatrixXd WPhi = Wv.asDiagonal() * cols;
  // Functions of the band that live mostly in the guarded zone cannot be written without large motion there
  // (A W Φ has eigenvalues near 0): a small ridge leaves them to the next iteration instead of exploding.
  constexpr double kRidge = 1e-2;
  const Eigen::PartialPivLU<Eigen::MatrixXd> solve(rows * WPhi + kRidge * Eigen::MatrixXd::Identity(end, end));
  std::vector<Vec3> cur = patch.V;
  for (int it = 0; it < o.iterations; ++it) {
    // Re-read what `read_heights` will see: the frame of the current points.
    const auto f = spectral::patch_frame(Mesh{cur, patch.F}, 0);
    const Eigen::VectorXd C = b.analysis.middleRows(layout.first, 3 * T) * heights(cur, reference, perm, f);
    Eigen::VectorXd dC = Eigen::VectorXd::Zero(end);
    bool any = false;
    const double delta = band_step(C, o);
    for (int j = 0; j < T; ++j) {
      const Triplet t = sort_triplet(C, 3 * j);
      if (!(t.range > 0)) continue;
      const auto bit = [&](int i) { return payload.at(static_cast<std::size_t>(layout.bit_of[o.symbol_bits * j + i])) != 0; };
      const MedianCells mc = median_cells(C, t, delta, o);
      // Only a median short of its cell's margin moves; Cmin and Cmax stay (Cayre et al.).
      const double y = o.symbol_bits == 2 ? target_cell_pair(mc.x, bit(0), bit(1), mc.cells, o.strength)
                                          : target_cell(mc.x, bit(0), mc.cells, o.strength);
      if (y != mc.x) {
        dC[layout.first + t.order[1]] = (y - mc.x) * mc.unit;
        any = true;
      }
    }
    if (!any) break;
    const Eigen::VectorXd dh = WPhi * solve.solve(dC);  // rotated lattice order, window applied
    const Vec3 z = f.axes.row(2).transpose();
    for (int v = 0; v < nv; ++v) {
      const int p = perm[v];
      // Along the normal, by the amount whose height component is dh, dh / cos(n, z), where |cos(n, z)| ≥
      // kGrazing; below, dh·cos/kGrazing², which vanishes with the cosine and keeps its sign. Where the lattice
      // turns away from the patch plane (a crease, a fold: cos < 0) a motion along +n lowers the height, and
      // the former clamp max(cos, 0.3) moved such points the wrong way by 3.3 dh, which the correction
      // iterations and the re-embedding rounds then fought (fandisk: MRMS 0.16 % of the diagonal and 7 rounds,
      // 0.034 % and 2 rounds now; fertility 0.14 → 0.020 %).
      constexpr double kGrazing = 0.3;
      const double nz = normals[p].dot(z);
      cur[p] += (std::abs(nz) >= kGrazing ? dh[v] / nz : dh[v] * nz / (kGrazing * kGrazing)) * normals[p];
    }
  }
  return cur;
}

}  // namespace umbi::watermark
