// FallController: the state machine balancing → falling → acting → fallen (paper §II, §V).
//   balancing: hold the reset pose; the Estimator fills RobotState; the FallDetector watches.
//   falling:   the tick the fall became certain: predict the default fall (FallPredictor), plan
//              the support action (SupportPlanner), publish the predictions; with an action
//              the same tick goes on to acting (its first command), else the phase stays.
//   acting:    execute the swing-leg task (SwingLegTask, IK Eq. 5–8) and/or inertia shaping
//              (InertiaShaper, J_I Eq. 9) in the null space of the swing-leg task, rate-limited
//              to the joint speed limits at the control period.
//   fallen:    the CoM is down (or the torso lies): hold the last command.
#include "controller/fall/fall_controller.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "controller/fall/predictor_input.h"
#include "controller/heading.h"
#include "controller/solver/inertia.h"
#include "controller/solver/inverse_kinematics.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"
#include "controller/solver/support_polygon.h"

namespace safefall {

struct FallController::Impl {
  Impl(std::shared_ptr<const RobotModel> m, EstimatorKind kind)
      : model(std::move(m)),
        estimator(MakeEstimator(kind, model)),
        data(*model),
        predictor(params.predictor),
        planner(*model, predictor, params.planner),
        swing(*model, params.swing),
        shaper(*model, params.shaper),
        com_shift(*model, params.com_shift) {}

  // The stateless part of the configuration: safe at any time.
  void ApplyDetectorConfig() {
    FallDetectorConfig d = params.detector;
    d.trigger_lean_rad = config.trigger_lean_deg / kDegPerRad;
    detector.SetConfig(d);
  }
  // The parts built from params; replacing them mid-action would stop the swing (issue 12,
  // defect 1), so it happens only while balancing.
  void Rebuild() {
    ApplyDetectorConfig();
    rebuild_pending = false;
    predictor = FallPredictor(params.predictor);
    planner = SupportPlanner(*model, predictor, params.planner);
    swing = SwingLegTask(*model, params.swing);
    shaper = InertiaShaper(*model, params.shaper);
    com_shift = ComShiftTask(*model, params.com_shift);
  }

  SupportPolygon CurrentPolygon() const {
    SupportPolygon p;
    (void)p.SetConvexHull(std::span<const Eigen::Vector2d>(
        state.support_polygon_W.data(), static_cast<std::size_t>(state.support_polygon_size)));
    return p;
  }

  SupportPolygon CatchPolygon() const {
    std::array<Eigen::Vector2d, 8> pts;
    int n = 0;
    for (int side = 0; side < 2; ++side) {
      double lowest = 1e9;
      for (const Eigen::Vector3d& c : state.sole_corners_W[side]) lowest = std::min(lowest, c.z());
      if (!state.foot_loaded[side] && lowest - params.predictor.ground_z_m > params.catch_height_m)
        continue;
      for (const Eigen::Vector3d& c : state.sole_corners_W[side]) pts[n++] = c.head<2>();
    }
    SupportPolygon p;
    (void)p.SetConvexHull(std::span<const Eigen::Vector2d>(pts.data(), n));
    return p;
  }

  // The predictor's input from the current state. The centroidal inertia is computed here (full
  // kinematics on the controller's own SolverData), not by the estimator every tick: only the
  // rare ticks that predict need it (docs/performance.md).
  FallPredictorInput PredictorInput() {
    return PredictorInputFrom(state, *model, data, p_W_com_rest, params.fallen_com_height_fraction);
  }

