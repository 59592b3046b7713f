#include "spectral/spectral.hpp"

#include "mesh/random.hpp"
#include "remesh/remesh.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace umbi::spectral {

namespace {

constexpr int kDenseMaxVertices = 3000;    // above: Spectra only (a dense solve takes minutes and GBs)
constexpr int kDenseAlwaysVertices = 600;  // up to level 5 the dense solve is as fast as Spectra (0.15 s)
constexpr int kFreeFrameRounds = 3;  // re-read rounds of the free 3D embedding (frame drift)
constexpr int kFrameRows = 6;        // first-order frame constraints of the min-norm normal embedding

int lattice_side(int level) { return 1 << level; }
int lattice_vertices(int level) {
  const int n = lattice_side(level);
  return (n + 1) * (n + 2) / 2;
}
// Row j holds n + 1 − j points (regular_triangle's order: j outer, i inner).
int lattice_index(int i, int j, int n) { return j * (n + 1) - j * (j - 1) / 2 + i; }

void check_level(int level, const char* where) {
  if (level < 1 || level > 8)
    throw std::invalid_argument(std::string(where) + ": level " + std::to_string(level) + " is outside [1, 8]");
}

// Lattice graph Laplacian, sparse, full symmetric storage. kNormalized gives the symmetric form
// I − D^{-1/2} A D^{-1/2}; `degree` receives D.
Eigen::SparseMatrix<double> lattice_laplacian(int level, Laplacian lap, Eigen::VectorXd& degree) {
  const Mesh t = remesh::regular_triangle(level);
  const int nv = static_cast<int>(t.nv());
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * t.nf());
  for (const Face& f : t.F)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  degree = Eigen::VectorXd::Zero(nv);
  for (const auto& [a, b] : edges) {
    degree[a] += 1;
    degree[b] += 1;
  }
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(2 * edges.size() + nv);
  for (int v = 0; v < nv; ++v) trip.emplace_back(v, v, lap == Laplacian::kCombinatorial ? degree[v] : 1.0);
  for (const auto& [a, b] : edges) {
    const double w = lap == Laplacian::kCombinatorial ? -1.0 : -1.0 / std::sqrt(degree[a] * degree[b]);
    trip.emplace_back(a, b, w);
    trip.emplace_back(b, a, w);
  }
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(trip.begin(), trip.end());
  return L;
}

// Shift-invert operator for Spectra with a sparse Cholesky (L − σI is positive definite for σ < 0, and LDLᵀ is
// several times faster than the SparseLU of Spectra's SparseSymShiftSolve on the 2D lattice).
class LdltShiftSolve {
 public:
  using Scalar = double;
  explicit LdltShiftSolve(const Eigen::SparseMatrix<double>& m) : m_(m) {}
  Eigen::Index rows() const { return m_.rows(); }
  Eigen::Index cols() const { return m_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> id(m_.rows(), m_.cols());
    id.setIdentity();
    solver_.compute(m_ - sigma * id);
    if (solver_.info() != Eigen::Success) throw std::runtime_error("compute_basis: sparse factorization of L - sigma*I failed");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> xv(x, m_.rows());
    Eigen::Map<Eigen::VectorXd> yv(y, m_.rows());
    yv.noalias() = solver_.solve(xv);
  }

