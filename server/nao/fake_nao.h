// The fake NAO (`safefall fake-nao`): a real emulator of the robot's low-level interface, not a
// mock. MuJoCo steps the NAO at 1 kHz in real time; every robot cycle the fake NAO writes one
// sensor message in the robot's own format to the client of a Unix stream socket and applies the
// client's commands through the position servos (SimRobot: joint ranges, motor speed limits,
// stiffness-scaled servo error).
//
//   lola mode (V6): LoLA's MessagePack map every 12 ms (83 Hz), LoLA key names and joint order,
//                   raw units (FSR in kg with noise, Angles without yaw, V6 axis conventions).
//   dcm mode  (V5): a DCM-style key/value map every 10 ms ({"dcm_time_ms", "memory"}) with the
//                   ALMemory key names; commands as {"set": [[key, value, time_ms], ...]}.
//
// A control channel (newline-delimited JSON over loopback TCP) lets tests and demos push the
// robot (it is a simulation), inject faults (late / dropped cycles, frozen sensors, a stall,
// a link cut, hot joints, the chest button), reset it and read its ground truth.
// docs/nao.md *The fake NAO* lists the requests.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "controller/profile.h"
#include "server/common/build_paths.h"

namespace safefall {

struct FakeNaoOptions {
  enum class Mode { kLola, kDcm };
  Mode mode = Mode::kLola;
  std::string model_dir = DefaultModelDir();
  std::string socket_path = "/tmp/safefall-fake-nao";  // the robot's is /tmp/robocup
  std::string control_host = "127.0.0.1";
  std::uint16_t control_port = 0;  // 0: any free port (printed)
  std::string pose = "stand";
  std::uint64_t seed = 1;
  double fsr_noise_N = 0.1;
  double imu_angle_noise_rad = 0.002;
  double joint_angle_noise_rad = 0.0017;
  // The real NAO's sole is the curved one (Table I); rectangular: the box the controller assumes.
  FootShape foot_shape = FootShape::kCurved;
  std::string body_id = "FAKE-NAO-0001";
  // Lockstep (tests on a loaded machine): after each sensor message wait for the client's reply
  // (at most lockstep_timeout_s) before stepping on, so that a slow machine slows the emulated
  // robot down instead of making its cycles late. Off: real time, like the robot.
  bool lockstep = false;
  double lockstep_timeout_s = 0.2;
};

class FakeNao {
 public:
  // Loads the model and opens both sockets; nullptr with *error on failure.
  static std::unique_ptr<FakeNao> Create(const FakeNaoOptions& options, std::string* error);
  ~FakeNao();
  FakeNao(const FakeNao&) = delete;
  FakeNao& operator=(const FakeNao&) = delete;

  // Runs the robot in real time until `stop` turns true (checked every cycle).
  void Run(const std::atomic<bool>& stop);
  std::uint16_t control_port() const;
  const std::string& socket_path() const;
  double cycle_period_s() const;

  struct Impl;

 private:
  explicit FakeNao(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace safefall
