#pragma once
// Datasets of a config: a mesh file under a data root, or a built-in analytic surface.
#include "engine/experiment.hpp"
#include "mesh/io.hpp"
#include "synthetic/synthetic.hpp"

#include <optional>
#include <string>
#include <vector>

namespace umbi::app {

struct DatasetSpec {
  std::string path;                                  // file, relative to a data root (empty for synthetic)
  std::optional<synthetic::SurfaceOptions> surface;  // set for synthetic datasets
};

// A loaded dataset: the mesh plus what a user should know about where it came from.
struct Dataset {
  Mesh mesh;
  std::string source;                // resolved file path, or "synthetic:<shape>"
  std::optional<LoadReport> report;  // file datasets only
  double diagonal = 0;
};

// Engine hook: reads a dataset entry strictly ({name, path} or {name, synthetic: {...}}).
engine::DatasetEntry dataset_intake(const engine::ConfigNode& entry, const std::string& name);
// Reads `synthetic: {shape: ..., ...}` into SurfaceOptions (strict; used by datasets and by --synthetic flags).
synthetic::SurfaceOptions read_surface(const engine::ConfigNode& n);
std::string surface_identity(const synthetic::SurfaceOptions& o);

// Loads or generates the mesh. Throws MeshLoadError / std::runtime_error with the file and the reason.
Dataset load_dataset(const DatasetSpec& spec, const std::vector<std::string>& data_roots);

}  // namespace umbi::app
