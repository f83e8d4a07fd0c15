// The paper's abstract *Interface* (§III): everything the controller may read from and write to
// a robot, and nothing backend-specific. Backends (MuJoCo simulation, real NAO bridge, fake NAO)
// derive from RobotInterface; the controller holds a reference to the base.
//
// All quantities are SI. Frames: W = world (x forward at start, y left, z up), T = torso.
// Joint arrays are indexed by JointId (order of kJointNames, NAOqi names).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace safefall {

// The NAO H25's hinge joints (hands omitted: their mass is lumped into the wrists as in the
// ros-naoqi URDF). RHipYawPitch is a measured joint but not a motor: it is coupled to
// LHipYawPitch (one motor, models/nao/SOURCES.md *Kinematics*) and commands for it are ignored.
enum JointId : int {
  kHeadYaw,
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
  kRHipYawPitch,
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
  kNumJoints
};

inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "HeadYaw",    "HeadPitch",      "LShoulderPitch", "LShoulderRoll", "LElbowYaw",  "LElbowRoll",
    "LWristYaw",  "LHipYawPitch",   "LHipRoll",       "LHipPitch",     "LKneePitch", "LAnklePitch",
    "LAnkleRoll", "RHipYawPitch",   "RHipRoll",       "RHipPitch",     "RKneePitch", "RAnklePitch",
    "RAnkleRoll", "RShoulderPitch", "RShoulderRoll",  "RElbowYaw",     "RElbowRoll", "RWristYaw"};

// The 8 foot force-sensitive resistors, NAOqi order (models/nao/SOURCES.md *Sensors*).
enum FsrId : int {
  kLFsrFL,
  kLFsrFR,
  kLFsrRL,
  kLFsrRR,
  kRFsrFL,
  kRFsrFR,
  kRFsrRL,
  kRFsrRR,
  kNumFsrs
};

inline constexpr std::array<std::string_view, kNumFsrs> kFsrNames = {
    "LFsrFL", "LFsrFR", "LFsrRL", "LFsrRR", "RFsrFL", "RFsrFR", "RFsrRL", "RFsrRR"};

using JointVector = std::array<double, kNumJoints>;

constexpr JointVector FilledJointVector(double value) {
  JointVector v{};
  for (double& x : v) x = value;
  return v;
}

// One reading of every sensor a NAO has.
struct SensorFrame {
  double time_s = 0.0;         // backend clock
  std::uint64_t sequence = 0;  // the backend's frame counter: +1 per new reading, never reused
  double age_s = 0.0;          // time from the measurement to this read (link and queue delay)
  JointVector q_rad{};         // measured joint angles
  bool has_qdot = false;       // joint velocities only if the backend measures them
  JointVector qdot_rad_s{};    // valid iff has_qdot
  Eigen::Vector3d gyro_T_rad_s = Eigen::Vector3d::Zero();  // torso angular rate, torso frame
  Eigen::Vector3d accel_T_m_s2 = Eigen::Vector3d::Zero();  // specific force, torso frame
                                                           // (+9.81 on z when upright)
  double roll_rad = 0.0;  // torso attitude (on-board filter on the NAO)
  double pitch_rad = 0.0;
  bool has_yaw = false;                  // yaw needs the extra IMU (paper §IV-B)
  double yaw_rad = 0.0;                  // valid iff has_yaw
  std::array<double, kNumFsrs> fsr_N{};  // normal force per FSR
};

// What the controller asks of the joints. Position control is what every backend has;
// velocity targets are a hint that backends may ignore (the NAO API has none, paper §V-C).
struct JointCommand {
  JointVector q_target_rad{};
  bool has_qdot_target = false;
  JointVector qdot_target_rad_s{};
  JointVector stiffness = FilledJointVector(1.0);  // 0 (limp) … 1 (full torque), NAOqi's meaning
};

struct Capabilities {
  bool has_joint_velocities = false;
  bool has_yaw = false;
  bool has_ground_truth = false;
  bool can_push = false;  // the backend can apply a simulated push
  double control_period_s = 0.001;
};

// Exact state that only simulated backends know (the paper's "perfect knowledge", Table I).
struct GroundTruth {
  Eigen::Vector3d p_W_torso = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_W_torso = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W_torso = Eigen::Vector3d::Zero();      // linear velocity, world frame
  Eigen::Vector3d omega_W_torso = Eigen::Vector3d::Zero();  // angular velocity, world frame
  JointVector qdot_rad_s{};
};

// The outcome of one sensor read. A simulated robot always delivers; a robot behind a link
// reports kLinkLost when no new frame arrived within its timeout (the frame then keeps the last
// reading, with its old sequence number and a growing age_s). The control loop reacts: an event,
// the controller disabled, the robot's safe state.
enum class SensorRead { kFresh, kLinkLost };

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  // Fills `out` with the newest reading (sequence, age_s included); never allocates. Returns
  // kLinkLost instead when the robot cannot be read.
  [[nodiscard]] virtual SensorRead ReadSensors(SensorFrame& out) = 0;
  // Sends a command; the backend clamps to its joint position and speed limits.
  virtual void WriteCommand(const JointCommand& command) = 0;
  virtual Capabilities GetCapabilities() const = 0;
  // Fills `out` and returns true only on backends that know the exact state.
  virtual bool ReadGroundTruth(GroundTruth& /*out*/) { return false; }
};

}  // namespace safefall
