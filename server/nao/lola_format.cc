#include "server/nao/lola_format.h"

#include <cmath>

namespace safefall {
namespace {

using link::kLinkJointNames;
using link::kNumLinkJoints;
using nlohmann::json;

constexpr std::array<const char*, 8> kFsrLola = {"FrontLeft", "FrontRight", "RearLeft",
                                                 "RearRight", "FrontLeft",  "FrontRight",
                                                 "RearLeft",  "RearRight"};

json Joints(const link::LinkJoints& v) { return json(std::vector<double>(v.begin(), v.end())); }

bool ReadJointArray(const json& map, const char* key, link::LinkJoints* out, bool* present,
                    std::string* reason) {
  const auto it = map.find(key);
  *present = it != map.end();
  if (!*present) return true;
  if (!it->is_array() || it->size() != kNumLinkJoints) {
    *reason = std::string("'") + key + "' must be an array of 25 numbers";
    return false;
  }
  for (int i = 0; i < kNumLinkJoints; ++i) {
    const json& v = (*it)[i];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      *reason = std::string("'") + key + "'[" + std::to_string(i) + "] is not a finite number";
      return false;
    }
    (*out)[i] = v.get<double>();
  }
  return true;
}

}  // namespace

Eigen::Vector3d RawAccelerometer(const Eigen::Vector3d& a, link::RobotKind kind) {
  // Both generations report gravity as negative z when upright (the opposite of a specific-force
  // accelerometer); V6 in addition mirrors y relative to V5.
  const double y = kind == link::RobotKind::kV6 ? a.y() : -a.y();
  return {-a.x(), y, -a.z()};
}

Eigen::Vector3d RawGyroscope(const Eigen::Vector3d& g, link::RobotKind kind) {
  return {g.x(), g.y(), kind == link::RobotKind::kV6 ? -g.z() : g.z()};
}

json LolaSensorMap(const SensorFrame& s, const RobotHousekeeping& h) {
  link::LinkJoints q{};
  link::JointVectorToLink(s.q_rad, 0.0, &q);
  const Eigen::Vector3d acc = RawAccelerometer(s.accel_T_m_s2, link::RobotKind::kV6);
  const Eigen::Vector3d gyr = RawGyroscope(s.gyro_T_rad_s, link::RobotKind::kV6);
  std::vector<double> fsr_kg(link::kNumLinkFsrs);
  for (int f = 0; f < link::kNumLinkFsrs; ++f) fsr_kg[f] = s.fsr_N[f] / kStandardGravity_m_s2;
  std::vector<double> touch(kLolaNumTouch, 0.0);
  touch[kLolaTouchChest] = h.chest_button ? 1.0 : 0.0;
  std::vector<int> status(h.status.begin(), h.status.end());
  return json{{"Position", Joints(q)},
              {"Stiffness", Joints(h.stiffness)},
              {"Temperature", Joints(h.temperature_C)},
              {"Current", Joints(h.current_A)},
              {"Status", status},
              {"Accelerometer", {acc.x(), acc.y(), acc.z()}},
              {"Gyroscope", {gyr.x(), gyr.y(), gyr.z()}},
              {"Angles", {s.roll_rad, s.pitch_rad}},
              {"FSR", fsr_kg},
              {"Touch", touch},
              {"Sonar", {2.55, 2.55}},
              {"Battery",
               {h.battery_charge, h.battery_status, h.battery_current_A, h.battery_temperature_C}},
              {"RobotConfig", {h.body_id, "6.0.0", "FAKE-HEAD", "6.0.0"}}};
}

bool ApplyLolaCommand(const json& map, JointCommand* command, std::string* reason) {
  if (!map.is_object()) {
    *reason = "a LoLA command must be a map";
    return false;
  }
  link::LinkJoints position{}, stiffness{};
  bool has_position = false, has_stiffness = false;
  if (!ReadJointArray(map, "Position", &position, &has_position, reason) ||
      !ReadJointArray(map, "Stiffness", &stiffness, &has_stiffness, reason)) {
    return false;
  }
  for (int i = 0; i < kNumLinkJoints; ++i) {
    const int j = link::JointOfLinkIndex(i);
    if (j < 0) continue;
    if (has_position) command->q_target_rad[j] = position[i];
    if (has_stiffness) command->stiffness[j] = stiffness[i];
  }
  command->q_target_rad[kRHipYawPitch] = command->q_target_rad[kLHipYawPitch];
  command->stiffness[kRHipYawPitch] = command->stiffness[kLHipYawPitch];
  return true;
}

