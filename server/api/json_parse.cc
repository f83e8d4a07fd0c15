// Strict parsing and validation of every API request body (json_codec.h; the encoders are in
// json_encode.cc).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "controller/heading.h"
#include "server/api/json_codec.h"

namespace safefall {
namespace {

using nlohmann::json;
const ValidationLimits& L = kValidationLimits;

std::string FormatNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// Where a value sits in the body: `field` is the error's field, `msg` the path in messages.
struct Path {
  std::string field;
  std::string msg;
  Path Child(const std::string& key) const {
    return {field.empty() ? key : field + "." + key, msg.empty() ? key : msg + "." + key};
  }
  Path Index(std::size_t i) const {
    const std::string s = "[" + std::to_string(i) + "]";
    return {field + s, msg + s};
  }
  const std::string& Name() const { return msg; }
};

bool Fail(ApiError* error, const Path& path, std::string message,
          const char* code = "bad_request") {
  if (error) *error = ApiError{code, std::move(message), path.field};
  return false;
}

bool RequireObject(const json& j, const Path& path, ApiError* error) {
  if (j.is_object()) return true;
  return Fail(
      error, path,
      (path.Name().empty() ? std::string("the body") : path.Name()) + " must be a JSON object");
}

bool RejectUnknown(const json& j, const Path& path, std::initializer_list<std::string_view> known,
                   ApiError* error) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
      return Fail(error, path.Child(it.key()), "unknown field " + path.Child(it.key()).Name());
    }
  }
  return true;
}

// Reads a finite number in [lo, hi] (lo excluded when lo_open).
bool ReadNumber(const json& j, const Path& path, double lo, double hi, double* out, ApiError* error,
                bool lo_open = false) {
  const std::string range =
      std::string(lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
  if (!j.is_number())
    return Fail(error, path, path.Name() + " must be a finite number in " + range);
  const double x = j.get<double>();
  if (!std::isfinite(x) || x > hi || (lo_open ? x <= lo : x < lo)) {
    return Fail(error, path, path.Name() + " must be a finite number in " + range);
  }
  *out = x;
  return true;
}

bool ReadInteger(const json& j, const Path& path, double lo, double hi, std::int64_t* out,
                 ApiError* error) {
  const std::string msg =
      path.Name() + " must be an integer in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
  if (!j.is_number_integer()) return Fail(error, path, msg);
  double x;
  std::int64_t v;
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT64_MAX)) return Fail(error, path, msg);
    v = static_cast<std::int64_t>(u);
  } else {
    v = j.get<std::int64_t>();
  }
  x = static_cast<double>(v);
  if (x < lo || x > hi) return Fail(error, path, msg);
  *out = v;
  return true;
}

bool ReadBool(const json& j, const Path& path, bool* out, ApiError* error) {
  if (!j.is_boolean()) return Fail(error, path, path.Name() + " must be a boolean");
  *out = j.get<bool>();
  return true;
}

template <typename Range>
std::string OneOf(const Range& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ", ";
    s += "\"" + std::string(n) + "\"";
  }
  return s;
}

template <typename Names>
bool ReadEnum(const json& j, const Path& path, const Names& names, std::string* out,
              ApiError* error) {
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (std::find(std::begin(names), std::end(names), s) != std::end(names)) {
      *out = s;
      return true;
    }
  }
  return Fail(error, path, path.Name() + " must be one of " + OneOf(names));
}

// A name: 1..max_name_length characters of [A-Za-z0-9_-].
bool ReadName(const json& j, const Path& path, std::string* out, ApiError* error) {
  const std::string msg = path.Name() + " must be a string of 1 to " +
                          std::to_string(L.max_name_length) + " characters [A-Za-z0-9_-]";
  if (!j.is_string()) return Fail(error, path, msg);
  const std::string& s = j.get_ref<const std::string&>();
  if (s.empty() || s.size() > L.max_name_length) return Fail(error, path, msg);
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return Fail(error, path, msg);
  }
  *out = s;
  return true;
}

