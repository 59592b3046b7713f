#include "mesh/openmesh_bridge.hpp"

#include <stdexcept>
#include <string>

namespace umbi {

OMMesh to_openmesh(const Mesh& m) {
  OMMesh om;
  std::vector<OMMesh::VertexHandle> vh;
  vh.reserve(m.nv());
  for (const auto& p : m.V) vh.push_back(om.add_vertex(OMMesh::Point(p.x(), p.y(), p.z())));
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const auto& t = m.F[f];
    const auto fh = om.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    if (!fh.is_valid())
      throw std::runtime_error("face " + std::to_string(f) + " makes the mesh non-manifold; OpenMesh cannot hold it");
  }
  return om;
}

Mesh from_openmesh(const OMMesh& om) {
  Mesh m;
  std::vector<int> map(om.n_vertices(), -1);
  for (const auto v : om.vertices()) {
    if (om.has_vertex_status() && om.status(v).deleted()) continue;
    map[v.idx()] = static_cast<int>(m.V.size());
    const auto& p = om.point(v);
    m.V.emplace_back(p[0], p[1], p[2]);
  }
  for (const auto f : om.faces()) {
    if (om.has_face_status() && om.status(f).deleted()) continue;
    Face t{};
    int k = 0;
    for (const auto v : om.fv_range(f)) {
      if (k < 3) t[k] = map[v.idx()];
      ++k;
    }
    if (k == 3) m.F.push_back(t);
  }
  return m;
}

}  // namespace umbi
