#include "server/nao/fake_nao.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "controller/heading.h"
#include "server/backend/trial_recorder.h"
#include "server/nao/lola_format.h"
#include "server/nao/msgpack_scan.h"
#include "server/nao/socket_util.h"
#include "server/sim/mujoco_witness.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/sim_robot.h"

namespace safefall {
namespace {

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kLolaPeriod_s = 0.012;
constexpr double kDcmPeriod_s = 0.010;
constexpr std::size_t kMaxClientBuffer = 1 << 20;
constexpr double kCurrentPerTorque_A_Nm = 0.15;  // synthetic: |τ| → motor current

struct ControlClient {
  int fd = -1;
  std::string in;
};

}  // namespace

struct FakeNao::Impl {
  FakeNaoOptions options;
  std::shared_ptr<const SceneModel> scene;
  std::unique_ptr<MujocoWorld> world;
  std::unique_ptr<SimRobot> robot;
  Profile profile;
  int steps_per_cycle = 12;
  double period_s = kLolaPeriod_s;
  int lola_listener = -1, control_listener = -1;
  std::uint16_t bound_control_port = 0;
  int client = -1;
  std::vector<std::uint8_t> client_in;
  std::vector<ControlClient> controls;
  JointCommand command;  // newest command applied (what the servos hold)
  RobotHousekeeping house;
  SensorFrame sensors, frozen;
  // Counters.
  std::uint64_t cycles = 0, frames_sent = 0, frames_dropped = 0, commands_applied = 0,
                commands_refused = 0, overruns = 0, clients_accepted = 0;
  double last_command_t_s = -1.0;
  // Faults.
  int drop_cycles = 0;
  int late_cycles = 0;
  double late_delay_s = 0.0;
  double freeze_until_s = -1.0;
  double chest_until_s = -1.0;
  // Ground-truth trial of the latest push.
  TrialRecorder recorder;
  std::optional<TrialResult> last_trial;
  PushSpec last_push;
  std::string pose;

  bool Load(std::string* error) {
    scene = LoadSceneModel(options.model_dir, {}, error, options.foot_shape);
    if (!scene) return false;
    world = std::make_unique<MujocoWorld>(scene);
    period_s = options.mode == FakeNaoOptions::Mode::kLola ? kLolaPeriod_s : kDcmPeriod_s;
    steps_per_cycle = std::max(1, static_cast<int>(std::lround(period_s / world->timestep_s())));
    profile = Profile::NaoHardware();
    profile.foot_shape = options.foot_shape;
    profile.name = "fake_nao";
    profile.control_period_s = steps_per_cycle * world->timestep_s();
    profile.command_latency_s = 0.0;  // the link and the bridge add the real latency
    profile.has_yaw = false;
    profile.ground_truth_pose = false;
    profile.fsr_noise_N = options.fsr_noise_N;
    profile.imu_angle_noise_rad = options.imu_angle_noise_rad;
    profile.joint_angle_noise_rad = options.joint_angle_noise_rad;
    robot = std::make_unique<SimRobot>(*world, profile, options.seed);
    house.body_id = options.body_id;
    house.temperature_C.fill(35.0);
    return ResetTo(options.pose, error);
  }

  bool ResetTo(const std::string& new_pose, std::string* error) {
    const int key = scene->KeyframeOf(new_pose);
    if (key < 0) {
      *error = "pose must be one of stand, single_support_left, single_support_right";
      return false;
    }
    pose = new_pose;
    world->ResetToKeyframe(key);
    const mjData* d = world->data();
    JointVector q{};
    for (int j = 0; j < kNumJoints; ++j) {
      q[j] = scene->actuator[j] >= 0 ? d->ctrl[scene->actuator[j]] : d->qpos[scene->joint_qpos[j]];
    }
    q[kRHipYawPitch] = q[kLHipYawPitch];
    robot->Reset(options.seed, q);
    // The robot stands when the bridge starts: the posture is held with full stiffness.
    command.q_target_rad = q;
    command.stiffness = FilledJointVector(1.0);
    recorder = TrialRecorder{};
    return true;
  }

  double Now() const { return world->time_s(); }

