// FallDetector: decides that a fall is certain and switches the controller from balancing to
// fall control (paper §V-B: "the lean angle ... is used to trigger"; capture-point criterion of
// §II-A).
//
// Two criteria, either triggers:
//   lean:          torso lean from vertical above trigger_lean_rad and still growing;
//   capture point: the capture point ξ (RobotState) at least cp_margin_m outside the support
//                  polygon, the CoM moving away from the polygon, for cp_debounce_s in a row
//                  (counted from the crossing, interpolated between the last tick and this one).
// The capture-point criterion is a candidate only: ConfirmTipping() then requires (a) the
// rigid-body pendulum of the FallPredictor to reach the floor from the current state (a rigid
// tilt whose energy is below the barrier swings back) and (b) the FSR CoP to sit at the pivot:
// within cop_edge_distance_m of the predicted pivot edge/corner (the paper's FSR edge/vertex
// contact, §IV-B; the FSRs are inset ≈ 2–4 cm from the sole edges). (b) rejects the servo-
// compliance sway of the legs after sideways pushes, which (a) alone mistakes for tipping.
// Reads:   RobotState (lean, lean rate, capture point, support polygon, CoM velocity).
// Writes:  its own small state. Params: FallDetectorConfig.
#pragma once

#include <string_view>

#include "controller/estimation/robot_state.h"
#include "controller/fall/fall_predictor.h"

namespace safefall {

struct FallDetectorConfig {
  double trigger_lean_rad = 10.0 * 3.14159265358979323846 / 180.0;
  double min_lean_rate_rad_s = 0.0;  // lean criterion needs d(lean)/dt above this
  bool use_capture_point = true;
  double cp_margin_m = 0.0;             // ξ this far outside the (loaded-sole) polygon …
  double cp_debounce_s = 0.005;         // … for this long (then confirmed by the pendulum)
  double cop_edge_distance_m = 0.05;    // CoP this close to the pivot (confirmation b)
  double min_outward_speed_m_s = 0.01;  // CoM speed away from the polygon
};

enum class FallTrigger { kNone, kLean, kCapturePoint };

inline constexpr std::string_view FallTriggerName(FallTrigger t) {
  switch (t) {
    case FallTrigger::kNone:
      return "none";
    case FallTrigger::kLean:
      return "lean";
    case FallTrigger::kCapturePoint:
      return "capture_point";
  }
  return "none";
}

class FallDetector {
 public:
  explicit FallDetector(const FallDetectorConfig& config = {}) : config_(config) {}
  void SetConfig(const FallDetectorConfig& config) { config_ = config; }
  const FallDetectorConfig& config() const { return config_; }
  void Reset() {
    cp_outside_since_s_ = -1.0;
    last_margin_time_s_ = -1.0;
  }
  // One tick; returns which criterion fired (kNone: still balancing).
  FallTrigger Update(const RobotState& state);
  // Confirmation of a kCapturePoint candidate with the pendulum prediction on the current polygon.
  bool ConfirmTipping(const RobotState& state, const SupportPolygon& polygon,
                      const FallPrediction& prediction) const;
  // Signed distance of ξ to the support polygon at the last Update (> 0 inside) [m].
  double capture_margin_m() const { return capture_margin_m_; }

 private:
  FallDetectorConfig config_;
  double cp_outside_since_s_ = -1.0;  // when ξ left the polygon (interpolated between ticks)
  double last_margin_m_ = 0.0;        // the margin at the last capture-point check …
  double last_margin_time_s_ = -1.0;  // … and its time (-1: none)
  double capture_margin_m_ = 0.0;
};

}  // namespace safefall
