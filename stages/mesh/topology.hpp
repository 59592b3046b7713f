#pragma once
// Edge and adjacency tables of a triangle mesh, built once and shared by the stages that walk the
// surface (curvature, smoothing, wavefronts). Deterministic: every table is ordered by vertex/face index,
// never by hash order, so that results do not depend on the run.
#include "mesh/mesh.hpp"

#include <array>
#include <vector>

namespace umbi {

struct Topology {
  // Undirected edges, each (a, b) with a < b, sorted lexicographically.
  std::vector<std::array<int, 2>> edges;
  // The faces on each side of an edge: [0] is the face where the edge runs a→b, [1] the one where it runs
  // b→a; -1 where there is none (boundary). Edges with more than two faces keep the first two and are
  // counted in nonmanifold_edges.
  std::vector<std::array<int, 2>> edge_faces;
  // face_edges[f][k] is the edge opposite vertex F[f][k] (i.e. F[f][k+1]–F[f][k+2]).
  std::vector<std::array<int, 3>> face_edges;
  // Vertex → neighbouring vertices and vertex → incident faces, CSR, each list sorted ascending.
  std::vector<int> vv_offset, vv;
  std::vector<int> vf_offset, vf;
  std::size_t nonmanifold_edges = 0;

  static Topology build(const Mesh& m);

  std::size_t num_edges() const { return edges.size(); }
  bool is_boundary_edge(std::size_t e) const { return edge_faces[e][0] < 0 || edge_faces[e][1] < 0; }
  // Neighbour range of vertex v: vv[vv_offset[v] .. vv_offset[v+1]).
  int valence(int v) const { return vv_offset[v + 1] - vv_offset[v]; }
  // Per vertex: 1 where it ends an edge with a single face (the mesh's boundary), else 0.
  std::vector<char> boundary_vertices() const;
};

// Signed dihedral angle β(e) of an interior edge: the angle between the normals of its two faces, positive
// where the surface is convex (the normals diverge outward), negative where it is concave; 0 on the boundary.
double signed_dihedral_angle(const Mesh& m, const Topology& t, std::size_t e);

// Number of boundary loops, components, and χ = V − E + F of the referenced part of the mesh.
struct TopologySummary {
  int boundary_loops = 0;
  int components = 0;
  long euler_characteristic = 0;
  int genus = 0;  // from χ = 2C − 2g − b, summed over components
};
TopologySummary summarize_topology(const Mesh& m, const Topology& t);

}  // namespace umbi