 private:
  const Eigen::SparseMatrix<double>& m_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

// Eigenvectors are defined up to sign: make the largest-|·| entry positive, the lowest index among entries within
// a relative 1e-9 of the maximum (the lattice symmetry makes exact ties common, rounding would pick either).
void fix_signs(Eigen::MatrixXd& E) {
  for (Eigen::Index c = 0; c < E.cols(); ++c) {
    const double mx = E.col(c).cwiseAbs().maxCoeff();
    for (Eigen::Index r = 0; r < E.rows(); ++r)
      if (std::abs(E(r, c)) >= mx * (1 - 1e-9)) {
        if (E(r, c) < 0) E.col(c) *= -1;
        break;
      }
  }
}

// Points of the patch in frame f: nv × 3, row v = axes·(p_v − origin).
Eigen::MatrixX3d local_coordinates(const std::vector<Vec3>& V, const PatchFrame& f) {
  Eigen::MatrixX3d X(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t v = 0; v < V.size(); ++v) X.row(static_cast<Eigen::Index>(v)) = (f.axes * (V[v] - f.origin)).transpose();
  return X;
}

void check_patch(const SpectralBasis& b, const Mesh& patch, const char* where) {
  if (static_cast<int>(patch.nv()) != b.vertices())
    throw std::invalid_argument(std::string(where) + ": patch has " + std::to_string(patch.nv()) + " vertices, the level-" +
                                std::to_string(b.level) + " basis " + std::to_string(b.vertices()));
  if (patch.nf() == 0) throw std::invalid_argument(std::string(where) + ": patch has no faces");
}

void check_band(const SpectralBasis& b, const BitLayout& layout, const char* where) {
  const int count = static_cast<int>(layout.bit_of.size());
  if (layout.first < 1 || count < 1 || layout.first + count > b.size())
    throw std::invalid_argument(std::string(where) + ": triplets [" + std::to_string(layout.first) + ", " +
                                std::to_string(layout.first + count) + ") are not inside [1, " + std::to_string(b.size()) +
                                ") of the basis (compute it with count >= first + count)");
}

Mesh permuted(const Mesh& patch, const std::vector<int>& perm) {
  Mesh p;
  p.F = patch.F;
  p.V.resize(patch.nv());
  for (std::size_t v = 0; v < perm.size(); ++v) p.V[v] = patch.V[perm[v]];
  return p;
}

// Which of P, Q, R is Cmin, Cinter, Cmax (ties broken by component index, so the choice is deterministic).
std::array<int, 3> sort_order(const Eigen::RowVector3d& c) {
  std::array<int, 3> o{0, 1, 2};
  std::stable_sort(o.begin(), o.end(), [&](int a, int b) { return c[a] < c[b]; });
  return o;
}

// Nearest value t* to t of one triplet component such that, the two other components p ≤ q kept, the triplet
// reads bit 1 with margin s: median ≥ m + s·h. Three cases by where t* falls (t ≤ p: median p; p ≤ t ≤ q:
// median t; t ≥ q: median q), each linear in t; their union is (−∞, u1] ∪ [l2, u3].
double nearest_bit1(double t, double p, double q, double s) {
  const double u1 = s < 1 ? (2 * p - q * (1 + s)) / (1 - s) : -std::numeric_limits<double>::infinity();
  const double l2 = 0.5 * (p + q) + 0.5 * s * (q - p), u3 = (2 * q - p * (1 - s)) / (1 + s);
  if (t <= u1 || (t >= l2 && t <= u3)) return t;
  double best = t < l2 ? l2 : u3;
  if (std::abs(u1 - t) < std::abs(best - t)) best = u1;
  return best;
}
// Bit 0 is bit 1 of the negated triplet.
double nearest_bit(double t, double p, double q, double s, bool bit) {
  return bit ? nearest_bit1(t, p, q, s) : -nearest_bit1(-t, -q, -p, s);
}

// Does the triplet read `bit` with margin at least s?
bool meets_margin(const Eigen::RowVector3d& c, bool bit, double s) {
  const auto od = sort_order(c);
  const double m = 0.5 * (c[od[0]] + c[od[2]]), h = 0.5 * (c[od[2]] - c[od[0]]);
  return bit ? c[od[1]] >= m + s * h : c[od[1]] <= m - s * h;
}

// Normal-only embedding as a minimum-norm problem. The margin condition of a triplet whose sort order is fixed
// is linear in its coefficients — bit 1: Cinter − (1−s)/2·Cmin − (1+s)/2·Cmax ≥ 0 (bit 0 mirrored) — and the
// coefficients are linear in the normal offsets d (C = A·(X + d·n) in a fixed frame). Each round re-reads the
// current points in their own frame (what `read` sees), gives every newly failing triplet a target order —
// the nearest one reachable by moving ONE component, that component chosen by how cheaply normal offsets move it
// (Σ_v a_jv² (n_v·e_c)²: on a near-flat patch the frame's z) — and solves min ‖δd‖ subject to all targeted
// triplets meeting their margin with equality: δd = Gᵀ(GGᵀ)⁻¹r. Targeted triplets that pass stay targeted
// (so that later steps keep them); those that fail again are re-targeted from their current values.
Eigen::VectorXd min_norm_normal_displacement(const Eigen::Ref<const Eigen::MatrixXd>& A, const Mesh& P,
                                             const std::vector<Vec3>& n, const std::vector<std::uint8_t>& payload,
                                             const BitLayout& layout, const EmbedOptions& o) {
  const int count = static_cast<int>(A.rows()), nv = static_cast<int>(A.cols());
  // Aim slightly beyond the margin so that the frame's drift between rounds does not leave triplets just short.
  const double s_eq = std::min(1.0, o.strength + 0.05 * (1 - o.strength));
  std::vector<std::array<int, 3>> config(static_cast<std::size_t>(count));  // target (min, inter, max); [0] = −1: free
  for (auto& c : config) c = {-1, -1, -1};
  Eigen::VectorXd d = Eigen::VectorXd::Zero(nv);
  Mesh cur = P;
  for (int it = 0; it < o.normal_iterations; ++it) {
    for (int v = 0; v < nv; ++v) cur.V[v] = P.V[v] + d[v] * n[v];
    const PatchFrame f = patch_frame(cur, 0);
    const Eigen::MatrixX3d X = local_coordinates(cur.V, f);
    const Eigen::MatrixX3d C = A * X;
    Eigen::MatrixX3d N(nv, 3);  // normals in the current frame
    for (int v = 0; v < nv; ++v) N.row(v) = (f.axes * n[v]).transpose();
    bool failing = false;
    for (int j = 0; j < count; ++j) {
      const bool bit = payload[layout.bit_of[j]] != 0;
      if (meets_margin(C.row(j), bit, o.strength)) continue;
      failing = true;
      // (Re)target it: a targeted triplet fails again only when the step swapped its Cmin and Cmax — the margin
      // equation fixes one linear combination, not the sign of h — and then reads the opposite bit.
      double best_cost = std::numeric_limits<double>::infinity();
      for (int c = 0; c < 3; ++c) {
        const int a = (c + 1) % 3, b = (c + 2) % 3;
        const double p = std::min(C(j, a), C(j, b)), q = std::max(C(j, a), C(j, b));
        const double t = nearest_bit(C(j, c), p, q, o.strength, bit);
        const double gain = A.row(j).cwiseAbs2().dot(N.col(c).cwiseAbs2());
        const double cost = (t - C(j, c)) * (t - C(j, c)) / std::max(gain, 1e-300);
        if (cost < best_cost) {
          best_cost = cost;
          Eigen::RowVector3d target = C.row(j);
          target[c] = t;
          config[j] = sort_order(target);
        }
      }
    }
    if (!failing) break;
    std::vector<int> rows;
    for (int j = 0; j < count; ++j)
      if (config[j][0] >= 0) rows.push_back(j);
    const int k = static_cast<int>(rows.size());
    // Plus kFrameRows equations (right-hand side 0) that keep the frame fixed to first order, so the step
    // does not rotate the axes it was computed in (without them the frame drifts by up to 0.3 rad on
    // strongly curved real patches and some never converge): the centroid (Σ δd_v n_v = 0), the tilt of the
    // least-variance axis (δcov_xz = δcov_yz = 0) and corner 0, which sets x (δd_0 = 0).
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k + kFrameRows, nv);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(k + kFrameRows);
    for (int c = 0; c < 3; ++c) G.row(k + c) = N.col(c).transpose();
    G.row(k + 3) = (N.col(0).cwiseProduct(X.col(2)) + X.col(0).cwiseProduct(N.col(2))).transpose();
    G.row(k + 4) = (N.col(1).cwiseProduct(X.col(2)) + X.col(1).cwiseProduct(N.col(2))).transpose();
    G(k + 5, 0) = 1;
    for (int e = k; e < k + kFrameRows; ++e)  // right-hand side 0: scale freely, to unit rows (conditioning)
      if (G.row(e).norm() > 0) G.row(e).normalize();
    for (int e = 0; e < k; ++e) {
      const int j = rows[e];
      const bool bit = payload[layout.bit_of[j]] != 0;
      Eigen::Vector3d w;  // g = w · (Cmin, Cinter, Cmax) ≥ 0 is the margin condition
      w = bit ? Eigen::Vector3d(-(1 - s_eq) / 2, 1, -(1 + s_eq) / 2) : Eigen::Vector3d((1 + s_eq) / 2, -1, (1 - s_eq) / 2);
      Eigen::Vector3d wc = Eigen::Vector3d::Zero();  // the same weights per component P, Q, R
      for (int q = 0; q < 3; ++q) wc[config[j][q]] = w[q];
      r[e] = -C.row(j).dot(wc.transpose());
      G.row(e) = A.row(j).cwiseProduct((N * wc).transpose());
    }
    Eigen::MatrixXd GG = G * G.transpose();
    GG.diagonal().array() += 1e-12 * GG.diagonal().maxCoeff();  // the rows may be nearly dependent
    d += G.transpose() * GG.ldlt().solve(r);
  }
  return d;
}

}  // namespace

