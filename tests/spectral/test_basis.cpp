// Spectral basis of the regular patch (§8.4): eigen-equation, orthonormality, determinism, cache, and the
// lattice rotation's automorphism properties — all checked against an independently built Laplacian.
#include "mesh/topology.hpp"
#include "remesh/remesh.hpp"
#include "spectral/spectral.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <thread>

using namespace umbi;
using namespace umbi::spectral;

namespace {

// Adjacency and degree of regular_triangle(level) from the shared Topology (not the stage's own edge list).
struct Graph {
  Eigen::MatrixXd A;
  Eigen::VectorXd deg;
};
Graph lattice_graph(int level) {
  const Mesh t = remesh::regular_triangle(level);
  const Topology topo = Topology::build(t);
  Graph g;
  g.A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(t.nv()), static_cast<Eigen::Index>(t.nv()));
  for (const auto& e : topo.edges) g.A(e[0], e[1]) = g.A(e[1], e[0]) = 1;
  g.deg = g.A.rowwise().sum();
  return g;
}

bool bit_identical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

class BasisLevels : public ::testing::TestWithParam<int> {};

TEST_P(BasisLevels, CombinatorialIsOrthonormalEigenbasis) {
  const int level = GetParam();
  const Graph g = lattice_graph(level);
  const Eigen::MatrixXd L = Eigen::MatrixXd(g.deg.asDiagonal()) - g.A;
  const SpectralBasis b = compute_basis(level, 0);
  const int n = (1 << level);
  ASSERT_EQ(b.vertices(), (n + 1) * (n + 2) / 2);
  ASSERT_EQ(b.size(), b.vertices());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(b.size(), b.size());
  EXPECT_LT((b.eigenvectors.transpose() * b.eigenvectors - I).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT((L * b.eigenvectors - b.eigenvectors * b.eigenvalues.asDiagonal()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_TRUE(bit_identical(b.analysis, b.eigenvectors.transpose()));
  EXPECT_NEAR(b.eigenvalues[0], 0.0, 1e-11);
  EXPECT_GT(b.eigenvalues[1], 1e-6);  // connected lattice: one zero eigenvalue
  for (int k = 1; k < b.size(); ++k) EXPECT_LE(b.eigenvalues[k - 1], b.eigenvalues[k]);
  // Gershgorin: λ ≤ 2·max degree (= 12) for D − A.
  EXPECT_LE(b.eigenvalues[b.size() - 1], 2 * g.deg.maxCoeff() + 1e-9);
  // Sign convention: each column's largest-|·| entry (first among near-ties) is positive.
  for (int c = 0; c < b.size(); ++c) {
    Eigen::Index r;
    b.eigenvectors.col(c).cwiseAbs().maxCoeff(&r);
    EXPECT_GT(b.eigenvectors(r, c), 0) << "column " << c;
  }
}

TEST_P(BasisLevels, NormalizedSolvesRandomWalkEigenproblem) {
  const int level = GetParam();
  const Graph g = lattice_graph(level);
  const Eigen::MatrixXd Lrw = Eigen::MatrixXd::Identity(g.A.rows(), g.A.cols()) - g.deg.cwiseInverse().asDiagonal() * g.A;
  const SpectralBasis b = compute_basis(level, 0, Laplacian::kNormalized);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(b.size(), b.size());
  EXPECT_LT((Lrw * b.eigenvectors - b.eigenvectors * b.eigenvalues.asDiagonal()).cwiseAbs().maxCoeff(), 1e-10);
  // D-orthonormal, analysis is the left inverse, and full-basis reconstruction X = V·(analysis·X).
  EXPECT_LT((b.eigenvectors.transpose() * g.deg.asDiagonal() * b.eigenvectors - I).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((b.analysis * b.eigenvectors - I).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(b.vertices(), 3);
  EXPECT_LT((b.eigenvectors * (b.analysis * X) - X).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(b.eigenvalues[0], 0.0, 1e-11);
  for (int k = 1; k < b.size(); ++k) EXPECT_LE(b.eigenvalues[k - 1], b.eigenvalues[k]);
  EXPECT_LE(b.eigenvalues[b.size() - 1], 2.0 + 1e-9);  // spectrum of I − D⁻¹A lies in [0, 2]
  // The constant vector is eigenvector 0: every other coefficient of a translation vanishes.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(b.vertices());
  EXPECT_LT((b.analysis * ones).tail(b.size() - 1).cwiseAbs().maxCoeff(), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Levels, BasisLevels, ::testing::Values(3, 4, 5));

TEST(Basis, TruncatedCountIsPrefixOfFull) {
  const SpectralBasis full = compute_basis(4, 0), part = compute_basis(4, 50);
  ASSERT_EQ(part.size(), 50);
  EXPECT_TRUE(bit_identical(part.eigenvectors, full.eigenvectors.leftCols(50)));
  EXPECT_TRUE(bit_identical(part.eigenvalues, full.eigenvalues.head(50)));
}

TEST(Basis, DeterministicBitIdentical) {
  for (Laplacian lap : {Laplacian::kCombinatorial, Laplacian::kNormalized}) {
    const SpectralBasis a = compute_basis(5, 120, lap), b = compute_basis(5, 120, lap);
    EXPECT_TRUE(bit_identical(a.eigenvectors, b.eigenvectors));
    EXPECT_TRUE(bit_identical(a.eigenvalues, b.eigenvalues));
    EXPECT_TRUE(bit_identical(a.analysis, b.analysis));
  }
  const SpectralBasis s1 = compute_basis_sparse(5, 60), s2 = compute_basis_sparse(5, 60);
  EXPECT_TRUE(bit_identical(s1.eigenvectors, s2.eigenvectors));
}

// The Spectra path against the dense one on the same lattice: same eigenvalues (so none is missed), and every
// eigenvector satisfies the eigen-equation and is orthonormal.
TEST(Basis, SparseAgreesWithDense) {
  const int level = 5, k = 60;
  for (Laplacian lap : {Laplacian::kCombinatorial, Laplacian::kNormalized}) {
    const SpectralBasis d = compute_basis_dense(level, k, lap), s = compute_basis_sparse(level, k, lap);
    ASSERT_EQ(s.size(), k);
    EXPECT_LT((s.eigenvalues - d.eigenvalues).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((s.analysis * s.eigenvectors - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff(), 1e-10);
    // Same spectral subspaces: the sparse vectors lie in the span of the dense ones (up to the last cluster, which
    // may be cut anywhere, so compare the first 40).
    const Eigen::MatrixXd Vs = s.eigenvectors.leftCols(40);
    const Eigen::MatrixXd proj = d.eigenvectors * (d.analysis * Vs);
    EXPECT_LT((proj - Vs).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Basis, SparsePathAboveDenseLimit) {
  const SpectralBasis b = compute_basis(7, 30);
  ASSERT_EQ(b.vertices(), 8385);
  ASSERT_EQ(b.size(), 30);
  const Mesh t = remesh::regular_triangle(7);
  const Topology topo = Topology::build(t);
  // L·V through the edge list (sparse), against V·Λ.
  Eigen::MatrixXd LV = Eigen::MatrixXd::Zero(b.vertices(), b.size());
  for (const auto& e : topo.edges) {
    LV.row(e[0]) += b.eigenvectors.row(e[0]) - b.eigenvectors.row(e[1]);
    LV.row(e[1]) += b.eigenvectors.row(e[1]) - b.eigenvectors.row(e[0]);
  }
  EXPECT_LT((LV - b.eigenvectors * b.eigenvalues.asDiagonal()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((b.eigenvectors.transpose() * b.eigenvectors - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(b.eigenvalues[0], 0.0, 1e-10);
  for (int k = 1; k < b.size(); ++k) EXPECT_LE(b.eigenvalues[k - 1], b.eigenvalues[k]);
}

TEST(Basis, RejectsBadArguments) {
  EXPECT_THROW(compute_basis(0, 0), std::invalid_argument);
  EXPECT_THROW(compute_basis(9, 10), std::invalid_argument);
  EXPECT_THROW(compute_basis(3, -1), std::invalid_argument);
  EXPECT_THROW(compute_basis(3, 46), std::invalid_argument);  // level 3 has 45 vertices
  EXPECT_THROW(compute_basis(7, 0), std::invalid_argument);   // all 8385: too large for either solver
  EXPECT_THROW(compute_basis_dense(7, 10), std::invalid_argument);
}

TEST(Basis, CacheReturnsSharedInstanceOnce) {
  const auto a = basis_for_level(4, 100);
  const auto b = basis_for_level(4, 100);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), basis_for_level(4, 100, Laplacian::kNormalized).get());
  EXPECT_NE(a.get(), basis_for_level(4, 99).get());
  // Concurrent first calls of a new key all get the same instance.
  std::vector<std::shared_ptr<const SpectralBasis>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back([&got, t] { got[t] = basis_for_level(5, 77); });
  for (auto& th : threads) th.join();
  for (int t = 1; t < 4; ++t) EXPECT_EQ(got[0].get(), got[t].get());
  EXPECT_TRUE(bit_identical(got[0]->eigenvectors, compute_basis(5, 77).eigenvectors));
}

TEST(Rotation, IsOrientationPreservingAutomorphism) {
  for (int level : {1, 2, 4, 5}) {
    const int n = 1 << level;
    const Mesh t = remesh::regular_triangle(level);
    const int nv = static_cast<int>(t.nv());
    const auto p0 = rotate_lattice(level, 0), p1 = rotate_lattice(level, 1), p2 = rotate_lattice(level, 2);
    for (int v = 0; v < nv; ++v) EXPECT_EQ(p0[v], v);
    std::vector<int> sorted = p1;
    std::sort(sorted.begin(), sorted.end());
    for (int v = 0; v < nv; ++v) ASSERT_EQ(sorted[v], v) << "not a permutation";
    for (int v = 0; v < nv; ++v) {
      EXPECT_EQ(p2[v], p1[p1[v]]);
      EXPECT_EQ(p1[p1[p1[v]]], v);
    }
    // Corner r becomes corner 0; the corners cycle among themselves.
    const int c0 = 0, c1 = n, c2 = nv - 1;
    EXPECT_EQ(p1[c0], c1);
    EXPECT_EQ(p1[c1], c2);
    EXPECT_EQ(p1[c2], c0);
    EXPECT_EQ(p2[c0], c2);
    // Geometry: rotated vertex v with barycentric weights (w0, w1, w2) is the original point with weight w_k on
    // corner (k + r) mod 3 — in lattice coordinates V = (i/n, j/n) = (weight on corner 1, weight on corner 2).
    for (int v = 0; v < nv; ++v) {
      const double w1 = t.V[v].x(), w2 = t.V[v].y(), w0 = 1 - w1 - w2;
      EXPECT_NEAR(t.V[p1[v]].x(), w0, 1e-12);  // original corner 1 carries w0 (rotated corner 0)
      EXPECT_NEAR(t.V[p1[v]].y(), w1, 1e-12);
    }
    // Faces map to faces with the same orientation (compare cyclically normalised triples).
    auto normal = [](Face f) {
      const int k = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
      return Face{f[k], f[(k + 1) % 3], f[(k + 2) % 3]};
    };
    std::set<Face> faces;
    for (const Face& f : t.F) faces.insert(normal(f));
    for (const auto& p : {p1, p2})
      for (const Face& f : t.F) EXPECT_TRUE(faces.count(normal({p[f[0]], p[f[1]], p[f[2]]}))) << "level " << level;
  }
  EXPECT_THROW(rotate_lattice(3, 3), std::invalid_argument);
  EXPECT_THROW(rotate_lattice(3, -1), std::invalid_argument);
}

// The Laplacian commutes with the rotation: a rotated eigenvector is an eigenvector of the same eigenvalue.
TEST(Rotation, CommutesWithLaplacian) {
  const SpectralBasis b = compute_basis(4, 0);
  const auto p = rotate_lattice(4, 1);
  Eigen::MatrixXd R(b.vertices(), b.size());
  for (int v = 0; v < b.vertices(); ++v) R.row(v) = b.eigenvectors.row(p[v]);
  const Graph g = lattice_graph(4);
  const Eigen::MatrixXd L = Eigen::MatrixXd(g.deg.asDiagonal()) - g.A;
  EXPECT_LT((L * R - R * b.eigenvalues.asDiagonal()).cwiseAbs().maxCoeff(), 1e-10);
}
