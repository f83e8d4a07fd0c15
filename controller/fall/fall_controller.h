// FallController: the paper's direction-changing fall controller behind RobotInterface.
// Each tick: estimate → detect → predict → plan → execute, at the backend's control period.
//
// Reads: SensorFrame (+ GroundTruth where the profile allows it), through its Estimator.
// Writes: JointCommand. Params: FallControllerConfig (API /controller), avoid-objects (API
// /objects), FallControllerParams. Reconfiguration never disturbs an action in progress: the
// config applies at once (it is read at the trigger), new params when balancing again.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controller/estimation/estimator.h"
#include "controller/estimation/make_estimator.h"
#include "controller/estimation/robot_state.h"
#include "controller/fall/avoid_object.h"
#include "controller/fall/com_shift_task.h"
#include "controller/fall/fall_config.h"
#include "controller/fall/fall_detector.h"
#include "controller/fall/fall_outcome.h"
#include "controller/fall/fall_predictor.h"
#include "controller/fall/inertia_shaper.h"
#include "controller/fall/support_planner.h"
#include "controller/fall/swing_leg_task.h"
#include "controller/robot_interface.h"

namespace safefall {

// Tuning of every component (defaults are the documented values, docs/controller.md). The
// user-facing switches stay in FallControllerConfig (API); trigger_lean_deg there overrides
// detector.trigger_lean_rad.
struct FallControllerParams {
  FallDetectorConfig detector;
  FallPredictorConfig predictor;
  SupportPlannerConfig planner;
  SwingLegTaskConfig swing;
  InertiaShaperConfig shaper;
  ComShiftTaskConfig com_shift;
  // Fill ShapingProbe's CoM fields (CoM, target, asked and achieved velocity, from
  // ComShiftTask::Rates' trace) — diagnostics only (bench/shaping_probe).
  bool record_shaping_probe = false;
  // Inertia shaping runs as the CoM shift (ComShiftTask) toward the target pivot and/or the
  // inertia task (InertiaShaper) in the primary task's null space.
  bool shaping_com_shift = true;
  // A lift's prediction includes the reaction to its own motion (SwingLegTask::LiftMotion, the
  // swing IK solved over this many iterations at the trigger).
  bool predict_lift_motion = true;
  int lift_ik_iterations = 6;
  bool shaping_inertia = true;
  // Without a swing, the stance ankle's pitch servo is driven this far toe-up past the measured
  // angle (beyond its torque limit, kp · 0.1 rad) to put the CoP at the heel when the target is
  // ahead of the CoM's fall direction: the x (forward, in the foot's yaw frame G) of the unit
  // vector toward the target minus that of the CoM's velocity above shaping_ankle_min_ahead
  // (offset 0: off). docs/controller.md *What limits single-support shaping*.
  double shaping_ankle_offset_rad = 0.3;
  double shaping_ankle_min_ahead = 0.34;                         // difference of unit-vector x in G
  double fallen_com_height_fraction = kFallenComHeightFraction;  // fallen: CoM below this × rest
  double fallen_lean_rad = 1.2;      // … or the torso leaning more than this
  double catch_height_m = 0.035;     // an unloaded sole this low catches a tilt (trigger check)
  double rest_com_speed_m_s = 0.03;  // CoM slower than this while balancing: "at rest"
};

// What the CoM shift did on the last acting tick (diagnostics: bench/shaping_probe.cc, the
// measurement of docs/controller.md *What limits single-support shaping*). Frame G/A as in
// ComShiftTask; `active` false (and the rest at their defaults) before shaping acts. The CoM
// fields (target, com_cmd, v_d, v_achieved) only with FallControllerParams::record_shaping_probe.
struct ShapingProbe {
  bool active = false;
  Side stance = Side::kLeft;
  Eigen::Isometry3d X_W_frame = Eigen::Isometry3d::Identity();  // the target frame at the trigger
  ComShiftFeature feature;                           // in the target frame (G, or A with a swing)
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // the shift's target, same frame
  // The CoM the shift plans from: at the commanded angles, the stance ankle at its measured
  // angle while the ankle rule drives it past (FallControllerParams::shaping_ankle_offset_rad).
  Eigen::Vector2d com_cmd = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_d = Eigen::Vector2d::Zero();  // asked CoM velocity (after the cap) [m/s]
  double shift_scale = 1.0;                       // SpeedScale applied to the shift's rates
  double inertia_scale = 1.0;                     // SpeedScale applied to the inertia task's rates
  // The shift's rates before scaling, as the CoM velocity they give (J_c q̇) [m/s]: the IK's
  // residual is |v_d − achieved|.
  Eigen::Vector2d v_achieved = Eigen::Vector2d::Zero();
  JointVector q_cmd_rad{};  // the command after the speed limits and ranges
};

class FallController {
 public:
  // Builds the robot model from the MJCF (models/nao/nao.xml) and the estimator `kind` on it.
  // nullptr + *error on failure.
  static std::unique_ptr<FallController> Create(const std::string& robot_mjcf_path,
                                                std::string* error,
                                                EstimatorKind kind = EstimatorKind::kOracle);
  ~FallController();

  // Takes effect at the next Reset.
  void SetEstimator(std::unique_ptr<Estimator> estimator);
  std::shared_ptr<const RobotModel> model() const;
  void SetConfig(const FallControllerConfig& config);
  void SetParams(const FallControllerParams& params);
  const FallControllerParams& params() const;
  // The plan chosen at the trigger (action kNone before any trigger).
  const SupportPlan& plan() const;
  void SetObjects(const std::vector<AvoidObject>& objects);
  // Starts over in `balancing`, holding the pose `q_hold_rad`.
  void Reset(const SensorFrame& sensors, const GroundTruth* truth, const JointVector& q_hold_rad);
  // One control tick. `truth` is null when the profile gives no ground truth.
  void Update(const SensorFrame& sensors, const GroundTruth* truth, JointCommand& out);

  const FallStatus& status() const;
  const RobotState& state() const;
  const ShapingProbe& shaping_probe() const;

  struct Impl;

 private:
  explicit FallController(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace safefall
