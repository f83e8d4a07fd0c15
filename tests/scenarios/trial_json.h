// Trial results as JSON for the scenario tests' artefacts (docs/img plots via
// scripts/plot_tracks.py): the fields of API.md's trial result that the plots and the results
// table need. Test-only helper (the API's codec lives in server/api).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "server/sim/sim_types.h"

namespace safefall {

inline nlohmann::json TrialToJson(const TrialResult& r, const std::string& label) {
  using nlohmann::json;
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json track = json::array();
  for (const TrackSample& s : r.com_track) {
    json poly = json::array();
    for (const Eigen::Vector2d& p : s.support_polygon_W) poly.push_back({p.x(), p.y()});
    track.push_back({{"t", s.t_s},
                     {"com", {s.p_W_com.x(), s.p_W_com.y(), s.p_W_com.z()}},
                     {"cop", s.p_W_cop ? json{s.p_W_cop->x(), s.p_W_cop->y()} : json(nullptr)},
                     {"capture_point", {s.p_W_capture_point.x(), s.p_W_capture_point.y()}},
                     {"support_polygon", poly},
                     {"lean_deg", s.lean_rad * 57.29577951308232}});
  }
  json events = json::array();
  for (const TrialEvent& e : r.events) events.push_back({{"t", e.t_s}, {"event", e.event}});
  json objects = json::array();
  for (const ObjectSpec& o : r.request.objects)
    objects.push_back({{"name", o.name}, {"x_m", o.x_m}, {"y_m", o.y_m}, {"radius_m", o.radius_m}});
  return {{"label", label},
          {"fell", r.fell},
          {"fall_heading_deg", opt(r.fall_heading_deg)},
          {"predicted_heading_deg", opt(r.predicted_heading_deg)},
          {"default_heading_deg", opt(r.default_heading_deg)},
          {"time_to_fall_s", opt(r.time_to_fall_s)},
          {"trigger_time_s", opt(r.trigger_time_s)},
          {"support_action_used", r.support_action_used},
          {"inertia_shaping", r.inertia_shaping},
          {"objects_hit", r.objects_hit},
          {"request",
           {{"pose", r.request.pose},
            {"push",
             {{"heading_deg", r.request.push.heading_deg},
              {"force_N", r.request.push.force_N},
              {"duration_s", r.request.push.duration_s},
              {"release_on_trigger", r.request.push.release_on_trigger}}},
            {"objects", objects}}},
          {"track", track},
          {"events", events}};
}

}  // namespace safefall
