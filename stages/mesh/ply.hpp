#pragma once
// Files a user opens in MeshLab: PLY meshes with per-vertex or per-face colour, point sets and edge sets.
#include "mesh/mesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace umbi {

using RGB = std::array<unsigned char, 3>;

// Diverging blue–white–red map of t ∈ [0, 1] (values outside are clamped); used for curvature.
RGB colormap_diverging(double t);
// Perceptually distinct colour for a category id (patch, type), stable for a given id.
RGB colormap_category(int id);

// Binary little-endian PLY. Colours are optional: empty means none; otherwise one per vertex / face.
void write_ply(const std::string& path, const Mesh& m, const std::vector<RGB>& vertex_colors = {},
               const std::vector<RGB>& face_colors = {});
// Points (no faces) with colours, e.g. umbilics coloured by type.
void write_points_ply(const std::string& path, const std::vector<Vec3>& points, const std::vector<RGB>& colors = {});
// Polylines as a PLY edge list (MeshLab shows these), e.g. the Delaunay edges between seeds.
void write_edges_ply(const std::string& path, const std::vector<Vec3>& points,
                     const std::vector<std::array<int, 2>>& edges, const std::vector<RGB>& point_colors = {});

}  // namespace umbi
