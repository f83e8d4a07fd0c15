// Plain data exchanged between a live backend, the session loop, headless trials, the CLI and the
// API: the API's error, pushes, objects, trial requests and results, live snapshots, the scene
// description and what a backend can do. No behaviour here; JSON lives in
// server/api/json_codec.h. Units in names; headings are API headings (controller/heading.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/fall/fall_config.h"
#include "controller/profile.h"
#include "controller/robot_interface.h"

namespace safefall {

// The API's error (docs/api.md *Errors*): `code` is one of bad_request, not_found,
// method_not_allowed, conflict, payload_too_large, unauthorized, backend_unavailable (and
// forbidden for a rejected Origin); `message` names the field; `field` is the offending field (""
// if none).
struct ApiError {
  std::string code;  // empty: no error
  std::string message;
  std::string field;
};

// What a live backend is and can do (docs/api.md *Capabilities*: /health, /model, WS hello).
struct BackendCapabilities {
  std::string backend = "sim";      // "sim" or the robot's kind ("nao", ...)
  bool has_ground_truth = false;    // knows the exact state (trials are measured exactly)
  bool can_push = false;            // POST /push applies a force in its physics
  bool can_reset = false;           // POST /reset puts the robot in a pose
  bool can_pause = false;           // POST /sim: pause, resume, step, set_speed
  bool objects_in_physics = false;  // objects are bodies the robot can hit (else: planner only)
  bool can_estop = false;           // POST /robot/estop cuts the robot's stiffness at once
  double control_period_s = 0.001;  // one control tick
};

// A robot backend's link and the robot's own state (docs/api.md *Robot*: GET /api/v1/robot, the
// `robot` object of /api/v1/health and of the snapshot). Plain data; the backend fills it.
struct RobotStatus {
  // The link to the robot.
  bool connected = false;
  bool lost = true;   // no sensor frame for the link's loss timeout (or not connected)
  std::string robot;  // the robot's kind ("V5", "V6")
  std::string body_id;
  double cycle_period_s = 0.0;
  double rate_hz = 0.0;  // accepted sensor frames per second
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;  // robot cycles without a frame (sequence gaps)
  std::uint64_t refused = 0;  // frames refused by the server (malformed, stale, replayed, ...)
  std::uint64_t commands_sent = 0;
  std::uint64_t bridge_refused_commands = 0;
  double transit_jitter_s = 0.0;      // the latest frame's delay beyond the fastest one
  double server_latency_s = 0.0;      // the server's own work: last frame in -> command out
  double server_latency_max_s = 0.0;  // since connect
  std::string last_error;             // "" if none
  // The robot, as it reports itself.
  std::string safety = "unknown";  // the bridge's state: active, hold, limp, sitting, off, estop
  std::vector<std::string> hot_joints;  // joints whose temperature status is not ok
  bool chest_button = false;
  double battery_charge = 0.0;  // 0..1
  double battery_current_A = 0.0;
  double battery_temperature_C = 0.0;
  bool moving_to_pose = false;        // a reset's slow move is running
  std::vector<std::string> warnings;  // link_lost, estop, hot_joints, disarmed, ...
};

// The scene for the viewer (GET /api/v1/model) in plain structs.
struct GeomInfo {
  std::string name;  // model name ("" if unnamed); objects are "object:<object name>"
  std::string body;  // "world" for static geoms
  std::string type;  // box | sphere | capsule | cylinder | plane
  std::vector<double> size;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  // in the body frame
  Eigen::Vector4d quat_wxyz{1, 0, 0, 0};
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1};
};
struct BodyInfo {
  std::string name, parent;
};
struct JointInfo {
  std::string name;
  double lo_rad, hi_rad;
};
struct ModelDescription {
  std::vector<BodyInfo> bodies;
  std::vector<GeomInfo> geoms;
  std::vector<JointInfo> joints;
};

// POST /api/v1/sim (docs/api.md): pause | resume | step | set_speed (backends that can pause).
struct SimCommand {
  enum class Action { kPause, kResume, kStep, kSetSpeed };  // kSimActionNames order
  Action action = Action::kPause;
  int steps = 1;       // control periods to advance; only with kStep (requires paused)
  double speed = 1.0;  // wall-clock factor; only with kSetSpeed
};

inline constexpr std::array<std::string_view, 4> kSimActionNames = {"pause", "resume", "step",
                                                                    "set_speed"};

// The pacing state of the live loop (the result of POST /api/v1/sim).
struct SimStatus {
  bool paused = false;
  double speed = 1.0;
  double time_s = 0.0;
};

// The API's names (one list each, read by the parsers, the backends and the contract test).
inline constexpr std::array<std::string_view, 3> kPoseNames = {"stand", "single_support_left",
                                                               "single_support_right"};

inline constexpr std::array<std::string_view, 2> kPushKinds = {"force", "actuator"};

