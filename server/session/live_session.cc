#include "server/session/live_session.h"

#include <algorithm>
#include <utility>

namespace safefall {
namespace {

constexpr int kDeadlineCheckEverySteps = 8;  // how often the stepping burst looks at the clock

SimError Unavailable() {
  return SimError{"backend_unavailable", "the live simulation is not running", ""};
}

}  // namespace

std::unique_ptr<LiveSession> LiveSession::Create(const LiveSessionOptions& options,
                                                 TrialStore* store, std::string* error) {
  std::unique_ptr<Simulation> sim = Simulation::Create(options.sim, error);
  if (!sim) return nullptr;
  return std::unique_ptr<LiveSession>(new LiveSession(options, std::move(sim), store));
}

LiveSession::LiveSession(const LiveSessionOptions& options, std::unique_ptr<Simulation> sim,
                         TrialStore* store)
    : options_(options), sim_(std::move(sim)), store_(store) {
  paused_ = options_.start_paused;
  sim_->SetEventSink([this](const TrialEvent& e) { OnSimEvent(e); });
  model_dirty_ = true;
  UpdateConfigCopy();
  Publish();  // LatestSnapshot() is never null
}

LiveSession::~LiveSession() { Stop(); }

void LiveSession::SetEventSink(EventSink sink) {
  std::lock_guard<std::mutex> lock(sink_mutex_);
  event_sink_ = std::move(sink);
}

void LiveSession::SetSnapshotSink(SnapshotSink sink) {
  std::lock_guard<std::mutex> lock(sink_mutex_);
  snapshot_sink_ = std::move(sink);
}

void LiveSession::Start() {
  std::lock_guard<std::mutex> lock(mailbox_mutex_);
  if (started_ || stopping_) return;
  started_ = true;
  thread_ = std::thread([this] { LoopMain(); });
}

void LiveSession::Stop() {
  std::deque<Queued> left;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    stopping_ = true;
    if (!thread_.joinable()) left.swap(mailbox_);
  }
  mailbox_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  for (Queued& q : left) {
    CommandOutcome outcome;
    outcome.error = Unavailable();
    q.done(std::move(outcome));
  }
}

void LiveSession::Enqueue(Command run, Done done) {
  SimError refusal;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (stopping_) {
      refusal = Unavailable();
    } else if (mailbox_.size() >= options_.max_mailbox) {
      refusal = SimError{"conflict", "too many commands queued; retry later", ""};
    } else {
      mailbox_.push_back(Queued{std::move(run), std::move(done)});
    }
  }
  if (!refusal.code.empty()) {
    CommandOutcome outcome;
    outcome.error = std::move(refusal);
    done(std::move(outcome));
    return;
  }
  mailbox_cv_.notify_one();
}

void LiveSession::Reset(std::string pose, std::uint64_t seed, Done done) {
  Enqueue(
      [this, pose = std::move(pose), seed](Simulation& sim, CommandOutcome& out) {
        if (sim.Reset(pose, seed, &out.error)) out.error = {};
      },
      std::move(done));
}

void LiveSession::Push(PushSpec push, bool reset_first, Done done) {
  Enqueue(
      [this, push = std::move(push), reset_first](Simulation& sim, CommandOutcome& out) {
        const std::string not_standing = NotStanding(sim);
        if (!not_standing.empty()) {
          if (!reset_first) {
            out.error = SimError{"conflict",
                                 "push refused: " + not_standing +
                                     "; only a balancing robot is pushed (reset it first, or "
                                     "send reset_first: true)",
                                 "reset_first"};
            return;
          }
          if (!sim.Reset(sim.pose(), 0, &out.error)) return;
        }
        const double t_s = sim.time_s();
        const int id = sim.Push(push, &out.error);
        if (id > 0) {
          out.error = {};
          out.push_id = id;
          out.applied_at_s = t_s;
        } else if (out.error.code.empty()) {
          out.error = SimError{"conflict", "the push could not be applied", ""};
        }
      },
      std::move(done));
}

std::string LiveSession::NotStanding(Simulation& sim) const {
  if (trial_fell_) return "the robot fell in the last trial and lies fallen";
  Snapshot s;
  sim.FillSnapshot(s);
  const FallPhase phase = s.controller_status.phase;
  if (phase == FallPhase::kBalancing) return "";
  return "the robot is " + std::string(FallPhaseName(phase));
}

void LiveSession::UpdateController(ControllerUpdate update, Done done) {
  Enqueue(
      [update = std::move(update)](Simulation& sim, CommandOutcome& out) {
        const FallControllerConfig next = update(sim.controller_config());
        if (sim.SetController(next, &out.error)) out.error = {};
      },
      std::move(done));
}