const json* Find(const json& j, const char* key) {
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

bool Missing(const Path& path, ApiError* error) {
  return Fail(error, path, path.Name() + " is required");
}

bool ParsePushAt(const json& j, const Path& path, PushSpec* out, ApiError* error) {
  if (!RequireObject(j, path, error)) return false;
  if (!RejectUnknown(j, path,
                     {"kind", "heading_deg", "force_N", "duration_s", "body", "height_m",
                      "release_on_trigger", "speed_mps", "stroke_m"},
                     error)) {
    return false;
  }
  PushSpec p;
  const json* v;
  if ((v = Find(j, "kind")) && !ReadEnum(*v, path.Child("kind"), kPushKinds, &p.kind, error)) {
    return false;
  }
  const bool actuator = p.IsActuator();
  if (!(v = Find(j, "heading_deg"))) return Missing(path.Child("heading_deg"), error);
  if (!ReadNumber(*v, path.Child("heading_deg"), -L.max_abs_heading_deg, L.max_abs_heading_deg,
                  &p.heading_deg, error)) {
    return false;
  }
  // A field of the other kind is an error, not silently ignored.
  for (const char* only : {"force_N", "speed_mps", "stroke_m"}) {
    const bool force_field = std::string_view(only) == "force_N";
    if (Find(j, only) && force_field == actuator) {
      return Fail(error, path.Child(only),
                  path.Child(only).Name() + " applies to push.kind \"" +
                      (force_field ? "force" : "actuator") + "\" only");
    }
  }
  if (actuator) {
    if (!(v = Find(j, "speed_mps"))) return Missing(path.Child("speed_mps"), error);
    if (!ReadNumber(*v, path.Child("speed_mps"), 0.0, L.max_rod_speed_mps, &p.speed_mps, error,
                    /*lo_open=*/true)) {
      return false;
    }
    if (!(v = Find(j, "stroke_m"))) return Missing(path.Child("stroke_m"), error);
    if (!ReadNumber(*v, path.Child("stroke_m"), 0.0, L.max_rod_stroke_m, &p.stroke_m, error,
                    /*lo_open=*/true)) {
      return false;
    }
  } else {
    if (!(v = Find(j, "force_N"))) return Missing(path.Child("force_N"), error);
    if (!ReadNumber(*v, path.Child("force_N"), 0.0, L.max_force_N, &p.force_N, error)) return false;
  }
  if (!(v = Find(j, "duration_s"))) return Missing(path.Child("duration_s"), error);
  if (!ReadNumber(*v, path.Child("duration_s"), 0.0, L.max_push_duration_s, &p.duration_s, error)) {
    return false;
  }
  if (!actuator && p.force_N * p.duration_s > L.max_push_impulse_Ns) {
    return Fail(error, path.Child("duration_s"),
                path.Name() + ".force_N × " + path.Name() +
                    ".duration_s (the impulse) must be at " + "most " +
                    std::to_string(static_cast<int>(L.max_push_impulse_Ns)) +
                    " N·s (docs/api.md Physical limits)");
  }
  if ((v = Find(j, "body")) && !ReadName(*v, path.Child("body"), &p.body, error)) return false;
  if ((v = Find(j, "height_m"))) {
    double h;
    if (!ReadNumber(*v, path.Child("height_m"), L.min_push_height_m, L.max_push_height_m, &h, error,
                    /*lo_open=*/true)) {
      return false;
    }
    p.height_m = h;
  }
  if ((v = Find(j, "release_on_trigger")) &&
      !ReadBool(*v, path.Child("release_on_trigger"), &p.release_on_trigger, error)) {
    return false;
  }
  *out = std::move(p);
  return true;
}

bool ParseControllerPatchAt(const json& j, const Path& path, ControllerPatch* out,
                            ApiError* error) {
  if (!RequireObject(j, path, error)) return false;
  if (!RejectUnknown(j, path,
                     {"enabled", "support_action", "inertia_shaping", "target_heading_deg",
                      "trigger_lean_deg"},
                     error)) {
    return false;
  }
  ControllerPatch p;
  const json* v;
  if ((v = Find(j, "enabled"))) {
    bool b;
    if (!ReadBool(*v, path.Child("enabled"), &b, error)) return false;
    p.enabled = b;
  }
  if ((v = Find(j, "support_action"))) {
    std::string name;
    if (!ReadEnum(*v, path.Child("support_action"), kSupportActionNames, &name, error)) {
      return false;
    }
    SupportAction a;
    if (!SupportActionFromName(name, a)) return false;  // unreachable: names listed above
    p.support_action = a;
  }
  if ((v = Find(j, "inertia_shaping"))) {
    bool b;
    if (!ReadBool(*v, path.Child("inertia_shaping"), &b, error)) return false;
    p.inertia_shaping = b;
  }
  if ((v = Find(j, "target_heading_deg"))) {
    if (v->is_null()) {
      p.target_heading_deg = std::optional<double>();
    } else {
      double h;
      if (!v->is_number()) {
        return Fail(error, path.Child("target_heading_deg"),
                    path.Child("target_heading_deg").Name() +
                        " must be null or a finite number in [-180, 180]");
      }
      if (!ReadNumber(*v, path.Child("target_heading_deg"), -L.max_abs_heading_deg,
                      L.max_abs_heading_deg, &h, error)) {
        return false;
      }
      p.target_heading_deg = std::optional<double>(h);
    }
  }
  if ((v = Find(j, "trigger_lean_deg"))) {
    double d;
    if (!ReadNumber(*v, path.Child("trigger_lean_deg"), L.min_trigger_lean_deg,
                    L.max_trigger_lean_deg, &d, error)) {
      return false;
    }
    p.trigger_lean_deg = d;
  }
  *out = p;
  return true;
}

bool ParseObjectListAt(const json& j, const Path& path, std::vector<ObjectSpec>* out,
                       ApiError* error) {
  if (!j.is_array() || j.size() > L.max_objects) {
    return Fail(
        error, path,
        path.Name() + " must be an array of at most " + std::to_string(L.max_objects) + " objects");
  }
  std::vector<ObjectSpec> objects;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const json& o = j[i];
    const Path p = path.Index(i);
    if (!RequireObject(o, p, error)) return false;
    if (!RejectUnknown(o, p, {"name", "x_m", "y_m", "radius_m", "height_m", "weight"}, error)) {
      return false;
    }
    ObjectSpec spec;
    const json* v;
    if (!(v = Find(o, "name"))) return Missing(p.Child("name"), error);
    if (!ReadName(*v, p.Child("name"), &spec.name, error)) return false;
    if (!names.insert(spec.name).second) {
      return Fail(error, p.Child("name"),
                  p.Child("name").Name() + " \"" + spec.name + "\" is used by another object");
    }
    if (!(v = Find(o, "x_m"))) return Missing(p.Child("x_m"), error);
    if (!ReadNumber(*v, p.Child("x_m"), -L.max_abs_object_xy_m, L.max_abs_object_xy_m, &spec.x_m,
                    error)) {
      return false;
    }
    if (!(v = Find(o, "y_m"))) return Missing(p.Child("y_m"), error);
    if (!ReadNumber(*v, p.Child("y_m"), -L.max_abs_object_xy_m, L.max_abs_object_xy_m, &spec.y_m,
                    error)) {
      return false;
    }
    if (!(v = Find(o, "radius_m"))) return Missing(p.Child("radius_m"), error);
    if (!ReadNumber(*v, p.Child("radius_m"), L.min_object_radius_m, L.max_object_radius_m,
                    &spec.radius_m, error)) {
      return false;
    }
    if ((v = Find(o, "height_m")) && !ReadNumber(*v, p.Child("height_m"), L.min_object_height_m,
                                                 L.max_object_height_m, &spec.height_m, error)) {
      return false;
    }
    if ((v = Find(o, "weight")) &&
        !ReadNumber(*v, p.Child("weight"), 0.0, L.max_object_weight, &spec.weight, error)) {
      return false;
    }
    objects.push_back(std::move(spec));
  }
  *out = std::move(objects);
  return true;
}

