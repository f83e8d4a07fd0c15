// Trial results as JSON for the scenario tests' artefacts (docs/img plots via
// scripts/plot_tracks.py): the API's own trial encoding (server/api/json_codec.h) plus a label,
// without the 30 Hz body frames (the plots do not replay).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "server/api/json_codec.h"
#include "server/backend/backend_types.h"

namespace safefall {

inline nlohmann::json TrialToJson(const TrialResult& r, const std::string& label) {
  nlohmann::json j = ToJson(r);
  j.erase("frames");
  j["label"] = label;
  return j;
}

}  // namespace safefall
