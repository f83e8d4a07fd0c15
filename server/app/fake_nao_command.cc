// `safefall fake-nao`: the emulated NAO (server/nao/fake_nao.h) until SIGINT/SIGTERM.
#include <csignal>
#include <cstdio>
#include <string>

#include "server/app/cli_util.h"
#include "server/app/commands.h"
#include "server/nao/fake_nao.h"

namespace safefall {
namespace {

constexpr const char* kCommand = "safefall fake-nao";
constexpr const char* kUsage =
    "usage: safefall fake-nao [options]\n"
    "\n"
    "Emulates a NAO's low-level interface: MuJoCo at 1 kHz in real time behind a Unix socket in\n"
    "the robot's own format, for the bridge (bridge/safefall_bridge.py) to drive. See "
    "docs/nao.md.\n"
    "\n"
    "options:\n"
    "  --mode lola|dcm     lola: V6 LoLA MessagePack at 83 Hz (default); dcm: V5 DCM-style 10 ms\n"
    "  --socket PATH       Unix socket of the robot interface (default /tmp/safefall-fake-nao)\n"
    "  --control-port N    loopback TCP port of the control channel (push, faults, state);\n"
    "                      0 = any free one (default), printed on stdout\n"
    "  --control-host A    address of the control channel (default 127.0.0.1)\n"
    "  --pose NAME         stand (default), single_support_left or single_support_right\n"
    "  --seed N            sensor noise seed (default 1)\n"
    "  --fsr-noise N       FSR noise sigma [N] (default 0.1)\n"
    "  --foot-shape S      curved (default: the real NAO's sole outline) or rectangular (the box\n"
    "                      the controller assumes; models/nao/SOURCES.md)\n"
    "  --body-id TEXT      RobotConfig body id (default FAKE-NAO-0001)\n"
    "  --model-dir DIR     directory with scene.xml and nao.xml (default: models/nao)\n"
    "  --lockstep          wait for the client's reply to each cycle before stepping on (tests\n"
    "                      on a loaded machine: slower than real time instead of late cycles)\n"
    "  -h, --help          this text\n"
    "\n"
    "control channel: one JSON object per line, one JSON reply per line, e.g.\n"
    "  {\"op\":\"push\",\"heading_deg\":0,\"force_N\":40,\"duration_s\":0.1}\n"
    "  {\"op\":\"push\",\"kind\":\"actuator\",\"heading_deg\":0,\"speed_mps\":0.1,"
    "\"stroke_m\":0.2,\"duration_s\":3}\n"
    "                      (the paper's linear actuator: a rod; {\"op\":\"push_end\"} retracts "
    "it)\n"
    "  {\"op\":\"fault\",\"kind\":\"stall\",\"duration_s\":0.2}   (drop, late, freeze, cut, chest, "
    "hot)\n"
    "  {\"op\":\"reset\",\"pose\":\"stand\"}   {\"op\":\"state\"}\n";

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

}  // namespace

int RunFakeNaoCommand(int argc, char** argv) {
  FakeNaoOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--lockstep") {
      options.lockstep = true;
      continue;
    }
    std::string value;
    bool bad = false;
    long n = 0;
    double x = 0;
    if (cli::TakeValue(argc, argv, &i, "--mode", &value, &bad, kCommand)) {
      if (bad) return 2;
      if (value == "lola") {
        options.mode = FakeNaoOptions::Mode::kLola;
      } else if (value == "dcm") {
        options.mode = FakeNaoOptions::Mode::kDcm;
      } else {
        std::fprintf(stderr, "%s: --mode must be lola or dcm, got '%s'\n", kCommand, value.c_str());
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--socket", &value, &bad, kCommand)) {
      if (bad) return 2;
      options.socket_path = value;
    } else if (cli::TakeValue(argc, argv, &i, "--control-port", &value, &bad, kCommand)) {
      if (bad || !cli::ParseInt(value, "--control-port", 0, 65535, &n, kCommand)) return 2;
      options.control_port = static_cast<std::uint16_t>(n);
    } else if (cli::TakeValue(argc, argv, &i, "--control-host", &value, &bad, kCommand)) {
      if (bad) return 2;
      options.control_host = value;
    } else if (cli::TakeValue(argc, argv, &i, "--pose", &value, &bad, kCommand)) {
      if (bad) return 2;
      options.pose = value;
    } else if (cli::TakeValue(argc, argv, &i, "--seed", &value, &bad, kCommand)) {
      if (bad || !cli::ParseInt(value, "--seed", 0, 1L << 40, &n, kCommand)) return 2;
      options.seed = static_cast<std::uint64_t>(n);
    } else if (cli::TakeValue(argc, argv, &i, "--fsr-noise", &value, &bad, kCommand)) {
      if (bad || !cli::ParseDouble(value, "--fsr-noise", 0, 10, &x, kCommand)) return 2;
      options.fsr_noise_N = x;
    } else if (cli::TakeValue(argc, argv, &i, "--foot-shape", &value, &bad, kCommand)) {
      if (bad) return 2;
      if (value == kFootShapeNames[0]) {
        options.foot_shape = FootShape::kRectangular;
      } else if (value == kFootShapeNames[1]) {
        options.foot_shape = FootShape::kCurved;
      } else {
        std::fprintf(stderr, "%s: --foot-shape must be curved or rectangular, got '%s'\n", kCommand,
                     value.c_str());
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--body-id", &value, &bad, kCommand)) {
      if (bad) return 2;
      options.body_id = value;
    } else if (cli::TakeValue(argc, argv, &i, "--model-dir", &value, &bad, kCommand)) {
      if (bad) return 2;
      options.model_dir = value;
    } else {
      std::fprintf(stderr, "%s: unknown option '%s' (see --help)\n", kCommand, arg.c_str());
      return 2;
    }
  }
  std::string error;
  std::unique_ptr<FakeNao> nao = FakeNao::Create(options, &error);
  if (!nao) {
    std::fprintf(stderr, "%s: %s\n", kCommand, error.c_str());
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("fake-nao: %s socket %s (cycle %.0f ms), control 127.0.0.1:%u\n",
              options.mode == FakeNaoOptions::Mode::kLola ? "lola" : "dcm",
              nao->socket_path().c_str(), nao->cycle_period_s() * 1e3,
              static_cast<unsigned>(nao->control_port()));
  std::fflush(stdout);
  nao->Run(g_stop);
  std::fputs("fake-nao: stopped\n", stderr);
  return 0;
}

}  // namespace safefall
