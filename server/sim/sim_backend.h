// SimBackend: the simulator as a live backend (server/backend/live_backend.h). Owns one
// Simulation and paces it by the wall clock: each RunDueTicks steps the simulation to
// sim_anchor + (now − wall_anchor) · speed, for at most until the deadline; when it lags by more
// than max_lag_s (the machine is too slow) the anchors are rebased, so it never fast-forwards to
// catch up. It can do everything: push, reset, pause/step/speed, objects in the physics.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "server/backend/live_backend.h"
#include "server/sim/simulation.h"

namespace safefall {

struct SimBackendOptions {
  SimulationOptions sim;
  double max_lag_s = 0.1;  // sim lag behind the wall-clock target before rebasing
  bool start_paused = false;
};

class SimBackend final : public LiveBackend {
 public:
  // Loads the model; nullptr and *error (MuJoCo's message) on failure.
  static std::unique_ptr<SimBackend> Create(const SimBackendOptions& options, std::string* error);

  BackendCapabilities capabilities() const override;
  TickReport RunDueTicks(Clock::time_point deadline) override;
  double time_s() const override { return sim_->time_s(); }
  double control_period_s() const override { return sim_->control_period_s(); }
  void FillSnapshot(Snapshot& out) const override;
  ModelDescription DescribeModel() const override { return sim_->DescribeModel(); }
  void SetEventSink(EventSink sink) override { sim_->SetEventSink(std::move(sink)); }
  std::optional<TrialResult> TakeFinishedTrial() override { return sim_->TakeFinishedTrial(); }

  [[nodiscard]] bool SetController(const FallControllerConfig& config, ApiError* error) override;
  const FallControllerConfig& controller_config() const override;
  [[nodiscard]] bool SetProfile(const Profile& profile, ApiError* error) override;
  const Profile& profile() const override { return sim_->profile(); }
  [[nodiscard]] bool SetObjects(const std::vector<ObjectSpec>& objects, ApiError* error) override;
  const std::vector<ObjectSpec>& objects() const override { return sim_->objects(); }
  const std::string& pose() const override { return sim_->pose(); }

  [[nodiscard]] bool Reset(const std::string& pose, std::uint64_t seed, ApiError* error) override;
  [[nodiscard]] int Push(const PushSpec& push, ApiError* error) override;
  [[nodiscard]] bool Control(const SimCommand& command, ApiError* error) override;
  SimStatus pacing() const override { return SimStatus{paused_, speed_, sim_->time_s()}; }

  Simulation& simulation() { return *sim_; }

 private:
  SimBackend(const SimBackendOptions& options, std::unique_ptr<Simulation> sim);
  void Rebase();
  // Rebases when the sim clock jumped (reset, rebuild, step) or the pacing changed: rebasing
  // after every command would drop the lag accumulated since the last tick.
  template <typename Op>
  auto Paced(Op op);

  const SimBackendOptions options_;
  std::unique_ptr<Simulation> sim_;
  bool paused_ = false;
  double speed_ = 1.0;
  bool anchored_ = false;  // the first RunDueTicks anchors the clocks
  Clock::time_point wall_anchor_;
  double sim_anchor_s_ = 0.0;
};

}  // namespace safefall
