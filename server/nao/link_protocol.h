// The server <-> bridge link (docs/nao.md *Link protocol*): one TCP connection (TCP_NODELAY),
// frames = 4-byte big-endian payload length + one MessagePack map. The bridge on the robot speaks
// first (hello), then sends one sensor frame per robot cycle; the server answers each sensor frame
// with at most one command frame naming the sensor sequence number it answers, or a heartbeat.
// Everything on the link is SI and REP-103 (x forward, y left, z up); joint arrays are in LoLA's
// 25-joint order (kLinkJointNames), converted by the bridge from the robot's own formats.
//
// This file: the messages as plain structs, their encoding/decoding with validation (every refusal
// has a reason), and the stream framer. No sockets here.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/robot_interface.h"

namespace safefall::link {

inline constexpr int kProtocolVersion = 1;
inline constexpr std::size_t kMaxFrameBytes = 16 * 1024;  // a sensor frame is ≈ 1.5 kB
inline constexpr int kNumLinkJoints = 25;
inline constexpr int kNumLinkFsrs = 8;

// LoLA's joint order (V6): no RHipYawPitch (same motor as LHipYawPitch), hands last.
inline constexpr std::array<std::string_view, kNumLinkJoints> kLinkJointNames = {
    "HeadYaw",    "HeadPitch",   "LShoulderPitch", "LShoulderRoll",  "LElbowYaw",
    "LElbowRoll", "LWristYaw",   "LHipYawPitch",   "LHipRoll",       "LHipPitch",
    "LKneePitch", "LAnklePitch", "LAnkleRoll",     "RHipRoll",       "RHipPitch",
    "RKneePitch", "RAnklePitch", "RAnkleRoll",     "RShoulderPitch", "RShoulderRoll",
    "RElbowYaw",  "RElbowRoll",  "RWristYaw",      "LHand",          "RHand"};

// Link index -> controller JointId (-1: a hand, not simulated or controlled).
int JointOfLinkIndex(int link_index);
// Controller JointId -> link index (RHipYawPitch maps to LHipYawPitch's slot).
int LinkIndexOfJoint(int joint);

using LinkJoints = std::array<double, kNumLinkJoints>;

enum class RobotKind { kV5, kV6 };
std::string_view RobotKindName(RobotKind kind);

struct Hello {
  int version = kProtocolVersion;
  std::string role = "bridge";  // "bridge" (robot side) or "server"
  RobotKind robot = RobotKind::kV6;
  std::string body_id;
  std::vector<std::string> joints;  // must equal kLinkJointNames on a bridge hello
  double cycle_period_s = 0.012;
  std::vector<std::string> capabilities;  // e.g. "lola", "dcm", "push" (a simulated robot)
  std::string software;                   // free text: bridge or server version
};

// Safety state the bridge reports (docs/nao.md *Bridge safety*).
enum class SafetyState { kActive, kHold, kLimp, kSitting, kOff, kEstop };
std::string_view SafetyStateName(SafetyState state);
std::optional<SafetyState> SafetyStateFromName(std::string_view name);

struct SensorMsg {
  std::uint64_t seq = 0;   // strictly increasing per connection
  double t_robot_s = 0.0;  // robot clock, monotonic
  LinkJoints q_rad{};
  LinkJoints stiffness{};
  LinkJoints current_A{};
  LinkJoints temperature_C{};
  std::array<int, kNumLinkJoints> status{};  // 0 ok, 1 hot, 2 very hot, 3 critical
  Eigen::Vector3d gyro_T_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_T_m_s2 = Eigen::Vector3d::Zero();  // +9.81 on z when upright
  double roll_rad = 0.0, pitch_rad = 0.0;
  std::array<double, kNumLinkFsrs> fsr_N{};
  double battery_charge = 0.0;  // 0..1
  double battery_current_A = 0.0;
  double battery_temperature_C = 0.0;
  bool chest_button = false;
  SafetyState safety = SafetyState::kActive;
  std::uint64_t last_command_seq = 0;  // newest command the bridge applied (0: none yet)
  std::uint64_t refused_commands = 0;  // commands the bridge refused so far
};

struct CommandMsg {
  std::uint64_t seq = 0;      // strictly increasing per connection (replays are refused)
  std::uint64_t answers = 0;  // the sensor frame it was computed from
  LinkJoints q_rad{};
  LinkJoints stiffness{};
  bool estop = false;  // cut stiffness now, latched until rearm
  bool rearm = false;  // leave a latched safe state (e-stop, limp, sit-down): an explicit reset
};

struct Heartbeat {
  double t_s = 0.0;  // sender's clock
};

enum class MsgType { kHello, kSensor, kCommand, kHeartbeat };

struct Message {
  MsgType type = MsgType::kHeartbeat;
  Hello hello;
  SensorMsg sensor;
  CommandMsg command;
  Heartbeat heartbeat;
};

// Encodes one message as a complete frame (length prefix + MessagePack).
std::vector<std::uint8_t> EncodeFrame(const Message& message);
std::vector<std::uint8_t> EncodeHello(const Hello& hello);
std::vector<std::uint8_t> EncodeSensor(const SensorMsg& sensor);
std::vector<std::uint8_t> EncodeCommand(const CommandMsg& command);
std::vector<std::uint8_t> EncodeHeartbeat(const Heartbeat& heartbeat);

// Decodes one payload (without the length prefix). On failure returns false and names the reason
// ("malformed: ...", field names included); `out` is then unspecified and must not be applied.
[[nodiscard]] bool DecodePayload(const std::uint8_t* data, std::size_t size, Message* out,
                                 std::string* reason);

// Reassembles frames from a byte stream. Push bytes in, pop complete payloads out. A length
// beyond kMaxFrameBytes (or zero) is unrecoverable (the stream has lost its framing): Broken()
// turns true, with the reason, and the connection must be closed.
class FrameReader {
 public:
  explicit FrameReader(std::size_t max_frame_bytes = kMaxFrameBytes) : max_(max_frame_bytes) {}
  void Append(const std::uint8_t* data, std::size_t size);
  // Moves the next complete payload into `payload`; false if none is complete yet (or broken).
  bool Next(std::vector<std::uint8_t>* payload);
  bool Broken() const { return !broken_reason_.empty(); }
  const std::string& broken_reason() const { return broken_reason_; }
  void Clear();

