#include "server/nao/link_protocol.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace safefall::link {
namespace {

using nlohmann::json;

// Link index -> JointId; -1 for the hands.
constexpr std::array<int, kNumLinkJoints> kJointOfLink = {kHeadYaw,
                                                          kHeadPitch,
                                                          kLShoulderPitch,
                                                          kLShoulderRoll,
                                                          kLElbowYaw,
                                                          kLElbowRoll,
                                                          kLWristYaw,
                                                          kLHipYawPitch,
                                                          kLHipRoll,
                                                          kLHipPitch,
                                                          kLKneePitch,
                                                          kLAnklePitch,
                                                          kLAnkleRoll,
                                                          kRHipRoll,
                                                          kRHipPitch,
                                                          kRKneePitch,
                                                          kRAnklePitch,
                                                          kRAnkleRoll,
                                                          kRShoulderPitch,
                                                          kRShoulderRoll,
                                                          kRElbowYaw,
                                                          kRElbowRoll,
                                                          kRWristYaw,
                                                          -1,
                                                          -1};

constexpr std::array<std::string_view, 6> kSafetyNames = {"active",  "hold", "limp",
                                                          "sitting", "off",  "estop"};

json Array(const LinkJoints& v) { return json(std::vector<double>(v.begin(), v.end())); }

std::vector<std::uint8_t> Frame(const json& j) {
  const std::vector<std::uint8_t> payload = json::to_msgpack(j);
  std::vector<std::uint8_t> out(4 + payload.size());
  const std::uint32_t n = static_cast<std::uint32_t>(payload.size());
  out[0] = static_cast<std::uint8_t>(n >> 24);
  out[1] = static_cast<std::uint8_t>(n >> 16);
  out[2] = static_cast<std::uint8_t>(n >> 8);
  out[3] = static_cast<std::uint8_t>(n);
  std::copy(payload.begin(), payload.end(), out.begin() + 4);
  return out;
}

// Field readers: each returns false and fills *reason naming the field.
bool Fail(std::string* reason, const std::string& text) {
  *reason = "malformed: " + text;
  return false;
}

bool GetNumber(const json& j, const char* key, double* out, std::string* reason,
               bool required = true) {
  const auto it = j.find(key);
  if (it == j.end()) return !required || Fail(reason, std::string("missing '") + key + "'");
  if (!it->is_number()) return Fail(reason, std::string("'") + key + "' is not a number");
  *out = it->get<double>();
  if (!std::isfinite(*out)) return Fail(reason, std::string("'") + key + "' is not finite");
  return true;
}

bool GetUint(const json& j, const char* key, std::uint64_t* out, std::string* reason,
             bool required = true) {
  const auto it = j.find(key);
  if (it == j.end()) return !required || Fail(reason, std::string("missing '") + key + "'");
  if (!it->is_number_unsigned()) {
    return Fail(reason, std::string("'") + key + "' is not a non-negative integer");
  }
  *out = it->get<std::uint64_t>();
  return true;
}

bool GetBool(const json& j, const char* key, bool* out, std::string* reason) {
  const auto it = j.find(key);
  if (it == j.end()) return true;  // flags default to false
  if (!it->is_boolean()) return Fail(reason, std::string("'") + key + "' is not a boolean");
  *out = it->get<bool>();
  return true;
}

bool GetString(const json& j, const char* key, std::string* out, std::string* reason,
               bool required = true) {
  const auto it = j.find(key);
  if (it == j.end()) return !required || Fail(reason, std::string("missing '") + key + "'");
  if (!it->is_string()) return Fail(reason, std::string("'") + key + "' is not a string");
  *out = it->get<std::string>();
  return true;
}

template <std::size_t N>
bool GetArray(const json& j, const char* key, std::array<double, N>* out, std::string* reason) {
  const auto it = j.find(key);
  if (it == j.end()) return Fail(reason, std::string("missing '") + key + "'");
  if (!it->is_array() || it->size() != N) {
    return Fail(reason, std::string("'") + key + "' must be an array of " + std::to_string(N));
  }
  for (std::size_t i = 0; i < N; ++i) {
    const json& v = (*it)[i];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return Fail(reason,
                  std::string("'") + key + "'[" + std::to_string(i) + "] is not a finite number");
    }
    (*out)[i] = v.get<double>();
  }
  return true;
}

bool GetVector3(const json& j, const char* key, Eigen::Vector3d* out, std::string* reason) {
  std::array<double, 3> a{};
  if (!GetArray(j, key, &a, reason)) return false;
  *out = Eigen::Vector3d(a[0], a[1], a[2]);
  return true;
}

