// The NAO's own sensor and actuator formats, as the fake NAO produces them: LoLA's MessagePack
// map (V6, 83 Hz) and the DCM/ALMemory key-value map (V5, 10 ms). Raw units and axes as the robot
// gives them — FSR in kg, accelerometer with gravity negative on z, V6 accelerometer y and gyro
// z mirrored relative to V5, Angles without yaw, joint positions only — so that the bridge's
// conversions to SI / REP-103 are exercised for real (docs/nao.md *Robot formats*).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "controller/robot_interface.h"
#include "server/nao/link_protocol.h"

namespace safefall {

inline constexpr double kStandardGravity_m_s2 = 9.80665;  // FSR kg <-> N

// The LoLA Touch array's index of the chest button.
inline constexpr int kLolaTouchChest = 0;
inline constexpr int kLolaNumTouch = 14;

// Per-joint and housekeeping values the controller's SensorFrame does not carry.
struct RobotHousekeeping {
  link::LinkJoints stiffness{};
  link::LinkJoints current_A{};
  link::LinkJoints temperature_C{};
  std::array<int, link::kNumLinkJoints> status{};
  bool chest_button = false;
  double battery_charge = 0.9, battery_status = 0.0, battery_current_A = -1.0,
         battery_temperature_C = 30.0;
  std::string body_id = "FAKE-NAO-0001";
};

// Raw accelerometer / gyroscope of the robot kind from REP-103 torso-frame values.
Eigen::Vector3d RawAccelerometer(const Eigen::Vector3d& accel_T_m_s2, link::RobotKind kind);
Eigen::Vector3d RawGyroscope(const Eigen::Vector3d& gyro_T_rad_s, link::RobotKind kind);

// One LoLA sensor map (V6 format: Position, Stiffness, Temperature, Current, Status,
// Accelerometer, Gyroscope, Angles, FSR, Touch, Sonar, Battery, RobotConfig).
nlohmann::json LolaSensorMap(const SensorFrame& sensors, const RobotHousekeeping& house);

// Applies a (possibly partial) LoLA command map to `command` (Position / Stiffness, 25 entries
// each). Unknown keys (LEDs, Sonar) are ignored. False with the reason on a malformed map; then
// `command` is unchanged.
[[nodiscard]] bool ApplyLolaCommand(const nlohmann::json& map, JointCommand* command,
                                    std::string* reason);

// ALMemory key names of the V5 DCM mode.
std::string DcmJointKey(std::string_view joint, std::string_view what);  // "Position/Sensor" ...
// One DCM-mode frame: {"dcm_time_ms": t, "memory": {key: value}} with the V5 raw conventions.
nlohmann::json DcmSensorMap(const SensorFrame& sensors, const RobotHousekeeping& house,
                            std::int64_t dcm_time_ms);
// Applies {"set": [[key, value, time_ms], ...]} (Position/Actuator and Hardness/Actuator keys).
[[nodiscard]] bool ApplyDcmCommand(const nlohmann::json& map, JointCommand* command,
                                   std::string* reason);

}  // namespace safefall
