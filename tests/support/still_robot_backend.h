// A live backend that looks to the session like a real robot (no physics): it ticks when its
// "frames" are due (every period_s of wall time, waiting in RunDueTicks like a robot link
// waits for its sensor frames, woken by Wake), can be configured, and can do none of the
// optional operations (push, reset, pause). Tests of the seam use it where the simulator would
// answer everything: the session and the API must report its capabilities and refuse what it
// cannot do with a 409 naming the capability.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include "server/backend/live_backend.h"

namespace safefall::testing {

class StillRobotBackend final : public LiveBackend {
 public:
  explicit StillRobotBackend(double period_s = 0.01) : period_s_(period_s) {}

  BackendCapabilities capabilities() const override {
    BackendCapabilities c;
    c.backend = "still_robot";
    c.control_period_s = period_s_;
    return c;  // no ground truth, no push, reset, pause, no objects in physics
  }
  TickReport RunDueTicks(Clock::time_point deadline) override {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_until(lock, deadline, [this] { return woken_; });
    woken_ = false;
    const Clock::time_point now = Clock::now();
    if (!started_) {
      start_ = now;
      started_ = true;
    }
    TickReport report;
    const auto due =
        static_cast<std::uint64_t>(std::chrono::duration<double>(now - start_).count() / period_s_);
    report.ticks = due - ticks_;
    ticks_ = due;
    report.advanced_s = static_cast<double>(report.ticks) * period_s_;
    return report;
  }
  void Wake() override {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
    cv_.notify_all();
  }
  double time_s() const override { return static_cast<double>(ticks_) * period_s_; }
  double control_period_s() const override { return period_s_; }
  void FillSnapshot(Snapshot& out) const override {
    out.time_s = time_s();
    out.profile = profile_.name;
    out.controller_config = controller_;
    out.objects = objects_;
  }
  ModelDescription DescribeModel() const override {
    ModelDescription m;
    m.bodies.push_back({"world", ""});
    m.bodies.push_back({"torso", "world"});
    return m;
  }
  void SetEventSink(EventSink sink) override { sink_ = std::move(sink); }
  std::optional<TrialResult> TakeFinishedTrial() override { return std::nullopt; }

  bool SetController(const FallControllerConfig& config, ApiError*) override {
    controller_ = config;
    return true;
  }
  const FallControllerConfig& controller_config() const override { return controller_; }
  bool SetProfile(const Profile& profile, ApiError*) override {
    profile_ = profile;
    return true;
  }
  const Profile& profile() const override { return profile_; }
  bool SetObjects(const std::vector<ObjectSpec>& objects, ApiError*) override {
    objects_ = objects;  // known to the planner only
    return true;
  }
  const std::vector<ObjectSpec>& objects() const override { return objects_; }
  const std::string& pose() const override { return pose_; }

 private:
  const double period_s_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool woken_ = false;
  bool started_ = false;
  Clock::time_point start_;
  std::uint64_t ticks_ = 0;
  EventSink sink_;
  FallControllerConfig controller_;
  Profile profile_;
  std::vector<ObjectSpec> objects_;
  std::string pose_;
};

}  // namespace safefall::testing
