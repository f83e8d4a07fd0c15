// Avoidance benchmark: random falls with objects placed where the uncontrolled fall goes, and
// how often `auto` misses every object.
//
// A case (seeded by its index alone, so shards give identical cases): pose `stand`, a steady push
// (release_on_trigger) with a random heading, force and application height. The case first runs
// with no control and no objects (the probe); if the robot falls, 1–3 objects (cylinders, radius
// and distance random) are placed: the first on the probe's fall direction (± jitter), the others
// at random headings within ±max_spread_deg of it. Then, with the objects, every fixed action
// runs (none, lift_left, lift_right, step_left, step_right, each with and without inertia
// shaping): the case is *avoidable* when one of them hits nothing. Finally `auto` runs.
// A layout the standing robot touches before its fall is detected (the uncontrolled run with
// the objects has no trigger and hit an object) is drawn again (layout_redraws).
//
// Reads: AvoidanceSpec. Writes: AvoidanceCaseResult per case, AvoidanceSummary.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "server/backend/backend_types.h"

namespace safefall {

class Simulation;

struct AvoidanceSpec {
  int cases = 20;
  std::uint64_t seed = 1;
  Profile profile;
  double min_force_N = 10.0;  // steady push force range (forward toppling push ≈ 8.5 N)
  double max_force_N = 24.0;
  double min_height_m = 0.28;  // push application height above the floor
  double max_height_m = 0.40;
  int min_objects = 1;
  int max_objects = 3;
  double min_distance_m = 0.25;  // object centre from the robot's rest CoM (x, y)
  double max_distance_m = 0.60;
  double min_radius_m = 0.05;
  double max_radius_m = 0.10;
  double object_height_m = 0.5;
  double first_jitter_deg = 10.0;  // first object: probe's fall heading ± this
  double max_spread_deg = 60.0;    // other objects: within ± this of the probe's heading
  double body_length_m = 0.58;     // the fallen robot: a segment this long from the rest CoM
  double body_half_width_m = 0.10;
  double max_time_s = 3.0;
  bool try_actions = true;  // false: probe, none and auto only (avoidable unknown)
};

// What one action did in a case.
struct AvoidanceRun {
  std::string strategy;  // "none", "lift_left+is", "auto", …
  bool ok = false;
  bool fell = false;
  bool avoided = false;    // hit no object
  bool triggered = false;  // the fall controller detected the fall
  std::optional<double> fall_heading_deg;
  std::optional<double> predicted_heading_deg;
  std::string action_used;
  bool shaping_used = false;
  double clearance_m = 0.0;  // measured (see MeasuredClearance_m); < 0: overlap
  std::vector<std::string> objects_hit;
};

struct AvoidanceCase {
  int index = 0;
  TrialRequest request;  // the push (objects filled in after the probe)
};

struct AvoidanceCaseResult {
  AvoidanceCase c;
  bool ok = false;
  std::string error;
  bool probe_fell = false;
  std::optional<double> probe_heading_deg;
  bool probe_triggered = false;  // the detector saw the probe's fall (no objects)
  // Layouts drawn again because the standing robot touched an object before its fall was
  // detected; layout_valid false: still so after the last draw (the case is not counted).
  int layout_redraws = 0;
  bool layout_valid = true;
  std::vector<ObjectSpec> objects;
  std::vector<AvoidanceRun> runs;  // fixed actions, then auto last
  bool avoidable = false;
  const AvoidanceRun* Find(const std::string& strategy) const;
};

// Cases of the benchmark; with shard (i, n) only those with index % n == i.
std::vector<AvoidanceCase> PlanAvoidance(const AvoidanceSpec& spec, int shard_index = 0,
                                         int shard_count = 1);

// Runs one case on `sim` (reused between cases).
AvoidanceCaseResult RunAvoidanceCase(Simulation& sim, const AvoidanceSpec& spec,
                                     const AvoidanceCase& c);

// Runs the cases on `threads` workers, each with its own Simulation; `on_done` is called
// (serialised) once per finished case, in completion order. Stops early if *cancel is set.
void RunAvoidance(const std::vector<AvoidanceCase>& cases, const AvoidanceSpec& spec,
                  const std::string& model_dir, int threads,
                  const std::function<void(const AvoidanceCaseResult&)>& on_done,
                  const std::atomic<bool>* cancel = nullptr);

// Clearance [m] of a fall toward `heading_deg` from `origin`: min over objects of the distance
// from the object's axis to the fallen body (segment of body_length_m) − radius − half width.
double MeasuredClearance_m(const AvoidanceSpec& spec, const Eigen::Vector2d& p_W_origin,
                           double heading_deg, const std::vector<ObjectSpec>& objects);

struct AvoidanceSummary {
  int cases = 0;
  int failed = 0;     // trials that could not run
  int not_falls = 0;  // the probe did not fall: no case
  int no_layout = 0;  // every layout drawn touched the standing robot: no case
  int layout_redraws = 0;
  int falls = 0;
  int never_triggered = 0;  // falls the detector did not see even without objects
  int avoidable = 0;
  int auto_avoided = 0;          // among avoidable
  int none_avoided = 0;          // among avoidable
  int auto_worse_than_none = 0;  // auto hit an object where none hit nothing (all falls)
  int auto_avoided_all = 0;      // among all falls
  int none_avoided_all = 0;
  double auto_mean_clearance_m = 0.0;  // over avoidable cases
  double none_mean_clearance_m = 0.0;
  int steps_taken = 0;         // auto trials whose action was a step
  int steps_within_15deg = 0;  // … whose measured heading was within 15° of the prediction
  std::vector<double> step_errors_deg;     // every step trial (fixed and auto)
  std::vector<double> lift_errors_deg;     // lift trials
  std::vector<double> shaping_errors_deg;  // trials with shaping
  double AutoRate() const { return avoidable ? double(auto_avoided) / avoidable : 0.0; }
  double NoneRate() const { return avoidable ? double(none_avoided) / avoidable : 0.0; }
};

AvoidanceSummary SummarizeAvoidance(const std::vector<AvoidanceCaseResult>& results);

// Fall-direction map: one small panel per case (objects, probe fall, auto fall), SVG.
std::string AvoidanceSvg(const AvoidanceSpec& spec, const std::vector<AvoidanceCaseResult>& results,
                         const AvoidanceSummary& summary, int max_panels = 60);

}  // namespace safefall
