#include "metrics/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace umbi::metrics {

namespace {

double box_distance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({lo[i] - p[i], 0.0, p[i] - hi[i]});
    d2 += d * d;
  }
  return d2;
}

// Slab test: entry parameter of the ray into the box within [tmin, tmax], or +inf on a miss.
double box_entry(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double tmin, double tmax) {
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double inv = 1.0 / d[i];
    double t0 = (lo[i] - o[i]) * inv, t1 = (hi[i] - o[i]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    tmin = std::max(tmin, t0);
    tmax = std::min(tmax, t1);
    if (tmin > tmax) return std::numeric_limits<double>::infinity();
  }
  return tmin;
}

constexpr int kStack = 128;

}  // namespace

bool ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, double tmin,
                  double tmax, double& t, Vec3& bary) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (det == 0 || !std::isfinite(det)) return false;  // ray parallel to the plane (or degenerate triangle)
  const double inv = 1.0 / det;
  const Vec3 tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < 0 || u + v > 1) return false;
  const double tt = e2.dot(qv) * inv;
  if (tt < tmin || tt > tmax) return false;
  t = tt;
  bary = Vec3(1 - u - v, u, v);
  return true;
}

void TriangleBVH::build(const Mesh& m, const Options& o) {
  nodes_.clear();
  face_.clear();
  tri_.clear();
  if (m.F.empty()) return;
  if (o.leaf_size < 1) throw std::invalid_argument("TriangleBVH: leaf_size must be >= 1");
  const int nf = static_cast<int>(m.nf());
  std::vector<Vec3> centroid(nf);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k)
      if (m.F[f][k] < 0 || m.F[f][k] >= static_cast<int>(m.nv()))
        throw std::invalid_argument("TriangleBVH: face " + std::to_string(f) + " has an out-of-range vertex index");
    centroid[f] = (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0;
  }
  std::vector<int> order(nf);
  for (int f = 0; f < nf; ++f) order[f] = f;
  nodes_.reserve(2 * static_cast<std::size_t>(nf / std::max(1, o.leaf_size) + 1));
  build_node(order, centroid, 0, nf, o.leaf_size);
  face_ = order;
  tri_.resize(nf);
  for (int s = 0; s < nf; ++s)
    for (int k = 0; k < 3; ++k) tri_[s][k] = m.V[m.F[order[s]][k]];
  // Leaf boxes bound the triangles (not only their centroids); internal boxes are unions, bottom-up.
  for (int n = static_cast<int>(nodes_.size()) - 1; n >= 0; --n) {
    Node& nd = nodes_[n];
    if (nd.count > 0) {
      nd.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
      nd.hi = -nd.lo;
      for (int s = nd.index; s < nd.index + nd.count; ++s)
        for (const auto& v : tri_[s]) nd.lo = nd.lo.cwiseMin(v), nd.hi = nd.hi.cwiseMax(v);
      // Padding far above rounding, far below any geometric scale: a ray through a vertex or edge lying on
      // the box boundary must not be culled by the rounding of the slab test (the triangle test may accept it).
      const double pad = 1e-9 * ((nd.hi - nd.lo).norm() + nd.lo.cwiseAbs().cwiseMax(nd.hi.cwiseAbs()).maxCoeff());
      nd.lo.array() -= pad;
      nd.hi.array() += pad;
    } else {
      nd.lo = nodes_[n + 1].lo.cwiseMin(nodes_[nd.index].lo);
      nd.hi = nodes_[n + 1].hi.cwiseMax(nodes_[nd.index].hi);
    }
  }
}

int TriangleBVH::build_node(std::vector<int>& order, const std::vector<Vec3>& centroid, int begin, int end,
                            int leaf_size) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  if (end - begin <= leaf_size) {
    nodes_[id].index = begin;
    nodes_[id].count = end - begin;
    return id;
  }
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int i = begin; i < end; ++i) lo = lo.cwiseMin(centroid[order[i]]), hi = hi.cwiseMax(centroid[order[i]]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  // Ties broken by face index so the split (hence every query's traversal) is fully determined.
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int a, int b) {
    const double ca = centroid[a][axis], cb = centroid[b][axis];
    return ca < cb || (ca == cb && a < b);
  });
  build_node(order, centroid, begin, mid, leaf_size);
  const int right = build_node(order, centroid, mid, end, leaf_size);
  nodes_[id].index = right;
  nodes_[id].count = 0;
  return id;
}

ClosestHit TriangleBVH::closest(const Vec3& p) const {
  if (empty()) throw std::runtime_error("TriangleBVH::closest: empty hierarchy (no faces)");
  return closest(p, std::numeric_limits<double>::infinity());
}

