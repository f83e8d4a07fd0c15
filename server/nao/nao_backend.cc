#include "server/nao/nao_backend.h"

#include <mujoco/mujoco.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "controller/estimation/make_estimator.h"
#include "controller/fall/fall_controller.h"
#include "server/backend/control_loop.h"
#include "server/backend/snapshot_support.h"
#include "server/nao/estimated_scene.h"
#include "server/nao/fake_nao_control.h"
#include "server/nao/nao_robot.h"
#include "server/nao/robot_trial.h"
#include "server/sim/scene_model.h"

namespace safefall {
namespace {

constexpr double kFakeControlTimeout_s = 0.5;  // a fake NAO answers within a few of its cycles
constexpr double kFallenLean_rad = 0.5;        // tilted this far: fallen (the bridge's limp tilt)

ApiError Conflict(const std::string& message, const std::string& field = {}) {
  return ApiError{"conflict", message, field};
}

}  // namespace

struct NaoBackend::Impl {
  NaoBackendOptions options;
  NaoRobot robot;
  std::unique_ptr<FallController> controller;
  std::unique_ptr<ControlLoop> loop;
  std::unique_ptr<FakeNaoControl> fake;
  std::shared_ptr<const SceneModel> scene;
  mjData* fk = nullptr;  // the scene posed by the estimate (body poses for the viewer)
  int wake_fd = -1;
  EventSink sink;

  FallControllerConfig config;
  Profile profile;
  std::string pose{kPoseNames[0]};

  RobotTrialRecorder trial;
  std::optional<TrialResult> finished;
  bool trial_fell = false;  // the last trial ended in a fall (until a reset)
  int next_push_id = 1;
  bool release_on_trigger = false;  // the running push ends at the fall detection
  double push_end_s = -1.0;         // robot time the fake NAO's push ends
  PushSpec last_push;

  // The reset's slow move.
  bool moving = false;
  JointVector move_from{}, move_to{};
  double move_start_s = 0.0, move_duration_s = 1.0;

  bool estopped = false;
  double last_reconnect_s = -1e9;
  std::chrono::steady_clock::time_point epoch = std::chrono::steady_clock::now();

  explicit Impl(const NaoBackendOptions& o) : options(o), robot(o.link) {}
  ~Impl() {
    if (fk) mj_deleteData(fk);
    if (wake_fd >= 0) ::close(wake_fd);
  }

