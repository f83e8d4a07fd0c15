// The actuator push (push.kind "actuator"): a kinematic rod with real contact. It arrives, touches
// and tips the robot; it does not touch it before it arrives; it retracts at the trigger; a rod
// that would miss the robot is rejected.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/heading.h"
#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

PushSpec Rod(double heading_deg, double speed_mps = 0.1, double stroke_m = 0.2,
             double duration_s = 3.0) {
  PushSpec p;
  p.kind = "actuator";
  p.heading_deg = heading_deg;
  p.speed_mps = speed_mps;
  p.stroke_m = stroke_m;
  p.duration_s = duration_s;
  return p;
}

std::shared_ptr<const SceneModel> Scene() {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  EXPECT_TRUE(scene) << error;
  return scene;
}

// The world alone: the rod starts 1 cm behind the torso and touches it only after ≈ 0.1 s at
// 0.1 m/s; while it pushes, the robot's CoM moves forward.
TEST(ActuatorPush, NoContactBeforeTheRodArrivesThenItPushes) {
  MujocoWorld world(Scene());
  world.ResetToKeyframe(world.scene().key_stand);
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(world.Step());  // settle
  const Eigen::Vector3d p_W_com0 = world.RobotCom();
  const Eigen::Vector3d p_W_aim(p_W_com0.x(), p_W_com0.y(), 0.37);
  ASSERT_TRUE(world.StartRodPush(p_W_aim, Eigen::Vector3d::UnitX(), 0.1, 0.2, 3.0));
  const double x_tip0 = world.RodTipWorld().x();
  EXPECT_LT(x_tip0, p_W_com0.x());  // behind the robot
  const int gap_steps = static_cast<int>(kRodStartGap_m / 0.1 / world.timestep_s());
  for (int i = 0; i < gap_steps * 8 / 10; ++i) ASSERT_TRUE(world.Step());
  EXPECT_FALSE(world.RodTouchedRobot()) << "contact before the rod arrived";
  EXPECT_NEAR(world.RodTipWorld().x() - x_tip0, 0.8 * kRodStartGap_m, 1e-3);
  for (int i = 0; i < gap_steps; ++i) ASSERT_TRUE(world.Step());
  EXPECT_TRUE(world.RodTouchedRobot());
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(world.Step());
  EXPECT_GT(world.RobotCom().x() - p_W_com0.x(), 0.01);  // pushed forward
}

// From behind (and 20° off it) the rod tips the (uncontrolled) robot over in the push direction,
// and the trial records it. (From the side the standing robot's wide stance holds it within the
// 0.2 m stroke.)
TEST(ActuatorPush, RodTipsTheRobotInThePushDirection) {
  for (double heading : {0.0, 20.0}) {
    TrialRequest r;
    r.push = Rod(heading);
    r.controller.enabled = false;
    TrialResult result;
    ApiError error;
    ASSERT_TRUE(RunTrial(r, DefaultModelDir(), &result, &error)) << error.message;
    ASSERT_TRUE(result.fell) << heading;
    // The toe edge turns a slightly oblique push forward (measured: 20° → ≈ 0°).
    EXPECT_LE(HeadingDistanceDeg(*result.fall_heading_deg, heading), 25.0) << heading;
    EXPECT_LE(std::abs(*result.fall_heading_deg), 25.0) << heading;
    ASSERT_FALSE(result.frames.empty());
    EXPECT_EQ(result.frames.front().bodies.back().name, "push_rod");  // for replay
  }
}

// A slow rod that stops short (1 cm of travel = just the gap) touches nothing and the robot stands.
TEST(ActuatorPush, ShortStrokeDoesNotReachTheRobot) {
  TrialRequest r;
  r.push = Rod(0.0, 0.1, 0.5 * kRodStartGap_m, 1.0);
  TrialResult result;
  ApiError error;
  ASSERT_TRUE(RunTrial(r, DefaultModelDir(), &result, &error)) << error.message;
  EXPECT_FALSE(result.fell);
}

// release_on_trigger: at fall_detected the rod retracts (its tip moves back) and is parked.
TEST(ActuatorPush, ReleaseOnTriggerRetractsTheRod) {
  SimulationOptions options;
  std::string load_error;
  auto sim = Simulation::Create(options, &load_error);
  ASSERT_TRUE(sim) << load_error;
  ApiError error;
  ASSERT_TRUE(sim->Reset("stand", 0, &error));
  for (int i = 0; i < 200; ++i) sim->StepControl();
  PushSpec p = Rod(0.0);
  p.release_on_trigger = true;
  ASSERT_GT(sim->Push(p, &error), 0) << error.message;
  Snapshot s;
  double tip_at_trigger = NAN, tip_max = -1e9;
  bool retracted = false, parked = false;
  for (int i = 0; i < 3000 && !parked; ++i) {
    sim->StepControl();
    sim->FillSnapshot(s);
    const bool triggered = s.controller_status.trigger_time_s.has_value();
    if (s.push) {
      EXPECT_EQ(s.push->kind, "actuator");
      const double x = s.push->p_W_application.x();
      if (!triggered) {
        EXPECT_TRUE(s.push->active);
        tip_max = std::max(tip_max, x);
      } else {
        if (std::isnan(tip_at_trigger)) tip_at_trigger = x;
        EXPECT_FALSE(s.push->active);
        if (x < tip_at_trigger - 0.02) retracted = true;
      }
    } else if (triggered) {
      parked = s.bodies.back().name == "push_rod" && s.bodies.back().pos.z() < -0.5;
    }
  }
  ASSERT_FALSE(std::isnan(tip_at_trigger)) << "never triggered";
  EXPECT_TRUE(retracted);
  EXPECT_TRUE(parked);
}

TEST(ActuatorPush, RodThatMissesTheRobotIsRejected) {
  SimulationOptions options;
  std::string load_error;
  auto sim = Simulation::Create(options, &load_error);
  ASSERT_TRUE(sim) << load_error;
  ApiError error;
  PushSpec p = Rod(0.0);
  p.height_m = 0.9;  // above the head (the NAO is 0.58 m tall)
  EXPECT_EQ(sim->Push(p, &error), 0);
  EXPECT_EQ(error.field, "height_m");
  // Nothing changed: no push is out and the rod is still parked under the floor.
  Snapshot snap;
  sim->FillSnapshot(snap);
  EXPECT_FALSE(snap.push.has_value());
  bool rod_seen = false;
  for (const auto& b : snap.bodies) {
    if (b.name != "push_rod") continue;
    rod_seen = true;
    EXPECT_LT(b.pos.z(), 0.0);
  }
  EXPECT_TRUE(rod_seen);
}

}  // namespace
}  // namespace safefall
