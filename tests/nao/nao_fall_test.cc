// End to end through the robot path: fake NAO (MuJoCo + LoLA socket) ← bridge ← link ← NaoRobot
// ← fall controller on the IMU + FSR estimate (no ground truth), paced by the robot's frames.
// The paper's lift-right push: the controller lifts the right foot and the fake NAO's own ground
// truth fall heading agrees with the simulator backend's trial of the same push within 10°; the
// server's trial (estimated) is recorded; then the link faults: the bridge reaches its safe state
// within 100 ms of the last valid command (robot time) and the server side sees the link lost
// within 3 cycles.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "controller/fall/fall_controller.h"
#include "controller/heading.h"
#include "lift_right_push.h"
#include "nao_processes.h"
#include "server/nao/estimated_scene.h"
#include "server/nao/nao_robot.h"
#include "server/nao/robot_trial.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

struct RobotRun {
  TrialResult trial;
  nlohmann::json fake_state;  // the fake NAO's ground truth at the end
  double max_work_s = 0.0;    // frame in → command out, the largest
  int frames = 0;
  double tilt_heading_deg = 0.0;  // of the estimated torso tilt at the end
};

// The live loop of a robot backend, in miniature: one controller tick per robot frame.
bool RunOnFakeNao(testing::FakeNaoRig& rig, const TrialRequest& request, RobotRun* out) {
  NaoLinkOptions o;
  o.port = rig.link_port;
  NaoRobot robot(o);
  std::string error;
  if (!robot.Connect(&error)) {
    ADD_FAILURE() << error;
    return false;
  }
  auto controller = FallController::Create(std::string(DefaultModelDir()) + "/nao.xml", &error,
                                           EstimatorKind::kImuFsr);  // no ground truth on a robot
  if (!controller) {
    ADD_FAILURE() << error;
    return false;
  }
  FallControllerConfig config = request.controller;
  config.enabled = true;
  controller->SetConfig(config);
  // Loading the controller's model can outlast the link's loss timeout: start on a fresh frame.
  if (!robot.WaitForFrame(0.5)) {
    ADD_FAILURE() << "no sensor frame after the controller was built";
    return false;
  }
  SensorFrame sensors;
  EXPECT_EQ(robot.ReadSensors(sensors), SensorRead::kFresh);
  controller->Reset(sensors, nullptr, sensors.q_rad);
  JointCommand command;
  RobotTrialRecorder trial;
  // The scene posed by the estimate: the trial ends at a non-foot body on the floor, as the
  // server's does.
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  if (!scene) {
    ADD_FAILURE() << error;
    return false;
  }
  std::unique_ptr<mjData, void (*)(mjData*)> fk(mj_makeData(scene->model.get()), mj_deleteData);
  // Settle 0.3 s, then push.
  const double t_start = robot.latest().t_robot_s;
  bool pushed = false, released = false;
  FallPhase last_phase = FallPhase::kBalancing;
  while (true) {
    if (!robot.WaitForFrame(0.5)) {
      ADD_FAILURE() << "link lost during the trial";
      return false;
    }
    const auto work_start = std::chrono::steady_clock::now();
    EXPECT_EQ(robot.ReadSensors(sensors), SensorRead::kFresh);
    controller->Update(sensors, nullptr, command);
    robot.WriteCommand(command);
    out->max_work_s = std::max(
        out->max_work_s,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - work_start).count());
    ++out->frames;
    const double t = robot.latest().t_robot_s - t_start;
    const FallStatus& status = controller->status();
    if (!pushed && t >= 0.3) {
      nlohmann::json push = {{"op", "push"},
                             {"kind", request.push.kind},
                             {"heading_deg", request.push.heading_deg},
                             {"duration_s", request.push.duration_s}};
      if (request.push.IsActuator()) {
        push["speed_mps"] = request.push.speed_mps;
        push["stroke_m"] = request.push.stroke_m;
      } else {
        push["force_N"] = request.push.force_N;
      }
      const auto r = rig.Control(push);
      if (!r.value("ok", false)) {
        ADD_FAILURE() << r.dump();
        return false;
      }
      trial.Start(t, controller->state(), request, "push_started");
      pushed = true;
    }
    if (status.phase != last_phase) {
      // A trigger with an action goes from balancing to acting in one tick.
      if (status.phase == FallPhase::kFalling ||
          (last_phase == FallPhase::kBalancing && status.phase == FallPhase::kActing)) {
        trial.AddEvent(t, "fall_detected");
        if (request.push.release_on_trigger && !released) {
          rig.Control({{"op", "push_end"}});
          released = true;
        }
      }
      if (status.phase == FallPhase::kActing) {
        trial.AddEvent(t, "action_started", std::string(SupportActionName(status.action_used)));
      }
      last_phase = status.phase;
    }
    if (pushed) {
      PoseSceneByEstimate(*scene, controller->state(), fk.get());
      trial.Tick(t, controller->state(), status, {}, NonFootBodyOnFloor(*scene, fk.get()));
      if (!trial.active()) break;
    }
    if (t > 10.0) {
      ADD_FAILURE() << "no trial end within 10 s";
      return false;
    }
  }
  out->tilt_heading_deg = trial.tilt_heading_deg();
  out->trial = *trial.Take();
  // Let the fake NAO's own (ground-truth) trial finish too: keep commanding until it reports it.
  for (int i = 0; i < 300; ++i) {
    out->fake_state = rig.Control({{"op", "state"}});
    if (out->fake_state.contains("trial")) break;
    if (!robot.WaitForFrame(0.5)) break;
    EXPECT_EQ(robot.ReadSensors(sensors), SensorRead::kFresh);
    controller->Update(sensors, nullptr, command);
    robot.WriteCommand(command);
  }
  return true;
}

