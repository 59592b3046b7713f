#include "naive_umbilics.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

namespace umbi::umbilics::naive {

Counts detect_literal(const Mesh& m, const curvature::CurvatureField& f) {
  Counts c;
  for (std::size_t t = 0; t < m.nf(); ++t) {
    const int A = m.F[t][0], B = m.F[t][1], C = m.F[t][2];
    const Vec3 e1 = (m.V[B] - m.V[A]).normalized();
    const Vec3 e3 = (m.V[B] - m.V[A]).cross(m.V[C] - m.V[A]).normalized();
    const Vec3 e2 = e3.cross(e1);
    double fv[3], gv[3];
    for (int k = 0; k < 3; ++k) {
      const int v = m.F[t][k];
      // The vertex tensor T'(v) rotated so that its normal becomes the triangle's, then read in (e1, e2).
      const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(f.normal[v], e3).toRotationMatrix();
      const Eigen::Matrix3d T = R * (f.kmin[v] * f.dmin[v] * f.dmin[v].transpose() +
                                     f.kmax[v] * f.dmax[v] * f.dmax[v].transpose()) * R.transpose();
      fv[k] = 0.5 * (e1.dot(T * e1) - e2.dot(T * e2));
      gv[k] = e1.dot(T * e2);
    }
    // Barycentric zero of the linear interpolants: λ_A f_A + λ_B f_B + λ_C f_C = 0 (same for g), Σλ = 1.
    Eigen::Matrix3d M;
    M << fv[0], fv[1], fv[2], gv[0], gv[1], gv[2], 1, 1, 1;
    const double det = M.determinant();
    if (det == 0 || !std::isfinite(det)) continue;
    const Eigen::Vector3d lam = M.inverse() * Eigen::Vector3d(0, 0, 1);
    if (lam.minCoeff() < 0) continue;
    // δ in the frame: sign(det[∇f; ∇g]) = sign of the orientation of (f, g) at A, B, C, i.e. of det(M)
    // times the triangle's orientation in (e1, e2), which is positive by construction.
    (det > 0 ? c.wedges : c.trisectors)++;
  }
  return c;
}

}  // namespace umbi::umbilics::naive
