// Sweeps: many headless trials over push headings × forces × poses × strategies (× objects),
// as a grid or a seeded random sample, on N worker threads. Each worker owns one Simulation and
// reuses it; all workers share the one immutable mjModel of the scene (SceneModel cache).
// Trials are independent and deterministic, so a sweep can be split into shards (`i/n`) that
// run as separate jobs and are merged afterwards with identical results.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "server/backend/backend_types.h"

namespace safefall {

// A strategy of a sweep: a support action with or without inertia shaping ("lift_right+is").
struct SweepStrategy {
  SupportAction action = SupportAction::kNone;
  bool inertia_shaping = false;
  std::string Name() const;
  // Parses "none", "lift_left", …, "auto", each optionally with the suffix "+is".
  [[nodiscard]] static bool Parse(const std::string& text, SweepStrategy* out);
};

struct SweepSpec {
  std::vector<double> headings_deg = {0, 45, 90, 135, 180, -135, -90, -45};
  std::vector<double> forces_N = {20};
  std::vector<double> durations_s = {0.3};
  std::vector<std::string> poses = {"stand"};
  std::vector<SweepStrategy> strategies = {SweepStrategy{}};
  std::optional<double> target_heading_deg;
  std::vector<ObjectSpec> objects;
  Profile profile;
  bool release_on_trigger = false;
  // Actuator push (push.kind "actuator"): the rod's speeds take the place of forces_N.
  bool actuator = false;
  std::vector<double> speeds_mps = {0.1};
  double stroke_m = 0.2;
  std::optional<double> push_height_m;  // default: the torso's CoM height
  double max_time_s = 3.0;
  std::uint64_t seed = 1;
  // 0: the full grid; N > 0: N trials drawn at random (heading uniform in [−180, 180), force
  // uniform between the smallest and largest of forces_N, pose/strategy/duration uniform).
  int random_samples = 0;
};

// One planned trial of a sweep: its index in the full sweep and its request.
struct SweepItem {
  int index = 0;
  std::string strategy;
  TrialRequest request;
};

// Every trial of the sweep in a fixed order; with shard (i, n) only those with index % n == i.
std::vector<SweepItem> PlanSweep(const SweepSpec& spec, int shard_index = 0, int shard_count = 1);

struct SweepOutcome {
  SweepItem item;
  bool ok = false;
  std::string error;
  TrialResult result;
};

// Runs the items on `threads` workers (≥ 1). `on_done` is called (serialised, from the workers)
// once per finished trial, in completion order. Stops early if *cancel becomes true.
void RunSweep(const std::vector<SweepItem>& items, const std::string& model_dir, int threads,
              const std::function<void(const SweepOutcome&)>& on_done,
              const std::atomic<bool>* cancel = nullptr);

}  // namespace safefall