// The documented push ranges (docs/api.md *Limits*, *Physical limits*: what a 5.3 kg NAO can
// meet). The API's validation (server/api/json_codec.h ValidationLimits) and the fake NAO's
// control channel both take them from here.
struct PushLimits {
  double max_force_N = 250.0;          // ≈ 5× the robot's weight: a hard adult shove
  double max_duration_s = 5.0;         // a steady actuator push
  double max_impulse_Ns = 100.0;       // force_N × duration_s
  double max_rod_speed_mps = 2.0;      // actuator push: (0, 2] m/s
  double max_rod_stroke_m = 0.5;       // actuator push: (0, 0.5] m
  double max_height_m = 1.0;           // application height: (0, 1] m above the floor
  double max_abs_heading_deg = 180.0;  // heading_deg in [-180, 180]
};
inline constexpr PushLimits kPushLimits{};

// A push: a force on a body ("force"), or the paper's linear actuator ("actuator"): a rod that
// starts just off the robot on the far side of `body` (its tip kRodStartGap_m from the robot's
// surface, aimed at the body's CoM at `height_m`) and moves toward `heading_deg` at speed_mps
// for at most stroke_m, holds, and retracts after duration_s (or at the trigger).
struct PushSpec {
  std::string kind = "force";  // "force" | "actuator"
  double heading_deg = 0.0;    // direction the push goes toward (0 = from behind)
  double force_N = 0.0;        // force only
  double duration_s = 0.0;     // force: how long; actuator: how long the rod is out
  std::string body = "torso";
  std::optional<double> height_m;   // application height above the floor; default: body CoM
  bool release_on_trigger = false;  // end the push (retract the rod) when the controller triggers
  double speed_mps = 0.0;           // actuator only: rod speed
  double stroke_m = 0.0;            // actuator only: longest travel of the rod
  bool IsActuator() const { return kind == "actuator"; }
};

struct ObjectSpec {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.05;
  double height_m = 0.3;
  double weight = 1.0;  // importance for the auto planner (person > vase > wall)
  bool operator==(const ObjectSpec&) const = default;
};

struct TrialRequest {
  std::string pose = "stand";
  PushSpec push;
  FallControllerConfig controller;
  std::vector<ObjectSpec> objects;
  Profile profile;
  std::uint64_t seed = 0;
  double max_time_s = 3.0;
  double push_delay_s = 0.2;  // settle time before the push starts
};

// One sample of a trial's track (10 ms apart): CoM and the support quantities.
struct TrackSample {
  double t_s = 0.0;
  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector2d> p_W_cop;
  Eigen::Vector2d p_W_capture_point = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> support_polygon_W;
  double lean_rad = 0.0;
};

struct BodyPose {
  std::string name;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat_wxyz{1, 0, 0, 0};
};

// The robot's body poses at one instant of a trial (for replay in the viewer).
struct TrialFrame {
  double t_s = 0.0;
  std::vector<BodyPose> bodies;
};

struct TrialEvent {
  double t_s = 0.0;
  std::string event;   // "push_started", "fall_detected", "action_started", "fallen", ...
  std::string detail;  // optional free text
  std::string cause;   // reset: request | objects | profile | sim_diverged (not in trial records)
};

struct TrialResult {
  int id = 0;
  std::string source = "api";  // "api" | "live" | "cli" | "sweep"
  bool fell = false;
  bool diverged = false;
  std::optional<double> fall_heading_deg;
  std::optional<double> predicted_heading_deg;
  std::optional<double> default_heading_deg;
  std::optional<double> time_to_fall_s;  // measured: from the trigger (or push) to the fall end
  std::optional<double> predicted_time_to_fall_s;  // the controller's prediction at the trigger
  std::optional<double> trigger_time_s;
  std::optional<double> fall_end_time_s;
  std::string support_action_used = "none";
  bool inertia_shaping = false;                 // requested
  bool shaping_used = false;                    // ran (requested, or chosen by auto)
  std::optional<double> predicted_clearance_m;  // objects: chosen action's predicted clearance
  std::vector<PlanCandidate> plan_candidates;   // what auto weighed at the trigger
  std::vector<std::string> objects_hit;
  std::vector<TrackSample> com_track;
  std::vector<TrialFrame> frames;  // body poses at ≈ 30 Hz, same clock as com_track
  std::vector<TrialEvent> events;
  TrialRequest request;  // echo of what was run
};

struct PushStatus {
  bool active = false;
  std::string kind = "force";
  double heading_deg = 0.0;
  double force_N = 0.0;
  Eigen::Vector3d p_W_application = Eigen::Vector3d::Zero();  // actuator: the rod's tip
  double speed_mps = 0.0;                                     // actuator only
};

// The live state published by the loop thread (docs/api.md *Snapshot*).
struct Snapshot {
  double time_s = 0.0;
  bool paused = false;
  double speed = 1.0;
  std::string backend = "sim";
  std::string profile = "ideal";
  std::vector<BodyPose> bodies;
  JointVector q_rad{};
  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector2d> p_W_cop;
  Eigen::Vector2d p_W_capture_point = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> support_polygon_W;
  double lean_deg = 0.0;
  std::array<double, kNumFsrs> fsr_N{};
  FallControllerConfig controller_config;
  FallStatus controller_status;
  std::optional<PushStatus> push;
  std::vector<ObjectSpec> objects;
  std::optional<RobotStatus> robot;  // robot backends only (estimated state above, not measured)
};

}  // namespace safefall
