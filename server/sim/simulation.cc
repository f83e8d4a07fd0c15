#include "server/sim/simulation.h"

#include <cmath>
#include <cstdio>

#include "controller/estimation/make_estimator.h"
#include "controller/fall/fall_controller.h"
#include "controller/heading.h"
#include "server/backend/control_loop.h"
#include "server/backend/snapshot_support.h"
#include "server/sim/mujoco_witness.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/physical_guard.h"
#include "server/sim/sim_robot.h"

namespace safefall {

struct Simulation::Impl {
  SimulationOptions options;
  std::shared_ptr<const SceneModel> scene;
  std::unique_ptr<MujocoWorld> world;
  std::unique_ptr<SimRobot> robot;
  std::unique_ptr<FallController> controller;
  std::string pose{kPoseNames[0]};
  std::uint64_t seed = 0;
  JointVector q_hold_rad{};
  int steps_per_control = 1;
  int next_push_id = 1;
  double trial_max_time_s = TrialRecorderConfig{}.max_time_s;
  PushSpec last_push;
  std::function<void(const TrialEvent&)> sink;
  std::unique_ptr<ControlLoop> loop;  // over robot and controller; rebuilt with the robot

  // The physics left the plausible (MuJoCo's warning, or a state no NAO reaches): the trial in
  // progress ends diverged (kept across the reset), sim_diverged says why, the world is reset.
  void Diverged(const std::string& why) {
    loop->MarkDiverged(world->time_s());  // records "sim_diverged" in the trial
    if (sink) sink(TrialEvent{world->time_s(), "sim_diverged", why, {}});
    ResetWorld();
    EmitReset("sim_diverged");
  }
  // The clock restarted: the "reset" event with what caused it (docs/api.md *WebSocket*).
  void EmitReset(const char* cause) { loop->Emit(world->time_s(), "reset", pose, cause); }
  void ResetWorld() {
    world->ResetToKeyframe(scene->KeyframeOf(pose));
    const mjData* d = world->data();
    for (int j = 0; j < kNumJoints; ++j) q_hold_rad[j] = d->qpos[scene->joint_qpos[j]];
    for (int j = 0; j < kNumJoints; ++j) {
      if (scene->actuator[j] >= 0) q_hold_rad[j] = d->ctrl[scene->actuator[j]];
    }
    q_hold_rad[kRHipYawPitch] = q_hold_rad[kLHipYawPitch];
    robot->Reset(seed, q_hold_rad);
    loop->Reset(q_hold_rad);
  }
  void SyncObjectsToController() {
    std::vector<AvoidObject> avoid;
    for (const ObjectSpec& o : scene->objects)
      avoid.push_back({{o.x_m, o.y_m}, o.radius_m, o.weight});
    controller->SetObjects(avoid);
  }
  bool Rebuild(const std::vector<ObjectSpec>& objects, const Profile& profile, std::string* error) {
    auto new_scene = LoadSceneModel(options.model_dir, objects, error, profile.foot_shape);
    if (!new_scene) return false;
    scene = std::move(new_scene);
    world = std::make_unique<MujocoWorld>(scene);
    options.profile = profile;
    robot = std::make_unique<SimRobot>(*world, profile, seed);
    controller->SetEstimator(MakeEstimator(EstimatorFor(profile), controller->model()));
    loop = std::make_unique<ControlLoop>(*robot, *controller);
    loop->SetEventSink([this](const TrialEvent& e) {
      if (sink) sink(e);
    });
    loop->SetReleasePush([this] {
      if (world->push().active) world->EndPush();
    });
    steps_per_control =
        std::max(1, static_cast<int>(std::lround(profile.control_period_s / world->timestep_s())));
    SyncObjectsToController();
    ResetWorld();
    return true;
  }
};

std::unique_ptr<Simulation> Simulation::Create(const SimulationOptions& options,
                                               std::string* error) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->controller = FallController::Create(options.model_dir + "/nao.xml", error);
  if (!impl->controller) return nullptr;
  impl->controller->SetConfig(options.controller);
  if (!impl->Rebuild(options.objects, options.profile, error)) return nullptr;
  return std::unique_ptr<Simulation>(new Simulation(std::move(impl)));
}

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;