  // The point the fall toward `azimuth` turns about: the polygon's extreme point along f_d (the
  // mean of the vertices within 5 mm of it: an edge's midpoint, or a corner).
  Eigen::Vector3d ShapingPivot_W(const Eigen::Vector2d* polygon_W, int n,
                                 double azimuth_rad) const {
    const Eigen::Vector2d f(std::cos(azimuth_rad), std::sin(azimuth_rad));
    double best = -1e9;
    for (int i = 0; i < n; ++i) best = std::max(best, f.dot(polygon_W[i]));
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int m = 0;
    for (int i = 0; i < n; ++i) {
      if (f.dot(polygon_W[i]) > best - 0.005) {
        sum += polygon_W[i];
        ++m;
      }
    }
    const Eigen::Vector2d p = m > 0 ? Eigen::Vector2d(sum / m) : Eigen::Vector2d::Zero();
    return {p.x(), p.y(), params.predictor.ground_z_m};
  }

  // What shaping toward `azimuth` will do (the planner's shaped candidates): per stance foot,
  // the CoM shift's target (ComShiftTask) on the current polygon and on that foot's sole (a
  // swing), reached to shaping_com_gain of the way, and the inertia the inertia task reaches.
  // The shift's part against the CoM's motion (`u_W_fall`, horizontal unit) is left out: the
  // shift cannot bring a CoM back that is falling away (a backward target while falling forward
  // predicted a backward fall; the robot fell forward onto the object, Scenario.F_*).
  ShapingEffect PredictShaping(double azimuth_rad, double time_to_fall_s,
                               const Eigen::Vector2d& u_W_fall) {
    ShapingEffect e;
    e.valid = true;
    e.moves_com = params.shaping_com_shift;
    e.azimuth_rad = azimuth_rad;
    const Eigen::Matrix3d R_W_T = state.R_W_torso.toRotationMatrix();
    const double k = std::max(params.shaper.gain_1_s, 1e-3);
    const double reached = 1.0 - std::exp(-k * std::max(time_to_fall_s, 0.0));
    const double gain = params.shaping_com_shift ? params.planner.shaping_com_gain : 0.0;
    const double ground_z = params.predictor.ground_z_m;
    for (Side stance : {Side::kLeft, Side::kRight}) {
      // The ankle frame's x-y, not Act's gravity-aligned G: with G here the prediction missed
      // more (avoidance 200 cases seed 1: shaping |pred − meas| median 25.4° vs 22.2°; e4 toward
      // 0° ideal predicted 71° for a measured 61°, in A 58°).
      const Eigen::Isometry3d& X_W_A = state.X_W_foot[Index(stance)];
      const Eigen::Vector2d c_A = (X_W_A.inverse() * state.p_W_com).head<2>();
      auto Shift = [&](const Eigen::Vector2d* polygon_W, int n) {
        if (n == 0) return Eigen::Vector3d::Zero().eval();
        const ComShiftFeature f = com_shift.Feature_A(polygon_W, n, azimuth_rad, X_W_A, ground_z);
        const Eigen::Vector2d t_A = com_shift.Target_A(f, c_A);
        Eigen::Vector3d dp =
            X_W_A.linear() * Eigen::Vector3d(t_A.x() - c_A.x(), t_A.y() - c_A.y(), 0.0);
        dp.z() = 0.0;  // the fallen-height test stays on the measured CoM height
        const double against = std::min(dp.head<2>().dot(u_W_fall), 0.0);
        dp.head<2>() -= against * u_W_fall;
        return (gain * dp).eval();
      };
      e.dp_W_com[Index(stance)] = Shift(state.support_polygon_W.data(), state.support_polygon_size);
      const std::array<Eigen::Vector2d, 4> sole = CornersXY(state.sole_corners_W[Index(stance)]);
      e.dp_W_com_swing[Index(stance)] = Shift(sole.data(), 4);
    }
    const Eigen::Matrix3d I_W = RotateInertia(R_W_T, CentroidalInertia_T(data));
    e.I_W_com =
        params.shaping_inertia
            ? Eigen::Matrix3d(I_W + reached * (shaper.DesiredInertia_W(I_W, azimuth_rad) - I_W))
            : I_W;
    return e;
  }