bool ParseProfileAt(const json& j, const Path& path, Profile* out, ApiError* error) {
  if (!RequireObject(j, path, error)) return false;
  if (!RejectUnknown(
          j, path,
          {"profile", "control_period_s", "command_latency_s", "joint_velocities",
           "ground_truth_pose", "has_yaw", "joint_angle_noise_rad", "imu_angle_noise_rad",
           "yaw_drift_rad_s", "fsr_noise_N", "torque_scale", "foot_shape"},
          error)) {
    return false;
  }
  const json* v;
  std::string name;
  if (!(v = Find(j, "profile"))) return Missing(path.Child("profile"), error);
  if (!ReadEnum(*v, path.Child("profile"), kProfileNames, &name, error)) return false;
  Profile p;
  if (!Profile::FromName(name, p)) return false;  // unreachable: names listed above
  struct NumberField {
    const char* key;
    double lo, hi;
    double* dst;
  };
  const NumberField numbers[] = {
      {"control_period_s", L.min_control_period_s, L.max_control_period_s, &p.control_period_s},
      {"command_latency_s", 0.0, L.max_command_latency_s, &p.command_latency_s},
      {"joint_angle_noise_rad", 0.0, L.max_angle_noise_rad, &p.joint_angle_noise_rad},
      {"imu_angle_noise_rad", 0.0, L.max_angle_noise_rad, &p.imu_angle_noise_rad},
      {"yaw_drift_rad_s", 0.0, L.max_yaw_drift_rad_s, &p.yaw_drift_rad_s},
      {"fsr_noise_N", 0.0, L.max_fsr_noise_N, &p.fsr_noise_N},
      {"torque_scale", L.min_torque_scale, L.max_torque_scale, &p.torque_scale},
  };
  for (const NumberField& f : numbers) {
    if ((v = Find(j, f.key)) && !ReadNumber(*v, path.Child(f.key), f.lo, f.hi, f.dst, error)) {
      return false;
    }
  }
  struct BoolField {
    const char* key;
    bool* dst;
  };
  const BoolField bools[] = {{"joint_velocities", &p.joint_velocities},
                             {"ground_truth_pose", &p.ground_truth_pose},
                             {"has_yaw", &p.has_yaw}};
  for (const BoolField& f : bools) {
    if ((v = Find(j, f.key)) && !ReadBool(*v, path.Child(f.key), f.dst, error)) return false;
  }
  if ((v = Find(j, "foot_shape"))) {
    std::string shape;
    if (!ReadEnum(*v, path.Child("foot_shape"), kFootShapeNames, &shape, error)) return false;
    p.foot_shape = shape == kFootShapeNames[1] ? FootShape::kCurved : FootShape::kRectangular;
  }
  *out = std::move(p);
  return true;
}