namespace {

enum class Solver { kAuto, kDense, kSparse };

SpectralBasis solve_basis(int level, int count, Laplacian laplacian, Solver solver) {
  check_level(level, "compute_basis");
  const int nv = lattice_vertices(level);
  if (count < 0 || count > nv)
    throw std::invalid_argument("compute_basis: count " + std::to_string(count) + " is outside [0, " + std::to_string(nv) +
                                "] for level " + std::to_string(level));
  const int k = count == 0 ? nv : count;
  // Dense below ~600 vertices or for a large share of the spectrum; otherwise Spectra: at level 6 (2145 vertices)
  // 220 eigenpairs take 0.4 s with shift-invert against 9–13 s for the full dense decomposition.
  if (solver == Solver::kAuto)
    solver = nv <= kDenseAlwaysVertices || (nv <= kDenseMaxVertices && 4 * k > nv) ? Solver::kDense : Solver::kSparse;
  if (solver == Solver::kDense && level > 6)
    throw std::invalid_argument("compute_basis: the dense solver is limited to level 6 (level " + std::to_string(level) +
                                " has " + std::to_string(nv) + " vertices: minutes and GBs)");
  if (solver == Solver::kSparse && (k < 1 || 2 * k >= nv))
    throw std::invalid_argument("compute_basis: count " + std::to_string(count) + " is too large for the sparse solver at level " +
                                std::to_string(level) + " (" + std::to_string(nv) + " vertices; it needs 1 <= count < nv/2)");
  Eigen::VectorXd degree;
  const Eigen::SparseMatrix<double> L = lattice_laplacian(level, laplacian, degree);
  SpectralBasis b;
  b.level = level;
  b.laplacian = laplacian;
  Eigen::MatrixXd U;  // orthonormal eigenvectors of the symmetric matrix
  if (solver == Solver::kDense) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(L), Eigen::ComputeEigenvectors);
    if (es.info() != Eigen::Success) throw std::runtime_error("compute_basis: dense eigen-decomposition failed");
    b.eigenvalues = es.eigenvalues().head(k);  // Eigen sorts ascending
    U = es.eigenvectors().leftCols(k);
  } else {
    // L is singular (λ0 = 0): shift just below 0 so that L − σI is positive definite and the eigenvalues nearest
    // σ are the lowest ones. Spectra's init() uses a fixed-seed start vector: reproducible.
    LdltShiftSolve op(L);
    const int ncv = std::min(nv, std::max(2 * k + 1, k + 32));
    Spectra::SymEigsShiftSolver<LdltShiftSolve> eigs(op, k, ncv, -1e-3);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw std::runtime_error("compute_basis: Spectra did not converge for level " + std::to_string(level) + ", count " +
                               std::to_string(k));
    const Eigen::VectorXd ev = eigs.eigenvalues();
    const Eigen::MatrixXd evec = eigs.eigenvectors();
    std::vector<int> order(static_cast<std::size_t>(ev.size()));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return ev[a] < ev[c]; });
    b.eigenvalues.resize(k);
    U.resize(nv, k);
    for (int c = 0; c < k; ++c) {
      b.eigenvalues[c] = ev[order[c]];
      U.col(c) = evec.col(order[c]);
    }
  }
  if (laplacian == Laplacian::kCombinatorial) {
    fix_signs(U);
    b.eigenvectors = std::move(U);
    b.analysis = b.eigenvectors.transpose();
  } else {
    // φ = D^{-1/2} u solves (I − D⁻¹A) φ = λ φ; φᵀ D φ = uᵀu = I, so analysis = φᵀ D.
    b.eigenvectors = degree.cwiseSqrt().cwiseInverse().asDiagonal() * U;
    fix_signs(b.eigenvectors);
    b.analysis = b.eigenvectors.transpose() * degree.asDiagonal();
  }
  return b;
}

}  // namespace

