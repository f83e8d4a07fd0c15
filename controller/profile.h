// The paper's Table I as a switch: what the controller can know and do on a backend.
// `ideal` is the paper's simulation, `nao_hardware` its experiment. Plain config struct;
// every backend honours it (docs/architecture.md *Profiles*).
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace safefall {

// The profile names of the API, the one list (Ideal(), NaoHardware(), FromName and the parser).
inline constexpr std::array<std::string_view, 2> kProfileNames = {"ideal", "nao_hardware"};

// The sole the (simulated) robot stands on, Table I "Foot shape": the box of the paper's
// simulation, or the real foot's curved perimeter (the box's outline with rounded corners,
// models/nao/SOURCES.md). The controller always assumes the box, as the paper's does (§IV-B).
enum class FootShape { kRectangular, kCurved };
inline constexpr std::array<std::string_view, 2> kFootShapeNames = {"rectangular", "curved"};

struct Profile {
  std::string name{kProfileNames[0]};
  double control_period_s = 0.001;     // 1 kHz ideal, ≈ 1/30 s on the hardware
  double command_latency_s = 0.0;      // delay from WriteCommand to the actuators
  bool joint_velocities = true;        // ideal: exact q̇; hardware: angles only
  bool ground_truth_pose = true;       // ideal: exact body pose; hardware: estimated (Eq. 10–13)
  bool has_yaw = true;                 // hardware: only with the extra IMU (paper Fig. 5)
  double joint_angle_noise_rad = 0.0;  // encoder noise (12-bit: 0.1°, models/nao/SOURCES.md)
  double imu_angle_noise_rad = 0.0;    // roll/pitch noise of the on-board filter
  double yaw_drift_rad_s = 0.0;        // drift of the extra IMU's yaw
  double fsr_noise_N = 0.0;
  double torque_scale = 1.0;  // fraction of stall torque available (stall under load)
  FootShape foot_shape = FootShape::kRectangular;

  bool operator==(const Profile&) const = default;

  static Profile Ideal();
  static Profile NaoHardware();
  // Returns false for an unknown name.
  [[nodiscard]] static bool FromName(const std::string& name, Profile& out);
};

inline Profile Profile::Ideal() { return Profile{}; }

inline Profile Profile::NaoHardware() {
  Profile p;
  p.name = kProfileNames[1];
  p.control_period_s = 0.033;  // ≈ 30 Hz (paper Table I), a whole number of 1 ms physics steps
  p.command_latency_s = 0.02;  // ALMotion runs at 50 Hz (models/nao/SOURCES.md): ≈ one cycle late
  p.joint_velocities = false;
  p.ground_truth_pose = false;
  p.has_yaw = true;
  p.joint_angle_noise_rad = 0.0017;  // 0.1° encoder resolution
  p.imu_angle_noise_rad = 0.005;
  p.yaw_drift_rad_s = 0.002;
  p.fsr_noise_N = 0.1;
  p.torque_scale = 0.8;
  p.foot_shape = FootShape::kCurved;
  return p;
}

inline bool Profile::FromName(const std::string& name, Profile& out) {
  if (name == kProfileNames[0]) {
    out = Ideal();
    return true;
  }
  if (name == kProfileNames[1]) {
    out = NaoHardware();
    return true;
  }
  return false;
}

}  // namespace safefall
