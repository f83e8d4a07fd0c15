// The server's own work per robot frame on the NAO backend: a sensor frame's bytes in → decode
// and gate → SensorFrame → fall controller on the IMU estimate (no ground truth) → command frame
// bytes out. No sockets (their cost is the kernel's); the target is ≤ 2 ms per frame.
#include <benchmark/benchmark.h>

#include "controller/fall/fall_controller.h"
#include "server/common/build_paths.h"
#include "server/nao/link_protocol.h"

namespace safefall {
namespace {

void BM_NaoFrameInToCommandOut(benchmark::State& state) {
  std::string error;
  auto controller =
      FallController::Create(std::string(DefaultModelDir()) + "/nao.xml", &error,
                             EstimatorKind::kImuFsr);  // the robot has no ground truth
  if (!controller) {
    state.SkipWithError(error.c_str());
    return;
  }
  FallControllerConfig config;
  controller->SetConfig(config);
  link::SensorMsg s;
  const double stand[] = {0, 0,    1.4, 0.3,  -1.4, -0.5, 0,    0,   0,   -0.4, 0.8, -0.4, 0,
                          0, -0.4, 0.8, -0.4, 0,    1.4,  -0.3, 1.4, 0.5, 0,    0.5, 0.5};
  for (int i = 0; i < link::kNumLinkJoints; ++i) s.q_rad[i] = stand[i];
  s.accel_T_m_s2 = {0, 0, 9.81};
  s.fsr_N.fill(6.5);
  SensorFrame sensors;
  link::ToSensorFrame(s, &sensors);
  controller->Reset(sensors, nullptr, sensors.q_rad);
  link::SensorGate gate(1e9);
  JointCommand command;
  std::uint64_t seq = 0;
  std::size_t bytes_out = 0;
  for (auto _ : state) {
    state.PauseTiming();
    s.seq = ++seq;
    s.t_robot_s = 0.012 * static_cast<double>(seq);
    s.q_rad[9] = -0.4 + 1e-4 * static_cast<double>(seq % 7);     // new angles every frame
    const std::vector<std::uint8_t> in = link::EncodeSensor(s);  // (the bridge's work)
    state.ResumeTiming();
    link::Message m;
    std::string reason;
    if (!link::DecodePayload(in.data() + 4, in.size() - 4, &m, &reason) ||
        !gate.Accept(m.sensor, s.t_robot_s, &reason)) {
      state.SkipWithError(reason.c_str());
      return;
    }
    link::ToSensorFrame(m.sensor, &sensors);
    controller->Update(sensors, nullptr, command);
    link::CommandMsg c;
    c.seq = seq;
    c.answers = m.sensor.seq;
    link::JointVectorToLink(command.q_target_rad, 0.0, &c.q_rad);
    link::JointVectorToLink(command.stiffness, 0.0, &c.stiffness);
    const std::vector<std::uint8_t> out = link::EncodeCommand(c);
    bytes_out += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["command_bytes"] = static_cast<double>(bytes_out) / static_cast<double>(seq);
}
BENCHMARK(BM_NaoFrameInToCommandOut)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safefall

BENCHMARK_MAIN();
