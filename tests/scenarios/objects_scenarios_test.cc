// Scenario (f): objects in the default fall path, `auto` against no control.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/heading.h"
#include "server/common/build_paths.h"
#include "tests/scenarios/scenario_util.h"

namespace safefall {
namespace {

constexpr double kForward_N = 1.2 * 8.5;  // 1.2 × the smallest toppling steady push (forward)
constexpr double kObjectDistance_m = 0.35;

// Object in the default path: hit without control, missed with auto (binary, no tolerance).
TEST(Scenario, F_ObjectInTheDefaultPathIsMissedWithAuto) {
  TrialRequest req = SteadyPush("stand", 0.0, kForward_N);
  req.objects.push_back({"vase", kObjectDistance_m, 0.0, 0.06, 0.3, 1.0});
  const TrialResult none = RunScenario(req, "f_none");
  req.controller.support_action = SupportAction::kAuto;
  const TrialResult aut = RunScenario(req, "f_auto");
  ASSERT_TRUE(none.fell);
  ASSERT_TRUE(aut.fell);
  EXPECT_EQ(none.objects_hit.size(), 1u);
  EXPECT_TRUE(aut.objects_hit.empty()) << "auto used " << aut.support_action_used;
  EXPECT_NE(aut.support_action_used, "none");
}

// Over 8 push headings, an object placed where the uncontrolled fall goes: auto never hits
// more objects than no control (the criterion), and misses the object at least for the
// straight forward and backward pushes (lifting cannot turn a sideways fall over the outer foot
// edge, and the diagonal pushes are 1.8× harder; measured: 2 of 8 misses, docs/controller.md).
TEST(Scenario, F_AutoNeverWorseThanNoneOverEightHeadings) {
  int auto_misses = 0;
  for (int k = 0; k < 8; ++k) {
    const double push_heading = -180.0 + 45.0 * k;
    const double force =
        std::abs(std::remainder(push_heading, 180.0)) > 1.0 ? 1.8 * kForward_N : kForward_N;
    TrialRequest req = SteadyPush("stand", push_heading, force);
    const TrialResult probe = RunScenario(req, "f8_probe_" + std::to_string(k));
    ASSERT_TRUE(probe.fell) << push_heading;
    const Eigen::Vector2d d = DirectionFromHeadingDeg(*probe.fall_heading_deg);
    req.objects.push_back(
        {"obj", kObjectDistance_m * d.x(), kObjectDistance_m * d.y(), 0.06, 0.3, 1.0});
    const TrialResult none = RunScenario(req, "f8_none_" + std::to_string(k));
    req.controller.support_action = SupportAction::kAuto;
    const TrialResult aut = RunScenario(req, "f8_auto_" + std::to_string(k));
    EXPECT_LE(aut.objects_hit.size(), none.objects_hit.size()) << "push " << push_heading;
    if (aut.objects_hit.empty()) ++auto_misses;
  }
  EXPECT_GE(auto_misses, 2);
}

// A push from the front with an object behind: auto throws a foot forward against the backward
// fall from the stance heel (docs/controller.md *Throw stall*). The throw stops the CoM's motion
// and the robot tips over the stance sole toward the swing side (measured −90.5° … −93.0° /
// +90.9°); the step is predicted as that stall (−102.7° / +102.7°) within the 15°. Before
// the stall model the rigid-body step model predicted −126.0° … −126.3° / +126.0° (33–36° off).
TEST(Scenario, F_AForwardThrowInABackwardFallIsPredictedAsAStall) {
  for (const double push_heading : {180.0, 170.0, -170.0}) {
    TrialRequest req = SteadyPush("stand", push_heading, 19.0);
    req.push.height_m = 0.35;
    req.objects.push_back({"obj", -0.35, 0.0, 0.06, 0.3, 1.0});
    req.controller.support_action = SupportAction::kAuto;
    const TrialResult r =
        RunScenario(req, "f_throw_" + std::to_string(static_cast<int>(push_heading)));
    ASSERT_TRUE(r.fell) << push_heading;
    ASSERT_TRUE(r.predicted_heading_deg && r.fall_heading_deg) << push_heading;
    EXPECT_EQ(r.support_action_used.rfind("step_", 0), 0u) << push_heading;
    EXPECT_TRUE(r.objects_hit.empty()) << push_heading;
    EXPECT_LE(HeadingDistanceDeg(*r.predicted_heading_deg, *r.fall_heading_deg), 15.0)
        << "push " << push_heading << ": predicted " << *r.predicted_heading_deg << ", measured "
        << *r.fall_heading_deg;
  }
}

}  // namespace
}  // namespace safefall

namespace safefall {
namespace {

// No trigger after pushes the robot survives, and a trigger before every fall: random short
// pushes (fixed seed, 2–35 N × 0.05–0.3 s, any heading, no release) straddling the threshold.
TEST(Scenario, RandomPushesTriggerIfAndOnlyIfTheRobotFalls) {
  ExpectRandomPushesTriggerIffFall(3, [](int, TrialRequest&) {});
}

}  // namespace
}  // namespace safefall
