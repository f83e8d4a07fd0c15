// The encoders of every API response and event (json_codec.h; the parsers are in
// json_parse.cc).
#include <cmath>
#include <string>

#include "controller/heading.h"
#include "server/api/json_codec.h"

namespace safefall {
namespace {

using nlohmann::json;

// Precision of encoded floats: positions 1 µm, angles 1e-6 rad, forces 1 mN. Rounding makes the
// shortest-round-trip dump short ("0.123457" rather than 17 digits).
// Values are scale factors: x is encoded as round(x * scale) / scale (exact decimal result).
constexpr double kRoundFine = 1e6;
constexpr double kRoundForce = 1e3;

double Round(double x, double scale = kRoundFine) {
  if (!std::isfinite(x)) return 0.0;           // never emit NaN/Inf (they are not JSON)
  return std::round(x * scale) / scale + 0.0;  // + 0.0: no "-0.0" in the output
}

json OptNumber(const std::optional<double>& x, double scale = kRoundFine) {
  if (!x || !std::isfinite(*x)) return nullptr;
  return Round(*x, scale);
}

json Vec2(const Eigen::Vector2d& v) { return json::array({Round(v.x()), Round(v.y())}); }
json Vec3(const Eigen::Vector3d& v) {
  return json::array({Round(v.x()), Round(v.y()), Round(v.z())});
}
json Polygon(const std::vector<Eigen::Vector2d>& polygon) {
  json a = json::array();
  for (const auto& p : polygon) a.push_back(Vec2(p));
  return a;
}

}  // namespace

// ---- Encoding ----------------------------------------------------------------------------

nlohmann::json ToJson(const FallControllerConfig& config) {
  return json{{"enabled", config.enabled},
              {"support_action", std::string(SupportActionName(config.support_action))},
              {"inertia_shaping", config.inertia_shaping},
              {"target_heading_deg", OptNumber(config.target_heading_deg)},
              {"trigger_lean_deg", Round(config.trigger_lean_deg)}};
}

nlohmann::json ToJson(const ObjectSpec& o) {
  return json{{"name", o.name},
              {"x_m", Round(o.x_m)},
              {"y_m", Round(o.y_m)},
              {"radius_m", Round(o.radius_m)},
              {"height_m", Round(o.height_m)},
              {"weight", Round(o.weight)}};
}

nlohmann::json ObjectsToJson(const std::vector<ObjectSpec>& objects) {
  json a = json::array();
  for (const auto& o : objects) a.push_back(ToJson(o));
  return json{{"objects", std::move(a)}};
}

nlohmann::json ToJson(const Profile& p) {
  return json{{"profile", p.name},
              {"control_period_s", p.control_period_s},
              {"command_latency_s", p.command_latency_s},
              {"joint_velocities", p.joint_velocities},
              {"ground_truth_pose", p.ground_truth_pose},
              {"has_yaw", p.has_yaw},
              {"joint_angle_noise_rad", p.joint_angle_noise_rad},
              {"imu_angle_noise_rad", p.imu_angle_noise_rad},
              {"yaw_drift_rad_s", p.yaw_drift_rad_s},
              {"fsr_noise_N", p.fsr_noise_N},
              {"torque_scale", p.torque_scale},
              {"foot_shape", kFootShapeNames[static_cast<int>(p.foot_shape)]}};
}

nlohmann::json ToJson(const PushSpec& p) {
  json j{{"kind", p.kind},
         {"heading_deg", p.heading_deg},
         {"duration_s", p.duration_s},
         {"body", p.body},
         {"release_on_trigger", p.release_on_trigger}};
  if (p.IsActuator()) {
    j["speed_mps"] = p.speed_mps;
    j["stroke_m"] = p.stroke_m;
  } else {
    j["force_N"] = p.force_N;
  }
  if (p.height_m) j["height_m"] = *p.height_m;
  return j;
}

nlohmann::json ToJson(const SimStatus& s) {
  return json{{"paused", s.paused}, {"speed", s.speed}, {"time_s", Round(s.time_s)}};
}

nlohmann::json ToJson(const TrialRequest& r) {
  json objects = ObjectsToJson(r.objects)["objects"];
  json controller = ToJson(r.controller);
  return json{{"pose", r.pose},
              {"push", ToJson(r.push)},
              {"controller", std::move(controller)},
              {"objects", std::move(objects)},
              {"profile", ToJson(r.profile)},
              {"seed", r.seed},
              {"max_time_s", r.max_time_s},
              {"push_delay_s", r.push_delay_s}};
}

// The planner's candidates at the trigger: [{action, inertia_shaping, predicted_heading_deg,
// clearance_m (null without objects), trusted, chosen}, ...].
static json CandidatesJson(const PlanCandidate* c, int n) {
  json out = json::array();
  for (int i = 0; i < n; ++i) {
    out.push_back(
        json{{"action", std::string(SupportActionName(c[i].action))},
             {"inertia_shaping", c[i].shaping},
             {"predicted_heading_deg", Round(c[i].predicted_heading_deg)},
             {"clearance_m",
              std::isfinite(c[i].clearance_m) ? json(Round(c[i].clearance_m)) : json(nullptr)},
             {"trusted", c[i].trusted},
             {"chosen", c[i].chosen}});
  }
  return out;
}

// [{"name", "pos": [x,y,z], "quat": [w,x,y,z]}, ...] (world frame), as in the snapshot.
static json BodiesJson(const std::vector<BodyPose>& poses) {
  json bodies = json::array();
  for (const BodyPose& b : poses) {
    bodies.push_back(json{{"name", b.name},
                          {"pos", Vec3(b.pos)},
                          {"quat", json::array({Round(b.quat_wxyz[0]), Round(b.quat_wxyz[1]),
                                                Round(b.quat_wxyz[2]), Round(b.quat_wxyz[3])})}});
  }
  return bodies;
}

nlohmann::json ToJson(const Snapshot& s) {
  json bodies = BodiesJson(s.bodies);
  json joints = json::object();
  for (int i = 0; i < kNumJoints; ++i) joints[std::string(kJointNames[i])] = Round(s.q_rad[i]);
  json fsr = json::object();
  for (int i = 0; i < kNumFsrs; ++i)
    fsr[std::string(kFsrNames[i])] = Round(s.fsr_N[i], kRoundForce);
  const FallControllerConfig& c = s.controller_config;
  const FallStatus& st = s.controller_status;
  json controller{{"phase", std::string(FallPhaseName(st.phase))},
                  {"enabled", c.enabled},
                  {"support_action", std::string(SupportActionName(c.support_action))},
                  {"action_used", std::string(SupportActionName(st.action_used))},
                  {"inertia_shaping", c.inertia_shaping},
                  {"predicted_heading_deg", OptNumber(st.predicted_heading_deg)},
                  {"default_heading_deg", OptNumber(st.default_heading_deg)},
                  {"target_heading_deg", OptNumber(c.target_heading_deg)},
                  {"time_to_fall_s", OptNumber(st.time_to_fall_s)},
                  {"trigger_time_s", OptNumber(st.trigger_time_s)},
                  {"trigger_lean_deg", Round(c.trigger_lean_deg)},
                  {"shaping_used", st.shaping_used},
                  {"clearance_m", OptNumber(st.clearance_m)},
                  {"no_safe_action", st.no_safe_action},
                  {"candidates", CandidatesJson(st.candidates.data(), st.candidate_count)}};
  json push = nullptr;
  if (s.push) {
    push = json{{"active", s.push->active},
                {"kind", s.push->kind},
                {"heading_deg", Round(s.push->heading_deg)},
                {"force_N", Round(s.push->force_N, kRoundForce)},
                {"p_W_application", Vec3(s.push->p_W_application)}};
    if (s.push->kind == "actuator") push["speed_mps"] = Round(s.push->speed_mps);
  }
  json j{{"time_s", Round(s.time_s)},
         {"paused", s.paused},
         {"speed", s.speed},
         {"backend", s.backend},
         {"profile", s.profile},
         {"bodies", std::move(bodies)},
         {"joints", std::move(joints)},
         {"com", Vec3(s.p_W_com)},
         {"cop", s.p_W_cop ? Vec2(*s.p_W_cop) : json(nullptr)},
         {"capture_point", Vec2(s.p_W_capture_point)},
         {"support_polygon", Polygon(s.support_polygon_W)},
         {"lean_deg", Round(s.lean_deg)},
         {"fsr_N", std::move(fsr)},
         {"controller", std::move(controller)},
         {"push", std::move(push)},
         {"objects", ObjectsToJson(s.objects)["objects"]}};
  if (s.robot) j["robot"] = RobotJson(s);
  return j;
}

nlohmann::json RobotJson(const Snapshot& s) {
  if (!s.robot) return nullptr;
  const RobotStatus& r = *s.robot;
  json torso = nullptr;
  for (const BodyPose& b : s.bodies) {
    if (b.name == "torso") {
      torso = json{{"pos", Vec3(b.pos)},
                   {"quat", json::array({Round(b.quat_wxyz[0]), Round(b.quat_wxyz[1]),
                                         Round(b.quat_wxyz[2]), Round(b.quat_wxyz[3])})}};
    }
  }
  return json{
      {"link",
       {{"connected", r.connected},
        {"lost", r.lost},
        {"robot", r.robot},
        {"body_id", r.body_id},
        {"cycle_period_s", Round(r.cycle_period_s)},
        {"rate_hz", Round(r.rate_hz, 1e2)},
        {"frames", r.frames},
        {"dropped", r.dropped},
        {"refused", r.refused},
        {"commands_sent", r.commands_sent},
        {"bridge_refused_commands", r.bridge_refused_commands},
        {"transit_jitter_s", Round(r.transit_jitter_s)},
        {"server_latency_s", Round(r.server_latency_s)},
        {"server_latency_max_s", Round(r.server_latency_max_s)},
        {"last_error", r.last_error}}},
      {"safety", r.safety},
      {"estop", r.safety == "estop"},
      {"armed", s.controller_config.enabled},
      {"hot_joints", r.hot_joints},
      {"chest_button", r.chest_button},
      {"battery",
       {{"charge", Round(r.battery_charge, 1e3)},
        {"current_A", Round(r.battery_current_A, 1e3)},
        {"temperature_C", Round(r.battery_temperature_C, 1e2)}}},
      {"moving_to_pose", r.moving_to_pose},
      {"warnings", r.warnings},
      {"estimated_pose",
       {{"torso", std::move(torso)}, {"com", Vec3(s.p_W_com)}, {"lean_deg", Round(s.lean_deg)}}}};
}

nlohmann::json TrialSummaryToJson(const TrialResult& r) {
  json events = json::array();
  for (const TrialEvent& e : r.events) {
    json ev{{"t", Round(e.t_s)}, {"event", e.event}};
    if (!e.detail.empty()) ev["detail"] = e.detail;
    events.push_back(std::move(ev));
  }
  return json{{"id", r.id},
              {"source", r.source},
              {"fell", r.fell},
              {"diverged", r.diverged},
              {"fall_heading_deg", OptNumber(r.fall_heading_deg)},
              {"predicted_heading_deg", OptNumber(r.predicted_heading_deg)},
              {"default_heading_deg", OptNumber(r.default_heading_deg)},
              {"time_to_fall_s", OptNumber(r.time_to_fall_s)},
              {"predicted_time_to_fall_s", OptNumber(r.predicted_time_to_fall_s)},
              {"support_action_used", r.support_action_used},
              {"inertia_shaping", r.inertia_shaping},
              {"shaping_used", r.shaping_used},
              {"predicted_clearance_m", OptNumber(r.predicted_clearance_m)},
              {"plan_candidates", CandidatesJson(r.plan_candidates.data(),
                                                 static_cast<int>(r.plan_candidates.size()))},
              {"objects_hit", r.objects_hit},
              {"trigger_time_s", OptNumber(r.trigger_time_s)},
              {"fall_end_time_s", OptNumber(r.fall_end_time_s)},
              {"events", std::move(events)},
              {"request", ToJson(r.request)}};  // what the trial was: its table row needs it
}

nlohmann::json ToJson(const TrialResult& r) {
  json j = TrialSummaryToJson(r);
  json com_track = json::array();
  json track = json::array();
  for (const TrackSample& s : r.com_track) {
    com_track.push_back(json::array(
        {Round(s.t_s), Round(s.p_W_com.x()), Round(s.p_W_com.y()), Round(s.p_W_com.z())}));
    track.push_back(json{{"t", Round(s.t_s)},
                         {"cop", s.p_W_cop ? Vec2(*s.p_W_cop) : json(nullptr)},
                         {"capture_point", Vec2(s.p_W_capture_point)},
                         {"support_polygon", Polygon(s.support_polygon_W)},
                         {"lean_deg", Round(s.lean_rad * kDegPerRad)}});
  }
  j["com_track"] = std::move(com_track);
  j["track"] = std::move(track);
  json frames = json::array();  // body poses for replay (API extension)
  for (const TrialFrame& f : r.frames) {
    frames.push_back(json{{"t", Round(f.t_s)}, {"bodies", BodiesJson(f.bodies)}});
  }
  j["frames"] = std::move(frames);
  return j;
}

nlohmann::json ToJson(const BackendCapabilities& c) {
  return json{{"backend", c.backend},     {"has_ground_truth", c.has_ground_truth},
              {"can_push", c.can_push},   {"can_reset", c.can_reset},
              {"can_pause", c.can_pause}, {"objects_in_physics", c.objects_in_physics},
              {"can_estop", c.can_estop}, {"control_period_s", Round(c.control_period_s)}};
}

nlohmann::json ToJson(const ModelDescription& m, const std::vector<ObjectSpec>& objects,
                      const BackendCapabilities& capabilities) {
  json bodies = json::array();
  for (const auto& b : m.bodies) bodies.push_back(json{{"name", b.name}, {"parent", b.parent}});
  json geoms = json::array();
  for (const auto& g : m.geoms) {
    json size = json::array();
    for (double x : g.size) size.push_back(Round(x));
    geoms.push_back(json{{"name", g.name},
                         {"body", g.body},
                         {"type", g.type},
                         {"size", std::move(size)},
                         {"pos", Vec3(g.pos)},
                         {"quat", json::array({Round(g.quat_wxyz[0]), Round(g.quat_wxyz[1]),
                                               Round(g.quat_wxyz[2]), Round(g.quat_wxyz[3])})},
                         {"rgba", json::array({Round(g.rgba[0]), Round(g.rgba[1]), Round(g.rgba[2]),
                                               Round(g.rgba[3])})}});
  }
  json joints = json::array();
  for (const auto& jt : m.joints) {
    joints.push_back(
        json{{"name", jt.name}, {"range_rad", json::array({Round(jt.lo_rad), Round(jt.hi_rad)})}});
  }
  return json{{"bodies", std::move(bodies)},
              {"geoms", std::move(geoms)},
              {"joints", std::move(joints)},
              {"objects", ObjectsToJson(objects)["objects"]},
              {"capabilities", ToJson(capabilities)}};
}

nlohmann::json ErrorJson(const ApiError& e) {
  return json{{"code", e.code.empty() ? "internal" : e.code},
              {"message", e.message},
              {"field", e.field.empty() ? json(nullptr) : json(e.field)}};
}

std::string ErrorBody(const ApiError& e) { return DumpJson(json{{"error", ErrorJson(e)}}); }

int HttpStatusForError(std::string_view code) {
  if (code == "bad_request") return 400;
  if (code == "unauthorized") return 401;
  if (code == "forbidden") return 403;
  if (code == "not_found") return 404;
  if (code == "method_not_allowed") return 405;
  if (code == "conflict") return 409;
  if (code == "payload_too_large") return 413;
  if (code == "backend_unavailable") return 503;
  return 500;
}

std::string DumpJson(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace safefall
