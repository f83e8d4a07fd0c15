// SimRobot: the MuJoCo backend of RobotInterface. Turns the world's state into the sensors a NAO
// has (joint encoders, IMU, 8 FSRs) with the profile's noise, and turns JointCommands into
// position-actuator targets with the NAO's joint speed limits, joint ranges and the profile's
// command latency. Stiffness s scales the servo's error (and so its torque): ctrl = q + s·(q* − q);
// the profile's torque_scale caps the torque at that fraction of the stall torque.
//
// Reads: MujocoWorld data. Writes: MujocoWorld ctrl. Params: Profile, seed (noise).
#pragma once

#include <array>
#include <random>

#include "controller/profile.h"
#include "controller/robot_interface.h"
#include "server/sim/mujoco_world.h"

namespace safefall {

class SimRobot final : public RobotInterface {
 public:
  SimRobot(MujocoWorld& world, const Profile& profile, std::uint64_t seed);

  [[nodiscard]] SensorRead ReadSensors(SensorFrame& out) override;
  void WriteCommand(const JointCommand& command) override;
  Capabilities GetCapabilities() const override;
  bool ReadGroundTruth(GroundTruth& out) override;

  // Re-seeds the noise and forgets pending commands; the rate limiter restarts from `q_rad`.
  void Reset(std::uint64_t seed, const JointVector& q_rad);
  // Moves due commands to the actuators; called once per physics step by the simulation.
  void ApplyDueCommands();
  // The rate-limited position target currently at the actuators.
  const JointVector& applied_target_rad() const { return applied_target_rad_; }

 private:
  struct Pending {
    double due_s = 0.0;
    JointCommand command;
  };
  static constexpr int kMaxPending = 64;

  void Actuate(const JointCommand& command);

  MujocoWorld& world_;
  Profile profile_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  double Noise(double sigma);  // sigma · N(0, 1), or 0 without a draw when sigma is 0
  std::array<Pending, kMaxPending> pending_{};
  int pending_head_ = 0, pending_count_ = 0;
  JointVector applied_target_rad_{};
  JointVector stiffness_{};
  double yaw_bias_rad_ = 0.0;
  std::uint64_t sequence_ = 0;
};

}  // namespace safefall