  double WallNow() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch).count();
  }
  double Now() const { return robot.latest().t_robot_s; }
  const SensorFrame& sensors() const { return loop->sensors(); }
  FallPhase phase() const { return controller->status().phase; }

  bool SetScene(const std::vector<ObjectSpec>& objects, std::string* error) {
    auto s = LoadSceneModel(options.model_dir, objects, error, profile.foot_shape);
    if (!s) return false;
    if (fk) mj_deleteData(fk);
    scene = std::move(s);
    fk = mj_makeData(scene->model.get());
    std::vector<AvoidObject> avoid;
    for (const ObjectSpec& o : objects) avoid.push_back({{o.x_m, o.y_m}, o.radius_m, o.weight});
    controller->SetObjects(avoid);
    return true;
  }

  // The keyframe pose's joint targets (the servo setpoints where the model has them).
  JointVector PoseJoints(int key) const {
    const mjModel* m = scene->model.get();
    JointVector q{};
    for (int j = 0; j < kNumJoints; ++j) {
      q[j] = scene->actuator[j] >= 0 ? m->key_ctrl[key * m->nu + scene->actuator[j]]
                                     : m->key_qpos[key * m->nq + scene->joint_qpos[j]];
    }
    q[kRHipYawPitch] = q[kLHipYawPitch];
    return q;
  }

  // Events of the control loop (and the backend's own): into the trial, then to the session.
  void OnEvent(const TrialEvent& e) {
    if (e.event == "fall_detected") {
      if (!trial.active()) {  // a robot pushed by hand: the trial starts here
        trial.Start(e.t_s, controller->state(), TrialRequestNow(PushSpec{}), "fall_detected");
      } else {
        trial.AddEvent(e.t_s, e.event, e.detail);
      }
      if (release_on_trigger && fake) {
        fake->Send({{"op", "push_end"}});  // no wait: the tick goes on
        release_on_trigger = false;
        push_end_s = e.t_s;
      }
    } else if (e.event == "link_lost") {
      trial.Abort(e.t_s, "link lost");
      TakeTrial();
      moving = false;
      Disarm("link lost");
    } else if (e.event != "fallen") {  // the trial records its own fall end
      trial.AddEvent(e.t_s, e.event, e.detail);
    }
    if (sink) sink(e);
  }

  // The trial that just ended (or was aborted), for the session to store.
  void TakeTrial() {
    if (std::optional<TrialResult> r = trial.Take()) {
      if (r->fall_heading_deg) {
        std::fprintf(stderr,
                     "safefall serve: live trial: fell toward %.1f deg (estimated CoM "
                     "displacement; torso tilted toward %.1f deg, yawed %.1f deg at the end)\n",
                     *r->fall_heading_deg, trial.tilt_heading_deg(), trial.yaw_deg());
      }
      trial_fell = r->fell;
      finished = std::move(r);
    }
  }

  void Disarm(const char* why) {
    if (!config.enabled) return;
    config.enabled = false;
    controller->SetConfig(config);
    std::fprintf(stderr, "safefall serve: controller disarmed (%s)\n", why);
  }

  TrialRequest TrialRequestNow(const PushSpec& push) const {
    TrialRequest r;
    r.pose = pose;
    r.push = push;
    r.controller = config;
    r.objects = scene->objects;
    r.profile = profile;
    return r;
  }

  // The robot's bodies as the estimate poses them.
  std::vector<BodyPose> BodyPoses() const {
    PoseSceneByEstimate(*scene, controller->state(), fk);
    return BodiesOfPosedScene();
  }
  // The bodies of `fk` as the last PoseSceneByEstimate left it.
  std::vector<BodyPose> BodiesOfPosedScene() const {
    std::vector<BodyPose> out;
    const mjModel* m = scene->model.get();
    for (int b = scene->robot_first_body; b < m->nbody; ++b) {
      if (b == scene->rod_body) continue;
      const char* name = mj_id2name(m, mjOBJ_BODY, b);
      out.push_back({name ? name : "", Eigen::Vector3d(fk->xpos + 3 * b),
                     Eigen::Vector4d(fk->xquat + 4 * b)});
    }
    return out;
  }

  // One robot frame: the reset's move, or the control loop; then the trial.
  void Tick() {
    if (moving) {
      MoveTick();
      return;
    }
    if (!loop->Control()) return;  // link lost (emitted once by the loop)
    const double t = Now();
    if (trial.active()) {  // after the command went out: not in the frame-to-command time
      PoseSceneByEstimate(*scene, controller->state(), fk);  // once: the bodies and the floor test
      trial.Tick(t, controller->state(), controller->status(), BodiesOfPosedScene(),
                 NonFootBodyOnFloor(*scene, fk));
      if (!trial.active()) TakeTrial();
    }
  }

  void MoveTick() {
    SensorFrame s;
    if (robot.ReadSensors(s) == SensorRead::kLinkLost) {
      moving = false;
      (void)loop->Control();  // emits link_lost
      return;
    }
    const double f = std::clamp((Now() - move_start_s) / move_duration_s, 0.0, 1.0);
    JointCommand c;
    for (int j = 0; j < kNumJoints; ++j) {
      c.q_target_rad[j] = move_from[j] + f * (move_to[j] - move_from[j]);
    }
    c.stiffness = FilledJointVector(1.0);
    robot.WriteCommand(c);
    if (f >= 1.0) {
      moving = false;
      loop->Reset(move_to);  // the controller holds the pose from the next frame
      loop->Emit(Now(), "pose_reached", pose);
    }
  }

  void TryReconnect() {
    const double now = WallNow();
    if (now - last_reconnect_s < options.reconnect_every_s) return;
    last_reconnect_s = now;
    std::string error;
    if (!robot.Connect(&error, options.reconnect_timeout_s)) return;
    std::fprintf(stderr, "safefall serve: link to the bridge back (%s:%u)\n",
                 options.link.host.c_str(), static_cast<unsigned>(options.link.port));
  }
};

