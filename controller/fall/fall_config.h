// Configuration and published status of the direction-changing fall controller (docs/api.md
// `/api/v1/controller` and the snapshot's `controller` block).
#pragma once

#include <optional>
#include <string_view>

namespace safefall {

enum class SupportAction { kNone, kLiftLeft, kLiftRight, kStepLeft, kStepRight, kAuto };

inline constexpr std::string_view SupportActionName(SupportAction a) {
  switch (a) {
    case SupportAction::kNone:
      return "none";
    case SupportAction::kLiftLeft:
      return "lift_left";
    case SupportAction::kLiftRight:
      return "lift_right";
    case SupportAction::kStepLeft:
      return "step_left";
    case SupportAction::kStepRight:
      return "step_right";
    case SupportAction::kAuto:
      return "auto";
  }
  return "none";
}

// Returns false for an unknown name.
[[nodiscard]] inline bool SupportActionFromName(std::string_view name, SupportAction& out) {
  for (SupportAction a :
       {SupportAction::kNone, SupportAction::kLiftLeft, SupportAction::kLiftRight,
        SupportAction::kStepLeft, SupportAction::kStepRight, SupportAction::kAuto}) {
    if (SupportActionName(a) == name) {
      out = a;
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

inline constexpr std::string_view FallPhaseName(FallPhase p) {
  switch (p) {
    case FallPhase::kBalancing:
      return "balancing";
    case FallPhase::kFalling:
      return "falling";
    case FallPhase::kActing:
      return "acting";
    case FallPhase::kFallen:
      return "fallen";
  }
  return "balancing";
}

// What the controller publishes each tick.
struct FallStatus {
  FallPhase phase = FallPhase::kBalancing;
  SupportAction action_used = SupportAction::kNone;  // resolved action (auto → concrete)
  std::optional<double> predicted_heading_deg;       // after the chosen action
  std::optional<double> default_heading_deg;         // with no action
  std::optional<double> time_to_fall_s;
  std::optional<double> trigger_time_s;
};

}  // namespace safefall