bool Simulation::Reset(const std::string& pose, std::uint64_t seed, ApiError* error) {
  if (impl_->scene->KeyframeOf(pose) < 0) {
    std::string names;
    for (std::string_view n : kPoseNames) names += (names.empty() ? "" : ", ") + std::string(n);
    *error = {"bad_request", "pose must be one of " + names, "pose"};
    return false;
  }
  impl_->pose = pose;
  impl_->seed = seed;
  (void)impl_->loop->TakeFinishedTrial();  // an explicit reset drops a result nobody took
  impl_->ResetWorld();
  impl_->EmitReset("request");
  return true;
}

bool Simulation::SetObjects(const std::vector<ObjectSpec>& objects, ApiError* error) {
  std::string message;
  if (!impl_->Rebuild(objects, impl_->options.profile, &message)) {
    *error = {"bad_request", message, "objects"};
    return false;
  }
  impl_->options.objects = objects;
  impl_->EmitReset("objects");  // the scene was rebuilt: the robot starts over
  return true;
}

bool Simulation::SetController(const FallControllerConfig& config, ApiError* /*error*/) {
  impl_->options.controller = config;
  impl_->controller->SetConfig(config);
  return true;
}

bool Simulation::SetProfile(const Profile& profile, ApiError* error) {
  const double dt = impl_->world->timestep_s();
  const double ratio = profile.control_period_s / dt;
  if (!(ratio >= 1.0 - 1e-9) || std::abs(ratio - std::round(ratio)) > 1e-6) {
    *error = {"bad_request",
              "profile.control_period_s must be a positive multiple of the physics step (" +
                  std::to_string(dt) + " s)",
              "control_period_s"};
    return false;
  }
  std::string message;
  if (!impl_->Rebuild(impl_->options.objects, profile, &message)) {
    *error = {"bad_request", "profile: the simulation could not be rebuilt: " + message, "profile"};
    return false;
  }
  impl_->EmitReset("profile");
  return true;
}

int Simulation::Push(const PushSpec& push, ApiError* error) {
  Impl& s = *impl_;
  const mjModel* m = s.world->model();
  const int body = mj_name2id(m, mjOBJ_BODY, push.body.c_str());
  if (body < 0 || !s.scene->IsRobotBody(body)) {
    *error = {"not_found", "push.body '" + push.body + "' is not a body of the robot", "body"};
    return 0;
  }
  const mjData* d = s.world->data();
  Eigen::Vector3d p_W(d->xipos + 3 * body);
  if (push.height_m) p_W.z() = *push.height_m;
  const Eigen::Vector2d dir = DirectionFromHeadingDeg(push.heading_deg);
  if (push.IsActuator()) {
    if (!s.world->StartRodPush(p_W, Eigen::Vector3d(dir.x(), dir.y(), 0.0), push.speed_mps,
                               push.stroke_m, push.duration_s)) {
      *error = {"bad_request",
                "push.height_m: a rod at this height and heading does not meet the robot",
                "height_m"};
      return 0;
    }
  } else {
    const Eigen::Vector3d force_W(push.force_N * dir.x(), push.force_N * dir.y(), 0.0);
    s.world->StartPush(body, force_W, p_W, push.duration_s);
  }
  s.last_push = push;
  TrialRequest request;
  request.pose = s.pose;
  request.push = push;
  request.controller = s.options.controller;
  request.objects = s.scene->objects;
  request.profile = s.options.profile;
  request.seed = s.seed;
  TrialRecorderConfig rc;
  rc.max_time_s = s.trial_max_time_s;
  s.loop->StartTrial(MujocoWitness(*s.world), request, rc);  // records and emits "push_started"
  return s.next_push_id++;
}