  void OnTrigger() {
    status.trigger_time_s = state.time_s;
    const std::uint64_t runs_before = predictor.runs(), search_before = planner.search_runs();
    PlannerInput in;
    in.state = &state;
    in.predictor = PredictorInput();
    in.current = CurrentPolygon();
    in.default_prediction = predictor.Predict(in.current, in.predictor);
    in.target_heading_deg = config.target_heading_deg;
    in.objects = &objects;
    // The lifts the planner will predict without a CoM shift (PlanLift) get their own motion.
    if (params.predict_lift_motion && !(config.inertia_shaping && params.shaping_com_shift)) {
      const SupportAction a = config.support_action;
      for (Side lifted : {Side::kLeft, Side::kRight}) {
        const SupportAction lift =
            lifted == Side::kLeft ? SupportAction::kLiftLeft : SupportAction::kLiftRight;
        if (a == SupportAction::kAuto || a == lift)
          in.lift_motion[Index(lifted)] =
              swing.LiftMotion(state, q_cmd, lifted, data, params.lift_ik_iterations);
      }
    }
    EnsureKinematics(*model, data, state.q_rad, KinematicsDetail::kFull);  // the planner's input
    // Desired fall direction for inertia shaping: the target, else the safest heading.
    std::optional<double> shaping_heading = config.target_heading_deg;
    if (!shaping_heading) shaping_heading = planner.SafestHeading_deg(in);
    const bool auto_mode = config.support_action == SupportAction::kAuto;
    if (shaping_heading && (config.inertia_shaping || auto_mode)) {
      // The direction the CoM is falling in now (the default prediction's end point is no guide:
      // at a lean trigger it can predict no fall).
      const Eigen::Vector2d v = state.v_W_com.head<2>();
      const Eigen::Vector2d u =
          v.norm() > 0.01 ? Eigen::Vector2d(v.normalized()) : Eigen::Vector2d::Zero();
      in.shaping = PredictShaping(AzimuthRadFromHeadingDeg(*shaping_heading),
                                  in.default_prediction.time_to_fall_s, u);
    }
    CandidateSummaries candidates;
    plan = planner.Plan(config.support_action, in, data, config.inertia_shaping, &candidates);
    status.trigger_predictions = static_cast<int>(predictor.runs() - runs_before);
    status.trigger_search_predictions = static_cast<int>(planner.search_runs() - search_before);
    status.action_used = plan.action;
    status.default_heading_deg = in.default_prediction.heading_deg;
    status.predicted_heading_deg = plan.prediction.heading_deg;
    status.time_to_fall_s = plan.prediction.time_to_fall_s;
    status.candidate_count = 0;
    for (const PlanCandidate& c : candidates) {
      if (c.valid) status.candidates[status.candidate_count++] = c;
    }
    const bool have_objects = !objects.empty();
    status.clearance_m.reset();
    if (have_objects) status.clearance_m = plan.clearance_m;
    status.no_safe_action = have_objects && !config.target_heading_deg && plan.clearance_m < 0.0;
    shaping_azimuth.reset();
    if (shaping_heading && (plan.shaping || config.inertia_shaping)) {
      shaping_azimuth = AzimuthRadFromHeadingDeg(*shaping_heading);
      // The locked inertia about the point the fall toward the target turns about (the chosen
      // action's polygon's extreme point along f_d); its desired value is set once, from the
      // inertia and the CoM at the trigger (InertiaShaper::RatesToward).
      p_W_shaping_pivot =
          Eigen::Vector3d(plan.prediction.p_W_pivot.x(), plan.prediction.p_W_pivot.y(),
                          params.predictor.ground_z_m);  // no polygon: the predicted pivot
      if (plan.support_polygon_size > 0) {
        p_W_shaping_pivot = ShapingPivot_W(plan.support_polygon_W.data(), plan.support_polygon_size,
                                           *shaping_azimuth);
      }
      EnsureKinematics(*model, data, state.q_rad, KinematicsDetail::kFull);
      const Eigen::Matrix3d I_W =
          RotateInertia(state.R_W_torso.toRotationMatrix(), CentroidalInertia_T(data));
      I_W_shaping_desired = shaper.DesiredInertiaAboutPivot_W(
          I_W, state.total_mass_kg, state.p_W_com - p_W_shaping_pivot, *shaping_azimuth);
      // The CoM shift's target, in the stance ankle frame (ComShiftTask): the extreme point
      // along f_d of the polygon the prediction shifted the CoM on (PredictShaping) — the
      // stance sole for a lift or a step (a step's polygon with the landed foot is 10–20 cm
      // wider, a target the prediction does not model; aiming at the stance sole took shaped
      // steps' |pred − meas| median from 22.7° to 19.9°, avoidance sweep, 200 cases), else the
      // action's polygon.
      shaping_stance = plan.action != SupportAction::kNone ? OtherSide(plan.swing) : StanceSide();
      const std::array<Eigen::Vector2d, 4> sole =
          CornersXY(state.sole_corners_W[Index(shaping_stance)]);
      const bool swings = plan.action != SupportAction::kNone;
      com_shift_active = swings || plan.support_polygon_size > 0;
      // Without a swing the target is in the gravity-aligned frame G at the stance ankle (yaw
      // only), not the ankle frame's x-y: e4's right foot already rolls over its outer edge at
      // the trigger (e4 toward 0° / 45°: 63° / 75° -> 61° / 72° ideal, 67° / 71° -> 52° / 52°
      // nao_hardware). With a swing it stays in the stance ankle frame, moving with the foot: in
      // G the lifted foot of e3 came down to 63 mm (PaperActuator test: > 65 mm).
      shift_in_ground = !swings;
      X_W_shift = shift_in_ground
                      ? ComShiftTask::GroundFrame_W(state.X_W_foot[Index(shaping_stance)])
                      : state.X_W_foot[Index(shaping_stance)];
      if (com_shift_active) {
        com_shift_feature =
            com_shift.Feature_A(swings ? sole.data() : plan.support_polygon_W.data(),
                                swings ? 4 : plan.support_polygon_size, *shaping_azimuth, X_W_shift,
                                params.predictor.ground_z_m);
      }
      // The stance ankle's pitch places the CoP at the heel when the target is ahead of the way
      // the CoM falls now (the CoM then falls forward of the CoP; docs/controller.md *What
      // limits single-support shaping*), in the foot's yaw frame G, without a swing. (Toward
      // the toe when the target is behind: e4 toward 90° under the 2× rod 54° -> 45°, not
      // kept.)
      ankle_cop_heel = false;
      if (params.shaping_com_shift && com_shift_active && shift_in_ground &&
          params.shaping_ankle_offset_rad > 0.0) {
        const Eigen::Vector3d v(state.v_W_com.x(), state.v_W_com.y(), 0.0);
        if (v.norm() > 0.01) {
          const double u_x = (X_W_shift.linear().transpose() * v.normalized()).x();
          const double ahead = com_shift_feature.f_A.x() - u_x;
          ankle_cop_heel = ahead > params.shaping_ankle_min_ahead;
        }
      }
    }
    status.shaping_used = shaping_azimuth.has_value();
  }