  void AcceptClients() {
    for (int fd = net::Accept(lola_listener); fd >= 0; fd = net::Accept(lola_listener)) {
      // One client at a time, like LoLA: a new connection replaces the old one.
      net::Close(&client);
      client = fd;
      client_in.clear();
      ++clients_accepted;
    }
    for (int fd = net::Accept(control_listener); fd >= 0; fd = net::Accept(control_listener)) {
      controls.push_back({fd, {}});
    }
  }

  void ReadClient() {
    if (client < 0) return;
    std::uint8_t buf[8192];
    for (;;) {
      const ssize_t n = ::recv(client, buf, sizeof(buf), 0);
      if (n > 0) {
        client_in.insert(client_in.end(), buf, buf + n);
        if (client_in.size() > kMaxClientBuffer) {  // a client that never completes a value
          net::Close(&client);
          client_in.clear();
          return;
        }
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        net::Close(&client);
        client_in.clear();
      }
      break;
    }
    std::size_t pos = 0;
    while (pos < client_in.size()) {
      const std::size_t size = MsgpackValueSize(client_in.data() + pos, client_in.size() - pos);
      if (size == kMsgpackIncomplete) break;
      if (size == kMsgpackInvalid) {  // garbage: the stream cannot be resynchronised
        ++commands_refused;
        net::Close(&client);
        client_in.clear();
        return;
      }
      const json j = json::from_msgpack(client_in.begin() + static_cast<std::ptrdiff_t>(pos),
                                        client_in.begin() + static_cast<std::ptrdiff_t>(pos + size),
                                        true, false);
      pos += size;
      std::string reason;
      JointCommand next = command;
      const bool ok = !j.is_discarded() && (options.mode == FakeNaoOptions::Mode::kLola
                                                ? ApplyLolaCommand(j, &next, &reason)
                                                : ApplyDcmCommand(j, &next, &reason));
      if (!ok) {
        ++commands_refused;
        continue;
      }
      command = next;
      robot->WriteCommand(command);
      ++commands_applied;
      last_command_t_s = Now();
    }
    client_in.erase(client_in.begin(), client_in.begin() + static_cast<std::ptrdiff_t>(pos));
  }

  void UpdateHousekeeping() {
    const mjData* d = world->data();
    for (int i = 0; i < link::kNumLinkJoints; ++i) {
      const int j = link::JointOfLinkIndex(i);
      house.stiffness[i] = j >= 0 ? std::clamp(command.stiffness[j], 0.0, 1.0) : 0.0;
      const int a = j >= 0 ? scene->actuator[j] : -1;
      house.current_A[i] = a >= 0 ? std::abs(d->actuator_force[a]) * kCurrentPerTorque_A_Nm : 0.0;
    }
    house.chest_button = Now() < chest_until_s;
  }

  void SendSensors() {
    if (drop_cycles > 0) {
      --drop_cycles;
      ++frames_dropped;
      return;
    }
    if (client < 0) return;
    (void)robot->ReadSensors(sensors);  // the simulated board is always read
    if (Now() < freeze_until_s) {
      sensors = frozen;  // a frozen sensor board: the same values again
    } else {
      frozen = sensors;
    }
    UpdateHousekeeping();
    const json map = options.mode == FakeNaoOptions::Mode::kLola
                         ? LolaSensorMap(sensors, house)
                         : DcmSensorMap(sensors, house, std::llround(Now() * 1000.0));
    const std::vector<std::uint8_t> bytes = json::to_msgpack(map);
    if (late_cycles > 0) {
      --late_cycles;
      std::this_thread::sleep_for(std::chrono::duration<double>(late_delay_s));
    }
    if (!net::WriteAll(client, bytes.data(), bytes.size(), period_s)) {
      net::Close(&client);  // the client stopped reading
      return;
    }
    ++frames_sent;
  }