bool Simulation::StepControl() {
  Impl& s = *impl_;
  (void)s.loop->Control();  // the simulated robot is always read
  for (int i = 0; i < s.steps_per_control; ++i) {
    s.robot->ApplyDueCommands();
    if (!s.world->Step()) {
      s.Diverged("physics: MuJoCo reported a warning or a non-finite state");
      return false;
    }
  }
  // A state no NAO reaches (flung across the room, absurd speeds) is divergence too.
  if (std::string why = NonPhysicalReason(*s.world); !why.empty()) {
    s.Diverged(why);
    return false;
  }
  s.loop->Record(MujocoWitness(*s.world), s.world->push().active);
  return true;
}

void Simulation::SetTrialMaxTime(double max_time_s) { impl_->trial_max_time_s = max_time_s; }

double Simulation::time_s() const { return impl_->world->time_s(); }
double Simulation::control_period_s() const {
  return impl_->steps_per_control * impl_->world->timestep_s();
}
double Simulation::physics_timestep_s() const { return impl_->world->timestep_s(); }
Simulation::ContactLoad Simulation::contact_load() const {
  const MujocoWorld& w = *impl_->world;
  return {w.PeakContacts(), w.model()->nconmax, w.PeakConstraints(), w.model()->njmax};
}
const FallControllerConfig& Simulation::controller_config() const {
  return impl_->options.controller;
}
const std::vector<ObjectSpec>& Simulation::objects() const { return impl_->scene->objects; }
const Profile& Simulation::profile() const { return impl_->options.profile; }
const std::string& Simulation::pose() const { return impl_->pose; }
bool Simulation::TrialFinished() const { return impl_->loop->TrialFinished(); }

std::optional<TrialResult> Simulation::TakeFinishedTrial() {
  auto r = impl_->loop->TakeFinishedTrial();
  if (r) r->source = "live";
  return r;
}

void Simulation::SetEventSink(std::function<void(const TrialEvent&)> sink) {
  impl_->sink = std::move(sink);
}

void Simulation::FillSnapshot(Snapshot& out) const {
  const Impl& s = *impl_;
  const mjModel* m = s.world->model();
  const mjData* d = s.world->data();
  out.time_s = d->time;
  out.profile = s.options.profile.name;
  out.bodies.resize(m->nbody - s.scene->robot_first_body);
  for (int b = s.scene->robot_first_body; b < m->nbody; ++b) {
    BodyPose& p = out.bodies[b - s.scene->robot_first_body];
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    p.name = name ? name : "";
    p.pos = Eigen::Vector3d(d->xpos + 3 * b);
    p.quat_wxyz = Eigen::Vector4d(d->xquat + 4 * b);
  }
  for (int j = 0; j < kNumJoints; ++j) out.q_rad[j] = d->qpos[s.scene->joint_qpos[j]];
  out.p_W_com = s.world->RobotCom();
  FillSupportFromState(s.controller->state(), out);
  for (int f = 0; f < kNumFsrs; ++f) out.fsr_N[f] = s.loop->sensors().fsr_N[f];
  out.controller_config = s.options.controller;
  out.controller_status = s.controller->status();
  out.objects = s.scene->objects;
  out.push.reset();
  if (s.world->push().active || s.world->RodOut()) {
    PushStatus p;
    p.active = s.world->push().active;
    p.kind = s.last_push.kind;
    p.heading_deg = s.last_push.heading_deg;
    p.force_N = s.last_push.force_N;
    p.speed_mps = s.last_push.speed_mps;
    p.p_W_application = s.world->push().rod ? s.world->RodTipWorld() : s.world->PushPointWorld();
    out.push = p;
  }
  // The actuator push's rod, posed like a robot body (parked under the floor when unused).
  const int rod = s.scene->rod_body;
  out.bodies.push_back(
      {"push_rod", Eigen::Vector3d(d->xpos + 3 * rod), Eigen::Vector4d(d->xquat + 4 * rod)});
}

FallController& Simulation::controller() { return *impl_->controller; }
const MujocoWorld& Simulation::world() const { return *impl_->world; }

ModelDescription Simulation::DescribeModel() const { return DescribeScene(*impl_->scene); }

}  // namespace safefall