  // Starts the planned action, if any (a support change or shaping): balancing → acting.
  void StartAction(double dt_s) {
    if (plan.action == SupportAction::kNone && !shaping_azimuth) return;
    swing.Start(plan, state, q_cmd, data, state.time_s);
    swing.set_control_body(!(shaping_azimuth && params.shaping_com_shift));
    status.phase = FallPhase::kActing;
    Act(dt_s);
  }

  Side StanceSide() const {
    if (swing.active()) return swing.stance();
    if (state.foot_loaded[0] != state.foot_loaded[1])
      return state.foot_loaded[0] ? Side::kLeft : Side::kRight;
    // Both (or neither) loaded: the foot nearer the capture point carries the fall.
    const double dl = (state.X_W_foot[0].translation().head<2>() - state.p_W_capture_point).norm();
    const double dr = (state.X_W_foot[1].translation().head<2>() - state.p_W_capture_point).norm();
    return dl <= dr ? Side::kLeft : Side::kRight;
  }

  void Act(double dt_s) {
    JointVector q = q_cmd;
    if (swing.active()) (void)swing.Update(state, state.time_s, data, q);
    if (shaping_azimuth && com_shift_active && dt_s > 0.0 && params.shaping_com_shift) {
      // The CoM shift, on the commanded angles after the swing task (a kinematic plan the
      // servos follow), in the swing task's null space, else with the other foot held in the
      // stance ankle frame (J_{R−L} holds p_R − p_L in the torso axes, which turn with the torso:
      // the feet drifted 1.6 cm relative to each other over a 12 cm CoM shift, ComShiftTask test).
      // The stance ankle driven past its measured angle (ankle_cop_heel) does not follow its
      // command: the shift plans from the angle it has (else the planned CoM ran 3.8 cm ahead
      // of the body in 60 ms, test SingleSupportShiftPlansFromTheAnkleAngleTheFootHas).
      JointVector q_kin = q;
      if (ankle_cop_heel) {
        const int j = shaping_stance == Side::kLeft ? kLAnklePitch : kRAnklePitch;
        q_kin[j] = state.q_rad[j];
      }
      UpdateKinematics(*model, data, q_kin, KinematicsDetail::kFramesAndCom);
      Eigen::Matrix<double, 6, kNumCoords> J1 = Eigen::Matrix<double, 6, kNumCoords>::Zero();
      if (swing.active()) {
        J1 = swing.TaskJacobian(data);
      } else {
        J1.leftCols<kNumLegCoords>() =
            ComputeStepAndBodyJacobian(*model, data, shaping_stance).topRows<6>();
      }
      // A in G from the measured stance foot now (the foot's tilt, and the ankle's motion as it
      // rolls about the edge, which stays where it is on the floor).
      const Eigen::Isometry3d X_G_A =
          shift_in_ground
              ? Eigen::Isometry3d(X_W_shift.inverse() * state.X_W_foot[Index(shaping_stance)])
              : Eigen::Isometry3d::Identity();
      ComShiftTask::Trace trace;
      CoordVector rates = com_shift.Rates(data, shaping_stance, com_shift_feature, &J1, X_G_A,
                                          params.record_shaping_probe ? &trace : nullptr);
      CoordVector coords = CoordsFromJoints(*model, q);
      const CoordVector used = (coords - CoordsFromJoints(*model, q_cmd)) / dt_s;
      const double scale = InertiaShaper::SpeedScale(*model, rates, used);
      probe.active = true;
      probe.stance = shaping_stance;
      probe.X_W_frame = X_W_shift;
      probe.feature = com_shift_feature;
      probe.shift_scale = scale;
      if (params.record_shaping_probe) {
        probe.com_cmd = trace.c_A;
        probe.target = trace.target_A;
        probe.v_d = trace.v_d;
        probe.v_achieved = trace.v_achieved;
      }
      rates *= scale;
      coords += rates * dt_s;
      JointsFromCoords(*model, coords, q);
    }
    if (shaping_azimuth && dt_s > 0.0 && params.shaping_inertia) {
      UpdateKinematics(*model, data, state.q_rad);
      const Side stance = StanceSide();
      // The primary task: the swing leg's, else the foot-to-foot constraint, which keeps a
      // second foot on the floor where it is and a free foot off it (the shaper moving the free
      // leg alone planted it: the single-support catch, docs/controller.md).
      Eigen::Matrix<double, 6, kNumCoords> J1 = Eigen::Matrix<double, 6, kNumCoords>::Zero();
      if (swing.active()) {
        J1 = swing.TaskJacobian(data);
      } else {
        J1.leftCols<kNumLegCoords>() = ComputeFootToFootJacobian(*model, data);
      }
      const Eigen::Vector3d r_W_pivot_com = state.p_W_com - p_W_shaping_pivot;
      CoordVector rates = shaper.RatesToward(data, state.R_W_torso.toRotationMatrix(), stance,
                                             I_W_shaping_desired, &J1, &r_W_pivot_com);
      CoordVector coords = CoordsFromJoints(*model, q);
      // The swing task goes first: shaping gets the joint speed it leaves, as a whole.
      const CoordVector swing_rates = (coords - CoordsFromJoints(*model, q_cmd)) / dt_s;
      probe.inertia_scale = InertiaShaper::SpeedScale(*model, rates, swing_rates);
      rates *= probe.inertia_scale;
      coords += rates * dt_s;
      JointsFromCoords(*model, coords, q);
    }
    if (shaping_azimuth && ankle_cop_heel) {
      // Past the servo's torque limit (kp · 0.1 rad = stall): the ankle pushes with all it has.
      const int j = shaping_stance == Side::kLeft ? kLAnklePitch : kRAnklePitch;
      q[j] = state.q_rad[j] - params.shaping_ankle_offset_rad;  // − : toe up
    }
    // Joint speed limits at the control period, then ranges.
    for (int j = 0; j < kNumJoints; ++j) {
      const double max_step = model->Limit(static_cast<JointId>(j)).speed_rad_s * dt_s;
      q[j] = q_cmd[j] + std::clamp(q[j] - q_cmd[j], -max_step, max_step);
    }
    ApplyCoupling(*model, q);
    ClampToLimits(*model, q);
    q_cmd = q;
    probe.q_cmd_rad = q;
  }