ClosestHit TriangleBVH::closest(const Vec3& p, double max_dist) const {
  ClosestHit best;
  if (empty()) return best;
  double best2 = max_dist * max_dist;
  if (!(best2 < std::numeric_limits<double>::infinity())) best2 = std::numeric_limits<double>::infinity();
  int best_slot = -1;
  Vec3 best_point = Vec3::Zero(), best_bary = Vec3::Zero();
  // Stack entries carry their box's squared distance (a lower bound), so a popped node is culled without
  // recomputing it once a closer triangle has been found meanwhile.
  struct Entry {
    int node;
    double d2;
  };
  Entry stack[kStack];
  int top = 0;
  stack[top++] = {0, box_distance2(p, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > best2) continue;
    const Node& nd = nodes_[e.node];
    if (nd.count > 0) {
      for (int s = nd.index; s < nd.index + nd.count; ++s) {
        Vec3 bary;
        const Vec3 q = closest_point_on_triangle(p, tri_[s][0], tri_[s][1], tri_[s][2], &bary);
        const double d2 = (p - q).squaredNorm();
        if (d2 < best2 || (d2 == best2 && best_slot < 0)) best2 = d2, best_slot = s, best_point = q, best_bary = bary;
      }
      continue;
    }
    const int l = e.node + 1, r = nd.index;
    const double dl = box_distance2(p, nodes_[l].lo, nodes_[l].hi), dr = box_distance2(p, nodes_[r].lo, nodes_[r].hi);
    if (top + 2 > kStack) throw std::runtime_error("TriangleBVH::closest: traversal stack overflow");
    // Nearer child pushed last so it is popped first; children beyond the current best are not pushed.
    if (dl <= dr) {
      if (dr <= best2) stack[top++] = {r, dr};
      if (dl <= best2) stack[top++] = {l, dl};
    } else {
      if (dl <= best2) stack[top++] = {l, dl};
      if (dr <= best2) stack[top++] = {r, dr};
    }
  }
  if (best_slot >= 0) {
    best.dist = std::sqrt(best2);
    best.face = face_[best_slot];
    best.point = best_point;
    best.barycentric = best_bary;
  }
  return best;
}

bool TriangleBVH::any_within2(const Vec3& p, double r2) const {
  if (empty()) return false;
  int stack[kStack];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& nd = nodes_[stack[--top]];
    if (box_distance2(p, nd.lo, nd.hi) > r2) continue;
    if (nd.count > 0) {
      for (int s = nd.index; s < nd.index + nd.count; ++s)
        if ((p - closest_point_on_triangle(p, tri_[s][0], tri_[s][1], tri_[s][2])).squaredNorm() <= r2) return true;
      continue;
    }
    if (top + 2 > kStack) throw std::runtime_error("TriangleBVH::any_within2: traversal stack overflow");
    // Nearer child popped first: a point on or near the surface exits at its first leaf.
    const int l = static_cast<int>(&nd - nodes_.data()) + 1, r = nd.index;
    if (box_distance2(p, nodes_[l].lo, nodes_[l].hi) <= box_distance2(p, nodes_[r].lo, nodes_[r].hi)) {
      stack[top++] = r;
      stack[top++] = l;
    } else {
      stack[top++] = l;
      stack[top++] = r;
    }
  }
  return false;
}

double TriangleBVH::max_distance2(const std::vector<Vec3>& points, double floor2) const {
  // A point within the running maximum cannot raise it: the any-hit test settles it, usually at the first
  // leaf; only the others need their exact closest distance.
  double h2 = floor2;
  for (const Vec3& q : points)
    if (!any_within2(q, h2)) h2 = std::max(h2, (q - closest(q).point).squaredNorm());  // closest()'s own d²
  return h2;
}

RayHit TriangleBVH::intersect(const Vec3& origin, const Vec3& dir, double tmax, double tmin) const {
  RayHit best;
  if (empty() || !(tmin <= tmax)) return best;
  double tbest = tmax;
  int stack[kStack];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& nd = nodes_[stack[--top]];
    if (box_entry(origin, dir, nd.lo, nd.hi, tmin, tbest) == std::numeric_limits<double>::infinity()) continue;
    if (nd.count > 0) {
      for (int s = nd.index; s < nd.index + nd.count; ++s) {
        double t;
        Vec3 bary;
        if (ray_triangle(origin, dir, tri_[s][0], tri_[s][1], tri_[s][2], tmin, tbest, t, bary) &&
            (t < best.t || (t == best.t && face_[s] < best.face))) {
          best.t = t, best.face = face_[s], best.barycentric = bary;
          tbest = t;
        }
      }
      continue;
    }
    const int l = static_cast<int>(&nd - nodes_.data()) + 1, r = nd.index;
    const double el = box_entry(origin, dir, nodes_[l].lo, nodes_[l].hi, tmin, tbest);
    const double er = box_entry(origin, dir, nodes_[r].lo, nodes_[r].hi, tmin, tbest);
    if (top + 2 > kStack) throw std::runtime_error("TriangleBVH::intersect: traversal stack overflow");
    if (el <= er) stack[top++] = r, stack[top++] = l;
    else stack[top++] = l, stack[top++] = r;
  }
  return best;
}

RayHit TriangleBVH::intersect_line(const Vec3& origin, const Vec3& dir, double max_abs_t) const {
  const RayHit fwd = intersect(origin, dir, max_abs_t, 0.0);
  RayHit back = intersect(origin, -dir, fwd.hit() ? fwd.t : max_abs_t, 0.0);
  if (back.hit() && (!fwd.hit() || back.t < fwd.t)) {
    back.t = -back.t;
    return back;
  }
  return fwd;
}

}  // namespace umbi::metrics
