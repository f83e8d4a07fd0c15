// One simulated NAO in its world with its fall controller, ticking together on the caller's
// thread (no threads inside). Used by the live session loop (server/session), by headless trials
// and by sweeps. Each Simulation owns its mjData; the mjModel for a given object set is shared.
//
// Tick: SimRobot::ReadSensors → controller → SimRobot::WriteCommand → mj_step × (control period /
// physics step). Divergence (NaN, MuJoCo warnings, or a state no NAO reaches: server/sim/
// physical_guard.h) is detected, reported as an event (the trial in progress ends diverged) and
// reset. Every reset emits "reset" with its cause (request, objects, profile, sim_diverged).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "server/backend/backend_types.h"
#include "server/common/build_paths.h"

namespace safefall {

class FallController;
class MujocoWorld;

struct SimulationOptions {
  std::string model_dir = DefaultModelDir();  // holds scene.xml + nao.xml
  Profile profile;
  FallControllerConfig controller;
  std::vector<ObjectSpec> objects;
};

class Simulation {
 public:
  // Returns nullptr and fills *error (MuJoCo's message) if the model fails to load.
  static std::unique_ptr<Simulation> Create(const SimulationOptions& options, std::string* error);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Commands. Each validates first and changes nothing on error (returns false, fills *error).
  [[nodiscard]] bool Reset(const std::string& pose, std::uint64_t seed, ApiError* error);
  [[nodiscard]] bool SetObjects(const std::vector<ObjectSpec>& objects, ApiError* error);
  [[nodiscard]] bool SetController(const FallControllerConfig& config, ApiError* error);
  [[nodiscard]] bool SetProfile(const Profile& profile, ApiError* error);
  // Bound on a trial's length after its push [s]: the trial ends then (fell = false if still up).
  void SetTrialMaxTime(double max_time_s);
  // Starts a push now; returns its id (>0) or 0 on error.
  [[nodiscard]] int Push(const PushSpec& push, ApiError* error);

  // Advances one control period. Returns false if the physics diverged (then it was reset).
  bool StepControl();
  double time_s() const;
  double control_period_s() const;
  double physics_timestep_s() const;

  // Contact load since the last reset against the scene's preallocated capacity (MJCF <size>).
  struct ContactLoad {
    int peak_contacts = 0, contact_capacity = 0;        // mjData ncon vs nconmax
    int peak_constraints = 0, constraint_capacity = 0;  // mjData nefc vs njmax
  };
  ContactLoad contact_load() const;

  // Fills the live state (bodies, joints, CoM/CoP/capture point/support polygon, controller).
  void FillSnapshot(Snapshot& out) const;
  const FallControllerConfig& controller_config() const;
  const std::vector<ObjectSpec>& objects() const;
  const Profile& profile() const;
  const std::string& pose() const;

  // The trial of the latest push has ended (its result is ready for TakeFinishedTrial).
  bool TrialFinished() const;
  // Moves the finished trial's result out (source "live"); empty optional if none is ready.
  std::optional<TrialResult> TakeFinishedTrial();

  // Called on the ticking thread for each event ("reset", "push_started", "fall_detected",
  // "action_started", "fallen", "sim_diverged"). Keep it cheap and non-blocking.
  void SetEventSink(std::function<void(const TrialEvent&)> sink);

  // Scene description for the viewer (docs/api.md GET /api/v1/model).
  ModelDescription DescribeModel() const;

  // Diagnostics (bench/shaping_probe.cc): the controller (its params may be set between trials)
  // and the world (mjData: actuator forces).
  FallController& controller();
  const MujocoWorld& world() const;

  struct Impl;

 private:
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Runs one headless push trial to its end (free-running, deterministic for a given request).
// Returns false and fills *error on invalid requests or model load failure.
[[nodiscard]] bool RunTrial(const TrialRequest& request, const std::string& model_dir,
                            TrialResult* result, ApiError* error);
// The same on an existing Simulation (reconfigured as the request says, then reset): sweep
// workers reuse one Simulation per thread. Gives the same result as RunTrial.
[[nodiscard]] bool RunTrialOn(Simulation& sim, const TrialRequest& request, TrialResult* result,
                              ApiError* error);

}  // namespace safefall