  // A force on a body, or the paper's linear actuator (kind "actuator": a rod at the body's CoM
  // height, or height_m, moving at speed_mps over at most stroke_m, retracted by push_end).
  json Push(const json& r, std::string* error) {
    PushSpec p;
    p.kind = r.value("kind", std::string("force"));
    p.heading_deg = r.value("heading_deg", 0.0);
    p.force_N = r.value("force_N", 0.0);
    p.duration_s = r.value("duration_s", 0.1);
    p.speed_mps = r.value("speed_mps", 0.0);
    p.stroke_m = r.value("stroke_m", 0.0);
    p.body = r.value("body", std::string("torso"));
    if (r.contains("height_m")) p.height_m = r.value("height_m", 0.0);
    if (p.kind != "force" && p.kind != "actuator") {
      *error = "push kind must be force or actuator";
      return nullptr;
    }
    // The API's ranges (kPushLimits); the server validated the request already, this channel
    // is also open to scripts.
    const PushLimits& L = kPushLimits;
    if (!(p.duration_s >= 0 && p.duration_s <= L.max_duration_s) ||
        !(std::abs(p.heading_deg) <= L.max_abs_heading_deg)) {
      *error = "push needs duration_s in [0, " + Num(L.max_duration_s) + "] and heading_deg in [-" +
               Num(L.max_abs_heading_deg) + ", " + Num(L.max_abs_heading_deg) + "]";
      return nullptr;
    }
    if (p.height_m && !(*p.height_m > 0 && *p.height_m <= L.max_height_m)) {
      *error = "push height_m must be in (0, " + Num(L.max_height_m) + "]";
      return nullptr;
    }
    if (!p.IsActuator() && !(p.force_N >= 0 && p.force_N <= L.max_force_N &&
                             p.force_N * p.duration_s <= L.max_impulse_Ns)) {
      *error = "a force push needs force_N in [0, " + Num(L.max_force_N) +
               "] and force_N × duration_s at most " + Num(L.max_impulse_Ns) + " N s";
      return nullptr;
    }
    if (p.IsActuator() && !(p.speed_mps > 0 && p.speed_mps <= L.max_rod_speed_mps &&
                            p.stroke_m > 0 && p.stroke_m <= L.max_rod_stroke_m)) {
      *error = "an actuator push needs speed_mps in (0, " + Num(L.max_rod_speed_mps) +
               "] and stroke_m in (0, " + Num(L.max_rod_stroke_m) + "]";
      return nullptr;
    }
    const mjModel* m = world->model();
    const int body = mj_name2id(m, mjOBJ_BODY, p.body.c_str());
    if (body < 0 || !scene->IsRobotBody(body)) {
      *error = "body '" + p.body + "' is not a body of the robot";
      return nullptr;
    }
    Eigen::Vector3d p_W(world->data()->xipos + 3 * body);
    if (p.height_m) p_W.z() = *p.height_m;
    const Eigen::Vector2d dir = DirectionFromHeadingDeg(p.heading_deg);
    if (p.IsActuator()) {
      if (!world->StartRodPush(p_W, Eigen::Vector3d(dir.x(), dir.y(), 0.0), p.speed_mps, p.stroke_m,
                               p.duration_s)) {
        *error = "a rod at this height and heading does not meet the robot";
        return nullptr;
      }
    } else {
      world->StartPush(body, Eigen::Vector3d(p.force_N * dir.x(), p.force_N * dir.y(), 0.0), p_W,
                       p.duration_s);
    }
    TrialRequest request;
    request.pose = pose;
    request.push = p;
    request.profile = profile;
    TrialRecorderConfig rc;
    rc.max_time_s = r.value("max_time_s", 3.0);
    recorder.Start(MujocoWitness(*world), request, rc);
    last_push = p;
    return json{{"ok", true}, {"t_s", Now()}};
  }

