// SwingLegTask: executes a SupportPlan's leg motion with the solver's shared-joint IK (paper
// §IV-A, Eq. 5–8): lift the swing foot straight up (lift_*, not re-planted) or swing it along a
// raised, smoothed path to the planned landing pose, flat on the floor with the planned yaw
// (step_*). Targets are world poses, re-expressed each tick in the (possibly tilting) stance
// ankle frame S; the body task keeps the torso where it was relative to the stance foot.
//
// Reads:   RobotState (foot poses), the plan. Writes: the leg joints of the command.
// Params:  SwingLegTaskConfig.
#pragma once

#include <Eigen/Geometry>

#include "controller/estimation/robot_state.h"
#include "controller/fall/support_planner.h"
#include "controller/fall/swing_reaction.h"
#include "controller/solver/inverse_kinematics.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

struct SwingLegTaskConfig {
  double lift_height_m = 0.04;      // lift_*: how far the foot is raised
  double lift_time_s = 0.12;        // lift_*: ramp time (the servos' speed limit also applies)
  double step_clearance_m = 0.025;  // step_*: apex height of the swing above the straight path
  double press_depth_m = 0.005;  // step_*: landing target this far below the floor (firm contact)
  InverseKinematicsConfig ik = [] {
    InverseKinematicsConfig c;
    c.max_iterations = 6;         // warm-started every tick
    c.min_error_decrease = 0.01;  // a target out of reach (pressing into the floor): stop
    c.epsilon = 0.1;              // Eq. 5: the step wins over the body placement
    return c;
  }();
};

class SwingLegTask {
 public:
  SwingLegTask(const RobotModel& model, const SwingLegTaskConfig& config = {})
      : model_(&model), config_(config) {}
  bool active() const { return active_; }
  Side stance() const { return stance_; }
  // Starts the plan's leg motion at time t_s (no-op for kNone).
  void Start(const SupportPlan& plan, const RobotState& state, const JointVector& q_cmd_rad,
             SolverData& data, double t_s);
  void Stop() { active_ = false; }
  // Whether the IK also holds the torso where it was relative to the stance foot (default); off
  // while another task (ComShiftTask) moves the body in this task's null space.
  void set_control_body(bool on) { control_body_ = on; }
  // Writes the leg joints of q_cmd_rad for time t_s. Returns the IK result.
  InverseKinematicsResult Update(const RobotState& state, double t_s, SolverData& data,
                                 JointVector& q_cmd_rad);
  // The primary-task Jacobian (6 × 23): swing ankle relative to stance ankle, in S, zero outside
  // the legs. Needs `data` at the configuration of interest.
  Eigen::Matrix<double, 6, kNumCoords> TaskJacobian(const SolverData& data) const;
  // Swing ankle target in the world at time t_s.
  Eigen::Isometry3d Target_W(double t_s) const;
  // What lifting `swing` moves, relative to the stance foot: this task's IK run from q_cmd_rad
  // to the lifted foot (lift_height_m up in the world, the torso position held in the stance
  // foot) over `iterations`, each body's displacement summed into an InternalMotion about the
  // stance ankle (world axes). The DLS solution rolls the pelvis (both HipRolls) as it bends the
  // swing leg (docs/controller.md *Lift reaction*). `iterations` is a cap (the IK stops at its
  // tolerance; a 4 cm lift from standing converges in 3). Leaves `data` at the lifted pose
  // (KinematicsDetail::kFramesAndCom). Invalid (no motion) for a tree of more than 64 bodies
  // (the NAO model has 25).
  InternalMotion LiftMotion(const RobotState& state, const JointVector& q_cmd_rad, Side swing,
                            SolverData& data, int iterations) const;
  // The motion from q0_rad to q1_rad relative to the `stance` foot at X_W_stance, as an
  // InternalMotion about that ankle (world axes). Leaves `data` at q1_rad (kFramesAndCom).
  static InternalMotion MotionBetween(const RobotModel& model, SolverData& data,
                                      const JointVector& q0_rad, const JointVector& q1_rad,
                                      Side stance, const Eigen::Isometry3d& X_W_stance);

 private:
  const RobotModel* model_;
  SwingLegTaskConfig config_;
  bool active_ = false;
  bool step_ = false;
  bool control_body_ = true;
  Side stance_ = Side::kLeft;
  double t0_s_ = 0.0, duration_s_ = 0.0;
  Eigen::Isometry3d X_W_swing0_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_W_goal_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_S_torso_ = Eigen::Isometry3d::Identity();
};

}  // namespace safefall