 private:
  std::size_t max_;
  std::vector<std::uint8_t> buffer_;
  std::size_t read_pos_ = 0;
  std::string broken_reason_;
};

// Why frames were refused (counted per connection; reported in the API's link health).
struct RefusalCounts {
  std::uint64_t malformed = 0;
  std::uint64_t oversized = 0;
  std::uint64_t out_of_order = 0;  // sequence number not above the last accepted (replay)
  std::uint64_t stale = 0;         // arrived later than the staleness bound
  std::uint64_t unexpected = 0;    // a valid message of the wrong kind at this point
  std::uint64_t total() const { return malformed + oversized + out_of_order + stale + unexpected; }
};

// Server-side acceptance of sensor frames: sequence numbers strictly increasing, robot time not
// going back, and "stale" = the frame's transit delay (local receive time − robot time, relative
// to the smallest seen) exceeds `stale_after_s`. Returns false with the reason and counts it.
class SensorGate {
 public:
  explicit SensorGate(double stale_after_s = 0.05) : stale_after_s_(stale_after_s) {}
  [[nodiscard]] bool Accept(const SensorMsg& frame, double t_local_s, std::string* reason);
  void Reset();
  const RefusalCounts& refusals() const { return refusals_; }
  RefusalCounts& refusals() { return refusals_; }
  // Smallest (local − robot) offset so far: robot time t maps to local time t + offset.
  double clock_offset_s() const { return min_offset_s_; }
  bool has_frame() const { return has_frame_; }

 private:
  double stale_after_s_;
  bool has_frame_ = false;
  std::uint64_t last_seq_ = 0;
  double last_t_robot_s_ = 0.0;
  double min_offset_s_ = 0.0;
  RefusalCounts refusals_;
};

// Conversions between the link's 25 LoLA joints and the controller's 24 (JointVector).
void LinkToJointVector(const LinkJoints& link, JointVector* out);
void JointVectorToLink(const JointVector& joints, double hand_value, LinkJoints* out);
// A sensor frame as the controller reads it (SI, REP-103 already; FSR in N).
void ToSensorFrame(const SensorMsg& msg, SensorFrame* out);

}  // namespace safefall::link