bool DecodeHello(const json& j, Hello* h, std::string* reason) {
  std::uint64_t version = 0;
  if (!GetUint(j, "v", &version, reason)) return false;
  h->version = static_cast<int>(std::min<std::uint64_t>(version, 1u << 30));
  if (!GetString(j, "role", &h->role, reason)) return false;
  if (h->role != "bridge" && h->role != "server")
    return Fail(reason, "'role' must be bridge or server");
  std::string robot = "V6";
  if (!GetString(j, "robot", &robot, reason, h->role == "bridge")) return false;
  if (robot == "V5") {
    h->robot = RobotKind::kV5;
  } else if (robot == "V6") {
    h->robot = RobotKind::kV6;
  } else {
    return Fail(reason, "'robot' must be V5 or V6");
  }
  if (!GetString(j, "body_id", &h->body_id, reason, false)) return false;
  if (!GetString(j, "software", &h->software, reason, false)) return false;
  h->joints.clear();
  h->capabilities.clear();
  for (const char* key : {"joints", "capabilities"}) {
    const auto it = j.find(key);
    if (it == j.end()) continue;
    if (!it->is_array()) return Fail(reason, std::string("'") + key + "' is not an array");
    auto& list = std::string_view(key) == "joints" ? h->joints : h->capabilities;
    for (const json& s : *it) {
      if (!s.is_string()) return Fail(reason, std::string("'") + key + "' holds a non-string");
      list.push_back(s.get<std::string>());
    }
  }
  h->cycle_period_s = 0.0;
  if (!GetNumber(j, "cycle_period_s", &h->cycle_period_s, reason, h->role == "bridge")) {
    return false;
  }
  if (h->role == "bridge") {
    if (!(h->cycle_period_s >= 0.001 && h->cycle_period_s <= 1.0)) {
      return Fail(reason, "'cycle_period_s' must be 0.001-1 s");
    }
    if (h->joints.size() != kLinkJointNames.size()) {
      return Fail(reason, "'joints' must list the 25 LoLA joints");
    }
    for (std::size_t i = 0; i < kLinkJointNames.size(); ++i) {
      if (h->joints[i] != kLinkJointNames[i]) {
        return Fail(reason, "'joints'[" + std::to_string(i) + "] is " + h->joints[i] +
                                ", expected " + std::string(kLinkJointNames[i]));
      }
    }
  }
  return true;
}

bool DecodeSensor(const json& j, SensorMsg* s, std::string* reason) {
  if (!GetUint(j, "seq", &s->seq, reason) || !GetNumber(j, "t_robot_s", &s->t_robot_s, reason) ||
      !GetArray(j, "q_rad", &s->q_rad, reason) ||
      !GetArray(j, "stiffness", &s->stiffness, reason) ||
      !GetArray(j, "current_A", &s->current_A, reason) ||
      !GetArray(j, "temperature_C", &s->temperature_C, reason) ||
      !GetVector3(j, "gyro_T_rad_s", &s->gyro_T_rad_s, reason) ||
      !GetVector3(j, "accel_T_m_s2", &s->accel_T_m_s2, reason) ||
      !GetNumber(j, "roll_rad", &s->roll_rad, reason) ||
      !GetNumber(j, "pitch_rad", &s->pitch_rad, reason) ||
      !GetArray(j, "fsr_N", &s->fsr_N, reason)) {
    return false;
  }
  std::array<double, kNumLinkJoints> status{};
  if (!GetArray(j, "status", &status, reason)) return false;
  for (int i = 0; i < kNumLinkJoints; ++i) {
    if (status[i] < 0 || status[i] > 3) return Fail(reason, "'status' values must be 0-3");
    s->status[i] = static_cast<int>(status[i]);
  }
  std::array<double, 3> battery{};
  if (!GetArray(j, "battery", &battery, reason)) return false;
  s->battery_charge = battery[0];
  s->battery_current_A = battery[1];
  s->battery_temperature_C = battery[2];
  if (!GetBool(j, "chest_button", &s->chest_button, reason)) return false;
  std::string safety;
  if (!GetString(j, "safety", &safety, reason)) return false;
  const auto state = SafetyStateFromName(safety);
  if (!state) return Fail(reason, "'safety' is not a known state");
  s->safety = *state;
  s->last_command_seq = 0;
  s->refused_commands = 0;
  return GetUint(j, "last_command_seq", &s->last_command_seq, reason, false) &&
         GetUint(j, "refused_commands", &s->refused_commands, reason, false);
}

