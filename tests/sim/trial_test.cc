// Headless push trials on the real NAO model (no fall control): physics sanity, determinism,
// fall-end detection and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "controller/heading.h"
#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

TrialResult RunOrFail(const TrialRequest& request) {
  TrialResult result;
  ApiError error;
  EXPECT_TRUE(RunTrial(request, DefaultModelDir(), &result, &error)) << error.message;
  return result;
}

TrialRequest PushFrom(double heading_deg, double force_N = 20.0, double duration_s = 0.3) {
  TrialRequest r;
  r.push.heading_deg = heading_deg;
  r.push.force_N = force_N;
  r.push.duration_s = duration_s;
  return r;
}

TEST(Trial, PushFromBehindToplesItForward) {
  const TrialResult r = RunOrFail(PushFrom(0.0));
  ASSERT_TRUE(r.fell);
  EXPECT_LE(std::abs(*r.fall_heading_deg), 15.0);
  EXPECT_FALSE(r.com_track.empty());
}

TEST(Trial, PushFromTheLeftToplesItToTheRight) {
  const TrialResult r = RunOrFail(PushFrom(90.0));
  ASSERT_TRUE(r.fell);
  EXPECT_NEAR(*r.fall_heading_deg, 90.0, 30.0);
}

TEST(Trial, PushFromTheFrontToplesItBackward) {
  const TrialResult r = RunOrFail(PushFrom(180.0));
  ASSERT_TRUE(r.fell);
  EXPECT_LE(HeadingDistanceDeg(*r.fall_heading_deg, 180.0), 30.0);
}

TEST(Trial, AxisPushesFallWithin30DegreesOfThePush) {
  for (double h : {0.0, 90.0, 180.0, -90.0}) {
    const TrialResult r = RunOrFail(PushFrom(h));
    ASSERT_TRUE(r.fell) << h;
    EXPECT_LE(HeadingDistanceDeg(*r.fall_heading_deg, h), 30.0) << "push heading " << h;
  }
}

TEST(Trial, WeakPushIsSurvived) {
  const TrialResult r = RunOrFail(PushFrom(0.0, 2.0, 0.3));
  EXPECT_FALSE(r.fell);
  EXPECT_FALSE(r.fall_heading_deg.has_value());
}

TEST(Trial, SameRequestAndSeedGiveBitIdenticalResults) {
  TrialRequest req = PushFrom(30.0);
  req.seed = 7;
  req.profile = Profile::NaoHardware();  // with sensor noise, so the seed matters
  const TrialResult a = RunOrFail(req);
  const TrialResult b = RunOrFail(req);
  ASSERT_EQ(a.com_track.size(), b.com_track.size());
  for (std::size_t i = 0; i < a.com_track.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.com_track[i].p_W_com.data(), b.com_track[i].p_W_com.data(),
                          3 * sizeof(double)),
              0)
        << "sample " << i;
  }
  EXPECT_EQ(a.fall_heading_deg, b.fall_heading_deg);
}

TEST(Trial, ObjectInTheFallPathIsReportedHit) {
  TrialRequest req = PushFrom(0.0);
  req.objects.push_back({"vase", 0.35, 0.0, 0.06, 0.3, 1.0});
  req.objects.push_back({"far", -1.0, 1.0, 0.06, 0.3, 1.0});
  const TrialResult r = RunOrFail(req);
  ASSERT_TRUE(r.fell);
  ASSERT_EQ(r.objects_hit.size(), 1u);
  EXPECT_EQ(r.objects_hit[0], "vase");
}

TEST(Trial, ShortTimeBoundEndsTheTrialAsNotFallen) {
  TrialRequest req = PushFrom(0.0);
  req.max_time_s = 0.2;  // the fall takes ≈ 0.5 s
  const TrialResult r = RunOrFail(req);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(*r.fall_end_time_s, 0.2, 0.002);
}

