// The paper's experiments (§V-B, Figs. 9–13) as scenario tests on the real MuJoCo model, with
// the paper's steady push (release_on_trigger) sized relative to the smallest steady push that
// topples the robot. Each expectation states its tolerance and why.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/heading.h"
#include "tests/scenarios/scenario_util.h"

namespace safefall {
namespace {

// Measured once (bisection, 0.1 N): standing robot pushed from behind, and single support on the
// left leg pushed from the left. Recomputed by the ThresholdsAreWhereTheyWereMeasured test.
constexpr double kStandForwardMin_N = 8.5;
constexpr double kSingleLeftLateralMin_N = 4.1;  // 4.8 while the hovering foot caught it
constexpr double kForceFactor = 1.2;             // 20 % above the smallest toppling push

TrialRequest Forward(SupportAction a) {
  TrialRequest r = SteadyPush("stand", 0.0, kForceFactor * kStandForwardMin_N);
  r.controller.support_action = a;
  return r;
}

TEST(Scenario, ThresholdsAreWhereTheyWereMeasured) {
  // ±0.5 N: the constants above are what the tests are sized from.
  EXPECT_NEAR(SmallestToppling_N("stand", 0.0, 6.0, 12.0, 5), kStandForwardMin_N, 0.5);
  EXPECT_NEAR(SmallestToppling_N("single_support_left", 90.0, 3.0, 10.0, 5),
              kSingleLeftLateralMin_N, 0.5);
}

// (a) Tolerance 10°: an axis push has no sideways component; the foot edges keep it straight.
TEST(Scenario, A_NoControlFallsForward) {
  const TrialResult r = RunScenario(Forward(SupportAction::kNone), "a_none");
  ASSERT_TRUE(r.fell);
  EXPECT_LE(std::abs(*r.fall_heading_deg), 10.0);
  ASSERT_TRUE(r.predicted_heading_deg);
  EXPECT_LE(HeadingDistanceDeg(*r.predicted_heading_deg, *r.fall_heading_deg), 10.0);
}

// (b) Lifting bends the fall toward the lifted side. Paper ≈ 90°; here the steady push leaves
// forward momentum at the trigger, so we require ≥ 30° of bend (3× the (a) tolerance) and
// mirror symmetry within 5°.
TEST(Scenario, B_LiftingAFootBendsTheFallToThatSide) {
  const TrialResult right = RunScenario(Forward(SupportAction::kLiftRight), "b_lift_right");
  const TrialResult left = RunScenario(Forward(SupportAction::kLiftLeft), "b_lift_left");
  ASSERT_TRUE(right.fell);
  ASSERT_TRUE(left.fell);
  EXPECT_EQ(right.support_action_used, "lift_right");
  EXPECT_GE(*right.fall_heading_deg, 30.0);
  EXPECT_LE(*right.fall_heading_deg, 120.0);
  EXPECT_LE(*left.fall_heading_deg, -30.0);
  EXPECT_NEAR(*right.fall_heading_deg, -*left.fall_heading_deg, 5.0);
  // Prediction within 15° (the accuracy aim).
  EXPECT_LE(HeadingDistanceDeg(*right.predicted_heading_deg, *right.fall_heading_deg), 15.0);
}

// A lift's prediction holds off the tuned force, forward and backward: the lift's IK rolls the
// pelvis over the stance leg, and the reaction of that motion turns the robot toward the lifted
// side (SwingLegTask::LiftMotion, swing_reaction.h). Pushes of 12, 18 and 24 N (1.4–2.8× the
// toppling push) from behind and from the front, lift right: each prediction within 10° of the
// fall (measured 3.4–7.8°; without the lift's motion 11.0–20.9°, the bend under-predicted).
TEST(Scenario, LiftPredictionHoldsForwardAndBackward) {
  for (double heading_deg : {0.0, 180.0}) {
    for (double force_N : {12.0, 18.0, 24.0}) {
      TrialRequest r = SteadyPush("stand", heading_deg, force_N);
      r.push.height_m = 0.34;
      r.controller.support_action = SupportAction::kLiftRight;
      TrialResult result;
      ApiError error;
      ASSERT_TRUE(RunTrial(r, DefaultModelDir(), &result, &error)) << error.message;
      ASSERT_TRUE(result.fell);
      ASSERT_TRUE(result.predicted_heading_deg);
      EXPECT_LE(HeadingDistanceDeg(*result.predicted_heading_deg, *result.fall_heading_deg), 10.0)
          << heading_deg << "° " << force_N << " N: predicted " << *result.predicted_heading_deg
          << ", fell " << *result.fall_heading_deg;
    }
  }
}

// (c) Inertia shaping toward 0° after the lift (steady force push): the CoM shift
// (ComShiftTask) puts the CoM over the left sole's toe edge, so the robot falls forward instead
// of over the stance foot's right edge: within 25° of forward (the experiment's aim; measured
// 2.8°, lifted alone 47.8°). Before the CoM shift, shaping the locked inertia alone turned that
// edge hinge by a few degrees: 39.9° shaped.
TEST(Scenario, C_LiftPlusInertiaShapingTowardForward) {
  const TrialResult lift = RunScenario(Forward(SupportAction::kLiftRight), "c_lift_right");
  TrialRequest req = Forward(SupportAction::kLiftRight);
  req.controller.inertia_shaping = true;
  req.controller.target_heading_deg = 0.0;
  const TrialResult shaped = RunScenario(req, "c_lift_right_shaping_0");
  ASSERT_TRUE(lift.fell);
  ASSERT_TRUE(shaped.fell);
  EXPECT_LE(std::abs(*shaped.fall_heading_deg), 25.0);
  EXPECT_GT(std::abs(*lift.fall_heading_deg), 40.0);  // the lift alone still bends it
}

// The single-support flip (issue 14): pushed from the left just above the smallest toppling push,
// the robot fell to its left (−92°) while the controller predicted +92°: the hovering right foot,
// 25 mm up, landed, caught the robot and rebounded it over the left foot's outer edge (measured
// at 5.2–5.7 N, 1.05–1.15× the toppling push then). With the hovering foot 35 mm up it falls
// right at every push of that range and from 1.05× the toppling push now, within 20° of +90° and
// within 10° of its prediction.
TEST(Scenario, SingleSupportFallsRightJustAboveTheTopplingPush) {
  for (const double force_N : {1.05 * kSingleLeftLateralMin_N, 5.2, 5.5, 5.7}) {
    const TrialResult r = RunScenario(SteadyPush("single_support_left", 90.0, force_N),
                                      "flip_" + std::to_string(static_cast<int>(force_N * 100)));
    ASSERT_TRUE(r.fell) << force_N;
    EXPECT_NEAR(*r.fall_heading_deg, 90.0, 20.0) << force_N;
    ASSERT_TRUE(r.predicted_heading_deg) << force_N;
    EXPECT_LE(HeadingDistanceDeg(*r.predicted_heading_deg, *r.fall_heading_deg), 10.0) << force_N;
  }
}

// (d) Single support on the left leg, pushed from the left: falls right (±15°: the support
// foot's right edge is the hinge); inertia shaping alone toward 0° falls ≥ 20° more forward than
// toward 90° (measured 62.2°, 69.9°, 94.2° for 0°, 45°, 90° with the CoM shift, ComShiftTask;
// before it 86°, 83°, 100°: the inertia task alone turns an edge hinge by a few degrees).
TEST(Scenario, D_InertiaShapingAloneOrdersTheFall) {
  const double F = 1.5 * kSingleLeftLateralMin_N;
  const TrialResult none = RunScenario(SteadyPush("single_support_left", 90.0, F), "d_none");
  ASSERT_TRUE(none.fell);
  EXPECT_NEAR(*none.fall_heading_deg, 90.0, 15.0);
  double h[3];
  const double targets[3] = {0.0, 45.0, 90.0};
  for (int i = 0; i < 3; ++i) {
    TrialRequest req = SteadyPush("single_support_left", 90.0, F);
    req.controller.inertia_shaping = true;
    req.controller.target_heading_deg = targets[i];
    const TrialResult r =
        RunScenario(req, "d_shaping_" + std::to_string(static_cast<int>(targets[i])));
    ASSERT_TRUE(r.fell) << targets[i];
    h[i] = *r.fall_heading_deg;
  }
  EXPECT_LE(h[0] + 20.0, h[2]);
}

// (e) Single support, stepping with the right foot toward +45° (right-forward) and +135°
// (right-backward): the support changes with the step — toward +135° to a two-foot hull with more
// than 4 vertices after landing (the paper's rectangle → line → pentagon), toward +45° from the
// left sole to the landed right sole (the left foot leaves the floor as the right one lands;
// measured) — and the fall follows the target: within 20° of it (measured 1° and 4° off; the
// step zone is coarse, 16 directions × 5 yaws × 3 swing times) and the two falls ≥ 60° apart.
TEST(Scenario, E_SteppingChangesThePolygonAndTheFall) {
  const double F = 2.5 * kSingleLeftLateralMin_N;  // trigger before the right foot lands
  double h[2];
  const double targets[2] = {45.0, 135.0};
  for (int i = 0; i < 2; ++i) {
    TrialRequest req = SteadyPush("single_support_left", 90.0, F);
    req.controller.support_action = SupportAction::kStepRight;
    req.controller.target_heading_deg = targets[i];
    const TrialResult r =
        RunScenario(req, "e_step_right_" + std::to_string(static_cast<int>(targets[i])));
    ASSERT_TRUE(r.fell);
    EXPECT_EQ(r.support_action_used, "step_right");
    h[i] = *r.fall_heading_deg;
    std::size_t max_vertices = 0;
    bool on_right_sole = false;  // a support polygon wholly right of the left foot (y < 0)
    for (const TrackSample& s : r.com_track) {
      max_vertices = std::max(max_vertices, s.support_polygon_W.size());
      bool right = !s.support_polygon_W.empty();
      for (const Eigen::Vector2d& v : s.support_polygon_W) right = right && v.y() < 0.0;
      on_right_sole = on_right_sole || right;
    }
    if (targets[i] > 90.0) {
      EXPECT_GE(max_vertices, 5u) << targets[i];
    } else {
      EXPECT_TRUE(on_right_sole) << targets[i];
    }
    EXPECT_LE(HeadingDistanceDeg(h[i], targets[i]), 20.0) << targets[i];
  }
  EXPECT_GE(h[1] - h[0], 60.0);
}

}  // namespace
}  // namespace safefall

namespace safefall {
namespace {

// 30 Hz (nao_hardware: latency, noise, no ground-truth pose → IMU + anchor-foot estimate): the
// controller still triggers, predicts the default fall forward within 15° and executes the lift;
// the bend is much smaller than at 1 kHz (measured 18° on the curved sole, 5.5° on the box, vs
// 48°, docs/controller.md), so only "not the other way" (≥ −2°) is asserted.
TEST(Scenario, ThirtyHertzHardwareProfileStillTriggersAndLifts) {
  TrialRequest req = Forward(SupportAction::kLiftRight);
  req.profile = Profile::NaoHardware();
  const TrialResult r = RunScenario(req, "hw_lift_right");
  ASSERT_TRUE(r.fell);
  ASSERT_TRUE(r.trigger_time_s);
  EXPECT_EQ(r.support_action_used, "lift_right");
  EXPECT_LE(std::abs(*r.default_heading_deg), 15.0);
  EXPECT_GE(*r.fall_heading_deg, -2.0);
}

}  // namespace
}  // namespace safefall
