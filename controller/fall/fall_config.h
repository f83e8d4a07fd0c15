// Configuration and published status of the direction-changing fall controller (docs/api.md
// `/api/v1/controller` and the snapshot's `controller` block).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace safefall {

enum class SupportAction { kNone, kLiftLeft, kLiftRight, kStepLeft, kStepRight, kAuto };

// The API's names of the enums, in enum order: the one list the parsers, the encoders and
// the docs' tests read (issue 12, defect 7).
inline constexpr std::array<std::string_view, 6> kSupportActionNames = {
    "none", "lift_left", "lift_right", "step_left", "step_right", "auto"};

inline constexpr std::string_view SupportActionName(SupportAction a) {
  return kSupportActionNames[static_cast<std::size_t>(a)];
}

// Returns false for an unknown name.
[[nodiscard]] inline bool SupportActionFromName(std::string_view name, SupportAction& out) {
  for (std::size_t i = 0; i < kSupportActionNames.size(); ++i) {
    if (kSupportActionNames[i] == name) {
      out = static_cast<SupportAction>(i);
      return true;
    }
  }
  return false;
}

struct FallControllerConfig {
  bool enabled = true;  // false: no detection at all
  SupportAction support_action = SupportAction::kNone;
  bool inertia_shaping = false;
  std::optional<double> target_heading_deg;  // API heading; nullopt: avoid objects / none
  double trigger_lean_deg = 20.0;            // lean-angle trigger (paper §V-B); docs/controller.md
};

enum class FallPhase { kBalancing, kFalling, kActing, kFallen };

inline constexpr std::array<std::string_view, 4> kFallPhaseNames = {"balancing", "falling",
                                                                    "acting", "fallen"};

inline constexpr std::string_view FallPhaseName(FallPhase p) {
  return kFallPhaseNames[static_cast<std::size_t>(p)];
}

// One candidate the planner weighed at the trigger: the best of its action kind (a step stands
// for the best of its foot's step zone), with or without inertia shaping.
struct PlanCandidate {
  SupportAction action = SupportAction::kNone;
  bool shaping = false;
  bool valid = false;   // the action was possible (a foot to stand on)
  bool trusted = true;  // its prediction can be relied on (docs/controller.md)
  double predicted_heading_deg = 0.0;
  double clearance_m = 0.0;  // robust clearance from the objects (+inf without objects)
  double score = 0.0;        // larger is better
  bool chosen = false;
};
inline constexpr int kMaxPlanCandidates = 10;  // {none, lift ×2, step ×2} × {-, shaping}

// What the controller publishes each tick.
struct FallStatus {
  FallPhase phase = FallPhase::kBalancing;
  SupportAction action_used = SupportAction::kNone;  // resolved action (auto → concrete)
  std::optional<double> predicted_heading_deg;       // after the chosen action
  std::optional<double> default_heading_deg;         // with no action
  std::optional<double> time_to_fall_s;
  std::optional<double> trigger_time_s;
  bool shaping_used = false;          // inertia shaping runs (chosen by auto or requested)
  std::optional<double> clearance_m;  // chosen action's predicted clearance (objects only)
  bool no_safe_action = false;        // objects: no candidate avoids every object
  int candidate_count = 0;            // entries of `candidates` (auto at the trigger)
  // The trigger tick's work: fall predictions at full accuracy and the step search's coarse ones.
  int trigger_predictions = 0;
  int trigger_search_predictions = 0;
  std::array<PlanCandidate, kMaxPlanCandidates> candidates{};
};

}  // namespace safefall
