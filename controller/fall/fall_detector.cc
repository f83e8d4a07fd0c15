#include "controller/fall/fall_detector.h"

#include <cmath>
#include <span>

#include "controller/solver/support_polygon.h"

namespace safefall {

FallTrigger FallDetector::Update(const RobotState& state) {
  if (state.lean_rad > config_.trigger_lean_rad &&
      state.lean_rate_rad_s > config_.min_lean_rate_rad_s) {
    return FallTrigger::kLean;
  }
  if (!config_.use_capture_point || state.support_polygon_size == 0) {
    cp_outside_since_s_ = -1.0;
    last_margin_time_s_ = -1.0;
    return FallTrigger::kNone;
  }
  SupportPolygon polygon;
  (void)polygon.SetConvexHull(std::span<const Eigen::Vector2d>(
      state.support_polygon_W.data(), static_cast<std::size_t>(state.support_polygon_size)));
  const Eigen::Vector2d& xi = state.p_W_capture_point;
  capture_margin_m_ = polygon.SignedDistance(xi);
  const Eigen::Vector2d away = xi - polygon.ClosestBoundaryPoint(xi);
  const double outward_speed =
      away.norm() > 0.0 ? state.v_W_com.head<2>().dot(away.normalized()) : 0.0;
  const double last_margin_m = last_margin_m_, last_time_s = last_margin_time_s_;
  last_margin_m_ = capture_margin_m_;
  last_margin_time_s_ = state.time_s;
  if (capture_margin_m_ < -config_.cp_margin_m && outward_speed > config_.min_outward_speed_m_s) {
    if (cp_outside_since_s_ < 0.0) {
      // When ξ left the polygon: between the last tick (inside) and this one, interpolated on
      // the margin. At 1 kHz that is this tick to within 1 ms; at 30 Hz it counts the time ξ
      // has been out since the crossing, where taking this tick as the start cost a whole tick
      // (33 ms) for a 5 ms debounce (docs/controller.md *Trigger at 30 Hz*).
      cp_outside_since_s_ = state.time_s;
      const double inside_m = last_margin_m + config_.cp_margin_m;
      const double outside_m = -(capture_margin_m_ + config_.cp_margin_m);
      if (last_time_s >= 0.0 && inside_m >= 0.0 && inside_m + outside_m > 0.0) {
        cp_outside_since_s_ -= (state.time_s - last_time_s) * outside_m / (inside_m + outside_m);
      }
    }
    if (state.time_s - cp_outside_since_s_ + 1e-9 >= config_.cp_debounce_s)
      return FallTrigger::kCapturePoint;
  } else {
    cp_outside_since_s_ = -1.0;
  }
  return FallTrigger::kNone;
}

}  // namespace safefall

namespace safefall {

bool FallDetector::ConfirmTipping(const RobotState& state, const SupportPolygon& polygon,
                                  const FallPrediction& prediction) const {
  if (!prediction.valid || !prediction.falls) return false;
  if (!state.has_cop) return false;
  const Eigen::Vector2d& cop = state.p_W_cop;
  double d = (cop - prediction.p_W_pivot).norm();
  if (!prediction.pivot_is_vertex) {
    // Distance to the line of the edge through the pivot.
    for (int i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d a = polygon.vertex(i), b = polygon.vertex((i + 1) % polygon.size());
      const Eigen::Vector2d ab = b - a;
      const double t = (prediction.p_W_pivot - a).dot(ab) / ab.squaredNorm();
      if (t < -1e-6 || t > 1.0 + 1e-6) continue;
      if ((a + t * ab - prediction.p_W_pivot).norm() > 1e-6) continue;
      d = std::abs(polygon.SignedDistanceToEdge(i, cop));
      break;
    }
  }
  return d <= config_.cop_edge_distance_m;
}

}  // namespace safefall