SpectralBasis compute_basis(int level, int count, Laplacian laplacian) { return solve_basis(level, count, laplacian, Solver::kAuto); }
SpectralBasis compute_basis_dense(int level, int count, Laplacian laplacian) {
  return solve_basis(level, count, laplacian, Solver::kDense);
}
SpectralBasis compute_basis_sparse(int level, int count, Laplacian laplacian) {
  return solve_basis(level, count, laplacian, Solver::kSparse);
}

std::shared_ptr<const SpectralBasis> basis_for_level(int level, int count, Laplacian laplacian) {
  check_level(level, "basis_for_level");
  if (count == lattice_vertices(level)) count = 0;  // the same basis either way
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const SpectralBasis> basis;
  };
  static std::mutex mutex;
  static std::map<std::tuple<int, int, int>, std::shared_ptr<Entry>> cache;
  std::shared_ptr<Entry> e;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[{level, count, static_cast<int>(laplacian)}];
    if (!slot) slot = std::make_shared<Entry>();
    e = slot;
  }
  // Outside the lock: other keys proceed; callers of this key wait here; an exception lets the next one retry.
  std::call_once(e->once, [&] { e->basis = std::make_shared<const SpectralBasis>(compute_basis(level, count, laplacian)); });
  return e->basis;
}