bool ReadSeed(const json& j, const Path& path, std::uint64_t* out, ApiError* error) {
  std::int64_t s;
  if (!ReadInteger(j, path, 0, L.max_seed, &s, error)) return false;
  *out = static_cast<std::uint64_t>(s);
  return true;
}

// Largest nesting depth of a JSON text, scanning outside strings (a guard before parsing).
int NestingDepth(std::string_view text) {
  int depth = 0, max_depth = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      max_depth = std::max(max_depth, ++depth);
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return max_depth;
}

}  // namespace

// ---- Parsing -----------------------------------------------------------------------------

bool ParseJsonBody(std::string_view text, nlohmann::json* out, ApiError* error) {
  const Path root;
  if (NestingDepth(text) > L.max_json_depth) {
    return Fail(error, root,
                "the body nests deeper than " + std::to_string(L.max_json_depth) + " levels");
  }
  // Detects duplicate keys: one key set per open object.
  std::vector<std::set<std::string>> keys;
  bool duplicate = false;
  std::string duplicate_key;
  const json::parser_callback_t callback = [&](int /*depth*/, json::parse_event_t event,
                                               json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second) {
          if (!duplicate) duplicate_key = parsed.get<std::string>();
          duplicate = true;
        }
        break;
      default:
        break;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/true,
                    /*ignore_comments=*/false);
  } catch (const json::exception& e) {  // parse_error, number overflow (out_of_range)
    return Fail(error, root, std::string("malformed JSON: ") + e.what());
  }
  if (duplicate) {
    return Fail(error, Path{duplicate_key, duplicate_key}, "duplicate field " + duplicate_key);
  }
  if (!j.is_object()) return Fail(error, root, "the body must be a JSON object");
  *out = std::move(j);
  return true;
}

bool ParseEstop(const nlohmann::json& body, ApiError* error) {
  const Path root;
  if (!RequireObject(body, root, error)) return false;
  return RejectUnknown(body, root, std::initializer_list<std::string_view>{}, error);
}