bool DecodeCommand(const json& j, CommandMsg* c, std::string* reason) {
  c->estop = c->rearm = false;
  return GetUint(j, "seq", &c->seq, reason) && GetUint(j, "answers", &c->answers, reason) &&
         GetArray(j, "q_rad", &c->q_rad, reason) &&
         GetArray(j, "stiffness", &c->stiffness, reason) &&
         GetBool(j, "estop", &c->estop, reason) && GetBool(j, "rearm", &c->rearm, reason);
}

}  // namespace

int JointOfLinkIndex(int link_index) {
  return link_index >= 0 && link_index < kNumLinkJoints ? kJointOfLink[link_index] : -1;
}

int LinkIndexOfJoint(int joint) {
  if (joint == kRHipYawPitch) joint = kLHipYawPitch;
  for (int i = 0; i < kNumLinkJoints; ++i) {
    if (kJointOfLink[i] == joint) return i;
  }
  return -1;
}

std::string_view RobotKindName(RobotKind kind) { return kind == RobotKind::kV5 ? "V5" : "V6"; }

std::string_view SafetyStateName(SafetyState state) {
  return kSafetyNames[static_cast<int>(state)];
}

std::optional<SafetyState> SafetyStateFromName(std::string_view name) {
  for (std::size_t i = 0; i < kSafetyNames.size(); ++i) {
    if (kSafetyNames[i] == name) return static_cast<SafetyState>(i);
  }
  return std::nullopt;
}

std::vector<std::uint8_t> EncodeHello(const Hello& h) {
  json j = {{"t", "hello"},
            {"v", h.version},
            {"role", h.role},
            {"robot", std::string(RobotKindName(h.robot))},
            {"body_id", h.body_id},
            {"joints", h.joints},
            {"cycle_period_s", h.cycle_period_s},
            {"capabilities", h.capabilities},
            {"software", h.software}};
  return Frame(j);
}

std::vector<std::uint8_t> EncodeSensor(const SensorMsg& s) {
  json j = {{"t", "sensor"},
            {"seq", s.seq},
            {"t_robot_s", s.t_robot_s},
            {"q_rad", Array(s.q_rad)},
            {"stiffness", Array(s.stiffness)},
            {"current_A", Array(s.current_A)},
            {"temperature_C", Array(s.temperature_C)},
            {"status", std::vector<int>(s.status.begin(), s.status.end())},
            {"gyro_T_rad_s", {s.gyro_T_rad_s.x(), s.gyro_T_rad_s.y(), s.gyro_T_rad_s.z()}},
            {"accel_T_m_s2", {s.accel_T_m_s2.x(), s.accel_T_m_s2.y(), s.accel_T_m_s2.z()}},
            {"roll_rad", s.roll_rad},
            {"pitch_rad", s.pitch_rad},
            {"fsr_N", std::vector<double>(s.fsr_N.begin(), s.fsr_N.end())},
            {"battery", {s.battery_charge, s.battery_current_A, s.battery_temperature_C}},
            {"chest_button", s.chest_button},
            {"safety", std::string(SafetyStateName(s.safety))},
            {"last_command_seq", s.last_command_seq},
            {"refused_commands", s.refused_commands}};
  return Frame(j);
}

std::vector<std::uint8_t> EncodeCommand(const CommandMsg& c) {
  json j = {{"t", "command"},
            {"seq", c.seq},
            {"answers", c.answers},
            {"q_rad", Array(c.q_rad)},
            {"stiffness", Array(c.stiffness)}};
  if (c.estop) j["estop"] = true;
  if (c.rearm) j["rearm"] = true;
  return Frame(j);
}

std::vector<std::uint8_t> EncodeHeartbeat(const Heartbeat& h) {
  return Frame(json{{"t", "heartbeat"}, {"t_s", h.t_s}});
}

std::vector<std::uint8_t> EncodeFrame(const Message& m) {
  switch (m.type) {
    case MsgType::kHello:
      return EncodeHello(m.hello);
    case MsgType::kSensor:
      return EncodeSensor(m.sensor);
    case MsgType::kCommand:
      return EncodeCommand(m.command);
    case MsgType::kHeartbeat:
      break;
  }
  return EncodeHeartbeat(m.heartbeat);
}