PatchFrame patch_frame(const Mesh& patch, int corner0) {
  if (patch.V.size() < 3) throw std::invalid_argument("patch_frame: patch has fewer than 3 points");
  if (corner0 < 0 || corner0 >= static_cast<int>(patch.nv()))
    throw std::invalid_argument("patch_frame: corner0 " + std::to_string(corner0) + " is not a vertex of the patch");
  PatchFrame f;
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : patch.V) c += p;
  f.origin = c / static_cast<double>(patch.nv());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : patch.V) cov += (p - f.origin) * (p - f.origin).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Vec3 z = es.eigenvectors().col(0);  // least variance: the patch's mean plane normal (PCA of §8.4)
  Vec3 mean_normal = Vec3::Zero();
  for (std::size_t k = 0; k < patch.nf(); ++k) mean_normal += face_normal_area(patch, k);
  if (z.dot(mean_normal) < 0) z = -z;
  const Vec3 d = patch.V[corner0] - f.origin;
  Vec3 x = d - d.dot(z) * z;
  const double scale = std::sqrt(std::max(cov.trace(), 0.0) / static_cast<double>(patch.nv()));
  if (!(x.norm() > 1e-9 * scale) || !(scale > 0))
    throw std::runtime_error("patch_frame: corner " + std::to_string(corner0) +
                             " projects onto the centroid (degenerate patch): no in-plane x axis");
  x.normalize();
  const Vec3 y = z.cross(x);
  f.axes.row(0) = x.transpose();
  f.axes.row(1) = y.transpose();
  f.axes.row(2) = z.transpose();
  return f;
}

std::vector<int> rotate_lattice(int level, int r) {
  if (level < 0 || level > 10) throw std::invalid_argument("rotate_lattice: level must be in [0, 10]");
  if (r < 0 || r > 2) throw std::invalid_argument("rotate_lattice: rotation " + std::to_string(r) + " is not 0, 1 or 2");
  const int n = lattice_side(level);
  std::vector<int> perm(static_cast<std::size_t>(lattice_vertices(level)));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i + j <= n; ++i) {
      // Rotated weights (w0, w1, w2) = (n − i − j, i, j) sit on original corners (r, r + 1, r + 2) mod 3.
      int oi = i, oj = j;
      if (r == 1) {
        oi = n - i - j;
        oj = i;
      } else if (r == 2) {
        oi = j;
        oj = n - i - j;
      }
      perm[lattice_index(i, j, n)] = lattice_index(oi, oj, n);
    }
  return perm;
}

