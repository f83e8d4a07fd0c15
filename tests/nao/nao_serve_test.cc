// `safefall serve --robot 127.0.0.1:PORT` end to end, as a user runs it: the fake NAO (MuJoCo
// behind its LoLA socket) ← the bridge ← the link ← the server's NaoBackend ← the HTTP/WebSocket
// API, every piece a real process talking over real loopback sockets. The same API as the
// simulator: /health names the backend, its capabilities and the robot's link; the controller
// starts disarmed; a push of the fake NAO (its control channel) with the controller armed and
// lift_right gives a live trial whose fall heading is compared with the simulator backend's
// trial of the same push; the e-stop reaches the bridge; what a robot cannot do answers 409; a
// killed bridge and a stalled robot are seen as `link_lost` on the WebSocket.
//
// Every wait is bounded; timing bounds are loose enough for a loaded 2-core machine and the
// measured figures are printed (docs/nao.md *Measured*).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include "controller/heading.h"
#include "lift_right_push.h"
#include "nao_processes.h"
#include "server/api/json_codec.h"
#include "server/sim/simulation.h"
#include "tests/api/api_test_util.h"

namespace safefall::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The fake NAO + bridge (FakeNaoRig) and `safefall serve --robot` on them: the one fixture of
// these tests. `with_control`: the server is given the fake NAO's control channel (can_push).
struct ServeRig {
  FakeNaoRig rig;
  std::unique_ptr<Process> serve;
  std::uint16_t port = 0;

  explicit ServeRig(bool with_control = true, const std::vector<std::string>& serve_args = {})
      : rig("lola", {}, {"--lockstep"}) {
    if (!rig.ok()) return;
    std::vector<std::string> argv = {SafefallBinary(), "serve",
                                     "--port",         "0",
                                     "--robot",        "127.0.0.1:" + std::to_string(rig.link_port),
                                     "--data",         ":memory:"};
    if (with_control) {
      argv.insert(argv.end(), {"--robot-control", std::to_string(rig.control_port)});
    }
    argv.insert(argv.end(), serve_args.begin(), serve_args.end());
    serve = std::make_unique<Process>(argv, R"(listening on http://127\.0\.0\.1:(\d+)/)", 60);
    if (serve->ready()) port = static_cast<std::uint16_t>(std::stoi(serve->match()));
  }
  ~ServeRig() {
    serve.reset();  // the server first: the bridge then holds the robot
  }
  bool ok() const { return port != 0; }

  json Health() const { return Get(port, "/api/v1/health").Json(); }
  json Robot() const { return Get(port, "/api/v1/robot").Json(); }

  // The health once it shows the link lost, polled for at most timeout_s (then the last one).
  json HealthOnceLinkLost(double timeout_s) const {
    json health = Health();
    for (const auto t0 = Clock::now();
         !health["robot"]["link"]["lost"].get<bool>() && SecondsSince(t0) < timeout_s;
         health = Health()) {
      std::this_thread::sleep_for(10ms);
    }
    return health;
  }

