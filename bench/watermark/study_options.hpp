#pragma once
// The name=value keys the watermark study drivers (study_sync, study_seeds, study_anticipate)
// share: each sets one field of WatermarkOptions, so that every driver reads a variant the same way; and their
// attack and argument syntax.
#include "watermark/watermark.hpp"

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace umbi::study {

// Sets the option named k to v; false when k is not a known key.
inline bool set_watermark_option(watermark::WatermarkOptions& o, const std::string& k, double v) {
  if (k == "level") o.level = static_cast<int>(v);
  else if (k == "first") o.mark.first = static_cast<int>(v);
  else if (k == "components") o.mark.components = static_cast<int>(v);
  else if (k == "strength") o.mark.strength = v;
  else if (k == "iterations") o.mark.iterations = static_cast<int>(v);
  else if (k == "guard") o.mark.corner_guard = v;
  else if (k == "rounds") o.rounds = static_cast<int>(v);
  else if (k == "track") o.features.select.track_down = v != 0;
  else if (k == "cells") o.mark.cells = static_cast<int>(v);
  else if (k == "bits") o.payload_bits = static_cast<int>(v);
  else if (k == "smooth") o.sync_smoothing.iterations = static_cast<int>(v);
  else if (k == "fair") o.sync_fairing.wavelength_percent = v;
  else if (k == "margin") o.partition.circle_margin = v;
  else if (k == "clip") o.partition.clip_circles = v != 0;
  else if (k == "cover") o.partition.cover_radius_percent = v;
  else if (k == "vrounds") o.partition.max_virtual_rounds = static_cast<int>(v);
  else if (k == "soft") o.soft_votes = v != 0;
  else if (k == "fairsteps") o.sync_fairing.steps = static_cast<int>(v);
  else if (k == "fairpasses") o.sync_fairing.passes = static_cast<int>(v);
  else if (k == "lambda") o.sync_smoothing.lambda = v;
  else if (k == "mu") o.sync_smoothing.taubin_mu = v;
  else if (k == "candmin") o.features.select.candidate_min_percent = v;
  else if (k == "nms") o.features.select.nms_percent = v;
  else if (k == "maxsel") o.features.select.max_selected = static_cast<int>(v);
  else if (k == "votemin") o.features.select.vote_min_percent = v;
  else if (k == "voteedges") o.features.select.vote_min_edges = v;
  else if (k == "slack") o.features.select.score_slack = static_cast<int>(v);
  else if (k == "minscore") o.features.select.min_score = static_cast<int>(v);
  else if (k == "candedges") o.features.select.candidate_min_edges = v;
  else if (k == "matchedges") o.features.select.match_edges = v;
  else if (k == "edge") o.mark.edge_guard = v;
  else if (k == "xfer") o.transfer_iterations = static_cast<int>(v);
  else if (k == "ls") o.transfer = v != 0 ? watermark::Transfer::kLeastSquares : watermark::Transfer::kInterpolate;
  else if (k == "refine") o.features.select.refine_edges = v;
  else if (k == "agree") o.target_agreement = v;
  else if (k == "step") o.mark.step = v;
  else if (k == "bend") o.transfer_bending = v;
  else if (k == "resid") o.residual_fairing.wavelength_percent = v;
  else if (k == "dstep") o.disks.step = v;
  else if (k == "dfloor") o.disks.floor_degrees = static_cast<int>(v);
  else return false;
  return true;
}

// "TYPE:S" → an attack of that type and strength ("midpoint": the 1-to-4 subdivision that keeps the surface).
inline attacks::AttackOptions parse_attack(const std::string& s) {
  attacks::AttackOptions a;
  const auto colon = s.find(':');
  a.type = s.substr(0, colon);
  a.strength = colon == std::string::npos ? 0.0 : std::atof(s.c_str() + colon + 1);
  if (a.type == "midpoint") a.type = "subdivision", a.scheme = "midpoint";
  return a;
}

// Arguments argv[first..]: name=value pairs go to `own` (the driver's keys; false = not one of them) and then to
// set_watermark_option, the others are appended to `plain`. False (after a message) on an unknown key.
inline bool parse_arguments(int argc, char** argv, int first, watermark::WatermarkOptions& o, std::vector<std::string>& plain,
                            const std::function<bool(const std::string&, double)>& own) {
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      plain.push_back(s);
      continue;
    }
    const std::string k = s.substr(0, eq);
    const double v = std::atof(s.c_str() + eq + 1);
    if (!own(k, v) && !set_watermark_option(o, k, v)) {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace umbi::study
