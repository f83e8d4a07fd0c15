// Throughput of the simulation, side by side in one run (issue 7): raw MuJoCo stepping of the NAO
// scene with no controller, whole trials with the fall controller in each mode, one controller
// tick, and encoding one state snapshot. `scripts/bench` runs this and prints the ratios.
//
// Every trial benchmark reports `steps_per_s` (physics steps per wall second) so it can be
// divided by BM_RawPhysics's figure.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>

#include "controller/fall/fall_controller.h"
#include "server/api/json_codec.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/sim_robot.h"
#include "server/sim/simulation.h"
#include "server/sim/sweep.h"

namespace safefall {
namespace {

constexpr double kForce_N = 20.0, kDuration_s = 0.3, kHorizon_s = 1.2;

std::shared_ptr<const SceneModel> Scene() {
  static std::shared_ptr<const SceneModel> scene = [] {
    std::string error;
    auto s = LoadSceneModel(SAFEFALL_MODEL_DIR, {}, &error);
    if (!s) {
      std::cerr << error << '\n';
      std::exit(1);
    }
    return s;
  }();
  return scene;
}

// MuJoCo alone: the stand keyframe's ctrl held, the same push as the trials, 1.2 s of a fall.
void BM_RawPhysics(benchmark::State& state) {
  MujocoWorld world(Scene());
  long steps = 0;
  for (auto _ : state) {
    world.ResetToKeyframe(world.scene().KeyframeOf("stand"));
    world.StartPush(world.scene().torso_body, Eigen::Vector3d(kForce_N, 0, 0),
                    Eigen::Vector3d(world.data()->xipos + 3 * world.scene().torso_body),
                    kDuration_s);
    const int n = static_cast<int>(kHorizon_s / world.timestep_s());
    for (int i = 0; i < n; ++i) world.Step();
    steps += n;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawPhysics)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A whole trial (settle 0.2 s, push, fall) with the controller in the given mode.
void BM_Trial(benchmark::State& state, const char* strategy) {
  SweepStrategy s;
  if (!SweepStrategy::Parse(strategy, &s)) std::abort();
  TrialRequest request;
  request.push.force_N = kForce_N;
  request.push.duration_s = kDuration_s;
  request.push.heading_deg = 0;
  request.controller.support_action = s.action;
  request.controller.inertia_shaping = s.inertia_shaping;
  std::string error;
  auto sim = Simulation::Create({}, &error);
  if (!sim) std::abort();
  long steps = 0;
  for (auto _ : state) {
    TrialResult result;
    SimError err;
    if (!RunTrialOn(*sim, request, &result, &err)) {
      state.SkipWithError(err.message.c_str());
      return;
    }
    steps += std::lround(sim->time_s() / sim->physics_timestep_s());
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Trial, none, "none")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Trial, lift_right, "lift_right")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Trial, step_right, "step_right")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Trial, inertia_shaping, "none+is")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Trial, lift_right_is, "lift_right+is")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Trial, step_right_is, "step_right+is")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Trial, auto, "auto")->Unit(benchmark::kMillisecond)->MinTime(2.0);

// One controller tick on a standing robot (balancing: estimate + detect).
void BM_ControllerTick(benchmark::State& state) {
  MujocoWorld world(Scene());
  world.ResetToKeyframe(world.scene().KeyframeOf("stand"));
  SimRobot robot(world, Profile::Ideal(), 1);
  std::string error;
  auto controller = FallController::Create(SAFEFALL_MODEL_DIR "/nao.xml", &error);
  if (!controller) std::abort();
  SensorFrame sensors;
  GroundTruth truth;
  JointCommand command;
  robot.ReadSensors(sensors);
  robot.ReadGroundTruth(truth);
  controller->Reset(sensors, &truth, sensors.q_rad);
  for (auto _ : state) {
    controller->Update(sensors, &truth, command);
    benchmark::DoNotOptimize(command);
  }
}
BENCHMARK(BM_ControllerTick)->Unit(benchmark::kMicrosecond);

// One physics step, for the tick-to-step ratio.
void BM_PhysicsStep(benchmark::State& state) {
  MujocoWorld world(Scene());
  world.ResetToKeyframe(world.scene().KeyframeOf("stand"));
  for (auto _ : state) world.Step();
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

// Encoding one live snapshot as the JSON text of a WebSocket state frame.
void BM_EncodeSnapshot(benchmark::State& state) {
  std::string error;
  auto sim = Simulation::Create({}, &error);
  if (!sim) std::abort();
  for (int i = 0; i < 100; ++i) sim->StepControl();
  Snapshot snapshot;
  std::size_t bytes = 0;
  for (auto _ : state) {
    sim->FillSnapshot(snapshot);
    const std::string text = DumpJson(ToJson(snapshot));
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes_per_frame"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeSnapshot)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safefall

BENCHMARK_MAIN();
