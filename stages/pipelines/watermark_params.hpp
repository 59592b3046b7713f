#pragma once
// Parameters of the blind watermark (§8.4) as config keys (watermark.*, partition.*), shared by the
// `watermark` pipeline (Fig 8.15) and the `embed` / `detect` commands, so a YAML file and `--set` mean the same.
#include "engine/params.hpp"
#include "watermark/watermark.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace umbi::app {

// watermark.* and partition.* (the umbilic chain's own keys come from umbilic_params()).
std::vector<engine::ParamSpec> watermark_params();
// Options of the scheme from a parameter set holding watermark_params(); `features` is left at its defaults —
// set it with umbilic_options() where the umbilic keys are declared (the detector gets its seeds from nodes).
watermark::WatermarkOptions watermark_options(const engine::ParamSet& p);
// watermark.patches alone (for nodes that declare only that key).
watermark::Patches patches_option(const engine::ParamSet& p);
// The keys the synchronisation copy (watermark::sync_surface) depends on, and sets them on `o`: the pipeline's
// node that smooths the attacked mesh declares exactly these, and watermark_options() reads them the same way.
std::vector<std::string> sync_surface_keys();
void set_sync_surface_options(const engine::ParamSet& p, watermark::WatermarkOptions& o);
// The key (watermark.key, any text) and the payload (watermark.payload in hex, or drawn from the key when "").
std::uint64_t watermark_key(const engine::ParamSet& p);
std::vector<std::uint8_t> watermark_payload(const engine::ParamSet& p);

}  // namespace umbi::app