  std::shared_ptr<const RobotModel> model;
  FallControllerParams params;
  FallControllerConfig config;
  std::vector<AvoidObject> objects;
  std::unique_ptr<Estimator> estimator;
  SolverData data;
  FallDetector detector;
  FallPredictor predictor;
  SupportPlanner planner;
  SwingLegTask swing;
  InertiaShaper shaper;
  JointVector q_hold_rad{};
  JointVector q_cmd{};
  FallStatus status;
  ShapingProbe probe;
  RobotState state;
  SupportPlan plan;
  std::optional<double> shaping_azimuth;
  Eigen::Vector3d p_W_shaping_pivot = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_W_shaping_desired = Eigen::Matrix3d::Identity();
  ComShiftTask com_shift;
  Side shaping_stance = Side::kLeft;
  ComShiftFeature com_shift_feature;
  Eigen::Isometry3d X_W_shift = Eigen::Isometry3d::Identity();  // the target's frame
  bool shift_in_ground = true;    // the shift's target in G (else in the stance ankle frame)
  bool ankle_cop_heel = false;    // the stance ankle pushes the CoP to the heel
  bool com_shift_active = false;  // a polygon to shift toward (else the inertia task alone)
  Eigen::Vector3d p_W_com_rest = Eigen::Vector3d::Zero();
  double last_time_s = 0.0;
  FallTrigger last_trigger = FallTrigger::kNone;
  bool rebuild_pending = false;
};

std::unique_ptr<FallController> FallController::Create(const std::string& robot_mjcf_path,
                                                       std::string* error, EstimatorKind kind) {
  RobotModelLoad load = RobotModel::Load(robot_mjcf_path);
  if (!load) {
    if (error) *error = load.error;
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(load.model, kind);
  impl->Rebuild();
  return std::unique_ptr<FallController>(new FallController(std::move(impl)));
}

FallController::FallController(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FallController::~FallController() = default;

void FallController::SetEstimator(std::unique_ptr<Estimator> estimator) {
  impl_->estimator = std::move(estimator);
}
std::shared_ptr<const RobotModel> FallController::model() const { return impl_->model; }

void FallController::SetConfig(const FallControllerConfig& config) {
  impl_->config = config;
  impl_->ApplyDetectorConfig();
}
void FallController::SetParams(const FallControllerParams& params) {
  impl_->params = params;
  if (impl_->status.phase == FallPhase::kBalancing) {
    impl_->Rebuild();
  } else {
    impl_->rebuild_pending = true;
  }
}
const FallControllerParams& FallController::params() const { return impl_->params; }
const SupportPlan& FallController::plan() const { return impl_->plan; }

void FallController::SetObjects(const std::vector<AvoidObject>& objects) {
  impl_->objects = objects;
}

void FallController::Reset(const SensorFrame& sensors, const GroundTruth* truth,
                           const JointVector& q_hold_rad) {
  Impl& s = *impl_;
  if (s.rebuild_pending) s.Rebuild();
  s.q_hold_rad = q_hold_rad;
  s.q_cmd = q_hold_rad;
  s.status = FallStatus{};
  s.plan = SupportPlan{};
  s.shaping_azimuth.reset();
  s.ankle_cop_heel = false;
  s.probe = ShapingProbe{};
  s.swing.Stop();
  s.detector.Reset();
  s.estimator->Reset(sensors, truth, s.state);
  s.p_W_com_rest = s.state.p_W_com;
  s.last_time_s = sensors.time_s;
}

void FallController::Update(const SensorFrame& sensors, const GroundTruth* truth,
                            JointCommand& out) {
  Impl& s = *impl_;
  s.estimator->Update(sensors, truth, s.state);
  const double dt = std::max(sensors.time_s - s.last_time_s, 0.0);
  s.last_time_s = sensors.time_s;
  switch (s.status.phase) {
    case FallPhase::kBalancing: {
      if (s.state.v_W_com.norm() < s.params.rest_com_speed_m_s) s.p_W_com_rest = s.state.p_W_com;
      if (!s.config.enabled) break;
      const FallTrigger trigger = s.detector.Update(s.state);
      // The capture-point criterion is only a candidate (FallDetector::ConfirmTipping).
      bool confirmed = trigger == FallTrigger::kLean;
      if (trigger == FallTrigger::kCapturePoint) {
        // A foot hovering just above the floor catches a tilt toward it: confirm also on the
        // polygon of every sole within catch_height_m of the floor.
        const SupportPolygon polygon = s.CurrentPolygon();
        const SupportPolygon catching = s.CatchPolygon();
        const FallPredictorInput input = s.PredictorInput();
        confirmed =
            s.detector.ConfirmTipping(s.state, polygon, s.predictor.Predict(polygon, input)) &&
            s.predictor.Predict(catching, input).falls;
      }
      if (confirmed) {
        s.last_trigger = trigger;
        s.status.phase = FallPhase::kFalling;
        s.OnTrigger();
        // The plan's first command goes out on the trigger tick itself: at 30 Hz waiting for
        // the next tick cost 33 ms of the fall (docs/controller.md *Trigger at 30 Hz*).
        s.StartAction(dt);
      }
      break;
    }
    case FallPhase::kFalling:  // no action (none without shaping): nothing to start
      break;
    case FallPhase::kActing:
      s.Act(dt);
      break;
    case FallPhase::kFallen:
      break;
  }
  if (s.status.phase == FallPhase::kFalling || s.status.phase == FallPhase::kActing) {
    const bool down =
        s.state.p_W_com.z() < s.params.fallen_com_height_fraction * s.p_W_com_rest.z() ||
        s.state.lean_rad > s.params.fallen_lean_rad;
    if (down) s.status.phase = FallPhase::kFallen;
  }
  out.q_target_rad = s.q_cmd;
  out.has_qdot_target = false;
  out.stiffness = FilledJointVector(1.0);
}

const FallStatus& FallController::status() const { return impl_->status; }
const RobotState& FallController::state() const { return impl_->state; }
const ShapingProbe& FallController::shaping_probe() const { return impl_->probe; }

}  // namespace safefall