void LiveSession::SetObjects(std::vector<ObjectSpec> objects, Done done) {
  Enqueue(
      [this, objects = std::move(objects)](Simulation& sim, CommandOutcome& out) {
        if (sim.SetObjects(objects, &out.error)) {
          out.error = {};
          model_dirty_ = true;
          trial_fell_ = false;  // the rebuild stood the robot up again
        }
      },
      std::move(done));
}

void LiveSession::SetProfile(Profile profile, Done done) {
  Enqueue(
      [this, profile = std::move(profile)](Simulation& sim, CommandOutcome& out) {
        if (sim.SetProfile(profile, &out.error)) {
          out.error = {};
          model_dirty_ = true;
          trial_fell_ = false;
        }
      },
      std::move(done));
}

void LiveSession::Control(SimCommand command, Done done) {
  Enqueue(
      [this, command](Simulation& sim, CommandOutcome& out) {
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
              out.error = {"conflict", "step needs the simulation paused", "action"};
              return;
            }
            for (int i = 0; i < command.steps; ++i) {
              sim.StepControl();
              CollectFinishedTrial();
            }
            {
              std::lock_guard<std::mutex> lock(publish_mutex_);
              stats_.control_steps += static_cast<std::uint64_t>(command.steps);
            }
            break;
        }
      },
      std::move(done));
}

std::shared_ptr<const Snapshot> LiveSession::LatestSnapshot() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return latest_;
}

LiveConfig LiveSession::Config() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return config_;
}

std::shared_ptr<const Simulation::ModelInfo> LiveSession::Model() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return model_;
}

LoopStats LiveSession::Stats() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return stats_;
}

// ---- Loop thread ---------------------------------------------------------------------------

void LiveSession::LoopMain() {
  const auto publish_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / std::max(1.0, options_.publish_rate_hz)));
  Rebase();
  last_iteration_ = Clock::now();
  rtf_wall_start_ = last_iteration_;
  next_publish_ = last_iteration_ + publish_period;
  for (;;) {
    RunCommands();
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      if (stopping_) break;
    }
    StepToWallClock();
    const Clock::time_point now = Clock::now();
    if (now >= next_publish_) {
      Publish();
      next_publish_ += publish_period;
      if (next_publish_ <= now) next_publish_ = now + publish_period;
    }
    std::unique_lock<std::mutex> lock(mailbox_mutex_);
    mailbox_cv_.wait_until(lock, next_publish_, [this] { return stopping_ || !mailbox_.empty(); });
    if (stopping_) break;
  }
  std::deque<Queued> left;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    left.swap(mailbox_);
  }
  for (Queued& q : left) {
    CommandOutcome outcome;
    outcome.error = Unavailable();
    q.done(std::move(outcome));
  }
}

void LiveSession::RunCommands() {
  for (;;) {
    Queued q;
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      if (mailbox_.empty() || stopping_) return;
      q = std::move(mailbox_.front());
      mailbox_.pop_front();
    }
    CommandOutcome outcome;
    const double t_before_s = sim_->time_s();
    const bool was_paused = paused_;
    const double old_speed = speed_;
    q.run(*sim_, outcome);
    if (outcome.ok()) {
      // Rebase only when the sim clock jumped (reset, rebuild, step) or the pacing changed:
      // rebasing after every command would drop the lag accumulated since the last tick.
      if (sim_->time_s() != t_before_s || paused_ != was_paused || speed_ != old_speed) Rebase();
      UpdateConfigCopy();
      Publish();  // a GET after the reply sees the command's effect
      outcome.controller = sim_->controller_config();
      outcome.objects = sim_->objects();
      outcome.profile = sim_->profile();
      outcome.snapshot = LatestSnapshot();
    }
    outcome.sim = SimStatus{paused_, speed_, sim_->time_s()};
    {
      std::lock_guard<std::mutex> lock(publish_mutex_);
      ++stats_.commands;
    }
    q.done(std::move(outcome));
  }
}