NaoBackend::NaoBackend(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
NaoBackend::~NaoBackend() = default;

std::unique_ptr<NaoBackend> NaoBackend::Create(const NaoBackendOptions& options,
                                               std::string* error) {
  if (options.profile.ground_truth_pose) {
    *error =
        "a robot has no ground truth: its profile must have ground_truth_pose false "
        "(use --profile nao_hardware)";
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(options);
  Impl& s = *impl;
  std::string message;
  // The slow parts first: building the controller can outlast the link's loss timeout.
  s.controller = FallController::Create(options.model_dir + "/nao.xml", &message,
                                        EstimatorKind::kImuFsr);  // no ground truth on a robot
  if (!s.controller) {
    *error = "cannot load the controller's model from " + options.model_dir + ": " + message;
    return nullptr;
  }
  s.profile = options.profile;  // before the scene: its foot shape is the profile's
  if (!s.SetScene(options.objects, &message)) {
    *error = "cannot load the scene from " + options.model_dir + ": " + message;
    return nullptr;
  }
  s.config = options.controller;
  s.config.enabled = false;  // disarmed until the user arms it
  s.controller->SetConfig(s.config);
  if (options.fake_control_port != 0) {
    s.fake = std::make_unique<FakeNaoControl>(options.fake_control_host, options.fake_control_port);
    nlohmann::json reply;
    if (!s.fake->Connect(2.0, &message) ||
        !s.fake->Request({{"op", "state"}}, 2.0, &reply, &message)) {
      *error = message;
      return nullptr;
    }
  }
  s.wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  s.robot.link().SetWakeFd(s.wake_fd);
  const std::string where = options.link.host + ":" + std::to_string(options.link.port);
  // The bridge may still be starting (three commands started at once): retry, bounded.
  const auto t_start = std::chrono::steady_clock::now();
  for (bool told = false; !s.robot.Connect(&message);) {
    const double waited_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (waited_s >= options.startup_wait_s) {
      char waited[64];
      std::snprintf(waited, sizeof waited, " (waited %.1f s, --robot-wait)", waited_s);
      *error = "cannot reach the bridge at " + where + ": " + message + waited +
               "; is safefall_bridge.py running there? docs/nao.md";
      return nullptr;
    }
    if (!told) {
      std::fprintf(stderr, "safefall serve: waiting up to %g s for the bridge at %s (%s)\n",
                   options.startup_wait_s, where.c_str(), message.c_str());
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(
        std::min(0.25, std::max(0.0, options.startup_wait_s - waited_s))));
  }
  s.profile.control_period_s = s.robot.GetCapabilities().control_period_s;
  s.loop = std::make_unique<ControlLoop>(s.robot, *s.controller);
  s.loop->SetEventSink([&s](const TrialEvent& e) { s.OnEvent(e); });
  if (!s.robot.WaitForFrame(1.0)) {
    *error = "connected to the bridge at " + where + ", but its sensor frames stopped";
    return nullptr;
  }
  SensorFrame first;
  (void)s.robot.ReadSensors(first);
  s.loop->Reset(first.q_rad);  // hold the posture the robot is in
  std::fprintf(stderr,
               "safefall serve: %s robot '%s' at %s, %.0f ms cycle; controller disarmed (arm it "
               "with PUT /api/v1/controller {\"enabled\": true})\n",
               std::string(link::RobotKindName(s.robot.link().hello().robot)).c_str(),
               s.robot.link().hello().body_id.c_str(), where.c_str(),
               s.profile.control_period_s * 1e3);
  return std::unique_ptr<NaoBackend>(new NaoBackend(std::move(impl)));
}

BackendCapabilities NaoBackend::capabilities() const {
  BackendCapabilities c;
  c.backend = "nao";
  c.has_ground_truth = false;
  c.can_push = impl_->fake != nullptr;
  c.can_reset = true;
  c.can_pause = false;
  c.objects_in_physics = false;
  c.can_estop = true;
  c.control_period_s = control_period_s();
  return c;
}

TickReport NaoBackend::RunDueTicks(Clock::time_point deadline) {
  Impl& s = *impl_;
  TickReport report;
  if (!s.robot.link().connected()) {
    if (!s.loop->link_lost()) (void)s.loop->Control();  // emits link_lost
    s.TryReconnect();
    return report;
  }
  const double t_before = s.Now();
  for (;;) {
    const double left_s = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left_s <= 0.0 || !s.robot.WaitForFrame(left_s)) break;
    s.Tick();
    ++report.ticks;
  }
  // A silent or closed link: the loop's read says so (link_lost, once).
  if (s.robot.link().Lost() && !s.loop->link_lost()) (void)s.loop->Control();
  report.advanced_s = std::max(0.0, s.Now() - t_before);
  return report;
}

void NaoBackend::Wake() {
  const std::uint64_t one = 1;
  if (impl_->wake_fd >= 0) (void)!::write(impl_->wake_fd, &one, sizeof(one));
}

double NaoBackend::time_s() const { return impl_->Now(); }
double NaoBackend::control_period_s() const { return impl_->profile.control_period_s; }

void NaoBackend::FillSnapshot(Snapshot& out) const {
  const Impl& s = *impl_;
  const RobotState& state = s.controller->state();
  out.time_s = s.Now();
  out.backend = "nao";
  out.profile = s.profile.name;
  out.bodies = s.BodyPoses();
  out.q_rad = s.sensors().q_rad;
  out.p_W_com = state.p_W_com;  // estimated
  FillSupportFromState(state, out);
  out.fsr_N = s.sensors().fsr_N;
  out.controller_config = s.config;
  out.controller_status = s.controller->status();
  if (s.trial_fell) out.controller_status.phase = FallPhase::kFallen;
  out.objects = s.scene->objects;
  out.push.reset();
  if (s.push_end_s > out.time_s) {
    PushStatus p;
    p.active = true;
    p.kind = s.last_push.kind;
    p.heading_deg = s.last_push.heading_deg;
    p.force_N = s.last_push.force_N;
    p.speed_mps = s.last_push.speed_mps;
    p.p_W_application = state.p_W_com;  // estimated: the robot's, not the rod's
    out.push = p;
  }
  const LinkHealth h = s.robot.link().Health();
  RobotStatus r;
  r.connected = h.connected;
  r.lost = h.lost || s.loop->link_lost();
  r.robot = h.robot;
  r.body_id = h.body_id;
  r.cycle_period_s = h.cycle_period_s;
  r.rate_hz = h.rate_hz;
  r.frames = h.frames;
  r.dropped = h.dropped;
  r.refused = h.refused.total();
  r.commands_sent = h.commands_sent;
  r.bridge_refused_commands = h.bridge_refused_commands;
  r.transit_jitter_s = h.transit_jitter_s;
  r.server_latency_s = h.server_latency_s;
  r.server_latency_max_s = h.server_latency_max_s;
  r.last_error = h.last_error;
  r.safety = h.safety;
  const link::SensorMsg& m = s.robot.latest();
  for (int i = 0; i < link::kNumLinkJoints; ++i) {
    if (m.status[i] > 0) r.hot_joints.push_back(std::string(link::kLinkJointNames[i]));
  }
  r.chest_button = m.chest_button;
  r.battery_charge = m.battery_charge;
  r.battery_current_A = m.battery_current_A;
  r.battery_temperature_C = m.battery_temperature_C;
  r.moving_to_pose = s.moving;
  if (r.lost) r.warnings.push_back("link_lost");
  if (r.safety == "estop" || s.estopped) r.warnings.push_back("estop");
  if (!r.hot_joints.empty()) r.warnings.push_back("hot_joints");
  if (r.chest_button) r.warnings.push_back("chest_button");
  if (r.safety != "active" && r.safety != "estop" && !r.lost)
    r.warnings.push_back("bridge_safe_state");
  if (!s.config.enabled) r.warnings.push_back("disarmed");
  out.robot = std::move(r);
}

ModelDescription NaoBackend::DescribeModel() const { return DescribeScene(*impl_->scene); }

void NaoBackend::SetEventSink(EventSink sink) { impl_->sink = std::move(sink); }

std::optional<TrialResult> NaoBackend::TakeFinishedTrial() {
  std::optional<TrialResult> r = std::move(impl_->finished);
  impl_->finished.reset();
  return r;
}

bool NaoBackend::SetController(const FallControllerConfig& config, ApiError* error) {
  Impl& s = *impl_;
  if (s.phase() != FallPhase::kBalancing || s.moving) {
    *error = Conflict(
        "the controller is changed only while the robot balances (it is " +
        std::string(s.moving ? "moving to a pose" : std::string(FallPhaseName(s.phase()))) + ")");
    return false;
  }
  if (config.enabled && !s.config.enabled) {
    if (s.loop->link_lost()) {
      *error =
          Conflict("the controller cannot be armed while the link to the robot is lost", "enabled");
      return false;
    }
    std::fprintf(stderr, "safefall serve: controller ARMED (%s)\n",
                 std::string(SupportActionName(config.support_action)).c_str());
  }
  if (!config.enabled && s.config.enabled) std::fprintf(stderr, "safefall serve: disarmed\n");
  s.config = config;
  s.controller->SetConfig(config);
  return true;
}

const FallControllerConfig& NaoBackend::controller_config() const { return impl_->config; }

bool NaoBackend::SetProfile(const Profile& profile, ApiError* error) {
  if (profile.ground_truth_pose) {
    *error = ApiError{"conflict",
                      "a robot has no ground truth: ground_truth_pose must be false on '" +
                          capabilities().backend + "'",
                      "ground_truth_pose"};
    return false;
  }
  const double period_s = impl_->profile.control_period_s;
  const Profile old_profile = impl_->profile;
  impl_->profile = profile;
  impl_->profile.control_period_s = period_s;  // the robot's cycle, not a setting
  if (profile.foot_shape !=
      old_profile.foot_shape) {  // the scene drawn (and planned on) follows the profile
    std::string message;
    if (!impl_->SetScene(impl_->scene->objects, &message)) {
      impl_->profile = old_profile;
      *error = ApiError{"bad_request", "profile: the scene could not be rebuilt: " + message,
                        "foot_shape"};
      return false;
    }
  }
  return true;
}

const Profile& NaoBackend::profile() const { return impl_->profile; }

bool NaoBackend::SetObjects(const std::vector<ObjectSpec>& objects, ApiError* error) {
  Impl& s = *impl_;
  if (s.phase() != FallPhase::kBalancing) {
    *error = Conflict("objects are changed only while the robot balances");
    return false;
  }
  std::string message;
  if (!s.SetScene(objects, &message)) {
    *error = ApiError{"bad_request", message, "objects"};
    return false;
  }
  return true;
}

const std::vector<ObjectSpec>& NaoBackend::objects() const { return impl_->scene->objects; }
const std::string& NaoBackend::pose() const { return impl_->pose; }

bool NaoBackend::Reset(const std::string& pose, std::uint64_t /*seed*/, ApiError* error) {
  Impl& s = *impl_;
  const int key = s.scene->KeyframeOf(pose);
  if (key < 0) {
    *error = ApiError{"bad_request", "pose '" + pose + "' is not a pose of the model", "pose"};
    return false;
  }
  if (!s.robot.link().connected() || s.loop->link_lost()) {
    *error = ApiError{"backend_unavailable", "the link to the robot is lost", ""};
    return false;
  }
  if (s.moving) {
    *error = Conflict("reset refused: the robot is already moving to a pose");
    return false;
  }
  const FallPhase phase = s.phase();
  const bool fallen = s.trial_fell || phase == FallPhase::kFallen ||
                      s.controller->state().lean_rad > kFallenLean_rad;
  if (phase == FallPhase::kFalling || phase == FallPhase::kActing) {
    *error = Conflict("reset refused: the robot is " + std::string(FallPhaseName(phase)));
    return false;
  }
  if (fallen) {
    if (!s.fake) {
      *error = Conflict(
          "reset refused: the robot is fallen; stand it up by hand, then reset (the reset only "
          "moves a standing robot slowly into the pose)");
      return false;
    }
    nlohmann::json reply;
    std::string message;  // a fake NAO is stood up in the pose through its control channel
    if (!s.fake->Request({{"op", "reset"}, {"pose", pose}}, kFakeControlTimeout_s, &reply,
                         &message)) {
      *error = ApiError{"backend_unavailable", message, ""};
      return false;
    }
  }
  s.trial.Abort(s.Now(), "reset");
  s.TakeTrial();
  s.trial_fell = false;
  s.estopped = false;
  s.release_on_trigger = false;
  s.push_end_s = -1.0;
  s.pose = pose;
  s.robot.RequestRearm();  // the next command leaves the bridge's latched safe state
  s.move_from = s.sensors().q_rad;
  s.move_to = s.PoseJoints(key);
  double largest_rad = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    largest_rad = std::max(largest_rad, std::abs(s.move_to[j] - s.move_from[j]));
  }
  s.move_duration_s =
      std::max(s.options.min_reset_move_s, largest_rad / s.options.reset_speed_rad_s);
  s.move_start_s = s.Now();
  s.moving = true;
  s.loop->Emit(s.Now(), "reset", pose, "request");
  return true;
}