// The paper's push (a linear actuator, PaperLiftRightRequest) through the fake NAO: the fall
// itself (the fake NAO's ground truth) lands within 10° of the simulator backend's trial of the
// same push, and the controller's estimate of it (the trial recorded without ground truth) within
// 5° of that truth.
TEST(NaoEndToEnd, PaperLiftRightThroughTheFakeNaoMatchesTheSimulator) {
  const TrialRequest request = testing::PaperLiftRightRequest();
  TrialResult sim;
  ApiError sim_error;
  ASSERT_TRUE(RunTrial(request, DefaultModelDir(), &sim, &sim_error)) << sim_error.message;
  ASSERT_TRUE(sim.fell);
  ASSERT_TRUE(sim.fall_heading_deg);

  testing::FakeNaoRig rig("lola", {}, {"--lockstep"});
  ASSERT_TRUE(rig.ok());
  RobotRun run;
  ASSERT_TRUE(RunOnFakeNao(rig, request, &run));
  ASSERT_TRUE(run.trial.fell);
  ASSERT_TRUE(run.trial.fall_heading_deg);
  EXPECT_EQ(run.trial.support_action_used, "lift_right");
  ASSERT_TRUE(run.fake_state.contains("trial")) << run.fake_state.dump();
  const double truth_deg = run.fake_state["trial"].value("fall_heading_deg", 999.0);
  std::printf(
      "paper lift-right (rod %.2f m/s): simulator %.1f deg, fake NAO trial (estimated CoM) %.1f "
      "deg, fake NAO ground truth %.1f deg (estimated torso tilt at the end %.1f deg); server "
      "work per frame max %.3f ms over %d frames\n",
      request.push.speed_mps, *sim.fall_heading_deg, *run.trial.fall_heading_deg, truth_deg,
      run.tilt_heading_deg, run.max_work_s * 1e3, run.frames);
  EXPECT_LE(HeadingDistanceDeg(truth_deg, *sim.fall_heading_deg), 10.0);
  EXPECT_LE(HeadingDistanceDeg(*run.trial.fall_heading_deg, truth_deg), 5.0);
  EXPECT_GT(run.trial.com_track.size(), 10u);  // the estimated CoM track is recorded
}

// Holds the robot over the link for `seconds` (one command per frame); returns false if the
// link was lost.
bool Hold(NaoRobot& robot, const JointVector& q, double seconds) {
  JointCommand c;
  c.q_target_rad = q;
  const double t0 = robot.latest().t_robot_s;
  while (robot.latest().t_robot_s - t0 < seconds) {
    if (!robot.WaitForFrame(0.5)) return false;
    robot.WriteCommand(c);
  }
  return true;
}

