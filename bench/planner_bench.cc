// Cost of the trigger tick, the one controller tick that predicts and plans (issue 15 item 3:
// ≤ 1 ms worst case). Real physics up to the trigger: a steady push on the standing robot is
// simulated once per push heading and the controller's inputs are recorded; each iteration
// replays them into a fresh controller (untimed) and times only the tick that triggers.
// Reported: the mean (manual time = the tick's thread CPU time) and the worst tick (`max_us`).
//   build/bench/planner_bench [--benchmark_filter=Auto]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iostream>

#include "controller/fall/fall_controller.h"
#include "controller/heading.h"
#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/scene_model.h"
#include "server/sim/sim_robot.h"

namespace safefall {
namespace {

// This thread's CPU time [s]: the tick's own cost, unaffected by other processes sharing the
// cores (wall time on a loaded machine would time the scheduler).
double ThreadCpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Recording {
  std::vector<SensorFrame> sensors;
  std::vector<GroundTruth> truth;
  JointVector q_hold{};
};

std::vector<AvoidObject> Objects(double push_heading_deg) {
  // Three objects around the default fall direction (the push direction), 0.3–0.5 m away: every
  // candidate kind is weighed.
  std::vector<AvoidObject> out;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d d = DirectionFromHeadingDeg(push_heading_deg + 40.0 * (k - 1));
    out.push_back({(0.3 + 0.1 * k) * d, 0.08, 1.0});
  }
  return out;
}

std::unique_ptr<FallController> MakeController(const FallControllerConfig& config,
                                               double push_heading_deg) {
  std::string error;
  auto c = FallController::Create(std::string(DefaultModelDir()) + "/nao.xml", &error);
  if (!c) {
    std::cerr << error << "\n";
    std::exit(1);
  }
  c->SetConfig(config);
  c->SetObjects(Objects(push_heading_deg));
  return c;
}

// Simulates the push with the controller running, recording its inputs up to the trigger.
Recording Record(const FallControllerConfig& config, double push_heading_deg, double force_N) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  if (!scene) {
    std::cerr << error << "\n";
    std::exit(1);
  }
  MujocoWorld world(scene);
  world.ResetToKeyframe(world.scene().KeyframeOf("stand"));
  SimRobot robot(world, Profile::Ideal(), 1);
  auto controller = MakeController(config, push_heading_deg);
  Recording rec;
  SensorFrame s;
  GroundTruth t;
  (void)robot.ReadSensors(s);
  robot.ReadGroundTruth(t);
  rec.q_hold = s.q_rad;
  robot.Reset(1, rec.q_hold);
  (void)robot.ReadSensors(s);
  controller->Reset(s, &t, rec.q_hold);
  const int body = mj_name2id(world.model(), mjOBJ_BODY, "torso");
  const Eigen::Vector2d dir = DirectionFromHeadingDeg(push_heading_deg);
  JointCommand cmd;
  bool pushed = false;
  for (int tick = 0; tick < 4000; ++tick) {
    (void)robot.ReadSensors(s);
    robot.ReadGroundTruth(t);
    rec.sensors.push_back(s);
    rec.truth.push_back(t);
    controller->Update(s, &t, cmd);
    if (controller->status().phase != FallPhase::kBalancing) return rec;
    robot.WriteCommand(cmd);
    if (!pushed && world.time_s() > 0.2) {
      const mjData* d = world.data();
      world.StartPush(body, Eigen::Vector3d(force_N * dir.x(), force_N * dir.y(), 0.0),
                      Eigen::Vector3d(d->xipos + 3 * body), 2.0);
      pushed = true;
    }
    const int steps = std::max(
        1, static_cast<int>(std::lround(Profile::Ideal().control_period_s / world.timestep_s())));
    for (int k = 0; k < steps; ++k) {
      robot.ApplyDueCommands();
      if (!world.Step()) break;
    }
  }
  std::cerr << "no trigger at push heading " << push_heading_deg << "\n";
  std::exit(1);
}

void TriggerTick(benchmark::State& state, SupportAction action, bool with_objects) {
  const double heading = static_cast<double>(state.range(0));
  FallControllerConfig config;
  config.support_action = action;
  const Recording rec =
      Record(config, heading, std::abs(std::remainder(heading, 180)) > 1 ? 20 : 12);
  auto controller = MakeController(config, heading);
  if (!with_objects) controller->SetObjects({});
  JointCommand cmd;
  double max_us = 0.0;
  for (auto _ : state) {
    controller->SetConfig(config);
    controller->Reset(rec.sensors.front(), &rec.truth.front(), rec.q_hold);
    for (std::size_t i = 0; i + 1 < rec.sensors.size(); ++i)
      controller->Update(rec.sensors[i], &rec.truth[i], cmd);
    const double t0 = ThreadCpu_s();
    controller->Update(rec.sensors.back(), &rec.truth.back(), cmd);
    const double s = ThreadCpu_s() - t0;
    benchmark::DoNotOptimize(cmd);
    if (controller->status().phase == FallPhase::kBalancing) state.SkipWithError("no trigger");
    state.SetIterationTime(s);
    max_us = std::max(max_us, 1e6 * s);
  }
  state.counters["max_us"] = max_us;
  state.counters["candidates"] = controller->status().candidate_count;
}

void BM_TriggerTickAutoObjects(benchmark::State& s) { TriggerTick(s, SupportAction::kAuto, true); }
void BM_TriggerTickStepRight(benchmark::State& s) {
  TriggerTick(s, SupportAction::kStepRight, true);
}
void BM_TriggerTickNone(benchmark::State& s) { TriggerTick(s, SupportAction::kNone, false); }
BENCHMARK(BM_TriggerTickAutoObjects)
    ->DenseRange(-135, 180, 45)
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TriggerTickStepRight)
    ->Arg(0)
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TriggerTickNone)
    ->Arg(0)
    ->UseManualTime()
    ->Iterations(30)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safefall

BENCHMARK_MAIN();