  json Fault(const json& r, std::string* error) {
    const std::string kind = r.value("kind", std::string());
    const double duration_s = r.value("duration_s", 0.0);
    const int n = r.value("cycles", 1);
    if (kind == "drop") {
      drop_cycles = std::max(0, n);
    } else if (kind == "stall") {  // no frames for duration_s
      drop_cycles = std::max(1, static_cast<int>(std::ceil(duration_s / period_s)));
    } else if (kind == "late") {
      late_cycles = std::max(0, n);
      late_delay_s = std::clamp(r.value("delay_s", 0.005), 0.0, 0.5);
    } else if (kind == "freeze") {
      freeze_until_s = Now() + duration_s;
    } else if (kind == "cut") {
      net::Close(&client);
      client_in.clear();
    } else if (kind == "chest") {
      chest_until_s = Now() + std::max(duration_s, 0.1);
    } else if (kind == "hot") {
      const std::string joint = r.value("joint", std::string());
      const int status = r.value("status", 2);
      int index = -1;
      for (int i = 0; i < link::kNumLinkJoints; ++i) {
        if (link::kLinkJointNames[i] == joint) index = i;
      }
      if (index < 0 || status < 0 || status > 3) {
        *error = "hot needs a LoLA joint name and status 0-3";
        return nullptr;
      }
      house.status[index] = status;
      house.temperature_C[index] = 35.0 + 20.0 * status;
    } else {
      *error = "fault kind must be drop, stall, late, freeze, cut, chest or hot";
      return nullptr;
    }
    return json{{"ok", true}, {"t_s", Now()}};
  }

  json State() const {
    const Eigen::Vector3d com = world->RobotCom();
    const mjtNum* q = world->data()->xquat + 4 * scene->torso_body;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    const double tilt_rad = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
    double s_max = 0.0, s_sum = 0.0;
    for (int j = 0; j < kNumJoints; ++j) {
      s_max = std::max(s_max, command.stiffness[j]);
      s_sum += command.stiffness[j];
    }
    json j = {{"t_s", Now()},
              {"mode", options.mode == FakeNaoOptions::Mode::kLola ? "lola" : "dcm"},
              {"cycle_period_s", period_s},
              {"cycles", cycles},
              {"frames_sent", frames_sent},
              {"frames_dropped", frames_dropped},
              {"commands_applied", commands_applied},
              {"commands_refused", commands_refused},
              {"overruns", overruns},
              {"clients_accepted", clients_accepted},
              {"client_connected", client >= 0},
              {"last_command_t_s", last_command_t_s},
              {"p_W_com", {com.x(), com.y(), com.z()}},
              {"torso_tilt_rad", tilt_rad},
              {"fallen", world->NonFootFloorContact()},
              {"stiffness_max", s_max},
              {"stiffness_mean", s_sum / static_cast<double>(kNumJoints)},
              {"push_active", world->push().active},
              {"trial_active", recorder.active()}};
    if (last_trial) {
      json t = {{"fell", last_trial->fell},
                {"fall_end_time_s", last_trial->fall_end_time_s.value_or(0)}};
      if (last_trial->fall_heading_deg) t["fall_heading_deg"] = *last_trial->fall_heading_deg;
      j["trial"] = t;
    }
    return j;
  }

  json Handle(const std::string& line) {
    const json r = json::parse(line, nullptr, false);
    if (r.is_discarded() || !r.is_object() || !r.contains("op") || !r["op"].is_string()) {
      return json{{"ok", false}, {"error", "a request is one JSON object with an 'op'"}};
    }
    const std::string op = r["op"].get<std::string>();
    std::string error;
    json reply;
    try {
      if (op == "push") {
        reply = Push(r, &error);
      } else if (op == "push_end") {  // a push released early (the API's release_on_trigger)
        world->EndPush();
        reply = json{{"ok", true}, {"t_s", Now()}};
      } else if (op == "fault") {
        reply = Fault(r, &error);
      } else if (op == "reset") {
        if (ResetTo(r.value("pose", std::string("stand")), &error)) {
          last_trial.reset();
          reply = json{{"ok", true}, {"t_s", Now()}};
        }
      } else if (op == "state") {
        reply = State();
        reply["ok"] = true;
      } else {
        error = "op must be push, push_end, fault, reset or state";
      }
    } catch (const json::exception& e) {
      error = std::string("bad field type: ") + e.what();
    }
    if (!error.empty()) return json{{"ok", false}, {"error", error}};
    return reply;
  }