// The bridge's safety events after `after_t` (robot time).
std::vector<nlohmann::json> SafetyEvents(const testing::FakeNaoRig& rig, double after_t) {
  std::vector<nlohmann::json> out;
  for (const auto& e : rig.BridgeEvents()) {
    if (e.value("kind", "") == "safety" && e.value("t_robot_s", 0.0) > after_t) out.push_back(e);
  }
  return out;
}

void ExpectSafeWithin100ms(const std::vector<nlohmann::json>& events, const char* what) {
  ASSERT_FALSE(events.empty()) << what << ": no safe state";
  const auto& e = events.front();
  EXPECT_TRUE(e["to"] == "hold" || e["to"] == "limp") << e.dump();
  // Robot time from the last valid command, less the lateness of the robot's own cycle (the
  // fake NAO runs late when this machine is overloaded).
  EXPECT_LE(e.value("since_last_valid_ms", 1e9) - e.value("cycle_late_ms", 0.0), 100.0)
      << what << ": " << e.dump();
}

// The fake NAO's control channel (open to scripts) refuses the pushes the API refuses, with the
// API's ranges (kPushLimits), and a refused push starts nothing.
TEST(FakeNaoControl, PushesOutsideTheApiRangesAreRefusedAndStartNothing) {
  testing::FakeNaoRig rig;
  ASSERT_TRUE(rig.ok());
  const PushLimits& L = kPushLimits;
  const nlohmann::json refused[] = {
      {{"op", "push"}, {"heading_deg", 0}, {"force_N", L.max_force_N + 1}, {"duration_s", 0.1}},
      {{"op", "push"},
       {"heading_deg", 0},
       {"force_N", L.max_force_N},
       {"duration_s", 1.01 * L.max_impulse_Ns / L.max_force_N}},
      {{"op", "push"}, {"heading_deg", 0}, {"force_N", 10}, {"duration_s", L.max_duration_s + 1}},
      {{"op", "push"}, {"heading_deg", 181}, {"force_N", 10}, {"duration_s", 0.1}},
      {{"op", "push"},
       {"heading_deg", 0},
       {"force_N", 10},
       {"duration_s", 0.1},
       {"height_m", L.max_height_m + 0.1}},
      {{"op", "push"},
       {"kind", "actuator"},
       {"heading_deg", 0},
       {"speed_mps", L.max_rod_speed_mps + 0.1},
       {"stroke_m", 0.2},
       {"duration_s", 1}},
      {{"op", "push"},
       {"kind", "actuator"},
       {"heading_deg", 0},
       {"speed_mps", 0.1},
       {"stroke_m", L.max_rod_stroke_m + 0.1},
       {"duration_s", 1}},
  };
  for (const nlohmann::json& r : refused) {
    const nlohmann::json reply = rig.Control(r);
    EXPECT_FALSE(reply.value("ok", true)) << r.dump();
    EXPECT_FALSE(reply.value("error", std::string()).empty()) << r.dump();
    EXPECT_FALSE(rig.Control({{"op", "state"}}).value("push_active", true)) << r.dump();
  }
  // At the limit it is accepted.
  EXPECT_TRUE(rig.Control({{"op", "push"},
                           {"heading_deg", 0},
                           {"force_N", L.max_force_N},
                           {"duration_s", L.max_impulse_Ns / L.max_force_N}})
                  .value("ok", false));
  EXPECT_TRUE(rig.Control({{"op", "state"}}).value("push_active", false));
}

