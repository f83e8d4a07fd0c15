// The paper's experiments (Sec. V-B) with its push — the linear actuator (push.kind "actuator")
// — in both profiles, with the settings of scripts/reproduce (docs/reproduction.md):
// standing: rod 0.1 m/s, released at the trigger, trigger_lean_deg 10; single support on the
// left foot: rod 0.6 m/s from the left, default trigger. Tolerances are the experiments' aims
// where the controller meets them, and stated plainly where it only bends the fall the right way
// (docs/reproduction.md has the measured numbers and what is not reproduced yet).
#include <gtest/gtest.h>

#include <cmath>

#include "controller/heading.h"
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
TEST(PaperActuator, LiftingAFootFallsToTheLiftedSide) {
  for (const char* profile : kProfiles) {
    const double right = Heading(RunScenario(Standing(profile, SupportAction::kLiftRight),
                                             std::string("act_e2_lift_right_") + profile));
    const double left = Heading(RunScenario(Standing(profile, SupportAction::kLiftLeft),
                                            std::string("act_e2_lift_left_") + profile));
    EXPECT_GE(right, 75.0) << profile;
    EXPECT_LE(right, 110.0) << profile;
    EXPECT_LE(left, -75.0) << profile;
    EXPECT_GE(left, -110.0) << profile;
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
    TrialRequest r = Standing(profile, SupportAction::kLiftRight);
    r.controller.inertia_shaping = true;
    r.controller.target_heading_deg = 0.0;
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

// (4) Single support, shaping toward 0°, 45°, 90°: the controller's predicted heading (the
// planned shaping's effect included) is within 10° of the measured fall in the ideal profile
// (the median aim; measured 0.6°, 1.6°, 0.2°). Before, the saturated, per-joint clipped
// shaping moved the free leg at random: 17°, 3°, 20° off.
TEST(PaperActuator, SingleSupportShapingFallsWherePredicted) {
  for (const double target : {0.0, 45.0, 90.0}) {
    TrialRequest r = SingleSupport("ideal", SupportAction::kNone);
    r.controller.inertia_shaping = true;
    r.controller.target_heading_deg = target;
    const TrialResult result =
        RunScenario(r, "act_e4_predicted_" + std::to_string(static_cast<int>(target)));
    ASSERT_TRUE(result.fell) << target;
    ASSERT_TRUE(result.predicted_heading_deg) << target;
    EXPECT_LE(HeadingDistanceDeg(*result.predicted_heading_deg, Heading(result)), 10.0) << target;
  }
}

// (4) Single support on the left foot, pushed from the left: falls right (90° ± 20°) without
// shaping; shaping toward 0° bends it toward forward by ≥ 5° (measured 17° in ideal, 14° on
// nao_hardware: about the stance foot's edge shaping turns the fall by a few degrees; the aim of
// 20° from 0° is not met, see docs/reproduction.md).
TEST(PaperActuator, SingleSupportFallsRightAndShapingBendsItForward) {
  for (const char* profile : kProfiles) {
    const double none = Heading(RunScenario(SingleSupport(profile, SupportAction::kNone),
                                            std::string("act_e4_none_") + profile));
    EXPECT_NEAR(none, 90.0, 20.0) << profile;
    TrialRequest shaped = SingleSupport(profile, SupportAction::kNone);
    shaped.controller.inertia_shaping = true;
    shaped.controller.target_heading_deg = 0.0;
    const double to0 = Heading(RunScenario(shaped, std::string("act_e4_shaping0_") + profile));
    EXPECT_LT(to0, none - 5.0) << profile;
    EXPECT_GT(to0, 0.0) << profile;  // still on the right: the bend, not a flip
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
// robot too: the step is taken and the falls are ordered like the targets (measured 64°, 122° on
// the curved sole).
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
  EXPECT_LE(HeadingDistanceDeg(Heading(r135), 135.0), 15.0);
}

}  // namespace
}  // namespace safefall
