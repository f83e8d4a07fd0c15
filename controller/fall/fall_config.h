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
