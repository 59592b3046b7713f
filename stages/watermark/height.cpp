#include "watermark/height.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace umbi::watermark {

namespace {

// Height of every lattice point over the frame's plane, in rotated lattice order (perm: rotate_lattice).
Eigen::VectorXd heights(const std::vector<Vec3>& V, const std::vector<int>& perm, const spectral::PatchFrame& f) {
  Eigen::VectorXd h(static_cast<Eigen::Index>(V.size()));
  const Vec3 z = f.axes.row(2).transpose();
  for (std::size_t v = 0; v < V.size(); ++v) h[static_cast<Eigen::Index>(v)] = z.dot(V[perm[v]] - f.origin);
  return h;
}

void check(const spectral::SpectralBasis& b, const Mesh& patch, const spectral::BitLayout& layout, const char* where) {
  if (static_cast<int>(patch.nv()) != b.vertices())
    throw std::invalid_argument(std::string(where) + ": patch has " + std::to_string(patch.nv()) + " points, the level-" +
                                std::to_string(b.level) + " basis " + std::to_string(b.vertices()));
  const int end = layout.first + 3 * static_cast<int>(layout.bit_of.size());
  if (layout.first < 1 || end > b.size())
    throw std::invalid_argument(std::string(where) + ": eigenvectors [" + std::to_string(layout.first) + ", " + std::to_string(end) +
                                ") exceed the basis (" + std::to_string(b.size()) + " eigenvectors)");
}

struct Triplet {
  std::array<int, 3> order;  // rows of C sorted by value: min, inter, max
  double m = 0, h = 0;
};
Triplet sort_triplet(const Eigen::VectorXd& C, int row) {
  Triplet t;
  t.order = {row, row + 1, row + 2};
  std::sort(t.order.begin(), t.order.end(), [&](int a, int b) { return C[a] < C[b] || (C[a] == C[b] && a < b); });
  t.m = 0.5 * (C[t.order[0]] + C[t.order[2]]);
  t.h = 0.5 * (C[t.order[2]] - C[t.order[0]]);
  return t;
}

}  // namespace

int height_triplets(const HeightOptions& o) { return o.components / 3; }

spectral::BitLayout height_layout(std::uint64_t key, const HeightOptions& o, int payload_bits) {
  if (height_triplets(o) < 1) throw std::invalid_argument("height triplets: components must be >= 3");
  return spectral::bit_layout(key, o.first, height_triplets(o), payload_bits);
}

int canonical_rotation(const spectral::SpectralBasis& b, const Mesh& patch, int first) {
  const auto f = spectral::patch_frame(patch, 0);  // origin and z do not depend on the corner
  std::vector<int> pairs;
  for (int i = 1; i + 1 < std::min(first, b.size()); ++i)
    if (b.eigenvalues[i + 1] - b.eigenvalues[i] <= 1e-8 * std::max(1.0, b.eigenvalues[i + 1])) pairs.push_back(i++);
  int best = 0;
  double best_score = 0;
  for (int r = 0; r < 3; ++r) {
    const Eigen::VectorXd h = heights(patch.V, spectral::rotate_lattice(b.level, r), f);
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
                                      const HeightOptions&) {
  check(b, patch, layout, "read_heights");
  const auto perm = spectral::rotate_lattice(b.level, canonical_rotation(b, patch, layout.first));
  const int T = static_cast<int>(layout.bit_of.size());
  const Eigen::VectorXd C = b.analysis.middleRows(layout.first, 3 * T) * heights(patch.V, perm, spectral::patch_frame(patch, 0));
  spectral::TripletReading r;
  r.bits.resize(T);
  r.soft.resize(T);
  for (int j = 0; j < T; ++j) {
    const Triplet t = sort_triplet(C, 3 * j);
    const double c = C[t.order[1]];
    r.bits[j] = c > t.m;
    r.soft[j] = t.h > 0 ? (c - t.m) / t.h : 0.0;
  }
  return r;
}

std::vector<Vec3> embed_heights(const spectral::SpectralBasis& b, const Mesh& patch, const std::vector<std::uint8_t>& payload,
                                const spectral::BitLayout& layout, const HeightOptions& o) {
  check(b, patch, layout, "embed_heights");
  if (!(o.strength > 0 && o.strength <= 1)) throw std::invalid_argument("embed_heights: strength must be in (0, 1]");
  if (o.iterations < 1) throw std::invalid_argument("embed_heights: iterations must be >= 1");
  const int T = static_cast<int>(layout.bit_of.size());
  const int nv = static_cast<int>(patch.nv());
  // The rotation and the normals are those of the unmarked patch: the band below `first` (which decides the
  // rotation) is not written, and the motion stays along the surface's own normals.
  const auto perm = spectral::rotate_lattice(b.level, canonical_rotation(b, patch, layout.first));
  const auto normals = vertex_normals(patch);
  const auto rows = b.analysis.middleRows(layout.first, 3 * T);
  const auto cols = b.eigenvectors.middleCols(layout.first, 3 * T);
  std::vector<Vec3> cur = patch.V;
  for (int it = 0; it < o.iterations; ++it) {
    // Re-read what `read_heights` will see: the frame of the current points.
    const auto f = spectral::patch_frame(Mesh{cur, patch.F}, 0);
    const Eigen::VectorXd C = rows * heights(cur, perm, f);
    Eigen::VectorXd dC = Eigen::VectorXd::Zero(3 * T);
    bool any = false;
    for (int j = 0; j < T; ++j) {
      const Triplet t = sort_triplet(C, 3 * j);
      const bool bit = payload.at(static_cast<std::size_t>(layout.bit_of[j])) != 0;
      const double target = bit ? t.m + o.strength * t.h : t.m - o.strength * t.h;
      const double c = C[t.order[1]];
      // Only a median short of its side's margin moves; Cmin and Cmax stay (Cayre et al.).
      if (bit ? c < target : c > target) {
        dC[t.order[1]] = target - c;
        any = true;
      }
    }
    if (!any) break;
    const Eigen::VectorXd dh = cols * dC;  // rotated lattice order
    const Vec3 z = f.axes.row(2).transpose();
    for (int v = 0; v < nv; ++v) {
      const int p = perm[v];
      // Along the normal, by the amount whose height component is dh: cos(n, z) is ≥ 0.3 on any lattice a
      // harmonic map can produce from a disk, and the clamp keeps a folded corner from exploding.
      const double nz = std::max(normals[p].dot(z), 0.3);
      cur[p] += (dh[v] / nz) * normals[p];
    }
  }
  return cur;
}

}  // namespace umbi::watermark
