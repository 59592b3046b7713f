#pragma once
// Mesh files in and out, with a loading report that says what the file really held.
//
// Every experiment starts by loading a mesh, and a silently repaired file corrupts everything
// downstream (the spectral basis, the umbilic seeds, the reference against which an attack is measured).
// So loading is strict: anything that cannot be read as a triangle mesh is an error naming the file and
// the reason, and anything that can be read but is unusual (holes, duplicates, non-manifold spots,
// inward faces) is counted in LoadReport and listed in its warnings; the engine decides what to do.
//
// Formats: OFF and OBJ (ASCII) are parsed here in double precision; PLY and STL are parsed by OpenMesh's
// readers into a raw polygon soup (see io.cpp for why OFF/OBJ do not go through OpenMesh).
#include "mesh/mesh.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace umbi {

// A file that cannot be loaded. what() is "<path>: <reason>".
class MeshLoadError : public std::runtime_error {
 public:
  MeshLoadError(const std::string& path, const std::string& reason)
      : std::runtime_error(path + ": " + reason), path_(path), reason_(reason) {}
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_, reason_;
};

struct LoadOptions {
  // Remove vertices that no kept face references (the raw Stanford bunny lists 1113 of them); they would
  // otherwise be isolated rows in every Laplacian.
  bool drop_unreferenced = true;
  // Flip all faces when a closed, consistently oriented mesh has negative signed volume (faces pointing
  // inward, as horse.off): curvature signs and the outward-normal convention of Mesh depend on it.
  bool fix_orientation = true;
  // Merge vertices with exactly equal positions into the first of them (then faces that collapse are
  // dropped as degenerate). Off by default: duplicates are often deliberate seams, and merging changes
  // the vertex count that the watermark indexes.
  bool merge_duplicate_vertices = false;
};

struct LoadReport {
  std::string path;    // as given to load_mesh
  std::string format;  // "off", "obj", "ply" or "stl" (from the extension, lower case)
  // Counts as listed in the file (faces = polygons, before triangulation) and as returned.
  std::size_t file_vertices = 0, file_faces = 0;
  std::size_t vertices = 0, faces = 0;
  // Vertices removed because no kept face references them (including those left orphaned by dropped
  // degenerate faces or merged duplicates); only when LoadOptions::drop_unreferenced.
  std::size_t unreferenced_removed = 0;
  // Referenced vertices whose position exactly equals that of an earlier referenced vertex.
  std::size_t duplicate_vertices = 0;
  // Of those, how many were merged away (LoadOptions::merge_duplicate_vertices).
  std::size_t duplicates_merged = 0;
  // Triangles dropped because they repeat a vertex index or have exactly zero area (after
  // triangulation and merging). STL: includes those OpenMesh's reader drops itself.
  std::size_t degenerate_faces = 0;
  // Kept faces over the same three vertices as an earlier kept face (any order); kept, but reported.
  std::size_t duplicate_faces = 0;
  // Edges with more than two incident faces.
  std::size_t nonmanifold_edges = 0;
  // Vertices whose incident faces do not form one fan (a single disk or half-disk), e.g. two cones
  // touching at their apex.
  std::size_t nonmanifold_vertices = 0;
  // Interior edges (exactly two faces) that both faces traverse in the same direction: the orientation
  // is inconsistent there, so the sign of the volume means nothing.
  std::size_t misoriented_edges = 0;
  std::size_t boundary_edges = 0;
  int boundary_loops = 0;
  int components = 0;
  long euler = 0;  // χ = V − E + F of the returned mesh
  int genus = 0;   // from χ = 2C − 2g − b
  // Signed volume as read (before any flip), in file units cubed; meaningful on closed meshes only.
  double signed_volume = 0.0;
  double bbox_diagonal = 0.0;  // of the returned mesh, file units
  double mean_edge = 0.0;      // mean edge length of the returned mesh, file units
  bool closed = false;         // no boundary edge and no non-manifold edge
  bool inward = false;         // closed, consistently oriented, and signed_volume < 0
  bool flipped = false;        // inward and LoadOptions::fix_orientation: faces were reversed
  // Number of polygons with more than three vertices that were split into triangles (0 = all triangles).
  std::size_t polygons_triangulated = 0;
  std::vector<std::string> warnings;  // one line each, human-readable
};

struct LoadedMesh {
  Mesh mesh;
  LoadReport report;
};

// Loads an .off/.obj/.ply/.stl file (extension case-insensitive) as a triangle mesh and reports what it
// held. Throws MeshLoadError for a missing/unreadable file, an unknown extension, garbage or truncated
// content, header counts the content contradicts, non-finite coordinates, out-of-range indices, faces
// with fewer than 3 vertices, polygons that cannot be triangulated, and meshes left without faces.
// Thread-safe (OpenMesh's readers are serialised internally).
LoadedMesh load_mesh(const std::string& path, const LoadOptions& options = {});

// Multi-line human-readable summary of a report (for `umbibatch info`).
std::string format_report(const LoadReport& r);

// Writes a mesh by extension: .off and .obj as text with shortest round-trip decimal doubles (a reload
// is bit-exact), .ply as binary little-endian float32 (write_ply), .stl as binary float32.
// Throws std::invalid_argument for an unknown extension or an invalid mesh (index out of range,
// non-finite coordinate), std::runtime_error if the file cannot be written.
void save_mesh(const std::string& path, const Mesh& m);

}  // namespace umbi