bool DecodePayload(const std::uint8_t* data, std::size_t size, Message* out, std::string* reason) {
  if (size > kMaxFrameBytes) {
    *reason = "oversized: " + std::to_string(size) + " bytes";
    return false;
  }
  const json j = json::from_msgpack(data, data + size, /*strict=*/true, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Fail(reason, "not a MessagePack value");
  if (!j.is_object()) return Fail(reason, "not a map");
  std::string type;
  if (!GetString(j, "t", &type, reason)) return false;
  if (type == "hello") {
    out->type = MsgType::kHello;
    return DecodeHello(j, &out->hello, reason);
  }
  if (type == "sensor") {
    out->type = MsgType::kSensor;
    return DecodeSensor(j, &out->sensor, reason);
  }
  if (type == "command") {
    out->type = MsgType::kCommand;
    return DecodeCommand(j, &out->command, reason);
  }
  if (type == "heartbeat") {
    out->type = MsgType::kHeartbeat;
    return GetNumber(j, "t_s", &out->heartbeat.t_s, reason);
  }
  return Fail(reason, "unknown message type '" + type + "'");
}

void FrameReader::Append(const std::uint8_t* data, std::size_t size) {
  if (Broken()) return;
  if (read_pos_ > 0 && read_pos_ == buffer_.size()) {
    buffer_.clear();
    read_pos_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

bool FrameReader::Next(std::vector<std::uint8_t>* payload) {
  if (Broken() || buffer_.size() - read_pos_ < 4) return false;
  const std::uint8_t* p = buffer_.data() + read_pos_;
  const std::size_t n = (std::size_t{p[0]} << 24) | (std::size_t{p[1]} << 16) |
                        (std::size_t{p[2]} << 8) | std::size_t{p[3]};
  if (n == 0 || n > max_) {
    broken_reason_ =
        "oversized: frame length " + std::to_string(n) + " (limit " + std::to_string(max_) + ")";
    return false;
  }
  if (buffer_.size() - read_pos_ < 4 + n) return false;
  payload->assign(p + 4, p + 4 + n);
  read_pos_ += 4 + n;
  if (read_pos_ > 64 * 1024) {  // compact now and then
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(read_pos_));
    read_pos_ = 0;
  }
  return true;
}

void FrameReader::Clear() {
  buffer_.clear();
  read_pos_ = 0;
  broken_reason_.clear();
}

bool SensorGate::Accept(const SensorMsg& frame, double t_local_s, std::string* reason) {
  if (has_frame_ && frame.seq <= last_seq_) {
    ++refusals_.out_of_order;
    *reason =
        "out_of_order: seq " + std::to_string(frame.seq) + " after " + std::to_string(last_seq_);
    return false;
  }
  if (has_frame_ && frame.t_robot_s < last_t_robot_s_) {
    ++refusals_.out_of_order;
    *reason = "out_of_order: robot time went back";
    return false;
  }
  const double offset_s = t_local_s - frame.t_robot_s;
  if (has_frame_ && offset_s - min_offset_s_ > stale_after_s_) {
    ++refusals_.stale;
    *reason = "stale: arrived " + std::to_string((offset_s - min_offset_s_) * 1e3) + " ms late";
    // A stale frame still moves the sequence on (a later replay of it is out of order).
    last_seq_ = frame.seq;
    last_t_robot_s_ = frame.t_robot_s;
    return false;
  }
  if (!has_frame_ || offset_s < min_offset_s_) min_offset_s_ = offset_s;
  has_frame_ = true;
  last_seq_ = frame.seq;
  last_t_robot_s_ = frame.t_robot_s;
  return true;
}

void SensorGate::Reset() {
  has_frame_ = false;
  last_seq_ = 0;
  last_t_robot_s_ = 0.0;
  min_offset_s_ = 0.0;
}

void LinkToJointVector(const LinkJoints& link, JointVector* out) {
  for (int i = 0; i < kNumLinkJoints; ++i) {
    const int j = kJointOfLink[i];
    if (j >= 0) (*out)[j] = link[i];
  }
  (*out)[kRHipYawPitch] = (*out)[kLHipYawPitch];
}

void JointVectorToLink(const JointVector& joints, double hand_value, LinkJoints* out) {
  for (int i = 0; i < kNumLinkJoints; ++i) {
    const int j = kJointOfLink[i];
    (*out)[i] = j >= 0 ? joints[j] : hand_value;
  }
}

void ToSensorFrame(const SensorMsg& msg, SensorFrame* out) {
  out->time_s = msg.t_robot_s;
  LinkToJointVector(msg.q_rad, &out->q_rad);
  out->has_qdot = false;
  out->qdot_rad_s.fill(0.0);
  out->gyro_T_rad_s = msg.gyro_T_rad_s;
  out->accel_T_m_s2 = msg.accel_T_m_s2;
  out->roll_rad = msg.roll_rad;
  out->pitch_rad = msg.pitch_rad;
  out->has_yaw = false;
  out->yaw_rad = 0.0;
  for (int f = 0; f < kNumLinkFsrs; ++f) out->fsr_N[f] = msg.fsr_N[f];
}

}  // namespace safefall::link
