#pragma once
// Conversion to and from OpenMesh's TriMesh, for the stages that use OpenMesh algorithms
// (decimation, subdivision, file I/O). Vertex and face order are preserved both ways.
#include "mesh/mesh.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace umbi {

struct OMTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OMMesh = OpenMesh::TriMesh_ArrayKernelT<OMTraits>;

// Throws std::runtime_error if OpenMesh rejects a face (non-manifold configuration), naming the face.
OMMesh to_openmesh(const Mesh& m);
// Skips deleted elements (call after garbage_collection or not: both work).
Mesh from_openmesh(const OMMesh& om);

}  // namespace umbi
