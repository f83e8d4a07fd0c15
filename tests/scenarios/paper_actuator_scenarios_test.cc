// The paper's experiments (Sec. V-B) with its push — the linear actuator (push.kind "actuator")
// — in both profiles, with the settings of scripts/reproduce (docs/reproduction.md):
// standing: rod 0.1 m/s, released at the trigger, trigger_lean_deg 10; single support on the
// left foot: rod 0.6 m/s from the left, default trigger. Tolerances are the experiments' aims
// where the controller meets them, and stated plainly where it only bends the fall the right way
// (docs/reproduction.md has the measured numbers and what is not reproduced yet).
#include <gtest/gtest.h>

#include <cmath>

#include "controller/fall/fall_controller.h"
#include "controller/fall/pivot_bound.h"
#include "controller/fall/predictor_input.h"
#include "controller/heading.h"
#include "controller/solver/solver_data.h"
#include "server/sim/mujoco_world.h"
#include "tests/scenarios/scenario_util.h"

namespace safefall {
namespace {

constexpr const char* kProfiles[] = {"ideal", "nao_hardware"};

TrialRequest RodTrial(const std::string& profile, const std::string& pose, double heading_deg,
                      double speed_mps, SupportAction action, double trigger_lean_deg) {
  TrialRequest r;
  r.pose = pose;
  r.push.kind = "actuator";
  r.push.heading_deg = heading_deg;
  r.push.speed_mps = speed_mps;
  r.push.stroke_m = 0.2;
  r.push.duration_s = 3.0;
  r.push.release_on_trigger = true;
  r.controller.support_action = action;
  r.controller.trigger_lean_deg = trigger_lean_deg;
  EXPECT_TRUE(Profile::FromName(profile, r.profile));
  r.max_time_s = 4.0;
  return r;
}

TrialRequest Standing(const std::string& profile, SupportAction action) {
  return RodTrial(profile, "stand", 0.0, 0.1, action, 10.0);
}

TrialRequest SingleSupport(const std::string& profile, SupportAction action) {
  return RodTrial(profile, "single_support_left", 90.0, 0.6, action, 20.0);
}

// `r` with inertia shaping toward `target_deg`.
TrialRequest ShapedToward(TrialRequest r, double target_deg) {
  r.controller.inertia_shaping = true;
  r.controller.target_heading_deg = target_deg;
  return r;
}

// `r`'s simulation (the controller's params replaced first when given), stepped to the push and
// pushed; null (with a test failure) if any step fails.
std::unique_ptr<Simulation> PushedTrial(const TrialRequest& r,
                                        const FallControllerParams* params = nullptr) {
  SimulationOptions options;
  options.profile = r.profile;
  options.controller = r.controller;
  std::string message;
  auto sim = Simulation::Create(options, &message);
  if (!sim) {
    ADD_FAILURE() << message;
    return nullptr;
  }
  if (params) sim->controller().SetParams(*params);
  ApiError error;
  if (!sim->SetController(r.controller, &error) || !sim->Reset(r.pose, r.seed, &error)) {
    ADD_FAILURE() << error.message;
    return nullptr;
  }
  sim->SetTrialMaxTime(r.max_time_s);
  while (sim->time_s() + 1e-9 < r.push_delay_s) {
    if (!sim->StepControl()) {
      ADD_FAILURE() << "the simulation stopped before the push";
      return nullptr;
    }
  }
  if (sim->Push(r.push, &error) == 0) {
    ADD_FAILURE() << error.message;
    return nullptr;
  }
  return sim;
}

double Heading(const TrialResult& r) {
  EXPECT_TRUE(r.fell);
  return r.fall_heading_deg.value_or(NAN);
}

// (1) No controller: nothing switches to fall control, the rod pushes through its stroke, the
// robot falls forward (paper Fig. 7). Tolerance 15°.
TEST(PaperActuator, NoControlFallsForward) {
  for (const char* profile : kProfiles) {
    TrialRequest r = Standing(profile, SupportAction::kNone);
    r.controller.enabled = false;
    const TrialResult result = RunScenario(r, std::string("act_e1_") + profile);
    EXPECT_LE(std::abs(Heading(result)), 15.0) << profile;
  }
}

// (2) Lifting a foot: falls to the lifted side (paper ≈ 90°); aim ≥ 75°, and not past 110°.
// Predicted within 6°: the push has tipped the stance foot onto its toes (7°), so the robot
// first rolls back onto its heel and then falls over the inner edge (FallPredictor's tilted
// sole). Measured 2.8° (ideal) and 0.3° / 0.5° (nao_hardware); on the sole taken flat the
// prediction kept the push's forward lean: 11.5° and 7.3° / 8.8° off.
TEST(PaperActuator, LiftingAFootFallsToTheLiftedSide) {
  for (const char* profile : kProfiles) {
    const TrialResult r = RunScenario(Standing(profile, SupportAction::kLiftRight),
                                      std::string("act_e2_lift_right_") + profile);
    const TrialResult l = RunScenario(Standing(profile, SupportAction::kLiftLeft),
                                      std::string("act_e2_lift_left_") + profile);
    const double right = Heading(r), left = Heading(l);
    EXPECT_GE(right, 75.0) << profile;
    EXPECT_LE(right, 110.0) << profile;
    EXPECT_LE(left, -75.0) << profile;
    EXPECT_GE(left, -110.0) << profile;
    ASSERT_TRUE(r.predicted_heading_deg && l.predicted_heading_deg) << profile;
    EXPECT_LE(HeadingDistanceDeg(*r.predicted_heading_deg, right), 6.0) << profile;
    EXPECT_LE(HeadingDistanceDeg(*l.predicted_heading_deg, left), 6.0) << profile;
  }
}

// (3) Lift right + inertia shaping: the shaper works in the swing task's null space and within
// the joint speed the swing leaves, so the lifted right foot stays up until the fall ends: its
// ankle at least 1 cm above where it stood (55 mm) from 0.2 s after the trigger (lift time and
// latency) on. Before, the shaper asked 8–15× the joint speed limits and each joint was clipped,
// which took the motion out of that null space: on nao_hardware the lifted foot was driven back
// onto the floor (ankle at 52 mm, the fall bent to 34° by the two-foot support, not by shaping).
TEST(PaperActuator, ShapingAfterALiftKeepsTheLiftedFootUp) {
  for (const char* profile : kProfiles) {
    const TrialRequest r = ShapedToward(Standing(profile, SupportAction::kLiftRight), 0.0);
    const TrialResult result = RunScenario(r, std::string("act_e3_foot_up_") + profile);
    ASSERT_TRUE(result.fell) << profile;
    ASSERT_TRUE(result.trigger_time_s && result.fall_end_time_s) << profile;
    const double lifted_s = *result.trigger_time_s + 0.2;
    int frames = 0;
    for (const TrialFrame& f : result.frames) {
      if (f.t_s < lifted_s || f.t_s > *result.fall_end_time_s) continue;
      for (const BodyPose& b : f.bodies) {
        if (b.name == "r_ankle") {
          EXPECT_GT(b.pos.z(), 0.065) << profile << " t=" << f.t_s;
        }
      }
      ++frames;
    }
    EXPECT_GE(frames, 5) << profile;
  }
}

// (3) Lift right + shaping toward 0°: the CoM shift (ComShiftTask) puts the CoM over the left
// sole's toe edge before the edge pivot sets in, so the robot falls forward, not over the
// stance foot's right edge (paper: shaping "cancels the effect of foot lifting"). Aim 25° of 0°
// in both profiles (measured 7.9° ideal, −4.6° nao_hardware; before the CoM shift 99.9° /
// 89.5°), predicted within 15° (measured 12.3° / 0.1°).
TEST(PaperActuator, ShapingAfterALiftFallsForward) {
  for (const char* profile : kProfiles) {
    const TrialRequest r = ShapedToward(Standing(profile, SupportAction::kLiftRight), 0.0);
    const TrialResult result = RunScenario(r, std::string("act_e3_forward_") + profile);
    const double h = Heading(result);
    EXPECT_LE(std::abs(h), 25.0) << profile;
    ASSERT_TRUE(result.predicted_heading_deg) << profile;
    EXPECT_LE(HeadingDistanceDeg(*result.predicted_heading_deg, h), 15.0) << profile;
  }
}

// (4) Single support, shaping toward 0°, 45°, 90°: the controller's predicted heading (the
// planned CoM shift included) is within 10° of the measured fall in the ideal profile (measured
// 6.4°, 4.2°, 5.4°; the shaped falls now bend 7–37° from the unshaped 100°). Before the CoM
// shift the falls bent ≤ 17°, predicted within 2°; before that the saturated, per-joint clipped
// shaping moved the free leg at random: 17°, 3°, 20° off.
TEST(PaperActuator, SingleSupportShapingFallsWherePredicted) {
  for (const double target : {0.0, 45.0, 90.0}) {
    const TrialRequest r = ShapedToward(SingleSupport("ideal", SupportAction::kNone), target);
    const TrialResult result =
        RunScenario(r, "act_e4_predicted_" + std::to_string(static_cast<int>(target)));
    ASSERT_TRUE(result.fell) << target;
    ASSERT_TRUE(result.predicted_heading_deg) << target;
    EXPECT_LE(HeadingDistanceDeg(*result.predicted_heading_deg, Heading(result)), 10.0) << target;
  }
}

// (4) Single support on the left foot, pushed from the left: falls right (90° ± 20°) without
// shaping; shaping toward 0° bends it toward forward by ≥ 40° (measured 44.6° in ideal, 46.2° on
// nao_hardware: 55.8° / 49.7°, with the stance ankle pushing the CoP to the heel; 39.1° / 44.3°
// before it, with the CoM shift's target in the gravity-aligned frame at the ankle; before the
// CoM shift 17° / 14°). The aim of 20° from 0° is out of reach at this trigger (the pivot bound,
// next test; docs/controller.md *What limits single-support shaping*).
TEST(PaperActuator, SingleSupportFallsRightAndShapingBendsItForward) {
  for (const char* profile : kProfiles) {
    const double none = Heading(RunScenario(SingleSupport(profile, SupportAction::kNone),
                                            std::string("act_e4_none_") + profile));
    EXPECT_NEAR(none, 90.0, 20.0) << profile;
    const TrialRequest shaped = ShapedToward(SingleSupport(profile, SupportAction::kNone), 0.0);
    const double to0 = Heading(RunScenario(shaped, std::string("act_e4_shaping0_") + profile));
    EXPECT_LT(to0, none - 40.0) << profile;
    EXPECT_GT(to0, 0.0) << profile;  // still on the right: the bend, not a flip
  }
}

// (4) What limits single-support shaping toward 0° (docs/controller.md *What limits
// single-support shaping*, bench/shaping_probe): at the trigger the robot already stands on the
// right foot that caught it, its lateral capture point beyond that sole's outer edge (measured
// 3.1 cm ideal), and the controller's own rigid-body model, with any corner of that sole held as
// the pivot for the whole fall and the CoM moved 8 cm forward at once, falls ≥ 46° from forward
// (measured 46.5° about the heel-outer corner; 60.4° without the shift): no CoP on that sole
// brings the fall within the aim's 20° of 0°. Bounds: 1.5 cm (half the measured excess), 35°.
TEST(PaperActuator, SingleSupportTriggerStateBoundsTheShapedFallAwayFromForward) {
  const TrialRequest r = ShapedToward(SingleSupport("ideal", SupportAction::kNone), 0.0);
  auto sim = PushedTrial(r);
  ASSERT_TRUE(sim);
  const Eigen::Vector3d p_W_rest = sim->world().RobotCom();  // pushed, not yet stepped
  const FallController& c = sim->controller();
  for (int i = 0; i < 2000 && !c.shaping_probe().active; ++i) ASSERT_TRUE(sim->StepControl());
  ASSERT_TRUE(c.shaping_probe().active);
  EXPECT_EQ(c.shaping_probe().stance, Side::kRight);
  const RobotState& st = c.state();
  const double omega = std::sqrt(9.81 / st.p_W_com.z());
  const double xi_y = st.p_W_com.y() + st.v_W_com.y() / omega;
  double outer_y = 1e9;
  for (const Eigen::Vector3d& k : st.sole_corners_W[Index(Side::kRight)])
    outer_y = std::min(outer_y, k.y());
  EXPECT_LT(xi_y, outer_y - 0.015);
  SolverData data(*c.model());
  const FallPredictorInput in =
      PredictorInputFrom(st, *c.model(), data, p_W_rest, c.params().fallen_com_height_fraction);
  const FallPredictor predictor(c.params().predictor);
  double best = 1e9;
  int falls = 0;
  for (const Eigen::Vector3d& k : st.sole_corners_W[Index(Side::kRight)]) {
    for (double d : {0.0, 0.04, 0.08}) {
      const FallPrediction p =
          PredictAboutCorner(predictor, k.head<2>(), in, Eigen::Vector2d(d, 0.0));
      EXPECT_TRUE(p.valid);
      if (p.falls) {
        ++falls;
        best = std::min(best, std::abs(p.heading_deg));
      }
    }
  }
  ASSERT_GT(falls, 0);  // else there is no bound to compare
  EXPECT_GT(best, 35.0);
  EXPECT_LT(best, 90.0);
}

// (4) Single support, shaping toward 45°: the CoM shift moves the CoM toward the right sole's
// front-outer corner and the stance ankle pushes the CoP to the heel (the target is ahead of the
// fall: FallControllerParams::shaping_ankle_offset_rad); the fall turns ≥ 35° toward the
// diagonal from the unshaped fall and within the aim 45° ± 20° in both profiles (measured 62.4°
// ideal, 47.7° nao_hardware; without the ankle 71.7° / 52.3°, ideal outside the aim; the e4
// sensitivity variants 52–80° / 48–83°, docs/reproduction.md).
// The pivot bound of the previous test for 45°: 60.4° about the heel-outer corner.
TEST(PaperActuator, SingleSupportShapingToward45BendsTheFall) {
  for (const char* profile : kProfiles) {
    const double none = Heading(RunScenario(SingleSupport(profile, SupportAction::kNone),
                                            std::string("act_e4_none45_") + profile));
    const TrialRequest r = ShapedToward(SingleSupport(profile, SupportAction::kNone), 45.0);
    const double h = Heading(RunScenario(r, std::string("act_e4_shaping45_") + profile));
    EXPECT_LT(h, none - 35.0) << profile;
    EXPECT_NEAR(h, 45.0, 20.0) << profile;
  }
}

// (4) The CoM shift plans on the commanded angles, but the stance ankle does not follow them
// while its pitch is driven toe-up past the measured angle (the CoP at the heel): the shift's
// kinematics take that ankle at its measured angle, so the CoM it plans from is the one the
// robot has. Over the first 60 ms of shaping toward 45° (ideal) the commanded CoM stays within
// 2.5 cm of the measured one in the target frame G (measured 1.6 cm; 3.8 cm with the kinematics
// at the commanded ankle angle, which put the commanded CoM ahead of the body). Part of that is
// by construction (the planned CoM now uses the measured ankle angle): the test guards the
// plan's consistency with the body, not the outcome (the falls move < 0.5°).
TEST(PaperActuator, SingleSupportShiftPlansFromTheAnkleAngleTheFootHas) {
  const TrialRequest r = ShapedToward(SingleSupport("ideal", SupportAction::kNone), 45.0);
  FallControllerParams params;
  params.record_shaping_probe = true;
  auto sim = PushedTrial(r, &params);
  ASSERT_TRUE(sim);
  const FallController& c = sim->controller();
  for (int i = 0; i < 2000 && !c.shaping_probe().active; ++i) ASSERT_TRUE(sim->StepControl());
  ASSERT_TRUE(c.shaping_probe().active);
  const double t0_s = sim->time_s();
  double worst_m = 0.0;
  while (sim->time_s() < t0_s + 0.06) {
    ASSERT_TRUE(sim->StepControl());
    const ShapingProbe& p = c.shaping_probe();
    const Eigen::Vector2d com_meas = (p.X_W_frame.inverse() * sim->world().RobotCom()).head<2>();
    worst_m = std::max(worst_m, (p.com_cmd - com_meas).norm());
  }
  EXPECT_LT(worst_m, 0.025);
}

// (3) Shaping alone toward 45° under the forward push (paper Fig. 8 e–f: a diagonal fall): the
// CoM shift toward the right sole's outer toe corner, the feet held in the stance ankle frame,
// turns it within 10° of 45° in both profiles (measured 44.9° ideal, 49.6° nao_hardware with the
// target in the gravity-aligned frame at the ankle; 32.3° / 41.6° in the ankle frame's x-y;
// before the CoM shift 51.2° / −4.5°, and 16.4° / −0.1° while the feet were held in the torso
// axes and slid).
TEST(PaperActuator, ShapingAloneTurnsAForwardFallDiagonal) {
  for (const char* profile : kProfiles) {
    const TrialRequest r = ShapedToward(Standing(profile, SupportAction::kNone), 45.0);
    const double h = Heading(RunScenario(r, std::string("act_e3_shaping45_") + profile));
    EXPECT_NEAR(h, 45.0, 10.0) << profile;
  }
}

// (5) Single support, stepping with the right foot toward +45° and +135° (ideal profile): the
// two targets give falls on the right, ordered like the targets (measured 34° and 145°, each
// within the aim of 15°: docs/reproduction.md).
TEST(PaperActuator, SteppingOrdersTheFallLikeTheTarget) {
  TrialRequest fwd = SingleSupport("ideal", SupportAction::kStepRight);
  fwd.controller.target_heading_deg = 45.0;
  TrialRequest back = fwd;
  back.controller.target_heading_deg = 135.0;
  const double h45 = Heading(RunScenario(fwd, "act_e5_step45_ideal"));
  const double h135 = Heading(RunScenario(back, "act_e5_step135_ideal"));
  EXPECT_GT(h45, 0.0);
  EXPECT_LT(h45, 70.0);
  EXPECT_GT(h135, h45 + 45.0);
  EXPECT_LT(h135, 180.0);
}

// (5) The same steps on nao_hardware: the robot tips over the left sole's outer edge, where the
// FSRs (inside the edge) read almost nothing, so the estimate called the stance foot unloaded and
// the planner refused the step (fell at 101° for both targets). A sole on the floor carries the
// robot too: the step is taken and the falls are ordered like the targets. Measured 44° (predicted
// 46°) and 122° on the curved sole with the swing leg's reaction in the step prediction
// (SwingReaction); 64° toward 45° before it, off the aim of 15°. Off the nominal push the 45° row
// spreads 35–73° (docs/reproduction.md, sensitivity of e5).
TEST(PaperActuator, SteppingOnHardwareProfileTakesTheStep) {
  TrialRequest fwd = SingleSupport("nao_hardware", SupportAction::kStepRight);
  fwd.controller.target_heading_deg = 45.0;
  TrialRequest back = fwd;
  back.controller.target_heading_deg = 135.0;
  const TrialResult r45 = RunScenario(fwd, "act_e5_step45_hw");
  const TrialResult r135 = RunScenario(back, "act_e5_step135_hw");
  EXPECT_EQ(r45.support_action_used, "step_right");
  EXPECT_EQ(r135.support_action_used, "step_right");
  EXPECT_GT(Heading(r135), Heading(r45) + 30.0);
  EXPECT_LE(HeadingDistanceDeg(Heading(r45), 45.0), 15.0);
  EXPECT_LE(HeadingDistanceDeg(Heading(r135), 135.0), 15.0);
}

}  // namespace
}  // namespace safefall