BitLayout bit_layout(std::uint64_t key, int first, int count, int payload_bits) {
  if (first < 1) throw std::invalid_argument("bit_layout: first must be >= 1 (eigenvector 0 is constant), got " + std::to_string(first));
  if (count < 1) throw std::invalid_argument("bit_layout: count must be >= 1, got " + std::to_string(count));
  if (payload_bits < 1) throw std::invalid_argument("bit_layout: payload_bits must be >= 1, got " + std::to_string(payload_bits));
  // Each patch carries the whole payload (§8.4); with fewer triplets than bits some bits would never be written.
  if (count < payload_bits)
    throw std::invalid_argument("bit_layout: " + std::to_string(count) + " triplets cannot carry all " + std::to_string(payload_bits) +
                                " payload bits");
  BitLayout l;
  l.first = first;
  l.bit_of.resize(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) l.bit_of[j] = j % payload_bits;
  Rng rng(mix_seed(key, hash_string("bit-layout")));
  for (int j = count - 1; j > 0; --j) std::swap(l.bit_of[j], l.bit_of[rng.below(static_cast<std::uint64_t>(j) + 1)]);
  return l;
}

Eigen::MatrixX3d coefficients(const SpectralBasis& b, const Mesh& patch, const PatchFrame& f) {
  check_patch(b, patch, "coefficients");
  return b.analysis * local_coordinates(patch.V, f);
}

