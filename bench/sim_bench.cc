// Throughput of the simulation, side by side in one run (issue 7): raw MuJoCo stepping of the NAO
// scene with no controller, whole trials with the fall controller in each mode, one controller
// tick, and encoding one state snapshot. `scripts/bench` runs this and prints the ratios.
//
// Every trial benchmark reports `steps_per_s` (physics steps per CPU second) so it can be divided
// by a raw-physics figure. Two denominators: BM_RawPhysics (a fixed 1.2 s fall, MuJoCo alone)
// and, in BM_TrialVsReplay/<mode>, the replay of the very physics inputs (ctrl, push force) that
// the trial of that mode applied, step for step, with nothing but mj_step: the same trajectory
// and contacts at the cost of MuJoCo alone, so its `ratio` is the fraction of MuJoCo's
// throughput that the controller, sensors, recorder and trial bookkeeping leave
// (docs/performance.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <vector>

#include "controller/fall/fall_controller.h"
#include "server/api/json_codec.h"
#include "server/common/build_paths.h"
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
    auto s = LoadSceneModel(DefaultModelDir(), {}, &error);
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
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawPhysics)->Unit(benchmark::kMillisecond);

TrialRequest BenchRequest(const char* strategy) {
  SweepStrategy s;
  if (!SweepStrategy::Parse(strategy, &s)) std::abort();
  TrialRequest request;
  request.push.force_N = kForce_N;
  request.push.duration_s = kDuration_s;
  request.push.heading_deg = 0;
  request.controller.support_action = s.action;
  request.controller.inertia_shaping = s.inertia_shaping;
  return request;
}

