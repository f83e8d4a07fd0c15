#include "server/sim/sim_backend.h"

#include <cmath>

namespace safefall {
namespace {

constexpr int kDeadlineCheckEverySteps = 8;  // how often the stepping burst looks at the clock

}  // namespace

std::unique_ptr<SimBackend> SimBackend::Create(const SimBackendOptions& options,
                                               std::string* error) {
  std::unique_ptr<Simulation> sim = Simulation::Create(options.sim, error);
  if (!sim) return nullptr;
  return std::unique_ptr<SimBackend>(new SimBackend(options, std::move(sim)));
}

SimBackend::SimBackend(const SimBackendOptions& options, std::unique_ptr<Simulation> sim)
    : options_(options), sim_(std::move(sim)), paused_(options.start_paused) {}

BackendCapabilities SimBackend::capabilities() const {
  BackendCapabilities c;
  c.backend = "sim";
  c.has_ground_truth = true;
  c.can_push = true;
  c.can_reset = true;
  c.can_pause = true;
  c.objects_in_physics = true;
  c.control_period_s = sim_->control_period_s();
  return c;
}

void SimBackend::Rebase() {
  wall_anchor_ = Clock::now();
  sim_anchor_s_ = sim_->time_s();
  anchored_ = true;
}

template <typename Op>
auto SimBackend::Paced(Op op) {
  const double t_before_s = sim_->time_s();
  const bool was_paused = paused_;
  const double old_speed = speed_;
  auto result = op();
  if (sim_->time_s() != t_before_s || paused_ != was_paused || speed_ != old_speed) Rebase();
  return result;
}

TickReport SimBackend::RunDueTicks(Clock::time_point deadline) {
  TickReport report;
  if (!anchored_) Rebase();
  if (paused_) return report;
  const Clock::time_point now = Clock::now();
  const double period_s = sim_->control_period_s();
  const double target_s =
      sim_anchor_s_ + std::chrono::duration<double>(now - wall_anchor_).count() * speed_;
  while (sim_->time_s() + 0.5 * period_s <= target_s) {
    if (!sim_->StepControl()) {
      report.clock_jumped = true;  // the simulation reset itself
      break;
    }
    ++report.ticks;
    if (report.ticks % kDeadlineCheckEverySteps == 0 && Clock::now() >= deadline) break;
  }
  report.advanced_s = static_cast<double>(report.ticks) * period_s;
  if (!report.clock_jumped && target_s - sim_->time_s() > options_.max_lag_s) {
    report.fell_behind = true;
  }
  if (report.clock_jumped || report.fell_behind) Rebase();
  return report;
}

void SimBackend::FillSnapshot(Snapshot& out) const {
  sim_->FillSnapshot(out);
  out.paused = paused_;
  out.speed = speed_;
  out.backend = "sim";
}

bool SimBackend::SetController(const FallControllerConfig& config, ApiError* error) {
  return sim_->SetController(config, error);
}

const FallControllerConfig& SimBackend::controller_config() const {
  return sim_->controller_config();
}

bool SimBackend::SetProfile(const Profile& profile, ApiError* error) {
  return Paced([&] { return sim_->SetProfile(profile, error); });
}

bool SimBackend::SetObjects(const std::vector<ObjectSpec>& objects, ApiError* error) {
  return Paced([&] { return sim_->SetObjects(objects, error); });
}

bool SimBackend::Reset(const std::string& pose, std::uint64_t seed, ApiError* error) {
  return Paced([&] { return sim_->Reset(pose, seed, error); });
}

int SimBackend::Push(const PushSpec& push, ApiError* error) { return sim_->Push(push, error); }

bool SimBackend::Control(const SimCommand& command, ApiError* error) {
  return Paced([&] {
    switch (command.action) {
      case SimCommand::Action::kPause:
        paused_ = true;
        break;
      case SimCommand::Action::kResume:
        paused_ = false;
        break;
      case SimCommand::Action::kSetSpeed:
        speed_ = command.speed;
        break;
      case SimCommand::Action::kStep:
        if (!paused_) {
          *error = {"conflict", "step needs the simulation paused", "action"};
          return false;
        }
        for (int i = 0; i < command.steps; ++i) sim_->StepControl();
        break;
    }
    return true;
  });
}

}  // namespace safefall