bool ParseReset(const nlohmann::json& body, ResetRequest* out, ApiError* error) {
  const Path root;
  if (!RequireObject(body, root, error)) return false;
  if (!RejectUnknown(body, root, {"pose", "seed"}, error)) return false;
  ResetRequest r;
  const json* v;
  if (!(v = Find(body, "pose"))) return Missing(root.Child("pose"), error);
  if (!ReadEnum(*v, root.Child("pose"), kPoseNames, &r.pose, error)) {
    return false;
  }
  if ((v = Find(body, "seed"))) {
    std::uint64_t s;
    if (!ReadSeed(*v, root.Child("seed"), &s, error)) return false;
    r.seed = s;
  }
  *out = std::move(r);
  return true;
}

bool ParsePush(const nlohmann::json& body, PushSpec* out, ApiError* error) {
  // Fields are named as in the body ("force_N"), messages as in the API ("push.force_N").
  if (!body.is_object()) return Fail(error, Path{}, "the push body must be a JSON object");
  ApiError e;
  PushSpec p;
  if (!ParsePushAt(body, Path{"", "push"}, &p, &e)) {
    // Path{"", "push"}.Child(k) yields field "k", message "push.k".
    if (error) *error = e;
    return false;
  }
  *out = std::move(p);
  return true;
}

bool ParseLivePush(const nlohmann::json& body, PushSpec* out, bool* reset_first, ApiError* error) {
  if (!body.is_object()) return Fail(error, Path{}, "the push body must be a JSON object");
  bool reset = false;
  json rest = body;
  if (const json* v = Find(body, "reset_first")) {
    if (!ReadBool(*v, Path{"", "push"}.Child("reset_first"), &reset, error)) return false;
    rest.erase("reset_first");
  }
  if (!ParsePush(rest, out, error)) return false;
  *reset_first = reset;
  return true;
}

bool ParseControllerPatch(const nlohmann::json& body, ControllerPatch* out, ApiError* error) {
  return ParseControllerPatchAt(body, Path{}, out, error);
}

FallControllerConfig ApplyControllerPatch(const ControllerPatch& patch, FallControllerConfig base) {
  if (patch.enabled) base.enabled = *patch.enabled;
  if (patch.support_action) base.support_action = *patch.support_action;
  if (patch.inertia_shaping) base.inertia_shaping = *patch.inertia_shaping;
  if (patch.target_heading_deg) base.target_heading_deg = *patch.target_heading_deg;
  if (patch.trigger_lean_deg) base.trigger_lean_deg = *patch.trigger_lean_deg;
  return base;
}

bool ParseControllerConfig(const nlohmann::json& body, const FallControllerConfig& base,
                           FallControllerConfig* out, ApiError* error) {
  ControllerPatch patch;
  if (!ParseControllerPatch(body, &patch, error)) return false;
  *out = ApplyControllerPatch(patch, base);
  return true;
}

bool ParseObjects(const nlohmann::json& body, std::vector<ObjectSpec>* out, ApiError* error) {
  const Path root;
  if (!RequireObject(body, root, error)) return false;
  if (!RejectUnknown(body, root, {"objects"}, error)) return false;
  const json* v = Find(body, "objects");
  if (!v) return Missing(root.Child("objects"), error);
  return ParseObjectListAt(*v, root.Child("objects"), out, error);
}

bool ParseSimCommand(const nlohmann::json& body, SimCommand* out, ApiError* error) {
  const Path root;
  if (!RequireObject(body, root, error)) return false;
  if (!RejectUnknown(body, root, {"action", "steps", "speed"}, error)) return false;
  SimCommand c;
  std::string action;
  const json* v;
  if (!(v = Find(body, "action"))) return Missing(root.Child("action"), error);
  if (!ReadEnum(*v, root.Child("action"), kSimActionNames, &action, error)) return false;
  c.action = static_cast<SimCommand::Action>(
      std::find(kSimActionNames.begin(), kSimActionNames.end(), action) - kSimActionNames.begin());
  if ((v = Find(body, "steps"))) {
    if (c.action != SimCommand::Action::kStep) {
      return Fail(error, root.Child("steps"), "steps is only allowed with action \"step\"");
    }
    std::int64_t steps;
    if (!ReadInteger(*v, root.Child("steps"), 1, L.max_step_count, &steps, error)) return false;
    c.steps = static_cast<int>(steps);
  }
  v = Find(body, "speed");
  if (c.action == SimCommand::Action::kSetSpeed) {
    if (!v) return Fail(error, root.Child("speed"), "speed is required with action \"set_speed\"");
    if (!ReadNumber(*v, root.Child("speed"), L.min_speed, L.max_speed, &c.speed, error)) {
      return false;
    }
  } else if (v) {
    return Fail(error, root.Child("speed"), "speed is only allowed with action \"set_speed\"");
  }
  *out = c;
  return true;
}