TEST(NaoLinkFaults, ServerGoneStallCorruptionAndReplay) {
  testing::FakeNaoRig rig;
  ASSERT_TRUE(rig.ok());
  NaoLinkOptions o;
  o.port = rig.link_port;
  auto robot = std::make_unique<NaoRobot>(o);
  std::string error;
  ASSERT_TRUE(robot->Connect(&error)) << error;
  SensorFrame s;
  EXPECT_EQ(robot->ReadSensors(s), SensorRead::kFresh);
  const JointVector stand = s.q_rad;
  ASSERT_TRUE(Hold(*robot, stand, 0.5));
  ASSERT_EQ(robot->latest().safety, link::SafetyState::kActive);

  // 1. The server stops commanding (a stalled server): safe state within 100 ms.
  double t_mark = robot->latest().t_robot_s;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(robot->WaitForFrame(0.5));  // read, do not answer
  ExpectSafeWithin100ms(SafetyEvents(rig, t_mark), "server stalled");
  EXPECT_EQ(robot->latest().safety, link::SafetyState::kHold);
  ASSERT_TRUE(Hold(*robot, stand, 0.3));  // the link is back: active again
  EXPECT_EQ(robot->latest().safety, link::SafetyState::kActive);

  // 2. A 200 ms stall of the robot's frames: the server sees the link lost within 3 cycles;
  //    the bridge, starved of robot cycles, cannot command either; frames resume after it.
  ASSERT_TRUE(rig.Control({{"op", "fault"}, {"kind", "stall"}, {"duration_s", 0.2}})["ok"]);
  auto last_frame = std::chrono::steady_clock::now();
  bool lost = false;
  double detected_after_s = 0.0;
  while (std::chrono::steady_clock::now() - last_frame < std::chrono::milliseconds(400)) {
    if (robot->WaitForFrame(0.002)) {
      last_frame = std::chrono::steady_clock::now();
      JointCommand c;
      c.q_target_rad = stand;
      robot->WriteCommand(c);
    } else if (robot->link().Lost()) {
      detected_after_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame).count();
      lost = true;
      break;
    }
  }
  EXPECT_TRUE(lost) << "the 200 ms stall was not seen as a lost link";
  EXPECT_TRUE(robot->link().Health().lost);
  std::printf(
      "stall: link lost seen %.1f ms after the last frame (threshold 2.5 cycles = %.0f ms)\n",
      detected_after_s * 1e3, 2.5 * robot->GetCapabilities().control_period_s * 1e3);
  ASSERT_TRUE(Hold(*robot, stand, 0.5));
  EXPECT_FALSE(robot->link().Health().lost);

  // 3. Corrupted and replayed frames are refused by the bridge and counted, never applied.
  const std::uint64_t refused_before = robot->latest().refused_commands;
  robot->link().SendRaw({0, 0, 0, 3, 0xc1, 0x00, 0x00});  // not MessagePack
  robot->link().ReplayLastCommand();                      // the same seq again
  ASSERT_TRUE(Hold(*robot, stand, 0.3));
  EXPECT_GE(robot->latest().refused_commands, refused_before + 2);
  EXPECT_EQ(robot->latest().safety, link::SafetyState::kActive);

  // 4. The server disappears (its socket closed): the bridge holds within 100 ms.
  t_mark = robot->latest().t_robot_s;
  robot.reset();  // the server process is gone (socket closed)
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ExpectSafeWithin100ms(SafetyEvents(rig, t_mark), "server gone");
}

TEST(NaoLinkFaults, BridgeKilledIsSeenAsLinkLostWithinThreeCycles) {
  testing::FakeNaoRig rig;
  ASSERT_TRUE(rig.ok());
  NaoLinkOptions o;
  o.port = rig.link_port;
  NaoRobot robot(o);
  std::string error;
  ASSERT_TRUE(robot.Connect(&error)) << error;
  SensorFrame s;
  EXPECT_EQ(robot.ReadSensors(s), SensorRead::kFresh);
  ASSERT_TRUE(Hold(robot, s.q_rad, 0.3));
  rig.bridge->Kill();  // SIGKILL: no goodbye
  // The closed socket is noticed at once; a silent bridge (stall above) within 2.5 cycles.
  // Frames the bridge sent just before it died may still be in the socket's buffer (a loaded
  // machine delays this thread, not the kill): those are read first, then the loss.
  int frames_after_kill = 0;
  while (frames_after_kill < 10 && robot.WaitForFrame(0.5)) ++frames_after_kill;
  EXPECT_LE(frames_after_kill, 3) << "frames read after the bridge was killed";
  EXPECT_TRUE(robot.link().Lost());
  EXPECT_TRUE(robot.link().Health().lost);
}

}  // namespace
}  // namespace safefall