// Defect 3 (issue 12): Profile::torque_scale acts. With a tenth of the stall torque the servos
// cannot hold the legs against a push the full-torque robot survives or falls from differently;
// before the fix both trials were identical.
TEST(Trial, TorqueScaleLimitsTheServos) {
  TrialRequest full = PushFrom(0.0);
  TrialRequest weak = full;
  weak.profile.torque_scale = 0.1;
  TrialResult a, b;
  ApiError error;
  ASSERT_TRUE(RunTrial(full, DefaultModelDir(), &a, &error)) << error.message;
  ASSERT_TRUE(RunTrial(weak, DefaultModelDir(), &b, &error)) << error.message;
  ASSERT_FALSE(a.com_track.empty());
  ASSERT_FALSE(b.com_track.empty());
  const std::size_t n = std::min(a.com_track.size(), b.com_track.size()) - 1;
  EXPECT_GT((a.com_track[n].p_W_com - b.com_track[n].p_W_com).norm(), 0.005)
      << "the same CoM track at 10 % and 100 % torque";
  EXPECT_TRUE(b.fell);  // a tenth of the torque cannot hold the robot up
}

TEST(Trial, UnknownPoseIsRejected) {
  TrialRequest req = PushFrom(0.0);
  req.pose = "handstand";
  TrialResult result;
  ApiError error;
  EXPECT_FALSE(RunTrial(req, DefaultModelDir(), &result, &error));
  EXPECT_EQ(error.field, "pose");
}

TEST(Trial, UnknownBodyIsRejected) {
  TrialRequest req = PushFrom(0.0);
  req.push.body = "tail";
  TrialResult result;
  ApiError error;
  EXPECT_FALSE(RunTrial(req, DefaultModelDir(), &result, &error));
  EXPECT_EQ(error.code, "not_found");
}

TEST(Trial, MissingModelReportsMujocoError) {
  TrialResult result;
  ApiError error;
  EXPECT_FALSE(RunTrial(PushFrom(0.0), "/nonexistent", &result, &error));
  EXPECT_NE(error.message.find("/nonexistent"), std::string::npos);
}

TEST(Simulation, DivergenceIsDetectedAndReset) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  ASSERT_TRUE(scene) << error;
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  world.data()->qvel[0] = NAN;
  EXPECT_FALSE(world.Step());
}

TEST(Simulation, StandsStillWithoutPush) {
  std::string error;
  auto sim = Simulation::Create({}, &error);
  ASSERT_TRUE(sim) << error;
  Snapshot before, after;
  sim->FillSnapshot(before);
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(sim->StepControl());
  sim->FillSnapshot(after);
  EXPECT_LT((after.p_W_com - before.p_W_com).norm(), 0.01);
  EXPECT_NEAR(sim->time_s(), 2.0, 1e-9);
}

TEST(Simulation, LivePushYieldsATrialResult) {
  std::string error;
  auto sim = Simulation::Create({}, &error);
  ASSERT_TRUE(sim) << error;
  std::vector<std::string> events;
  sim->SetEventSink([&](const TrialEvent& e) { events.push_back(e.event); });
  PushSpec push;
  push.force_N = 20;
  push.duration_s = 0.3;
  ApiError serr;
  ASSERT_GT(sim->Push(push, &serr), 0);
  for (int i = 0; i < 4000 && !sim->TrialFinished(); ++i) sim->StepControl();
  auto r = sim->TakeFinishedTrial();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->source, "live");
  EXPECT_TRUE(r->fell);
  // One emitter per event: "trial_done" is the session's (when it stores the trial), not the
  // simulation's.
  EXPECT_EQ(std::find(events.begin(), events.end(), "trial_done"), events.end());
  EXPECT_EQ(std::count(events.begin(), events.end(), "push_started"), 1);
  EXPECT_EQ(std::count_if(r->events.begin(), r->events.end(),
                          [](const TrialEvent& e) { return e.event == "push_started"; }),
            1);
  ASSERT_FALSE(r->frames.empty());
  EXPECT_EQ(r->frames.front().bodies.size(), 25u);
  EXPECT_NEAR(r->frames.back().t_s, r->com_track.back().t_s, 1e-9);
}

}  // namespace
}  // namespace safefall