bool ParseProfile(const nlohmann::json& body, Profile* out, ApiError* error) {
  return ParseProfileAt(body, Path{}, out, error);
}

bool ParseTrialRequest(const nlohmann::json& body, const TrialRequest& defaults, TrialRequest* out,
                       ApiError* error) {
  const Path root;
  if (!RequireObject(body, root, error)) return false;
  if (!RejectUnknown(body, root,
                     {"pose", "push", "controller", "objects", "profile", "seed", "max_time_s",
                      "push_delay_s"},
                     error)) {
    return false;
  }
  TrialRequest r = defaults;
  const json* v;
  if ((v = Find(body, "pose")) && !ReadEnum(*v, root.Child("pose"), kPoseNames, &r.pose, error)) {
    return false;
  }
  if (!(v = Find(body, "push"))) return Missing(root.Child("push"), error);
  if (!ParsePushAt(*v, root.Child("push"), &r.push, error)) return false;
  if ((v = Find(body, "controller"))) {
    ControllerPatch patch;
    if (!ParseControllerPatchAt(*v, root.Child("controller"), &patch, error)) return false;
    r.controller = ApplyControllerPatch(patch, defaults.controller);
  }
  if ((v = Find(body, "objects")) &&
      !ParseObjectListAt(*v, root.Child("objects"), &r.objects, error)) {
    return false;
  }
  if ((v = Find(body, "profile"))) {
    if (v->is_string()) {
      std::string name;
      if (!ReadEnum(*v, root.Child("profile"), kProfileNames, &name, error)) {
        return false;
      }
      if (!Profile::FromName(name, r.profile)) return false;  // unreachable
    } else if (v->is_object()) {
      if (!ParseProfileAt(*v, root.Child("profile"), &r.profile, error)) return false;
    } else {
      return Fail(error, root.Child("profile"),
                  "profile must be \"ideal\", \"nao_hardware\" or a profile object");
    }
  }
  if ((v = Find(body, "seed")) && !ReadSeed(*v, root.Child("seed"), &r.seed, error)) return false;
  if ((v = Find(body, "max_time_s")) &&
      !ReadNumber(*v, root.Child("max_time_s"), L.min_trial_time_s, L.max_trial_time_s,
                  &r.max_time_s, error)) {
    return false;
  }
  if ((v = Find(body, "push_delay_s")) && !ReadNumber(*v, root.Child("push_delay_s"), 0.0,
                                                      L.max_push_delay_s, &r.push_delay_s, error)) {
    return false;
  }
  *out = std::move(r);
  return true;
}

bool ParseSubscribe(const nlohmann::json& body, double* rate_hz, ApiError* error) {
  const Path root;
  if (!RequireObject(body, root, error)) return false;
  if (!RejectUnknown(body, root, {"rate_hz"}, error)) return false;
  const json* v = Find(body, "rate_hz");
  if (!v) return Missing(root.Child("rate_hz"), error);
  if (v->is_number() && v->get<double>() == 0.0) {
    *rate_hz = 0.0;
    return true;
  }
  return ReadNumber(*v, root.Child("rate_hz"), L.min_rate_hz, L.max_rate_hz, rate_hz, error);
}

bool ParseWsMessage(std::string_view text, WsRequest* out, ApiError* error) {
  json j;
  out->id.reset();
  if (!ParseJsonBody(text, &j, error)) return false;
  const Path root;
  if (const json* id = Find(j, "id")) {
    std::int64_t v;
    if (!id->is_null()) {
      if (!ReadInteger(*id, root.Child("id"), -9007199254740991.0, 9007199254740991.0, &v, error)) {
        return false;
      }
      out->id = v;
    }
    j.erase("id");
  }
  const json* op = Find(j, "op");
  if (!op) return Missing(root.Child("op"), error);
  std::string name;
  if (!ReadEnum(*op, root.Child("op"), kWsOps, &name, error)) {
    return false;
  }
  j.erase("op");
  out->op = std::move(name);
  out->body = std::move(j);
  return true;
}

}  // namespace safefall