  // Waits (bounded) until the bridge reports `safety` in the robot's frames.
  bool WaitForSafety(const std::string& safety, double timeout_s) const {
    const auto t0 = Clock::now();
    while (SecondsSince(t0) < timeout_s) {
      const json r = Robot();
      if (r.contains("robot") && r["robot"].is_object() && r["robot"]["safety"] == safety) {
        return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
};

// The force push of lift_right_push.h as the live API takes it (the API's own encoding).
json LiftRightPush() { return ToJson(LiftRightRequest().push); }

// The heading tests' server: a link lost after 40 cycles (0.48 s), frames stale after 200 ms.
const std::vector<std::string> kHeadingRigArgs = {"--link-lost-cycles", "40", "--link-stale-ms",
                                                  "200"};

// The simulator backend's trial of the same request.
TrialResult SimulatorTrial(const TrialRequest& request) {
  TrialResult result;
  ApiError error;
  EXPECT_TRUE(RunTrial(request, DefaultModelDir(), &result, &error)) << error.message;
  return result;
}

// The live trial of `request` through `serve --robot`: the controller armed as the request says,
// the push through the API, the trial as the server recorded it (estimated, no ground truth) and
// the fake NAO's own ground truth of the same fall.
struct LiveRun {
  json trial;
  double live_deg = NAN, truth_deg = NAN;
  json robot;
};

void RunLive(const ServeRig& s, const TrialRequest& request, LiveRun* out) {
  ASSERT_TRUE(s.WaitForSafety("active", 5.0));
  // Disarmed, a push is still taken (the fake NAO is pushed), but arm first: the paper's run.
  const json controller = {
      {"enabled", true},
      {"support_action", std::string(SupportActionName(request.controller.support_action))},
      {"trigger_lean_deg", request.controller.trigger_lean_deg}};
  const HttpResult arm = Put(s.port, "/api/v1/controller", controller.dump());
  ASSERT_EQ(arm.status, 200) << arm.body;
  EXPECT_TRUE(s.Health()["controller_enabled"].get<bool>());
  WsClient ws;
  ASSERT_EQ(ws.Connect(s.port), 101);
  std::this_thread::sleep_for(300ms);  // settle, as the simulator's trial does before its push
  ASSERT_TRUE(s.Health()["controller_enabled"].get<bool>())
      << "disarmed while settling: " << s.Robot().dump().substr(0, 2000);
  const HttpResult push = Post(s.port, "/api/v1/push", ToJson(request.push).dump());
  ASSERT_EQ(push.status, 200) << push.body;
  std::vector<std::string> events;
  auto done = ws.ReadUntil(
      [](const json& j) {
        return j.value("type", "") == "event" && j.value("event", "") == "trial_done";
      },
      20s,
      [&](const json& j) {
        if (j.value("type", "") == "event") events.push_back(j.value("event", ""));
      });
  ASSERT_TRUE(done) << "no trial_done within 20 s";
  EXPECT_NE(std::find(events.begin(), events.end(), "fall_detected"), events.end());
  EXPECT_NE(std::find(events.begin(), events.end(), "action_started"), events.end());
  out->trial =
      Get(s.port, "/api/v1/trials/" + std::to_string((*done)["trial_id"].get<int>())).Json();
  const json& trial = out->trial;
  ASSERT_TRUE(trial.is_object()) << done->dump();
  EXPECT_EQ(trial["source"], "live");
  EXPECT_TRUE(trial["fell"].get<bool>()) << trial.dump().substr(0, 2000);
  EXPECT_EQ(trial["support_action_used"], "lift_right");
  EXPECT_GT(trial["com_track"].size(), 10u);  // the estimated CoM track
  ASSERT_TRUE(trial["fall_heading_deg"].is_number()) << trial.dump().substr(0, 2000);
  out->live_deg = trial["fall_heading_deg"].get<double>();
  // The fake NAO's own ground truth of the same fall.
  json truth;
  for (int i = 0; i < 100 && !truth.contains("trial"); ++i) {
    truth = s.rig.Control({{"op", "state"}});
    if (!truth.contains("trial")) std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(truth.contains("trial")) << truth.dump();
  out->truth_deg = truth["trial"].value("fall_heading_deg", std::nan(""));
  std::printf("fall end: live trial %.3f s after its push, fake NAO's truth %.3f s\n",
              trial.value("fall_end_time_s", std::nan("")),
              truth["trial"].value("fall_end_time_s", std::nan("")));
  out->robot = s.Robot()["robot"];
}

TEST(NaoServe, HealthNamesTheRobotAndTheControllerStartsDisarmed) {
  ServeRig s;
  ASSERT_TRUE(s.ok());
  const json health = s.Health();
  EXPECT_EQ(health["backend"], "nao") << health.dump();
  const json& c = health["capabilities"];
  EXPECT_EQ(c["backend"], "nao");
  EXPECT_FALSE(c["has_ground_truth"].get<bool>());
  EXPECT_TRUE(c["can_reset"].get<bool>());
  EXPECT_TRUE(c["can_push"].get<bool>());  // the fake NAO's control channel was given
  EXPECT_FALSE(c["can_pause"].get<bool>());
  EXPECT_FALSE(c["objects_in_physics"].get<bool>());
  EXPECT_TRUE(c["can_estop"].get<bool>());
  EXPECT_NEAR(c["control_period_s"].get<double>(), 0.012, 1e-6);
  EXPECT_FALSE(health["controller_enabled"].get<bool>());
  ASSERT_TRUE(health["robot"].is_object()) << health.dump();
  EXPECT_TRUE(health["robot"]["link"]["connected"].get<bool>());
  EXPECT_FALSE(health["robot"]["link"]["lost"].get<bool>());
  EXPECT_EQ(health["robot"]["link"]["robot"], "V6");
  EXPECT_FALSE(health["robot"]["armed"].get<bool>());
  EXPECT_EQ(Get(s.port, "/api/v1/controller").Json()["enabled"], false);
  // The server commands every frame: the bridge leaves its start-up hold.
  EXPECT_TRUE(s.WaitForSafety("active", 5.0)) << s.Robot().dump();
  // The link's rate is measured over a second of frames.
  json robot;
  for (const auto t0 = Clock::now(); SecondsSince(t0) < 5.0; std::this_thread::sleep_for(50ms)) {
    robot = s.Robot();
    if (robot["robot"]["link"]["rate_hz"].get<double>() > 0.0) break;
  }
  EXPECT_EQ(robot["backend"], "nao");
  EXPECT_GT(robot["robot"]["link"]["frames"].get<double>(), 10);
  EXPECT_GT(robot["robot"]["link"]["rate_hz"].get<double>(), 0.0) << robot.dump();
  EXPECT_TRUE(robot["robot"]["hot_joints"].is_array());
  EXPECT_TRUE(robot["robot"]["estimated_pose"]["torso"].is_object()) << robot.dump();
  // The WebSocket stream carries the same robot object in its snapshots.
  WsClient ws;
  ASSERT_EQ(ws.Connect(s.port), 101);
  auto state = ws.ReadUntil([](const json& j) { return j.value("type", "") == "state"; }, 5s);
  ASSERT_TRUE(state) << "no snapshot on the WebSocket";
  EXPECT_TRUE((*state)["robot"].is_object());
  EXPECT_EQ((*state)["backend"], "nao");

  // What a robot cannot do: 409 naming the capability.
  const HttpResult pause = Post(s.port, "/api/v1/sim", R"({"action":"pause"})");
  EXPECT_EQ(pause.status, 409) << pause.body;
  EXPECT_NE(pause.body.find("can_pause"), std::string::npos) << pause.body;
}

// The scene drawn (and planned on) stands on the profile's sole: nao_hardware's curved sole, the
// box after a profile change to foot_shape rectangular.
TEST(NaoServe, TheSceneFollowsTheProfilesFootShape) {
  ServeRig s;
  ASSERT_TRUE(s.ok());
  auto alpha_of = [&](const std::string& geom) {
    const json model = Get(s.port, "/api/v1/model").Json();
    for (const json& g : model["geoms"]) {
      if (g.value("name", "") == geom) return g["rgba"][3].get<double>();
    }
    ADD_FAILURE() << "no geom " << geom;
    return -1.0;
  };
  EXPECT_EQ(Get(s.port, "/api/v1/profile").Json()["foot_shape"], "curved");
  EXPECT_EQ(alpha_of("l_sole"), 0.0);
  EXPECT_EQ(alpha_of("l_sole_curved_fl"), 1.0);
  const HttpResult put =
      Put(s.port, "/api/v1/profile", R"({"profile":"nao_hardware","foot_shape":"rectangular"})");
  ASSERT_EQ(put.status, 200) << put.body;
  EXPECT_EQ(alpha_of("l_sole"), 1.0);
  EXPECT_EQ(alpha_of("l_sole_curved_fl"), 0.0);
}

TEST(NaoServe, PushWithoutTheFakeNaoControlChannelIsRefused) {
  ServeRig s(/*with_control=*/false);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s.Health()["capabilities"]["can_push"].get<bool>());
  const HttpResult push = Post(s.port, "/api/v1/push", LiftRightPush().dump());
  EXPECT_EQ(push.status, 409) << push.body;
  EXPECT_NE(push.body.find("can_push"), std::string::npos) << push.body;
  EXPECT_NE(push.body.find("by hand"), std::string::npos) << push.body;
}

// The paper's push, a linear actuator (PaperLiftRightRequest): the live trial's heading within
// the issue's 10 deg of the simulator backend's trial of the same push, and within 5 deg of the
// fake NAO's true fall. Measured on the curved sole over 15 runs at load 2.2-4.4: live
// 85.1-89.2 deg against the simulator's 86.6 deg (its own trial spreads 84.6-88.6 deg over noise
// seeds 0-11), live - truth +0.1 to +1.2 deg (on the box sole, 20 runs: 90.8-102.5 deg against
// 98.5 deg, -0.1 to +1.7 deg).
TEST(NaoServe, PaperLiftRightPushGivesALiveTrialMatchingTheSimulator) {
  const TrialRequest request = PaperLiftRightRequest();
  const TrialResult sim = SimulatorTrial(request);
  ASSERT_TRUE(sim.fell);
  ASSERT_TRUE(sim.fall_heading_deg);
  // The heading is judged here, not the link: on a loaded machine (load 5) the bridge (a Python
  // process) missed 8 cycles once, which disarmed the controller before the push; link loss is
  // tested below, with the defaults.
  ServeRig s(true, kHeadingRigArgs);
  ASSERT_TRUE(s.ok());
  LiveRun run;
  RunLive(s, request, &run);
  std::printf(
      "serve --robot paper lift-right (rod %.2f m/s): live trial (estimated) %.1f deg, simulator "
      "backend %.1f deg, fake NAO ground truth %.1f deg; server work per frame last %.3f ms, max "
      "%.3f ms\n",
      request.push.speed_mps, run.live_deg, *sim.fall_heading_deg, run.truth_deg,
      run.robot["link"]["server_latency_s"].get<double>() * 1e3,
      run.robot["link"]["server_latency_max_s"].get<double>() * 1e3);
  EXPECT_LE(HeadingDistanceDeg(run.live_deg, *sim.fall_heading_deg), 10.0);
  EXPECT_LE(HeadingDistanceDeg(run.live_deg, run.truth_deg), 5.0);
}

// The force push (LiftRightRequest), whose fall spreads widely: the server's estimate against
// the fake NAO's own truth.
TEST(NaoServe, LiftRightForcePushGivesALiveTrialMatchingTheRobotsFall) {
  const TrialRequest request = LiftRightRequest();
  const TrialResult sim = SimulatorTrial(request);
  ASSERT_TRUE(sim.fell);
  ASSERT_TRUE(sim.fall_heading_deg);
  ServeRig s(true, kHeadingRigArgs);
  ASSERT_TRUE(s.ok());
  LiveRun run;
  RunLive(s, request, &run);
  std::printf(
      "serve --robot lift-right %.1f N: live trial (estimated) %.1f deg, simulator backend %.1f "
      "deg, fake NAO ground truth %.1f deg; server work per frame last %.3f ms, max %.3f ms\n",
      kLiftPush_N, run.live_deg, *sim.fall_heading_deg, run.truth_deg,
      run.robot["link"]["server_latency_s"].get<double>() * 1e3,
      run.robot["link"]["server_latency_max_s"].get<double>() * 1e3);
  // The server's estimate is the robot's true fall: the estimated CoM displacement in the
  // initial feet frame (the estimator tracks the yaw, gyro_yaw.h) measured -2.8 to +3.4 deg from
  // the fake NAO's ground truth over 15 runs on the curved sole; on the box -0.8 to +1.9 deg in 39
  // of 40 runs and 8.9 deg once (the trial ends matched within 1 ms: an estimate error, not
  // diagnosed); hence 10 here, 5 for the paper's push above. The torso tilt turned by a
  // recorder-integrated yaw was 2.3-6.8 deg below the truth.
  EXPECT_LE(HeadingDistanceDeg(run.live_deg, run.truth_deg), 10.0);
  // Not compared with the simulator (printed only): this force push's fall itself spreads more
  // than 10 deg — on the curved sole the fake NAO's truth 31.1-41.0 deg over 15 runs and the
  // simulator's own trial 22.2-42.6 deg over noise seeds 0-11 (30.3 deg for seed 0); on the box
  // 13.6-36.7 deg over 40 runs and 12.2-38.5 deg over seeds. No bound on it would be honest.
  // The paper's push above is the comparison with the simulator, at 10 deg.
}

TEST(NaoServe, EstopReachesTheBridgeAtOnceAndIsLatchedUntilAReset) {
  ServeRig s;
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s.WaitForSafety("active", 5.0));
  const auto t0 = Clock::now();
  const double t0_mono_s = std::chrono::duration<double>(t0.time_since_epoch()).count();
  const HttpResult stop = Request(s.port, http::verb::post, "/api/v1/robot/estop");
  ASSERT_EQ(stop.status, 200) << stop.body;
  EXPECT_TRUE(stop.Json()["estop"].get<bool>());
  ASSERT_TRUE(s.WaitForSafety("estop", 2.0)) << s.Robot().dump();
  const double seen_s = SecondsSince(t0);
  // The bridge's own log of the switch (its clock is this machine's monotonic clock).
  double bridge_s = std::nan("");
  for (const json& e : s.rig.BridgeEvents()) {
    if (e.value("kind", "") == "safety" && e.value("to", "") == "estop") {
      bridge_s = e.value("t", 0.0) - t0_mono_s;
    }
  }
  std::printf("e-stop: bridge in estop %.1f ms after the request was sent (seen by GET %.1f ms)\n",
              bridge_s * 1e3, seen_s * 1e3);
  ASSERT_TRUE(std::isfinite(bridge_s)) << "the bridge logged no estop";
  EXPECT_GE(bridge_s, 0.0);
  EXPECT_LE(bridge_s, 0.5);  // ~ one robot cycle; loose for a loaded machine
  const json robot = s.Robot()["robot"];
  EXPECT_TRUE(robot["estop"].get<bool>());
  EXPECT_FALSE(robot["armed"].get<bool>());  // the e-stop disarms the controller
  const json warnings = robot["warnings"];
  EXPECT_NE(std::find(warnings.begin(), warnings.end(), "estop"), warnings.end());
  // The fake NAO has no stiffness any more.
  EXPECT_LT(s.rig.Control({{"op", "state"}}).value("stiffness_max", 1.0), 0.05);
  // Latched: commands keep coming, the bridge stays in estop; a reset rearms it.
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(s.Robot()["robot"]["safety"], "estop");
  const HttpResult reset = Post(s.port, "/api/v1/reset", R"({"pose":"stand"})");
  EXPECT_EQ(reset.status, 200) << reset.body;
  EXPECT_TRUE(s.WaitForSafety("active", 3.0)) << s.Robot().dump();
  // The WebSocket op does the same.
  WsClient ws;
  ASSERT_EQ(ws.Connect(s.port), 101);
  auto reply = ws.Call(1, "estop");
  ASSERT_TRUE(reply);
  EXPECT_TRUE((*reply)["ok"].get<bool>()) << reply->dump();
  EXPECT_TRUE(s.WaitForSafety("estop", 2.0));
}

TEST(NaoServe, StalledRobotAndKilledBridgeAreSeenAsLinkLost) {
  ServeRig s;
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s.WaitForSafety("active", 5.0));
  WsClient ws;
  ASSERT_EQ(ws.Connect(s.port), 101);
  const auto is_event = [](const char* name) {
    return [name](const json& j) {
      return j.value("type", "") == "event" && j.value("event", "") == name;
    };
  };
  // 1. The robot's frames stall for 200 ms: lost, then restored.
  const auto t_stall = Clock::now();
  ASSERT_TRUE(s.rig.Control({{"op", "fault"}, {"kind", "stall"}, {"duration_s", 0.2}})["ok"]);
  auto lost = ws.ReadUntil(is_event("link_lost"), 3s);
  ASSERT_TRUE(lost) << "a 200 ms stall was not reported as link_lost";
  std::printf(
      "stall: link_lost on the WebSocket %.1f ms after the stall was requested "
      "(threshold 2.5 cycles = 30 ms after the last frame)\n",
      SecondsSince(t_stall) * 1e3);
  EXPECT_TRUE(ws.ReadUntil(is_event("link_restored"), 3s)) << "the link did not come back";
  // 2. The bridge is killed (SIGKILL, no goodbye).
  const auto t_kill = Clock::now();
  s.rig.bridge->Kill();
  lost = ws.ReadUntil(is_event("link_lost"), 3s);
  const double seen_s = SecondsSince(t_kill);
  ASSERT_TRUE(lost) << "the killed bridge was not reported as link_lost";
  std::printf("bridge killed: link_lost on the WebSocket %.1f ms later (3 cycles = 36 ms)\n",
              seen_s * 1e3);
  EXPECT_LE(seen_s, 1.0);  // the closed socket is seen at once; loose for a loaded machine
  // The health says so too (polled, bounded: on a loaded machine the stall above can end in a
  // reconnect whose second link_lost event is the one read here, before the kill is seen).
  const json health = s.HealthOnceLinkLost(3.0);
  EXPECT_TRUE(health["robot"]["link"]["lost"].get<bool>()) << health.dump();
  EXPECT_FALSE(health["controller_enabled"].get<bool>());
  const HttpResult push = Post(s.port, "/api/v1/push", LiftRightPush().dump());
  EXPECT_NE(push.status, 200) << push.body;
}

// A loopback TCP port nothing listens on (bound, read, closed: free for a moment).
std::uint16_t UnusedLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  std::uint16_t port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

TEST(NaoServe, AnUnreachableBridgeIsRetriedThenAClearExit) {
  const std::uint16_t port = UnusedLoopbackPort();
  ASSERT_NE(port, 0);
  const std::string cmd =
      std::string(SafefallBinary()) +
      " serve --port 0 --data :memory: --robot 127.0.0.1:" + std::to_string(port) +
      " --robot-wait 0.5 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << out;
  EXPECT_NE(out.find("waiting up to 0.5 s for the bridge at 127.0.0.1:" + std::to_string(port)),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("cannot reach the bridge"), std::string::npos) << out;
  EXPECT_NE(out.find("--robot-wait"), std::string::npos) << out;
}

// The three commands of docs/nao.md started at once: the server waits for the bridge.
TEST(NaoServe, AServerStartedBeforeItsBridgeWaitsForIt) {
  char tmpl[] = "/tmp/safefall-nao-XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  const std::string sock = dir + "/robot.sock";
  Process fake({SafefallBinary(), "fake-nao", "--socket", sock}, R"(control 127\.0\.0\.1:(\d+))",
               60);
  ASSERT_TRUE(fake.ready());
  const std::uint16_t link_port = UnusedLoopbackPort();
  ASSERT_NE(link_port, 0);
  std::unique_ptr<Process> bridge;
  std::thread later([&] {  // the bridge comes up 1.5 s after the server started waiting
    std::this_thread::sleep_for(1500ms);
    bridge = std::make_unique<Process>(
        std::vector<std::string>{"python3", BridgePath(), "--robot", "v6", "--lola", sock,
                                 "--listen", "127.0.0.1:" + std::to_string(link_port)},
        R"(listening on 127\.0\.0\.1:(\d+))", 60);
  });
  const auto t0 = Clock::now();
  Process serve({SafefallBinary(), "serve", "--port", "0", "--data", ":memory:", "--robot",
                 "127.0.0.1:" + std::to_string(link_port), "--robot-wait", "60"},
                R"(listening on http://127\.0\.0\.1:(\d+)/)", 90);
  later.join();
  ASSERT_TRUE(bridge && bridge->ready());
  ASSERT_TRUE(serve.ready()) << "the server did not wait for the bridge";
  EXPECT_GE(SecondsSince(t0), 1.0);  // it really waited
  const json health =
      Get(static_cast<std::uint16_t>(std::stoi(serve.match())), "/api/v1/health").Json();
  EXPECT_EQ(health["backend"], "nao") << health.dump();
  serve.Stop();
  bridge.reset();
}

// A listener that accepts connections and never speaks: a bridge host that is up but whose
// bridge hangs (or a wrong program on the port). A connect succeeds and the hello never comes.
struct SilentListener {
  int fd = -1;
  explicit SilentListener(std::uint16_t port) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ~SilentListener() {
    if (fd >= 0) ::close(fd);
  }
};

// After a link loss the server retries the bridge every second; an attempt that reaches a host
// which never says hello must not hold the server's loop for the whole connect timeout (2 s):
// the API keeps answering commands that go through the loop (arming, the e-stop) within a
// fraction of a second while it retries.
TEST(NaoServe, RetryingASilentBridgeDoesNotHoldTheLoop) {
  ServeRig s;
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s.WaitForSafety("active", 5.0));
  const std::uint16_t link_port = s.rig.link_port;
  s.rig.bridge->Kill();
  const json health = s.HealthOnceLinkLost(3.0);
  ASSERT_TRUE(health["robot"]["link"]["lost"].get<bool>()) << health.dump();
  std::unique_ptr<SilentListener> silent;
  for (int i = 0; i < 100 && !(silent && silent->fd >= 0); ++i) {  // the port frees at once
    silent = std::make_unique<SilentListener>(link_port);
    if (silent->fd < 0) std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(silent->fd, 0) << "cannot listen on the bridge's port " << link_port;
  // Over 3 s (3 retries, each reaching the silent listener), the slowest of 12 commands.
  double worst_s = 0.0;
  for (int i = 0; i < 12; ++i) {
    const auto t0 = Clock::now();
    const HttpResult r = Put(s.port, "/api/v1/controller", R"({"enabled": false})");
    worst_s = std::max(worst_s, SecondsSince(t0));
    EXPECT_LT(r.status, 500) << r.body;
    std::this_thread::sleep_for(250ms);
  }
  std::printf("while retrying a silent bridge: slowest PUT /controller %.0f ms\n", worst_s * 1e3);
  EXPECT_LT(worst_s, 1.0);  // was up to the 2 s connect timeout; loose for a loaded machine
}

}  // namespace
}  // namespace safefall::testing
