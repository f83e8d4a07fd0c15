// NaoBackend: a real (or fake) NAO behind the bridge as a live backend
// (server/backend/live_backend.h), what `safefall serve --robot HOST:PORT` runs.
//
// The loop is paced by the robot: RunDueTicks waits for the robot's sensor frames until its
// deadline and runs one ControlLoop tick per accepted frame (read → IMU + FSR estimator, never
// ground truth → fall controller → one command answering that frame); Wake() interrupts the wait
// (an eventfd polled with the link's socket). The controller starts **disarmed** (config
// `enabled` false) whatever the options say: the user arms it (PUT /api/v1/controller) when
// someone is ready to catch the robot. A lost link (ControlLoop: `link_lost`) disarms it again
// and the backend tries to reconnect every reconnect_every_s, each try bounded by
// reconnect_timeout_s (it runs on the loop thread).
//
// Operations (capabilities()): reset = a slow move to the pose with stiffness on, which also
// rearms the bridge's latched safe state (refused while the robot is fallen, falling or already
// moving; a fake NAO is first put back in the pose through its control channel); push (a force or
// the paper's linear actuator, a rod in the fake NAO's world) only with a fake NAO's control
// channel (a real robot answers 409 with the reason); e-stop at once
// (EmergencyStop: stiffness 0, latched at the bridge until a reset); no pause; objects are for
// the planner and drawn, not simulated.
//
// Live trials (RobotTrialRecorder) start at a push of the fake NAO or, on a robot pushed by hand,
// at the fall detection; they record the *estimated* CoM track and end as the recorder says (or
// are aborted by a lost link or an e-stop). The session stores them (source "live").
//
// Reads: NaoRobot frames, the fake NAO's replies. Writes: commands, e-stop / rearm frames,
// events, TrialResults, RobotStatus in the snapshot. Params: NaoBackendOptions.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/backend/live_backend.h"
#include "server/nao/nao_link.h"

namespace safefall {

struct NaoBackendOptions {
  NaoLinkOptions link;
  std::string model_dir;  // scene.xml + nao.xml (the controller's model, the viewer's scene)
  Profile profile;        // ground_truth_pose must be false; the control period is the robot's
  FallControllerConfig controller;  // `enabled` is forced false: the user arms the controller
  std::vector<ObjectSpec> objects;  // for the planner and the viewer
  std::string fake_control_host = "127.0.0.1";
  std::uint16_t fake_control_port = 0;  // a fake NAO's control channel (can_push); 0: a robot
  double reset_speed_rad_s = 0.5;       // the reset's slow move: the largest joint's speed
  double min_reset_move_s = 1.0;
  double reconnect_every_s = 1.0;  // after the link is gone
  // Each retry's connect, hello and first frame: the loop (and the API's commands through it)
  // waits this long at most per retry; a bridge on the LAN answers within milliseconds.
  double reconnect_timeout_s = 0.2;
  double startup_wait_s = 10.0;  // Create retries an unreachable bridge this long
};

class NaoBackend final : public LiveBackend {
 public:
  // Loads the model and the controller, connects to the bridge (and the fake NAO's control
  // channel if given) and waits for a first frame. nullptr and *error (naming what failed and
  // where) on failure.
  static std::unique_ptr<NaoBackend> Create(const NaoBackendOptions& options, std::string* error);
  ~NaoBackend() override;

  BackendCapabilities capabilities() const override;
  TickReport RunDueTicks(Clock::time_point deadline) override;
  void Wake() override;
  double time_s() const override;
  double control_period_s() const override;
  void FillSnapshot(Snapshot& out) const override;
  ModelDescription DescribeModel() const override;
  void SetEventSink(EventSink sink) override;
  std::optional<TrialResult> TakeFinishedTrial() override;

  [[nodiscard]] bool SetController(const FallControllerConfig& config, ApiError* error) override;
  const FallControllerConfig& controller_config() const override;
  [[nodiscard]] bool SetProfile(const Profile& profile, ApiError* error) override;
  const Profile& profile() const override;
  [[nodiscard]] bool SetObjects(const std::vector<ObjectSpec>& objects, ApiError* error) override;
  const std::vector<ObjectSpec>& objects() const override;
  const std::string& pose() const override;

  [[nodiscard]] bool Reset(const std::string& pose, std::uint64_t seed, ApiError* error) override;
  [[nodiscard]] int Push(const PushSpec& push, ApiError* error) override;
  [[nodiscard]] bool EmergencyStop(ApiError* error) override;

  // The link's health (thread-safe).
  LinkHealth link_health() const;

  struct Impl;

 private:
  explicit NaoBackend(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace safefall
