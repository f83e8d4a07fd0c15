// GyroYaw: the torso's yaw ψ for a robot whose IMU gives roll and pitch only (the NAO's attitude
// filter; the paper added an IMU for yaw, §IV-B). Without it the estimate's frame turns with the
// torso, and the robot turns a lot while it falls: in the lift-right fall the stance foot itself
// pivots ≈ 47° on a sole corner and the torso ≈ 55°, so neither a frame fixed to the stance foot
// nor a yaw-free frame is the robot's initial feet frame the simulator's trials are measured in.
//
//   * Kinematic while a loaded foot is flat on the floor: a flat loaded foot does not turn, so
//     ψ = ψ_F − yaw of the foot seen in the torso's level frame, ψ_F that foot's world yaw frozen
//     when it became the flat anchor. No gyro drift accumulates while the robot stands.
//   * Else integrated from the gyro (trapezoidal) as the ZYX Euler yaw rate
//     ψ̇ = (ω_y sin φ + ω_z cos φ) / cos θ (body rates ω, roll φ, pitch θ): the world-z rate
//     alone misses φ̇ sin θ, large in a forward fall.
//
// The first update with a flat foot puts the world x axis along that foot (the initial feet
// frame, in which the stand pose's torso faces x); without one the start is ψ = 0.
//
// Reads: gyro, roll, pitch, the flat anchor foot's level-frame yaw. Writes: ψ [rad].
#pragma once

#include <Eigen/Core>

namespace safefall {

struct GyroYawConfig {
  double min_cos_pitch = 0.1;  // ψ̇'s 1/cos θ is bounded here (pitch ≤ 84°)
};

class GyroYaw {
 public:
  explicit GyroYaw(const GyroYawConfig& config = {}) : config_(config) {}

  // Starts over; the next Update is a first one.
  void Reset();
  // One tick, dt_s after the previous one. flat_foot: the index of the loaded foot that is flat
  // on the floor (−1: none), foot_yaw_level_rad its yaw in the torso's level frame (Ry(θ) Rx(φ)).
  double Update(double dt_s, const Eigen::Vector3d& gyro_T_rad_s, double roll_rad, double pitch_rad,
                int flat_foot, double foot_yaw_level_rad);
  double yaw_rad() const { return yaw_rad_; }

 private:
  GyroYawConfig config_;
  bool first_ = true;
  double yaw_rad_ = 0.0;
  double last_rate_rad_s_ = 0.0;
  int held_foot_ = -1;
  double foot_yaw_W_rad_ = 0.0;
};

}  // namespace safefall