// A whole trial (settle 0.2 s, push, fall) with the controller in the given mode.
void BM_Trial(benchmark::State& state, const char* strategy) {
  const TrialRequest request = BenchRequest(strategy);
  std::string error;
  auto sim = Simulation::Create({}, &error);
  if (!sim) std::abort();
  long steps = 0;
  for (auto _ : state) {
    TrialResult result;
    ApiError err;
    if (!RunTrialOn(*sim, request, &result, &err)) {
      state.SkipWithError(err.message.c_str());
      return;
    }
    steps += std::lround(sim->time_s() / sim->physics_timestep_s());
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

// ---- replaying a trial's physics inputs --------------------------------------------------------

// What each mj_step of a trial was given: the state before its first step, then per step the
// actuator controls and applied body forces. Captured with MuJoCo's control callback, which
// mj_step calls inside mj_forward after SimRobot wrote ctrl and the world the push force; an
// mj_forward outside a step (reset, snapshot) at the same sim time is overwritten by the step's.
// The positions seen there are kept too, so that the replay can prove it retraced the trial.
struct InputTrace {
  std::vector<double> qpos_start, qvel_start;
  std::vector<double> times_s;
  std::vector<double> ctrl, xfrc, qpos;  // per step: nu, 6·nbody, nq
};
InputTrace* g_trace = nullptr;
bool g_replay_exact = true;
std::size_t g_replay_steps = 0;  // distinct sim times seen by CheckReplayStep
double g_replay_last_time_s = 0.0;

template <typename T>
void Store(std::vector<T>& v, std::size_t step, const T* src, std::size_t n) {
  v.resize((step + 1) * n);
  std::memcpy(v.data() + step * n, src, n * sizeof(T));
}

void RecordStepInputs(const mjModel* m, mjData* d) {
  InputTrace& t = *g_trace;
  if (t.times_s.empty() || t.times_s.back() != d->time) t.times_s.push_back(d->time);
  const std::size_t step = t.times_s.size() - 1;
  Store(t.ctrl, step, d->ctrl, static_cast<std::size_t>(m->nu));
  Store(t.xfrc, step, d->xfrc_applied, static_cast<std::size_t>(6 * m->nbody));
  Store(t.qpos, step, d->qpos, static_cast<std::size_t>(m->nq));
  if (step == 0) {
    t.qpos_start.assign(d->qpos, d->qpos + m->nq);
    t.qvel_start.assign(d->qvel, d->qvel + m->nv);
  }
}

// The same point of each replayed step (same de-duplication by sim time as the recording):
// positions bit-identical to the trial's?
void CheckReplayStep(const mjModel* m, mjData* d) {
  if (g_replay_steps == 0 || d->time != g_replay_last_time_s) ++g_replay_steps;
  g_replay_last_time_s = d->time;
  const std::size_t step = g_replay_steps - 1;
  if (step >= g_trace->times_s.size()) {
    g_replay_exact = false;
    return;
  }
  const double* expected = g_trace->qpos.data() + step * static_cast<std::size_t>(m->nq);
  g_replay_exact = g_replay_exact && std::memcmp(d->qpos, expected, sizeof(double) * m->nq) == 0;
}

// Replays `trace` on `d` with mj_step alone (reset as a trial's: keyframe, then mj_forward).
void Replay(const InputTrace& trace, const mjModel* m, mjData* d, int key) {
  mj_resetDataKeyframe(m, d, key);
  d->time = trace.times_s[0];
  std::memcpy(d->qpos, trace.qpos_start.data(), trace.qpos_start.size() * sizeof(double));
  std::memcpy(d->qvel, trace.qvel_start.data(), trace.qvel_start.size() * sizeof(double));
  mj_forward(m, d);
  const auto nu = static_cast<std::size_t>(m->nu), nx = static_cast<std::size_t>(6 * m->nbody);
  for (std::size_t i = 0; i < trace.times_s.size(); ++i) {
    std::memcpy(d->ctrl, trace.ctrl.data() + i * nu, nu * sizeof(double));
    std::memcpy(d->xfrc_applied, trace.xfrc.data() + i * nx, nx * sizeof(double));
    mj_step(m, d);
  }
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A trial and the replay of its physics inputs, alternately, each iteration: `ratio` is the
// median over iterations of (replay CPU time / trial CPU time) = trial throughput / mj_step-alone
// throughput on the same trajectory. Alternating pairs of ≈ 20 ms cancel the slow phases of a
// shared machine that separate benchmarks run seconds apart do not.
void BM_TrialVsReplay(benchmark::State& state, const char* strategy) {
  const TrialRequest request = BenchRequest(strategy);
  std::string error;
  auto sim = Simulation::Create({}, &error);
  if (!sim) std::abort();
  // The trial, once, with the callback recording its inputs.
  InputTrace trace;
  {
    TrialResult result;
    ApiError err;
    g_trace = &trace;
    mjcb_control = RecordStepInputs;
    const bool ok = RunTrialOn(*sim, request, &result, &err);
    mjcb_control = nullptr;
    if (!ok) {
      state.SkipWithError(err.message.c_str());
      return;
    }
  }
  MujocoWorld world(Scene());
  const int key = world.scene().KeyframeOf("stand");
  // One checked replay (the callback compares every step), then the timed ones without it.
  g_replay_exact = true;
  g_replay_steps = 0;
  mjcb_control = CheckReplayStep;
  Replay(trace, world.model(), world.data(), key);
  mjcb_control = nullptr;
  g_trace = nullptr;
  const bool exact = g_replay_exact && g_replay_steps == trace.times_s.size();
  const auto steps = static_cast<double>(trace.times_s.size());
  double trial_s = 0.0, replay_s = 0.0;
  std::vector<double> ratios;
  for (auto _ : state) {
    TrialResult result;
    ApiError err;
    const double t0 = ThreadCpuSeconds();
    if (!RunTrialOn(*sim, request, &result, &err)) {
      state.SkipWithError(err.message.c_str());
      return;
    }
    const double t1 = ThreadCpuSeconds();
    Replay(trace, world.model(), world.data(), key);
    const double t2 = ThreadCpuSeconds();
    trial_s += t1 - t0;
    replay_s += t2 - t1;
    ratios.push_back((t2 - t1) / (t1 - t0));
  }
  std::sort(ratios.begin(), ratios.end());
  const auto n = static_cast<double>(ratios.size());
  state.counters["trial_steps_per_s"] = steps * n / trial_s;
  state.counters["replay_steps_per_s"] = steps * n / replay_s;
  state.counters["ratio"] = ratios[ratios.size() / 2];
  // 1: the replay retraced the trial's trajectory bit for bit (same contacts, same work).
  state.counters["replay_exact"] = exact ? 1.0 : 0.0;
}

#define SAFEFALL_TRIAL_BENCH(name, strategy)                                  \
  BENCHMARK_CAPTURE(BM_Trial, name, strategy)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(BM_TrialVsReplay, name, strategy)->Unit(benchmark::kMillisecond)
SAFEFALL_TRIAL_BENCH(none, "none");
SAFEFALL_TRIAL_BENCH(lift_right, "lift_right");
SAFEFALL_TRIAL_BENCH(step_right, "step_right");
SAFEFALL_TRIAL_BENCH(inertia_shaping, "none+is");
SAFEFALL_TRIAL_BENCH(lift_right_is, "lift_right+is");
SAFEFALL_TRIAL_BENCH(step_right_is, "step_right+is");
SAFEFALL_TRIAL_BENCH(auto, "auto");

// One controller tick on a standing robot (balancing: estimate + detect).
// `with_truth`: the OracleEstimator (ground-truth torso pose, the simulation's default) or the
// ImuFsrEstimator (IMU attitude + anchor foot, Eq. 10–13, the nao_hardware profile's).
void ControllerTick(benchmark::State& state, bool with_truth) {
  MujocoWorld world(Scene());
  world.ResetToKeyframe(world.scene().KeyframeOf("stand"));
  SimRobot robot(world, Profile::Ideal(), 1);
  std::string error;
  auto controller =
      FallController::Create(std::string(DefaultModelDir()) + "/nao.xml", &error,
                             with_truth ? EstimatorKind::kOracle : EstimatorKind::kImuFsr);
  if (!controller) std::abort();
  SensorFrame sensors;
  GroundTruth truth;
  JointCommand command;
  (void)robot.ReadSensors(sensors);  // the simulated robot is always read
  robot.ReadGroundTruth(truth);
  const GroundTruth* t = with_truth ? &truth : nullptr;
  controller->Reset(sensors, t, sensors.q_rad);
  // New joint angles every tick, as on a real robot (a repeated configuration would let the
  // solver skip its kinematics): one knee alternates by 1 µrad.
  const double knee_rad = sensors.q_rad[kLKneePitch];
  bool odd = false;
  for (auto _ : state) {
    sensors.q_rad[kLKneePitch] = knee_rad + (odd ? 1e-6 : 0.0);
    odd = !odd;
    controller->Update(sensors, t, command);
    benchmark::DoNotOptimize(command);
  }
}
void BM_ControllerTick(benchmark::State& state) { ControllerTick(state, true); }
void BM_ControllerTickImu(benchmark::State& state) { ControllerTick(state, false); }
BENCHMARK(BM_ControllerTick)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControllerTickImu)->Unit(benchmark::kMicrosecond);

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
