// JSON ⇄ plain structs for the API (docs/api.md): strict parsing and validation of every request
// body, and the encoders of every response. Pure nlohmann_json, no networking; used by the HTTP
// and WebSocket server (server/api), the CLI (`safefall trial`) and the tests.
//
// Implemented in json_parse.cc (the parsers) and json_encode.cc (the encoders).
//
// Reads: request bodies (nlohmann::json objects). Writes: the backend_types structs, or an ApiError
// naming the offending field. Parameters: ValidationLimits (the documented ranges).
//
// Validation rules (all parsers): the body must be a JSON object; unknown fields are rejected;
// every number must be finite and inside its documented range; integers must be JSON integers
// (1.0 is not an integer); enums are exact, case-sensitive names. A parser that fails leaves its
// output untouched. Error fields are paths relative to the body: "force_N", "push.force_N",
// "objects[2].radius_m"; messages name the same path, e.g. "push.force_N must be a finite number
// in [0, 500]".
//
// Headings (`heading_deg`, `target_heading_deg`) must lie in [-180, 180] (API headings,
// docs/architecture.md *Conventions*); they are stored as given (±180 both mean "backward").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/backend/backend_types.h"
#include "server/session/session_types.h"

namespace safefall {

// The documented ranges (docs/api.md *Limits*; the push ranges are what a 5.3 kg NAO can meet,
// docs/api.md *Physical limits*).
struct ValidationLimits {
  double max_force_N = kPushLimits.max_force_N;  // the push ranges: server/backend PushLimits
  double max_push_duration_s = kPushLimits.max_duration_s;
  double max_push_impulse_Ns = kPushLimits.max_impulse_Ns;
  double max_abs_heading_deg = kPushLimits.max_abs_heading_deg;  // every API heading
  double min_push_height_m = 0.0;                                // exclusive
  double max_push_height_m = kPushLimits.max_height_m;
  double max_rod_speed_mps = kPushLimits.max_rod_speed_mps;
  double max_rod_stroke_m = kPushLimits.max_rod_stroke_m;
  double min_speed = 0.05;
  double max_speed = 20.0;
  int max_step_count = 10000;
  double min_rate_hz = 1.0;
  double max_rate_hz = 120.0;
  double min_trigger_lean_deg = 1.0;
  double max_trigger_lean_deg = 60.0;
  double max_abs_object_xy_m = 10.0;
  double min_object_radius_m = 0.01;
  double max_object_radius_m = 1.0;
  double min_object_height_m = 0.01;
  double max_object_height_m = 2.0;
  double max_object_weight = 10.0;
  std::size_t max_objects = 16;
  std::size_t max_name_length = 32;
  double min_trial_time_s = 0.1;
  double max_trial_time_s = 20.0;
  double max_push_delay_s = 2.0;
  double max_seed = 9007199254740991.0;  // 2^53 - 1: exact in JavaScript
  int max_json_depth = 32;
  // Profile overrides.
  double min_control_period_s = 0.0005;
  double max_control_period_s = 0.1;
  double max_command_latency_s = 0.2;
  double max_angle_noise_rad = 0.1;
  double max_yaw_drift_rad_s = 0.1;
  double max_fsr_noise_N = 5.0;
  double min_torque_scale = 0.1;
  double max_torque_scale = 1.0;
};
inline constexpr ValidationLimits kValidationLimits{};

// ---- Parsing -----------------------------------------------------------------------------

// Parses a request body: well-formed JSON, a single object, nesting depth ≤ max_json_depth,
// no duplicate keys.
[[nodiscard]] bool ParseJsonBody(std::string_view text, nlohmann::json* out, ApiError* error);

// POST /api/v1/reset: {"pose": "stand"|"single_support_left"|"single_support_right", "seed"?}.
struct ResetRequest {
  std::string pose = "stand";
  std::optional<std::uint64_t> seed;
};
[[nodiscard]] bool ParseReset(const nlohmann::json& body, ResetRequest* out, ApiError* error);

// POST /api/v1/push: {"heading_deg", "force_N", "duration_s", "body"?, "height_m"?,
// "release_on_trigger"?}. `body` is checked for form only (the simulation knows the names).
[[nodiscard]] bool ParsePush(const nlohmann::json& body, PushSpec* out, ApiError* error);
// The live push (POST /api/v1/push, WebSocket op push): ParsePush's fields plus "reset_first"
// (boolean, default false: the push is refused unless the robot is balancing).
[[nodiscard]] bool ParseLivePush(const nlohmann::json& body, PushSpec* out, bool* reset_first,
                                 ApiError* error);

// PUT /api/v1/controller: every field optional; present fields replace the current ones.
struct ControllerPatch {
  std::optional<bool> enabled;
  std::optional<SupportAction> support_action;
  std::optional<bool> inertia_shaping;
  std::optional<std::optional<double>> target_heading_deg;  // engaged-but-empty: null
  std::optional<double> trigger_lean_deg;
};
[[nodiscard]] bool ParseControllerPatch(const nlohmann::json& body, ControllerPatch* out,
                                        ApiError* error);
FallControllerConfig ApplyControllerPatch(const ControllerPatch& patch, FallControllerConfig base);
// ParseControllerPatch + ApplyControllerPatch onto `base`.
[[nodiscard]] bool ParseControllerConfig(const nlohmann::json& body,
                                         const FallControllerConfig& base,
                                         FallControllerConfig* out, ApiError* error);

// PUT /api/v1/objects: {"objects": [{"name", "x_m", "y_m", "radius_m", "height_m"?,
// "weight"?}]}; names unique, [A-Za-z0-9_-], at most max_objects.
[[nodiscard]] bool ParseObjects(const nlohmann::json& body, std::vector<ObjectSpec>* out,
                                ApiError* error);

// POST /api/v1/sim: {"action", "steps"? (only with step), "speed"? (required with set_speed)}.
[[nodiscard]] bool ParseSimCommand(const nlohmann::json& body, SimCommand* out, ApiError* error);

// PUT /api/v1/profile: {"profile": "ideal"|"nao_hardware", ...overrides of Profile's fields}.
[[nodiscard]] bool ParseProfile(const nlohmann::json& body, Profile* out, ApiError* error);

// POST /api/v1/trials: {"pose"?, "push", "controller"?, "objects"?, "profile"? (name or
// profile object), "seed"?, "max_time_s"?, "push_delay_s"?}. Absent fields keep `defaults`;
// `controller` is merged onto defaults.controller.
[[nodiscard]] bool ParseTrialRequest(const nlohmann::json& body, const TrialRequest& defaults,
                                     TrialRequest* out, ApiError* error);

// POST /api/v1/robot/estop and the WebSocket op estop: an empty object (no fields).
[[nodiscard]] bool ParseEstop(const nlohmann::json& body, ApiError* error);

// WebSocket subscribe: {"rate_hz": 1..120} (0 stops the stream: extension).
[[nodiscard]] bool ParseSubscribe(const nlohmann::json& body, double* rate_hz, ApiError* error);

// A WebSocket client message {"id"?: int, "op": "...", ...fields}. On success `body` holds the
// fields other than id/op. On failure `id` is still filled when it was readable.
inline constexpr const char* kWsOps[] = {"reset",   "push",  "controller", "objects",  "sim",
                                         "profile", "trial", "estop",      "subscribe"};
struct WsRequest {
  std::optional<std::int64_t> id;
  std::string op;
  nlohmann::json body = nlohmann::json::object();
};
[[nodiscard]] bool ParseWsMessage(std::string_view text, WsRequest* out, ApiError* error);

// ---- Encoding ----------------------------------------------------------------------------

// docs/api.md *Snapshot* plus extensions: controller.{enabled, action_used, default_heading_deg,
// trigger_time_s, trigger_lean_deg}, push.p_W_application, objects.
nlohmann::json ToJson(const Snapshot& snapshot);
// A robot backend's `robot` object (docs/api.md *Robot*: link health, the bridge's safety state,
// hot joints, chest button, battery, the estimated pose); null without one (the simulator).
nlohmann::json RobotJson(const Snapshot& snapshot);
// docs/api.md *Trial result* plus extensions: diverged, fall_end_time_s, `track` (per-sample t,
// cop, capture_point, support_polygon, lean_deg, parallel to com_track) and `request` (the echo).
nlohmann::json ToJson(const TrialResult& result);
// The trial without its tracks and request (for GET /api/v1/trials).
nlohmann::json TrialSummaryToJson(const TrialResult& result);
// GET /api/v1/model (with the backend's capabilities).
nlohmann::json ToJson(const ModelDescription& model, const std::vector<ObjectSpec>& objects,
                      const BackendCapabilities& capabilities);
// The `capabilities` object of /api/v1/health, /api/v1/model and the WebSocket hello.
nlohmann::json ToJson(const BackendCapabilities& capabilities);
nlohmann::json ToJson(const FallControllerConfig& config);
nlohmann::json ToJson(const ObjectSpec& object);
nlohmann::json ObjectsToJson(const std::vector<ObjectSpec>& objects);  // {"objects": [...]}
nlohmann::json ToJson(const Profile& profile);  // {"profile": name, ...every field}
nlohmann::json ToJson(const PushSpec& push);
nlohmann::json ToJson(const SimStatus& status);
nlohmann::json ToJson(const TrialRequest& request);  // accepted back by ParseTrialRequest

nlohmann::json ErrorJson(const ApiError& error);  // {"code", "message", "field"}
std::string ErrorBody(const ApiError& error);     // {"error": {"code", "message", "field"}}
int HttpStatusForError(std::string_view code);    // bad_request → 400, …; unknown → 500
// dump() that never throws (invalid UTF-8 is replaced).
std::string DumpJson(const nlohmann::json& value);

}  // namespace safefall