std::vector<Vec3> embed(const SpectralBasis& b, const Mesh& patch, const std::vector<std::uint8_t>& payload,
                        const BitLayout& layout, const EmbedOptions& o) {
  check_patch(b, patch, "embed");
  check_band(b, layout, "embed");
  const int first = layout.first, count = static_cast<int>(layout.bit_of.size());
  if (o.first != first || o.count != count)
    throw std::invalid_argument("embed: options band (first " + std::to_string(o.first) + ", count " + std::to_string(o.count) +
                                ") differs from the bit layout's (first " + std::to_string(first) + ", count " +
                                std::to_string(count) + ")");
  if (!(o.strength > 0 && o.strength <= 1))
    throw std::invalid_argument("embed: strength must be in (0, 1], got " + std::to_string(o.strength));
  if (o.normal_iterations < 0) throw std::invalid_argument("embed: normal_iterations must be >= 0");
  for (int bit : layout.bit_of)
    if (bit < 0 || bit >= static_cast<int>(payload.size()))
      throw std::invalid_argument("embed: layout uses payload bit " + std::to_string(bit) + ", payload has " +
                                  std::to_string(payload.size()) + " bits");

  const std::vector<int> perm = rotate_lattice(b.level, o.rotation);
  const Mesh P = permuted(patch, perm);
  const auto A = b.analysis.middleRows(first, count);       // count × nv
  const auto E = b.eigenvectors.middleCols(first, count);   // nv × count
  const PatchFrame f0 = patch_frame(P, 0);
  const Eigen::MatrixX3d X0 = local_coordinates(P.V, f0);
  const Eigen::MatrixX3d C0 = A * X0;
  std::vector<std::array<int, 3>> order(static_cast<std::size_t>(count));  // Cmin / Cinter / Cmax components
  for (int j = 0; j < count; ++j) order[j] = sort_order(C0.row(j));
  const double s = o.strength;
  // ΔC: only the median component moves, to m ± s·h, and only when it is not already beyond that margin.
  // m and h come from the current values of the components that were Cmin / Cmax originally.
  auto correction = [&](const Eigen::MatrixX3d& C, bool& any) {
    Eigen::MatrixX3d dC = Eigen::MatrixX3d::Zero(count, 3);
    any = false;
    for (int j = 0; j < count; ++j) {
      const auto& od = order[j];
      const double cmin = C(j, od[0]), cint = C(j, od[1]), cmax = C(j, od[2]);
      const double m = 0.5 * (cmin + cmax), h = 0.5 * (cmax - cmin);
      double target = cint;
      if (payload[layout.bit_of[j]]) {
        if (cint < m + s * h) target = m + s * h;
      } else if (cint > m - s * h) {
        target = m - s * h;
      }
      if (target != cint) {
        dC(j, od[1]) = target - cint;
        any = true;
      }
    }
    return dC;
  };

  std::vector<Vec3> W(P.nv());
  bool any = false;
  if (o.normal_iterations == 0) {
    // Free 3D displacement: E orthonormal (combinatorial) or analysis·E = I, so in a fixed frame the new
    // coefficients are exactly C0 + ΔC. The displacement tilts the frame a little (PCA axes, corner direction),
    // which would leave some triplets short of the margin (|soft| 0.38 instead of 0.5 seen) or, where two
    // components are nearly tied, swap which one is the median: a few re-read rounds in the recomputed frame,
    // each sorting the CURRENT coefficients as `read` will, absorb that (usually one suffices; with the
    // original order kept instead, 2–5 of 53 real bunny / hand / spot patches kept a wrong triplet).
    Eigen::MatrixX3d X1 = X0 + E * correction(C0, any);
    for (std::size_t v = 0; v < W.size(); ++v) W[v] = f0.origin + f0.axes.transpose() * X1.row(static_cast<Eigen::Index>(v)).transpose();
    Mesh cur = P;
    for (int round = 0; round < kFreeFrameRounds && any; ++round) {
      cur.V = W;
      const PatchFrame f = patch_frame(cur, 0);
      X1 = local_coordinates(cur.V, f);
      const Eigen::MatrixX3d C1 = A * X1;
      for (int j = 0; j < count; ++j) order[j] = sort_order(C1.row(j));  // what `read` will sort
      const Eigen::MatrixX3d dC = correction(C1, any);
      if (!any) break;
      X1 += E * dC;
      for (std::size_t v = 0; v < W.size(); ++v) W[v] = f.origin + f.axes.transpose() * X1.row(static_cast<Eigen::Index>(v)).transpose();
    }
  } else {
    const std::vector<Vec3> n = vertex_normals(P);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(P.nv()));
    if (o.normal_solver == NormalSolver::kMinNorm) {
      d = min_norm_normal_displacement(A, P, n, payload, layout, o);
    } else {
      // Plain alternating projections onto {displacements along the vertex normals} and {coefficients meeting
      // the margin}: each round re-reads the current points in their own (recomputed) frame, maps the remaining
      // ΔC of the median components to 3D (E·ΔC) and keeps its normal component.
      Mesh cur = P;
      for (int it = 0; it < o.normal_iterations; ++it) {
        for (std::size_t v = 0; v < cur.nv(); ++v) cur.V[v] = P.V[v] + d[static_cast<Eigen::Index>(v)] * n[v];
        const PatchFrame f = patch_frame(cur, 0);
        const Eigen::MatrixX3d dC = correction(A * local_coordinates(cur.V, f), any);
        if (!any) break;
        const Eigen::MatrixX3d dX = E * dC;  // local coordinates of frame f
        for (std::size_t v = 0; v < cur.nv(); ++v) {
          const Vec3 local_n = f.axes * n[v];
          d[static_cast<Eigen::Index>(v)] += dX.row(static_cast<Eigen::Index>(v)).dot(local_n.transpose());
        }
      }
    }
    for (std::size_t v = 0; v < W.size(); ++v) W[v] = P.V[v] + d[static_cast<Eigen::Index>(v)] * n[v];
  }
  for (const Vec3& w : W)
    if (!w.allFinite()) throw std::runtime_error("embed: non-finite watermarked position (degenerate patch?)");
  // Back to the patch's own vertex order.
  std::vector<Vec3> out(patch.nv());
  for (std::size_t v = 0; v < perm.size(); ++v) out[perm[v]] = W[v];
  return out;
}

