// The plausibility guard (server/sim/physical_guard.h): a state no NAO reaches is divergence —
// sim_diverged + reset, and the trial in progress reports diverged: true. The pushes here are
// far beyond what the API accepts (docs/api.md Physical limits); the simulation itself does not
// validate, so they show what the guard catches whatever the cause.
#include "server/sim/physical_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/scene_model.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

TEST(PhysicalGuard, StandingRobotIsPlausible) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  ASSERT_TRUE(scene) << error;
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(world.Step());
  EXPECT_EQ(NonPhysicalReason(world), "");
}

TEST(PhysicalGuard, FarAwayOrFastRobotIsNot) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  ASSERT_TRUE(scene) << error;
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  const mjModel* m = world.model();
  // The robot's root is its free joint: qpos[0..2] position, qvel[0..2] linear velocity.
  int root = -1;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE && scene->IsRobotBody(m->jnt_bodyid[j])) root = j;
  }
  ASSERT_GE(root, 0);
  const int qa = m->jnt_qposadr[root], va = m->jnt_dofadr[root];
  world.data()->qpos[qa] = 1600.0;  // the 500 N × 5 s push of the bug report
  mj_forward(m, world.data());
  EXPECT_NE(NonPhysicalReason(world).find("CoM at"), std::string::npos);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  world.data()->qvel[va] = 50.0;
  mj_forward(m, world.data());
  EXPECT_NE(NonPhysicalReason(world).find("speed"), std::string::npos);
}

TEST(PhysicalGuard, AFlingingPushIsDivergenceAndTheTrialSaysSo) {
  std::string error;
  auto sim = Simulation::Create({}, &error);
  ASSERT_TRUE(sim) << error;
  std::vector<TrialEvent> events;
  sim->SetEventSink([&](const TrialEvent& e) { events.push_back(e); });
  PushSpec push;
  push.force_N = 5000;  // 20× what the API accepts
  push.duration_s = 2.0;
  ApiError serr;
  ASSERT_GT(sim->Push(push, &serr), 0);
  bool diverged = false;
  for (int i = 0; i < 4000 && !sim->TrialFinished(); ++i) {
    if (!sim->StepControl()) diverged = true;
  }
  EXPECT_TRUE(diverged);
  auto r = sim->TakeFinishedTrial();
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->diverged);
  EXPECT_FALSE(r->fell);
  const auto diverged_event = std::find_if(
      events.begin(), events.end(), [](const TrialEvent& e) { return e.event == "sim_diverged"; });
  ASSERT_NE(diverged_event, events.end());
  EXPECT_TRUE(diverged_event->detail.rfind("non-physical", 0) == 0 ||
              diverged_event->detail.rfind("physics", 0) == 0)
      << diverged_event->detail;
  // The reset that follows is announced with its cause.
  const auto reset_event = std::find_if(diverged_event, events.end(), [](const TrialEvent& e) {
    return e.event == "reset" && e.cause == "sim_diverged";
  });
  EXPECT_NE(reset_event, events.end());
  // Reset: the robot stands at the origin again and the next step is fine.
  Snapshot s;
  sim->FillSnapshot(s);
  EXPECT_LT(s.p_W_com.head<2>().norm(), 0.1);
  EXPECT_TRUE(sim->StepControl());
}

}  // namespace
}  // namespace safefall