int NaoBackend::Push(const PushSpec& push, ApiError* error) {
  Impl& s = *impl_;
  if (!s.fake) {
    *error = CapabilityConflict(capabilities(), "push", "can_push",
                                "a real robot is pushed by hand (only a fake NAO, given "
                                "--robot-control PORT, is pushed through the API)");
    return 0;
  }
  if (s.moving) {
    *error = Conflict("push refused: the robot is moving to a pose");
    return 0;
  }
  if (s.loop->link_lost()) {
    *error = ApiError{"backend_unavailable", "the link to the robot is lost", ""};
    return 0;
  }
  nlohmann::json request = {{"op", "push"},
                            {"kind", push.kind},
                            {"heading_deg", push.heading_deg},
                            {"duration_s", push.duration_s},
                            {"body", push.body}};
  if (push.IsActuator()) {  // the paper's linear actuator, a rod in the fake NAO's world
    request["speed_mps"] = push.speed_mps;
    request["stroke_m"] = push.stroke_m;
  } else {
    request["force_N"] = push.force_N;
  }
  if (push.height_m) request["height_m"] = *push.height_m;
  nlohmann::json reply;
  std::string message;
  if (!s.fake->Request(request, kFakeControlTimeout_s, &reply, &message)) {
    *error = ApiError{
        message.rfind("the fake NAO refused", 0) == 0 ? "bad_request" : "backend_unavailable",
        message, ""};
    return 0;
  }
  const double t = s.Now();
  s.trial.Start(t, s.controller->state(), s.TrialRequestNow(push), "push_started");
  s.trial_fell = false;
  s.release_on_trigger = push.release_on_trigger;
  s.last_push = push;
  s.push_end_s = t + push.duration_s;
  if (s.sink) s.sink(TrialEvent{t, "push_started", {}, {}});
  return s.next_push_id++;
}

bool NaoBackend::EmergencyStop(ApiError* error) {
  Impl& s = *impl_;
  const bool sent = s.robot.EmergencyStop();
  s.estopped = true;
  s.moving = false;
  s.Disarm("e-stop");
  s.trial.Abort(s.Now(), "e-stop");
  s.TakeTrial();
  if (s.sink) s.sink(TrialEvent{s.Now(), "estop", sent ? "sent" : "link down", {}});
  if (!sent) {
    *error = ApiError{"backend_unavailable",
                      "the e-stop could not be sent: the link to the robot is down (the bridge "
                      "holds, then sits the robot down on its own; use the chest button)",
                      ""};
    return false;
  }
  std::fprintf(stderr, "safefall serve: E-STOP sent (stiffness cut, latched until a reset)\n");
  return true;
}

LinkHealth NaoBackend::link_health() const { return impl_->robot.link().Health(); }

}  // namespace safefall
