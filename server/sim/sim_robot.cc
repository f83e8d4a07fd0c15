#include "server/sim/sim_robot.h"

#include <algorithm>
#include <cmath>

#include "controller/joint_speed_limits.h"

namespace safefall {

SimRobot::SimRobot(MujocoWorld& world, const Profile& profile, std::uint64_t seed)
    : world_(world), profile_(profile), rng_(seed) {
  stiffness_.fill(1.0);
}

void SimRobot::Reset(std::uint64_t seed, const JointVector& q_rad) {
  rng_.seed(seed);
  pending_head_ = pending_count_ = 0;
  applied_target_rad_ = q_rad;
  stiffness_.fill(1.0);
  yaw_bias_rad_ = 0.0;
  sequence_ = 0;
}

Capabilities SimRobot::GetCapabilities() const {
  Capabilities c;
  c.has_joint_velocities = profile_.joint_velocities;
  c.has_yaw = profile_.has_yaw;
  c.has_ground_truth = profile_.ground_truth_pose;
  c.can_push = true;
  c.control_period_s = profile_.control_period_s;
  return c;
}

double SimRobot::Noise(double sigma) {
  // No draw for a noise-free channel (the ideal profile reads 34 channels per tick).
  return sigma > 0.0 ? sigma * unit_normal_(rng_) : 0.0;
}

SensorRead SimRobot::ReadSensors(SensorFrame& out) {
  const SceneModel& scene = world_.scene();
  const mjData* d = world_.data();
  out.time_s = d->time;
  out.sequence = ++sequence_;
  out.age_s = 0.0;  // read straight from the physics state
  out.has_qdot = profile_.joint_velocities;
  for (int j = 0; j < kNumJoints; ++j) {
    out.q_rad[j] = d->qpos[scene.joint_qpos[j]] + Noise(profile_.joint_angle_noise_rad);
    out.qdot_rad_s[j] = out.has_qdot ? d->qvel[scene.joint_dof[j]] : 0.0;
  }
  for (int i = 0; i < 3; ++i) {
    out.accel_T_m_s2[i] = d->sensordata[scene.accel_adr + i];
    out.gyro_T_rad_s[i] = d->sensordata[scene.gyro_adr + i];
  }
  // Torso attitude as the on-board filter reports it: roll about x, pitch about y (ZYX Euler).
  const mjtNum* q = d->xquat + 4 * scene.torso_body;
  const Eigen::Quaterniond R(q[0], q[1], q[2], q[3]);
  const Eigen::Matrix3d M = R.toRotationMatrix();
  out.roll_rad = std::atan2(M(2, 1), M(2, 2)) + Noise(profile_.imu_angle_noise_rad);
  out.pitch_rad = std::asin(std::clamp(-M(2, 0), -1.0, 1.0)) + Noise(profile_.imu_angle_noise_rad);
  out.has_yaw = profile_.has_yaw;
  yaw_bias_rad_ += profile_.yaw_drift_rad_s * profile_.control_period_s;
  out.yaw_rad = out.has_yaw ? std::atan2(M(1, 0), M(0, 0)) + yaw_bias_rad_ : 0.0;
  for (int f = 0; f < kNumFsrs; ++f) {
    out.fsr_N[f] = std::max(0.0, d->sensordata[scene.fsr_adr[f]] + Noise(profile_.fsr_noise_N));
  }
  return SensorRead::kFresh;  // the simulator never loses its robot
}

bool SimRobot::ReadGroundTruth(GroundTruth& out) {
  if (!profile_.ground_truth_pose) return false;
  const SceneModel& scene = world_.scene();
  const mjModel* m = world_.model();
  const mjData* d = world_.data();
  const int b = scene.torso_body;
  out.p_W_torso = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b);
  const mjtNum* q = d->xquat + 4 * b;
  out.R_W_torso = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_XBODY, b, vel, 0);  // world frame, at the torso origin
  out.omega_W_torso = Eigen::Vector3d(vel[0], vel[1], vel[2]);
  out.v_W_torso = Eigen::Vector3d(vel[3], vel[4], vel[5]);
  for (int j = 0; j < kNumJoints; ++j) out.qdot_rad_s[j] = d->qvel[scene.joint_dof[j]];
  return true;
}

void SimRobot::WriteCommand(const JointCommand& command) {
  const double due_s = world_.time_s() + profile_.command_latency_s;
  if (pending_count_ == kMaxPending) {  // latency longer than the buffer: drop the oldest
    pending_head_ = (pending_head_ + 1) % kMaxPending;
    --pending_count_;
  }
  Pending& slot = pending_[(pending_head_ + pending_count_) % kMaxPending];
  slot.due_s = due_s;
  slot.command = command;
  ++pending_count_;
  ApplyDueCommands();
}

void SimRobot::ApplyDueCommands() {
  constexpr double kTimeEpsilon_s = 1e-9;
  while (pending_count_ > 0 && pending_[pending_head_].due_s <= world_.time_s() + kTimeEpsilon_s) {
    Actuate(pending_[pending_head_].command);
    pending_head_ = (pending_head_ + 1) % kMaxPending;
    --pending_count_;
  }
  // The servo law, every physics step (q moves under the servo, the target does not).
  const SceneModel& scene = world_.scene();
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  for (int j = 0; j < kNumJoints; ++j) {
    const int a = scene.actuator[j];
    if (a < 0) continue;
    const double q = d->qpos[scene.joint_qpos[j]];
    d->ctrl[a] = q + stiffness_[j] * (applied_target_rad_[j] - q);
    // Profile::torque_scale: the servo reaches only that fraction of its stall torque, i.e. the
    // position error it acts on is capped at scale · forcerange / kp (a full scale changes
    // nothing: the actuator's own force range is the limit then).
    const double stall_Nm =
        std::max(-m->actuator_forcerange[2 * a], m->actuator_forcerange[2 * a + 1]);
    const double kp = m->actuator_gainprm[a * mjNGAIN];
    if (profile_.torque_scale < 1.0 && stall_Nm > 0.0 && kp > 0.0) {
      const double max_error_rad = profile_.torque_scale * stall_Nm / kp;
      d->ctrl[a] = q + std::clamp(d->ctrl[a] - q, -max_error_rad, max_error_rad);
    }
    if (m->actuator_ctrllimited[a]) {
      d->ctrl[a] =
          std::clamp(d->ctrl[a], m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
    }
  }
}

void SimRobot::Actuate(const JointCommand& command) {
  // The NAO's servos cannot move faster than the motors' no-load speed: limit the step of the
  // target per control period (models/nao/SOURCES.md *Actuators*). LHipYawPitch drives both hips.
  const SceneModel& scene = world_.scene();
  const mjModel* m = world_.model();
  const double period_s = profile_.control_period_s;
  for (int j = 0; j < kNumJoints; ++j) {
    const int a = scene.actuator[j];
    if (a < 0) continue;
    double target = command.q_target_rad[j];
    if (!std::isfinite(target)) continue;
    if (m->actuator_ctrllimited[a]) {
      target = std::clamp(target, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
    }
    const double max_step = kJointMaxSpeed_rad_s[j] * period_s;
    applied_target_rad_[j] += std::clamp(target - applied_target_rad_[j], -max_step, max_step);
    stiffness_[j] = std::clamp(command.stiffness[j], 0.0, 1.0);
  }
  applied_target_rad_[kRHipYawPitch] = applied_target_rad_[kLHipYawPitch];
}

}  // namespace safefall