TripletReading read(const SpectralBasis& b, const Mesh& patch, const BitLayout& layout, int rotation) {
  check_patch(b, patch, "read");
  check_band(b, layout, "read");
  const int count = static_cast<int>(layout.bit_of.size());
  const Mesh P = permuted(patch, rotate_lattice(b.level, rotation));
  const Eigen::MatrixX3d C = b.analysis.middleRows(layout.first, count) * local_coordinates(P.V, patch_frame(P, 0));
  TripletReading r;
  r.bits.resize(static_cast<std::size_t>(count));
  r.soft.resize(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    const auto od = sort_order(C.row(j));
    const double cmin = C(j, od[0]), cint = C(j, od[1]), cmax = C(j, od[2]);
    const double m = 0.5 * (cmin + cmax), h = 0.5 * (cmax - cmin);
    r.bits[j] = cint > m ? 1 : 0;
    r.soft[j] = h > 0 ? (cint - m) / h : 0.0;
  }
  return r;
}

PatchVote vote(const TripletReading& r, const BitLayout& layout, int payload_bits) {
  if (payload_bits < 1) throw std::invalid_argument("vote: payload_bits must be >= 1");
  if (r.soft.size() != layout.bit_of.size())
    throw std::invalid_argument("vote: reading has " + std::to_string(r.soft.size()) + " triplets, layout " +
                                std::to_string(layout.bit_of.size()));
  PatchVote v;
  v.sum.assign(static_cast<std::size_t>(payload_bits), 0.0);
  double total = 0;
  for (std::size_t j = 0; j < r.soft.size(); ++j) {
    const int bit = layout.bit_of[j];
    if (bit < 0 || bit >= payload_bits)
      throw std::invalid_argument("vote: layout uses bit " + std::to_string(bit) + " of a " + std::to_string(payload_bits) + "-bit payload");
    v.sum[bit] += r.soft[j];
    total += std::abs(r.soft[j]);
  }
  v.bits.resize(v.sum.size());
  double agree = 0;
  for (std::size_t k = 0; k < v.sum.size(); ++k) {
    v.bits[k] = v.sum[k] > 0 ? 1 : 0;
    agree += std::abs(v.sum[k]);
  }
  v.agreement = total > 0 ? agree / total : 0.0;
  return v;
}

std::vector<std::uint8_t> bits_from_hex(const std::string& hex, int bits) {
  if (bits < 0) throw std::invalid_argument("bits_from_hex: bits must be >= 0");
  std::string h = hex;
  if (h.size() >= 2 && h[0] == '0' && (h[1] == 'x' || h[1] == 'X')) h = h.substr(2);
  if (h.empty()) throw std::invalid_argument("bits_from_hex: \"" + hex + "\" has no hex digit");
  std::vector<std::uint8_t> all;
  all.reserve(4 * h.size());
  for (char c : h) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else throw std::invalid_argument("bits_from_hex: '" + std::string(1, c) + "' in \"" + hex + "\" is not a hex digit");
    for (int k = 3; k >= 0; --k) all.push_back(static_cast<std::uint8_t>((d >> k) & 1));
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(bits), 0);
  const std::size_t nb = static_cast<std::size_t>(bits);
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::size_t from_right = all.size() - 1 - k;  // position counted from the least significant bit
    if (from_right >= nb) {
      if (all[k]) throw std::invalid_argument("bits_from_hex: \"" + hex + "\" has more than " + std::to_string(bits) + " bits");
      continue;
    }
    out[nb - 1 - from_right] = all[k];
  }
  return out;
}

std::string hex_from_bits(const std::vector<std::uint8_t>& bits) {
  static const char* digits = "0123456789abcdef";
  const std::size_t pad = (4 - bits.size() % 4) % 4;
  std::string out;
  int d = 0, filled = static_cast<int>(pad);
  for (std::uint8_t b : bits) {
    d = (d << 1) | (b ? 1 : 0);
    if (++filled == 4) {
      out.push_back(digits[d]);
      d = 0;
      filled = 0;
    }
  }
  return out;
}

double bit_error_rate(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("bit_error_rate: sizes differ (" + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ")");
  if (a.empty()) return 0.0;
  std::size_t diff = 0;
  for (std::size_t k = 0; k < a.size(); ++k) diff += (a[k] != 0) != (b[k] != 0);
  return static_cast<double>(diff) / static_cast<double>(a.size());
}

}  // namespace umbi::spectral