std::string DcmJointKey(std::string_view joint, std::string_view what) {
  return "Device/SubDeviceList/" + std::string(joint) + "/" + std::string(what) + "/Value";
}

json DcmSensorMap(const SensorFrame& s, const RobotHousekeeping& h, std::int64_t dcm_time_ms) {
  json memory = json::object();
  link::LinkJoints q{};
  link::JointVectorToLink(s.q_rad, 0.0, &q);
  for (int i = 0; i < kNumLinkJoints; ++i) {
    const std::string_view name = kLinkJointNames[i];
    memory[DcmJointKey(name, "Position/Sensor")] = q[i];
    memory[DcmJointKey(name, "Hardness/Actuator")] = h.stiffness[i];
    memory[DcmJointKey(name, "ElectricCurrent/Sensor")] = h.current_A[i];
    memory[DcmJointKey(name, "Temperature/Sensor")] = h.temperature_C[i];
    memory["Device/SubDeviceList/" + std::string(name) + "/Temperature/Sensor/Status"] =
        h.status[i];
  }
  const Eigen::Vector3d acc = RawAccelerometer(s.accel_T_m_s2, link::RobotKind::kV5);
  const Eigen::Vector3d gyr = RawGyroscope(s.gyro_T_rad_s, link::RobotKind::kV5);
  const std::string imu = "Device/SubDeviceList/InertialSensor/";
  const char* axes = "XYZ";
  for (int i = 0; i < 3; ++i) {
    memory[imu + "Accelerometer" + axes[i] + "/Sensor/Value"] = acc[i];
    memory[imu + "Gyroscope" + axes[i] + "/Sensor/Value"] = gyr[i];
  }
  memory[imu + "AngleX/Sensor/Value"] = s.roll_rad;
  memory[imu + "AngleY/Sensor/Value"] = s.pitch_rad;
  memory[imu + "AngleZ/Sensor/Value"] = 0.0;  // gyro-integrated, arbitrary zero
  for (int f = 0; f < link::kNumLinkFsrs; ++f) {
    memory[std::string("Device/SubDeviceList/") + (f < 4 ? "LFoot" : "RFoot") + "/FSR/" +
           kFsrLola[f] + "/Sensor/Value"] = s.fsr_N[f] / kStandardGravity_m_s2;
  }
  memory["Device/SubDeviceList/ChestBoard/Button/Sensor/Value"] = h.chest_button ? 1.0 : 0.0;
  memory["Device/SubDeviceList/Battery/Charge/Sensor/Value"] = h.battery_charge;
  memory["Device/SubDeviceList/Battery/Current/Sensor/Value"] = h.battery_current_A;
  memory["Device/SubDeviceList/Battery/Temperature/Sensor/Value"] = h.battery_temperature_C;
  memory["Device/DeviceList/ChestBoard/BodyId"] = h.body_id;
  return json{{"dcm_time_ms", dcm_time_ms}, {"memory", std::move(memory)}};
}

bool ApplyDcmCommand(const json& map, JointCommand* command, std::string* reason) {
  const auto it = map.is_object() ? map.find("set") : map.end();
  if (it == map.end() || !it->is_array()) {
    *reason = "a DCM command must be {\"set\": [[key, value, time_ms], ...]}";
    return false;
  }
  JointCommand next = *command;
  for (const json& entry : *it) {
    if (!entry.is_array() || entry.size() != 3 || !entry[0].is_string() || !entry[1].is_number() ||
        !std::isfinite(entry[1].get<double>())) {
      *reason = "each DCM command entry must be [key, finite value, time_ms]";
      return false;
    }
    const std::string key = entry[0].get<std::string>();
    const double value = entry[1].get<double>();
    bool known = false;
    for (int i = 0; i < kNumLinkJoints && !known; ++i) {
      const int j = link::JointOfLinkIndex(i);
      if (key == DcmJointKey(kLinkJointNames[i], "Position/Actuator")) {
        known = true;
        if (j >= 0) next.q_target_rad[j] = value;
      } else if (key == DcmJointKey(kLinkJointNames[i], "Hardness/Actuator")) {
        known = true;
        if (j >= 0) next.stiffness[j] = value;
      }
    }
    if (!known) {
      *reason = "unknown DCM actuator key '" + key + "'";
      return false;
    }
  }
  next.q_target_rad[kRHipYawPitch] = next.q_target_rad[kLHipYawPitch];
  next.stiffness[kRHipYawPitch] = next.stiffness[kLHipYawPitch];
  *command = next;
  return true;
}

}  // namespace safefall
