#pragma once
// The literal reading of Cho–Prost–Jung method I, as the reference for the fast stages/cho/cho.cpp: the
// centroid summed in the input face order, each bin's exponent found by the paper's fixed steps
// k ← k ∓ Δk from k = 1 until the bin mean crosses its target, bins processed one after the other.
#include "cho/cho.hpp"

namespace umbi::cho::naive {

// Same contract as cho::embed; delta_k is the paper's step of the exponent (dimensionless).
Mesh embed(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload, const ChoOptions& o,
           double delta_k = 1e-3);

}  // namespace umbi::cho::naive
