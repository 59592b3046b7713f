// Connectivity-changing attacks: decimation (OpenMesh Decimater) and subdivision (OpenMesh LoopT, own midpoint).
#include "attacks/attacks.hpp"

#include "mesh/openmesh_bridge.hpp"
#include "mesh/topology.hpp"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace umbi::attacks {
namespace {

std::size_t live_vertices(const OMMesh& om) {
  std::size_t n = 0;
  for (const auto v : om.all_vertices())
    if (!om.status(v).deleted()) ++n;
  return n;
}

// One decimation pass to `target` live vertices. OpenMesh's DecimaterT counts om.n_vertices(), deleted ones
// included, so the caller garbage-collects before a second pass.
void decimate_pass(OMMesh& om, std::size_t target, double max_normal_deviation, double max_aspect_ratio) {
  using namespace OpenMesh::Decimater;
  DecimaterT<OMMesh> dec(om);
  ModQuadricT<OMMesh>::Handle quadric;  // priority: quadric error (Garland–Heckbert), no error bound
  dec.add(quadric);
  dec.module(quadric).unset_max_err();
  ModNormalFlippingT<OMMesh>::Handle flip;  // binary: refuses collapses that turn a face normal too far
  dec.add(flip);
  dec.module(flip).set_max_normal_deviation(max_normal_deviation);
  ModAspectRatioT<OMMesh>::Handle aspect;  // binary: refuses collapses that create slivers
  if (max_aspect_ratio > 0) {
    dec.add(aspect);
    dec.module(aspect).set_aspect_ratio(static_cast<float>(max_aspect_ratio));
  }
  if (!dec.initialize()) throw std::runtime_error("decimation: OpenMesh decimater failed to initialise");
  dec.decimate_to(target);
}

}  // namespace

AttackResult decimation(const Mesh& m, const DecimationOptions& o) {
  if (!(o.strength >= 0 && o.strength < 100))
    throw std::invalid_argument("decimation: strength (% of vertices removed) must be in [0, 100)");
  const std::size_t nv = m.nv();
  const auto removed = static_cast<std::size_t>(std::llround(static_cast<double>(nv) * o.strength / 100.0));
  const std::size_t target = nv - std::min(removed, nv);
  if (removed == 0) {
    AttackResult r{m, std::nullopt, std::vector<int>(nv)};
    std::iota(r.vertex_map.begin(), r.vertex_map.end(), 0);
    return r;
  }

  OMMesh om = to_openmesh(m);
  // Requested here (reference-counted) so they outlive the decimater, which releases its own requests.
  om.request_vertex_status();
  om.request_edge_status();
  om.request_face_status();
  om.request_face_normals();
  om.update_face_normals();  // ModNormalFlippingT compares against these (and warns if it has to compute them)
  // The original index rides along as a property, because garbage_collection() reorders vertices.
  OpenMesh::VPropHandleT<int> original;
  om.add_property(original);
  for (const auto v : om.vertices()) om.property(original, v) = v.idx();

  const std::size_t tolerance = nv / 100;  // "target within 1 %" of the input vertex count
  decimate_pass(om, target, o.max_normal_deviation, o.max_aspect_ratio);
  if (live_vertices(om) > target + tolerance && o.max_aspect_ratio > 0) {
    om.garbage_collection();
    decimate_pass(om, target, o.max_normal_deviation, 0.0);  // the sliver guard stalled: finish without it
  }
  om.garbage_collection();
  const std::size_t left = om.n_vertices();
  if (left > target + tolerance)
    throw std::runtime_error("decimation: stopped at " + std::to_string(left) + " vertices, target " +
                             std::to_string(target) + " (collapses refused to keep the mesh manifold and unfolded)");

  // Survivors in their original order, so the output is a sub-sequence of the input vertices.
  const Mesh tmp = from_openmesh(om);
  std::vector<int> order(tmp.nv());
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> orig(tmp.nv());
  for (std::size_t i = 0; i < tmp.nv(); ++i) orig[i] = om.property(original, OMMesh::VertexHandle(static_cast<int>(i)));
  std::sort(order.begin(), order.end(), [&](int a, int b) { return orig[a] < orig[b]; });
  AttackResult r;
  r.vertex_map.assign(nv, -1);
  std::vector<int> renumber(tmp.nv());
  for (std::size_t k = 0; k < order.size(); ++k) {
    renumber[order[k]] = static_cast<int>(k);
    r.vertex_map[orig[order[k]]] = static_cast<int>(k);
    r.mesh.V.push_back(tmp.V[order[k]]);
  }
  r.mesh.F.reserve(tmp.nf());
  for (const auto& f : tmp.F) r.mesh.F.push_back({renumber[f[0]], renumber[f[1]], renumber[f[2]]});
  return r;
}

// ---------------------------------------------------------------------------------------------------------
namespace {

// One 1-to-4 split: vertex nv + e sits at the midpoint of edge e; the corner triangles keep the orientation
// of their parent (a, m_ab, m_ca), and the central one is (m_ab, m_bc, m_ca).
Mesh midpoint_split(const Mesh& m) {
  const Topology t = Topology::build(m);
  Mesh out;
  const int nv = static_cast<int>(m.nv());
  out.V = m.V;
  out.V.reserve(m.nv() + t.num_edges());
  for (const auto& e : t.edges) out.V.push_back(0.5 * (m.V[e[0]] + m.V[e[1]]));
  out.F.reserve(4 * m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const auto [a, b, c] = m.F[f];
    // face_edges[f][k] is opposite corner k.
    const int m_bc = nv + t.face_edges[f][0], m_ca = nv + t.face_edges[f][1], m_ab = nv + t.face_edges[f][2];
    out.F.push_back({a, m_ab, m_ca});
    out.F.push_back({b, m_bc, m_ab});
    out.F.push_back({c, m_ca, m_bc});
    out.F.push_back({m_ab, m_bc, m_ca});
  }
  return out;
}

}  // namespace

AttackResult subdivision(const Mesh& m, const SubdivisionOptions& o) {
  if (o.iterations < 0 || o.iterations > 6) throw std::invalid_argument("subdivision: iterations must be in [0, 6]");
  AttackResult r;
  r.vertex_map.resize(m.nv());
  std::iota(r.vertex_map.begin(), r.vertex_map.end(), 0);  // both schemes keep the original vertices first
  if (o.scheme == SubdivisionScheme::midpoint) {
    r.mesh = m;
    for (int i = 0; i < o.iterations; ++i) r.mesh = midpoint_split(r.mesh);
    return r;
  }
  if (o.iterations == 0) {
    r.mesh = m;
    return r;
  }
  OMMesh om = to_openmesh(m);
  om.request_vertex_status();  // from_openmesh reads the deleted flags
  om.request_face_status();
  OpenMesh::Subdivider::Uniform::LoopT<OMMesh, double> loop;
  // LoopT adds edge vertices with new_vertex() after the existing ones and only moves the old ones, so
  // vertex i of the input is vertex i of the output.
  if (!loop.attach(om) || !loop(static_cast<std::size_t>(o.iterations)))
    throw std::runtime_error("subdivision: OpenMesh LoopT failed");
  loop.detach();
  r.mesh = from_openmesh(om);
  return r;
}

}  // namespace umbi::attacks