  void ServeControl() {
    for (ControlClient& c : controls) {
      char buf[4096];
      for (;;) {
        const ssize_t n = ::recv(c.fd, buf, sizeof(buf), 0);
        if (n > 0) {
          c.in.append(buf, static_cast<std::size_t>(n));
          if (c.in.size() > 65536) net::Close(&c.fd);
          if (c.fd < 0) break;
          continue;
        }
        if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR))
          net::Close(&c.fd);
        break;
      }
      if (c.fd < 0) continue;
      for (std::size_t nl = c.in.find('\n'); nl != std::string::npos; nl = c.in.find('\n')) {
        const std::string line = c.in.substr(0, nl);
        c.in.erase(0, nl + 1);
        const std::string out = Handle(line).dump() + "\n";
        if (!net::WriteAll(c.fd, reinterpret_cast<const std::uint8_t*>(out.data()), out.size(),
                           0.1)) {
          net::Close(&c.fd);
          break;
        }
      }
    }
    std::erase_if(controls, [](const ControlClient& c) { return c.fd < 0; });
  }

  void StepCycle() {
    for (int i = 0; i < steps_per_cycle; ++i) {
      robot->ApplyDueCommands();
      if (!world->Step()) {
        std::fprintf(stderr, "fake-nao: physics diverged at t = %.3f s; reset to %s\n", Now(),
                     pose.c_str());
        std::string error;
        ResetTo(pose, &error);
        return;
      }
    }
    if (recorder.active()) {
      recorder.Tick(MujocoWitness(*world), RobotState{}, FallStatus{}, world->push().active);
      if (recorder.finished()) last_trial = recorder.Take();
    }
    ++cycles;
  }

  // Waits for socket activity until `deadline`, serving it as it comes.
  void ServeUntil(Clock::time_point deadline) {
    for (;;) {
      std::vector<pollfd> fds = {{lola_listener, POLLIN, 0}, {control_listener, POLLIN, 0}};
      if (client >= 0) fds.push_back({client, POLLIN, 0});
      for (const ControlClient& c : controls) fds.push_back({c.fd, POLLIN, 0});
      const auto left = deadline - Clock::now();
      const int ms = static_cast<int>(std::max<long>(
          0, std::chrono::duration_cast<std::chrono::microseconds>(left).count() / 1000));
      const int rc = poll(fds.data(), fds.size(), ms);
      if (rc > 0) {
        AcceptClients();
        ReadClient();
        ServeControl();
      }
      if (Clock::now() >= deadline) return;
      if (rc == 0) {  // sub-millisecond remainder
        std::this_thread::sleep_until(deadline);
        return;
      }
    }
  }
};

std::unique_ptr<FakeNao> FakeNao::Create(const FakeNaoOptions& options, std::string* error) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (!impl->Load(error)) return nullptr;
  impl->lola_listener = net::ListenUnix(options.socket_path, error);
  if (impl->lola_listener < 0) return nullptr;
  impl->control_listener =
      net::ListenTcp(options.control_host, options.control_port, &impl->bound_control_port, error);
  if (impl->control_listener < 0) return nullptr;
  return std::unique_ptr<FakeNao>(new FakeNao(std::move(impl)));
}

FakeNao::FakeNao(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FakeNao::~FakeNao() {
  Impl& s = *impl_;
  net::Close(&s.client);
  for (ControlClient& c : s.controls) net::Close(&c.fd);
  net::Close(&s.control_listener);
  if (s.lola_listener >= 0) {
    net::Close(&s.lola_listener);
    ::unlink(s.options.socket_path.c_str());
  }
}

void FakeNao::Run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s.period_s));
  Clock::time_point next = Clock::now();
  while (!stop.load(std::memory_order_relaxed)) {
    s.StepCycle();
    const std::uint64_t applied = s.commands_applied;
    const std::uint64_t sent = s.frames_sent;
    s.SendSensors();
    if (s.options.lockstep && s.frames_sent > sent) {
      const Clock::time_point give_up =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(s.options.lockstep_timeout_s));
      while (s.commands_applied == applied && s.client >= 0 && Clock::now() < give_up) {
        s.ServeUntil(std::min(give_up, Clock::now() + std::chrono::milliseconds(1)));
      }
    }
    next += period;
    if (Clock::now() > next + period) {  // too slow: do not fast-forward to catch up
      ++s.overruns;
      next = Clock::now();
    }
    s.ServeUntil(next);
  }
}

std::uint16_t FakeNao::control_port() const { return impl_->bound_control_port; }
const std::string& FakeNao::socket_path() const { return impl_->options.socket_path; }
double FakeNao::cycle_period_s() const { return impl_->period_s; }

}  // namespace safefall
