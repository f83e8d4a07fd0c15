// When a robot counts as fallen, the one definition the controller (phase `fallen`) and the
// trial recorder (fall end) share (docs/architecture.md *Conventions*, fall outcome).
#pragma once

namespace safefall {

// Fallen: the CoM below this fraction of its height at rest (at the push, for a trial).
inline constexpr double kFallenComHeightFraction = 0.45;

}  // namespace safefall