void LiveSession::StepToWallClock() {
  const Clock::time_point now = Clock::now();
  const double wall_dt_s = std::chrono::duration<double>(now - last_iteration_).count();
  last_iteration_ = now;
  if (paused_) {
    rtf_wall_start_ = now;  // the window counts running time only
    rtf_window_sim_s_ = 0.0;
    rtf_running_wall_s_ = 0.0;
    return;
  }
  rtf_running_wall_s_ += wall_dt_s;
  const double period_s = sim_->control_period_s();
  const double target_s =
      sim_anchor_s_ + std::chrono::duration<double>(now - wall_anchor_).count() * speed_;
  const auto deadline = now + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(1.0 / options_.publish_rate_hz));
  std::uint64_t steps = 0;
  bool diverged = false;
  while (sim_->time_s() + 0.5 * period_s <= target_s) {
    if (!sim_->StepControl()) {
      diverged = true;  // the simulation reset itself; its clock jumped
      break;
    }
    ++steps;
    CollectFinishedTrial();
    if (steps % kDeadlineCheckEverySteps == 0 && Clock::now() >= deadline) break;
  }
  const double burst_s = std::chrono::duration<double>(Clock::now() - now).count();
  rtf_window_sim_s_ += static_cast<double>(steps) * period_s;  // sim seconds in this window
  bool rebase = diverged;
  if (!diverged && target_s - sim_->time_s() > options_.max_lag_s) rebase = true;
  {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    stats_.control_steps += steps;
    stats_.max_step_burst_s = std::max(stats_.max_step_burst_s, burst_s);
    if (rebase && !diverged) ++stats_.rebases;
    if (rtf_running_wall_s_ >= options_.rtf_window_s) {
      stats_.real_time_factor = rtf_window_sim_s_ / rtf_running_wall_s_;
      rtf_window_sim_s_ = 0.0;
      rtf_running_wall_s_ = 0.0;
    }
  }
  if (rebase) Rebase();
  if (diverged) UpdateConfigCopy();
}

void LiveSession::Rebase() {
  wall_anchor_ = Clock::now();
  sim_anchor_s_ = sim_->time_s();
}

void LiveSession::Publish() {
  auto snapshot = std::make_shared<Snapshot>();
  sim_->FillSnapshot(*snapshot);
  snapshot->paused = paused_;
  snapshot->speed = speed_;
  snapshot->backend = options_.backend;
  const FallPhase phase = snapshot->controller_status.phase;
  if (phase == FallPhase::kFallen && last_phase_ != FallPhase::kFallen && !sim_reported_fallen_) {
    Emit(SessionEvent{snapshot->time_s, "fallen", "", 0, 0});
  }
  last_phase_ = phase;
  // The live phase ends with the trial: once it recorded a fall the robot is fallen (it may
  // still slide down an object, the controller's own fall detection lagging behind).
  if (trial_fell_) snapshot->controller_status.phase = FallPhase::kFallen;
  {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    latest_ = std::move(snapshot);
    config_.sim = SimStatus{paused_, speed_, latest_->time_s};
    ++stats_.publishes;
  }
  std::lock_guard<std::mutex> lock(sink_mutex_);  // held: a cleared sink is never called after
  if (snapshot_sink_) snapshot_sink_();
}

void LiveSession::CollectFinishedTrial() {
  if (!sim_->TrialFinished()) return;
  std::optional<TrialResult> result = sim_->TakeFinishedTrial();
  if (!result) return;
  result->source = "live";
  trial_fell_ = result->fell;
  const double t_s = sim_->time_s();
  std::shared_ptr<const TrialResult> stored = store_->Add(std::move(*result));
  Emit(SessionEvent{t_s, "trial_done", "", stored->id, 0});
}

void LiveSession::OnSimEvent(const TrialEvent& event) {
  if (event.event == "trial_done") return;  // re-emitted with its store id by CollectFinishedTrial
  if (event.event == "fallen") sim_reported_fallen_ = true;
  if (event.event == "reset" || event.event == "push_started" || event.event == "sim_diverged") {
    sim_reported_fallen_ = false;
    trial_fell_ = false;
    last_phase_ = FallPhase::kBalancing;
  }
  Emit(SessionEvent{event.t_s, event.event, event.detail, 0, 0});
}

void LiveSession::Emit(SessionEvent event) {
  std::lock_guard<std::mutex> lock(sink_mutex_);
  if (event_sink_) event_sink_(event);
}

void LiveSession::UpdateConfigCopy() {
  LiveConfig c;
  c.controller = sim_->controller_config();
  c.objects = sim_->objects();
  c.profile = sim_->profile();
  c.pose = sim_->pose();
  c.sim = SimStatus{paused_, speed_, sim_->time_s()};
  std::shared_ptr<const Simulation::ModelInfo> model;
  if (model_dirty_) model = std::make_shared<const Simulation::ModelInfo>(sim_->DescribeModel());
  model_dirty_ = false;
  std::lock_guard<std::mutex> lock(publish_mutex_);
  config_ = std::move(c);
  if (model) model_ = std::move(model);
}

}  // namespace safefall
