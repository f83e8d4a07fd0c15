// SupportPlanner with objects (no physics): metric clearance and its weighting, the candidate
// summaries `auto` publishes, and steps that never land on an object.
#include "controller/fall/support_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "controller/fall/fall_controller.h"
#include "controller/heading.h"
#include "tests/controller/fall/fall_test_util.h"

namespace safefall {
namespace {

// Tilts the standing robot forward (kinematic fake) until the controller triggers.
void TiltUntilTrigger(FallController& c, SensorFrame& s, GroundTruth& t) {
  JointCommand cmd;
  for (int i = 1; i < 400 && c.status().phase == FallPhase::kBalancing; ++i) {
    const double lean = 0.45 * (i / 400.0) * (i / 400.0);
    s.time_s = 0.001 * i;
    t.R_W_torso = Eigen::Quaterniond(Eigen::AngleAxisd(lean, Eigen::Vector3d::UnitY()));
    t.omega_W_torso = Eigen::Vector3d(0, 0.9 * i / 400.0 / 0.4, 0);
    for (int f = 0; f < kNumFsrs; ++f) s.fsr_N[f] = (f % 4) < 2 ? 13.0 : 0.0;
    c.Update(s, &t, cmd);
  }
}

// The world heading the tilt falls toward with `auto` and no objects [deg]; NaN if it does not.
double DefaultTiltHeading_deg(SensorFrame& s, GroundTruth& t) {
  FallControllerConfig config;
  config.support_action = SupportAction::kAuto;
  auto probe = testing::StandingController(s, t, config);
  if (!probe) return std::nan("");
  TiltUntilTrigger(*probe, s, t);
  return probe->status().default_heading_deg.value_or(std::nan(""));
}

// A standing controller with one object `dist_m` from the CoM toward `heading_deg`, tilted until
// it triggers.
std::unique_ptr<FallController> TiltedWithObject(const FallControllerConfig& config, SensorFrame& s,
                                                 GroundTruth& t, double heading_deg, double dist_m,
                                                 double radius_m) {
  auto c = testing::StandingController(s, t, config);
  if (!c) return nullptr;
  const Eigen::Vector2d d = DirectionFromHeadingDeg(heading_deg);
  c->SetObjects({{dist_m * d + c->state().p_W_com.head<2>(), radius_m, 1.0}});
  TiltUntilTrigger(*c, s, t);
  return c;
}

// `auto`, tilted toward where it falls without objects, with an object 0.35 m along that path.
std::unique_ptr<FallController> AutoTiltedOntoAnObjectInItsPath(SensorFrame& s, GroundTruth& t) {
  const double heading_deg = DefaultTiltHeading_deg(s, t);
  if (!std::isfinite(heading_deg)) return nullptr;
  FallControllerConfig config;
  config.support_action = SupportAction::kAuto;
  return TiltedWithObject(config, s, t, heading_deg, 0.35, 0.08);
}

TEST(SupportPlanner, MetricClearanceIsNegativeOnTheObjectAndWeighted) {
  auto model = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(model);
  FallPredictor predictor;
  SupportPlanner planner(*model.model, predictor);
  std::vector<AvoidObject> objects = {{{0.35, 0.0}, 0.06, 1.0}};
  PlannerInput in;
  in.objects = &objects;
  // Falling straight onto it: the body axis passes through the object: −(r + half width).
  EXPECT_NEAR(planner.Clearance_m(0.0, in), -(0.06 + 0.10), 1e-9);
  EXPECT_GT(planner.Clearance_m(90.0, in), 0.0);
  EXPECT_GT(planner.Clearance_m(90.0, in), planner.Clearance_m(45.0, in));
  // Robust clearance: the worst heading within ± u (toward the object).
  EXPECT_LT(planner.RobustClearance_m(60.0, 20.0, in), planner.Clearance_m(60.0, in));
  EXPECT_NEAR(planner.RobustClearance_m(60.0, 20.0, in), planner.Clearance_m(40.0, in), 1e-9);
  // Weight 2: a clear fall counts half, a hit twice.
  const double clear1 = planner.Clearance_m(90.0, in), hit1 = planner.Clearance_m(0.0, in);
  objects[0].weight = 2.0;
  EXPECT_NEAR(planner.Clearance_m(90.0, in), 0.5 * clear1, 1e-9);
  EXPECT_NEAR(planner.Clearance_m(0.0, in), 2.0 * hit1, 1e-9);
  const auto safest = planner.SafestHeading_deg(in);
  ASSERT_TRUE(safest);
  EXPECT_NEAR(std::abs(*safest), 180.0, 1.0);
}

TEST(SupportPlanner, AutoPublishesEveryCandidateAndChoosesTheBestScore) {
  SensorFrame s;
  GroundTruth t;
  auto c = AutoTiltedOntoAnObjectInItsPath(s, t);
  ASSERT_TRUE(c);
  const FallStatus& st = c->status();
  ASSERT_NE(st.phase, FallPhase::kBalancing);
  // none, two lifts, two steps, each with and without shaping (both feet loaded).
  EXPECT_EQ(st.candidate_count, kMaxPlanCandidates);
  int chosen = 0;
  double best = -1e18;
  for (int i = 0; i < st.candidate_count; ++i) best = std::max(best, st.candidates[i].score);
  for (int i = 0; i < st.candidate_count; ++i) {
    const PlanCandidate& k = st.candidates[i];
    if (!k.chosen) continue;
    ++chosen;
    EXPECT_EQ(k.score, best);
    EXPECT_EQ(k.action, st.action_used);
    EXPECT_EQ(k.shaping, st.shaping_used);
    ASSERT_TRUE(st.clearance_m);
    EXPECT_NEAR(*st.clearance_m, k.clearance_m, 1e-12);
  }
  EXPECT_EQ(chosen, 1);
  // The no-action candidate falls onto the object; the chosen one is predicted clear of it.
  EXPECT_LT(st.candidates[0].clearance_m, 0.0);
  EXPECT_GT(*st.clearance_m, 0.0);
  EXPECT_FALSE(st.no_safe_action);
}

// A shaped candidate is never counted safer than its unshaped twin: the shaping may do anything
// from nothing to all that is predicted (measured over the avoidance benchmark, seed 1, 200
// cases: shaped candidates bent the fall 0.31× their predicted bend, median; a quarter not at
// all), so its robust clearance covers the arc from the twin's heading to its own.
TEST(SupportPlanner, AShapedCandidateIsNeverSaferThanItsUnshapedTwin) {
  SensorFrame s;
  GroundTruth t;
  auto c = AutoTiltedOntoAnObjectInItsPath(s, t);
  ASSERT_TRUE(c);
  const FallStatus& st = c->status();
  ASSERT_EQ(st.candidate_count, kMaxPlanCandidates);
  int pairs = 0, bent = 0;
  for (int i = 0; i < st.candidate_count; ++i) {
    const PlanCandidate& shaped = st.candidates[i];
    if (!shaped.shaping) continue;
    for (int j = 0; j < st.candidate_count; ++j) {
      const PlanCandidate& twin = st.candidates[j];
      if (twin.shaping || twin.action != shaped.action) continue;
      ++pairs;
      EXPECT_LE(shaped.clearance_m, twin.clearance_m + 1e-12) << SupportActionName(shaped.action);
      if (HeadingDistanceDeg(shaped.predicted_heading_deg, twin.predicted_heading_deg) > 10.0)
        ++bent;
    }
  }
  EXPECT_EQ(pairs, kMaxPlanCandidates / 2);
  EXPECT_GT(bent, 0);  // the shaping is predicted to bend some candidates (else nothing is tested)
}

// `auto` with inertia_shaping on makes every candidate shaped (docs/api.md): there are no
// unshaped twins, so each candidate is scored as the same action requested alone is.
TEST(SupportPlanner, ForcedShapingScoresEachCandidateAsItsFixedAction) {
  SensorFrame s;
  GroundTruth t;
  FallControllerConfig config;
  // An object beside the default path (40° off it, 0.5 m out): the intervals the candidates are
  // scored over decide how close to it they count.
  const double heading_deg = DefaultTiltHeading_deg(s, t);
  ASSERT_TRUE(std::isfinite(heading_deg));
  config.inertia_shaping = true;
  auto run = [&](SupportAction action) {
    config.support_action = action;
    auto c = TiltedWithObject(config, s, t, heading_deg + 40.0, 0.5, 0.05);
    EXPECT_TRUE(c);
    return c;
  };
  const auto automatic = run(SupportAction::kAuto);
  const FallStatus& st = automatic->status();
  ASSERT_EQ(st.candidate_count, kMaxPlanCandidates / 2);
  int compared = 0;
  for (SupportAction a :
       {SupportAction::kNone, SupportAction::kLiftLeft, SupportAction::kLiftRight}) {
    const auto fixed = run(a);
    ASSERT_TRUE(fixed->status().clearance_m);
    for (int i = 0; i < st.candidate_count; ++i) {
      if (st.candidates[i].action != a) continue;
      EXPECT_TRUE(st.candidates[i].shaping);
      EXPECT_NEAR(st.candidates[i].clearance_m, *fixed->status().clearance_m, 1e-9)
          << SupportActionName(a);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 3);
}

TEST(SupportPlanner, StepsNeverLandOnAnObject) {
  FallControllerConfig config;
  config.support_action = SupportAction::kStepRight;
  config.target_heading_deg = 60.0;
  SensorFrame s;
  GroundTruth t;
  auto free_floor = testing::StandingController(s, t, config);
  ASSERT_TRUE(free_floor);
  TiltUntilTrigger(*free_floor, s, t);
  ASSERT_EQ(free_floor->plan().action, SupportAction::kStepRight);
  const Eigen::Vector2d p_step = free_floor->plan().p_W_step;
  // An object exactly where that step landed: the new step keeps off it.
  auto c = testing::StandingController(s, t, config);
  ASSERT_TRUE(c);
  const double radius_m = 0.04;
  c->SetObjects({{p_step, radius_m, 1.0}});
  TiltUntilTrigger(*c, s, t);
  const SupportPlan& plan = c->plan();
  ASSERT_EQ(plan.action, SupportAction::kStepRight);
  auto model = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(model);
  const auto foot =
      SoleFootprint_W(model.model->Sole(Side::kRight), plan.p_W_step, plan.yaw_W_step_rad);
  // The sole outline (corners and points every tenth of each edge) outside the object (+ the
  // clearance kept).
  for (int i = 0; i < 4; ++i) {
    for (double f = 0.0; f < 1.0; f += 0.1) {
      const Eigen::Vector2d p = foot[i] + f * (foot[(i + 1) % 4] - foot[i]);
      EXPECT_GT((p - p_step).norm(), radius_m);
    }
  }
  EXPECT_GT((plan.p_W_step - p_step).norm(), radius_m);
}

// The trigger tick's work stays bounded (issue: ≤ 1 ms on the 1 kHz loop; bench/planner_bench
// times it): auto weighs ten candidates with a coarse-to-fine step search, the shaped steps only
// around their unshaped step; an explicit step ranks its grid with the coarse predictor and
// predicts only its best cells at full accuracy (it predicted all 960 at full accuracy before).
TEST(SupportPlanner, TriggerWorkIsBounded) {
  SensorFrame s;
  GroundTruth t;
  FallControllerConfig config;
  config.support_action = SupportAction::kAuto;
  auto c = testing::StandingController(s, t, config);
  ASSERT_TRUE(c);
  c->SetObjects({{Eigen::Vector2d(0.35, 0.0) + c->state().p_W_com.head<2>(), 0.08, 1.0}});
  TiltUntilTrigger(*c, s, t);
  ASSERT_EQ(c->status().candidate_count, kMaxPlanCandidates);
  std::printf("auto: %d full + %d coarse predictions\n", c->status().trigger_predictions,
              c->status().trigger_search_predictions);
  EXPECT_GT(c->status().trigger_predictions, 0);
  EXPECT_LE(c->status().trigger_predictions, 40);
  EXPECT_LE(c->status().trigger_search_predictions, 300);

  config.support_action = SupportAction::kStepRight;
  config.target_heading_deg = 60.0;
  auto step = testing::StandingController(s, t, config);
  ASSERT_TRUE(step);
  TiltUntilTrigger(*step, s, t);
  ASSERT_EQ(step->plan().action, SupportAction::kStepRight);
  std::printf("step_right: %d full + %d coarse predictions\n", step->status().trigger_predictions,
              step->status().trigger_search_predictions);
  EXPECT_LE(step->status().trigger_predictions, 20);
  EXPECT_GT(step->status().trigger_search_predictions, 100);  // the whole grid, ranked
}

}  // namespace
}  // namespace safefall
