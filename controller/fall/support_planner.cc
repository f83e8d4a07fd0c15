#include "controller/fall/support_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "controller/heading.h"
#include "controller/solver/kinematics.h"

namespace safefall {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double YawOf(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return std::atan2(R(1, 0), R(0, 0));
}

// Separating-axis test for two convex quadrilaterals (x, y), with a clearance.
bool Overlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b,
             double clearance_m) {
  for (const auto* poly : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d edge = (*poly)[(i + 1) % 4] - (*poly)[i];
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      const Eigen::Vector2d n = axis.normalized();
      double amin = kInf, amax = -kInf, bmin = kInf, bmax = -kInf;
      for (const auto& p : a) {
        amin = std::min(amin, n.dot(p));
        amax = std::max(amax, n.dot(p));
      }
      for (const auto& p : b) {
        bmin = std::min(bmin, n.dot(p));
        bmax = std::max(bmax, n.dot(p));
      }
      if (amax + clearance_m < bmin || bmax + clearance_m < amin) return false;
    }
  }
  return true;
}

std::array<Eigen::Vector2d, 4> XY(const std::array<Eigen::Vector3d, 4>& c) {
  return {c[0].head<2>(), c[1].head<2>(), c[2].head<2>(), c[3].head<2>()};
}

void StorePolygon(const SupportPolygon& poly, SupportPlan& plan) {
  plan.support_polygon_size = std::min<int>(poly.size(), plan.support_polygon_W.size());
  for (int i = 0; i < plan.support_polygon_size; ++i) plan.support_polygon_W[i] = poly.vertex(i);
}

}  // namespace

std::array<Eigen::Vector2d, 4> SoleFootprint_W(const SoleRectangle& sole, const Eigen::Vector2d& p,
                                               double yaw_rad) {
  const Eigen::Rotation2Dd R(yaw_rad);
  std::array<Eigen::Vector2d, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = p + R * sole.corners_A[i].head<2>();
  return out;
}

double SupportPlanner::Clearance_deg(double heading_deg, const PlannerInput& in) const {
  if (!in.objects) return kInf;
  double best = kInf;
  for (const AvoidObject& o : *in.objects) {
    const Eigen::Vector2d d = o.p_W - in.predictor.p_W_origin;
    const double dist = d.norm();
    if (dist - o.radius_m > config_.fall_radius_m) continue;
    const double center = HeadingDegFromVector(d);
    const double half =
        dist <= o.radius_m + config_.body_half_width_m
            ? 180.0
            : std::asin((o.radius_m + config_.body_half_width_m) / dist) * kDegPerRad;
    const double gap = std::max(0.0, HeadingDistanceDeg(heading_deg, center) - half);
    best = std::min(best, gap / std::max(o.weight, 1e-6));
  }
  return best;
}

std::optional<double> SupportPlanner::SafestHeading_deg(const PlannerInput& in) const {
  if (!in.objects || in.objects->empty()) return std::nullopt;
  double best_h = 0.0, best_s = -1.0;
  for (int h = -179; h <= 180; ++h) {
    const double s = Clearance_deg(h, in);
    if (s > best_s) {
      best_s = s;
      best_h = h;
    }
  }
  if (std::isinf(best_s)) return std::nullopt;
  return best_h;
}

double SupportPlanner::Score(double heading_deg, bool falls, const PlannerInput& in) const {
  if (in.target_heading_deg) {
    const double cost = falls ? HeadingDistanceDeg(heading_deg, *in.target_heading_deg)
                              : config_.not_falling_cost_deg;
    return -cost;
  }
  // A candidate predicted not to fall is scored by where it leans (conservative: the prediction
  // of recovery is the least reliable one).
  (void)falls;
  const double s = Clearance_deg(heading_deg, in);
  return std::isinf(s) ? 1e6 : s;
}

double SupportPlanner::SwingSpeedAlong_m_s(const SolverData& data, const RobotState& state,
                                           Side swing, const Eigen::Vector2d& d) const {
  // J_{R−L} rows 0–2: d(p_R − p_L) in T; the swing foot relative to the stance one.
  const FootToFootJacobian J = ComputeFootToFootJacobian(*model_, data);
  const double sign = swing == Side::kRight ? 1.0 : -1.0;
  const Eigen::Vector3d d_W(d.x(), d.y(), 0.0);
  const Eigen::Vector3d d_T = state.R_W_torso.toRotationMatrix().transpose() * d_W;
  double v = 0.0;
  for (int k = 0; k < kNumLegCoords; ++k) {
    const double speed = model_->Limit(model_->CoordJoints()[k]).speed_rad_s;
    v += std::abs(sign * d_T.dot(J.block<3, 1>(0, k))) * speed;
  }
  return v;
}

SupportPlan SupportPlanner::PlanNone(const PlannerInput& in) const {
  SupportPlan plan;
  plan.action = SupportAction::kNone;
  plan.prediction = in.default_prediction;
  plan.score = Score(plan.prediction.heading_deg, plan.prediction.falls, in);
  StorePolygon(in.current, plan);
  return plan;
}

SupportPlan SupportPlanner::PlanLift(Side swing, const PlannerInput& in) const {
  const RobotState& s = *in.state;
  if (!s.foot_loaded[Index(OtherSide(swing))]) return PlanNone(in);
  SupportPolygon stance;
  const auto corners = XY(s.sole_corners_W[Index(OtherSide(swing))]);
  (void)stance.SetConvexHull(corners);
  SupportPlan plan;
  plan.action = swing == Side::kLeft ? SupportAction::kLiftLeft : SupportAction::kLiftRight;
  plan.swing = swing;
  FallPredictorInput p = in.predictor;
  Eigen::Vector3d c, v;
  if (predictor_->Propagate(in.current, p, config_.lift_unload_time_s, c, v)) {
    p.p_W_com = c;
    p.v_W_com = v;
  }
  plan.prediction = predictor_->Predict(stance, p);
  plan.prediction.time_to_fall_s += config_.lift_unload_time_s;
  plan.score = Score(plan.prediction.heading_deg, plan.prediction.falls, in);
  StorePolygon(stance, plan);
  return plan;
}

SupportPlan SupportPlanner::PlanStep(Side swing, const PlannerInput& in, SolverData& data) const {
  const RobotState& s = *in.state;
  const Side stance_side = OtherSide(swing);
  if (!s.foot_loaded[Index(stance_side)]) return PlanNone(in);
  const auto stance_xy = XY(s.sole_corners_W[Index(stance_side)]);
  SupportPolygon stance;
  (void)stance.SetConvexHull(stance_xy);
  const Eigen::Isometry3d& X_W_stance = s.X_W_foot[Index(stance_side)];
  const Eigen::Isometry3d& X_W_swing = s.X_W_foot[Index(swing)];
  const Eigen::Vector2d p_stance = X_W_stance.translation().head<2>();
  const Eigen::Vector2d p_swing = X_W_swing.translation().head<2>();
  const double yaw_stance = YawOf(X_W_stance);
  const double tau_max = std::clamp(in.default_prediction.time_to_fall_s - config_.margin_s,
                                    config_.min_step_time_s, config_.max_step_time_s);
  SupportPlan best = PlanNone(in);
  best.score = -kInf;
  best.action = SupportAction::kNone;
  const SupportAction action =
      swing == Side::kLeft ? SupportAction::kStepLeft : SupportAction::kStepRight;
  std::array<Eigen::Vector2d, 8> pts;
  for (int ti = 0; ti < config_.step_times; ++ti) {
    // Shorter swings land sooner but reach less far (zone radius ∝ τ).
    const double tau = config_.step_times == 1
                           ? tau_max
                           : config_.min_step_time_s + (tau_max - config_.min_step_time_s) * ti /
                                                           (config_.step_times - 1);
    // CoM at landing: on the stance sole alone during the swing.
    FallPredictorInput p = in.predictor;
    Eigen::Vector3d c, v;
    if (predictor_->Propagate(stance, p, tau, c, v)) {
      p.p_W_com = c;
      p.v_W_com = v;
    }
    for (int a = 0; a < config_.zone_directions; ++a) {
      const double ang = 2.0 * std::numbers::pi * a / config_.zone_directions;
      const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
      const double reach =
          SwingSpeedAlong_m_s(data, s, swing, d) * config_.zone_speed_fraction * tau;
      for (int ri = 1; ri <= config_.zone_radii; ++ri) {
        const Eigen::Vector2d target = p_swing + d * reach * ri / config_.zone_radii;
        if ((target - p_stance).norm() > config_.max_step_m) continue;
        for (double yaw_deg : config_.foot_yaws_deg) {
          // Positive API yaw = toe outward for that foot (right: clockwise).
          const double yaw_out = (swing == Side::kRight ? -1.0 : 1.0) * yaw_deg / kDegPerRad;
          const double yaw = yaw_stance + yaw_out;
          const auto foot = SoleFootprint_W(model_->Sole(swing), target, yaw);
          if (Overlap(foot, stance_xy, config_.sole_clearance_m)) continue;
          // The swing foot must stay on its own side of the stance foot.
          const Eigen::Vector2d rel = Eigen::Rotation2Dd(-yaw_stance) * (target - p_stance);
          if ((swing == Side::kLeft ? rel.y() : -rel.y()) < 0.0) continue;
          for (int i = 0; i < 4; ++i) {
            pts[i] = stance_xy[i];
            pts[4 + i] = foot[i];
          }
          SupportPolygon poly;
          (void)poly.SetConvexHull(pts);
          FallPrediction pred = predictor_->Predict(poly, p);
          pred.time_to_fall_s += tau;
          const double score = Score(pred.heading_deg, pred.falls, in) -
                               1e-3 * (target - p_swing).norm();  // prefer shorter steps on ties
          if (score > best.score) {
            best.action = action;
            best.swing = swing;
            best.p_W_step = target;
            best.yaw_W_step_rad = yaw;
            best.duration_s = tau;
            best.prediction = pred;
            best.score = score;
            StorePolygon(poly, best);
          }
        }
      }
    }
  }
  if (best.action == SupportAction::kNone) return PlanNone(in);
  return best;
}

SupportPlan SupportPlanner::Plan(SupportAction requested, const PlannerInput& in,
                                 SolverData& data) const {
  switch (requested) {
    case SupportAction::kNone:
      return PlanNone(in);
    case SupportAction::kLiftLeft:
      return PlanLift(Side::kLeft, in);
    case SupportAction::kLiftRight:
      return PlanLift(Side::kRight, in);
    case SupportAction::kStepLeft:
      return PlanStep(Side::kLeft, in, data);
    case SupportAction::kStepRight:
      return PlanStep(Side::kRight, in, data);
    case SupportAction::kAuto:
      break;
  }
  SupportPlan best = PlanNone(in);
  const bool have_goal = in.target_heading_deg || (in.objects && !in.objects->empty());
  if (!have_goal) return best;
  if (!in.target_heading_deg && best.score >= config_.safe_clearance_deg) return best;
  for (SupportAction a : {SupportAction::kLiftLeft, SupportAction::kLiftRight,
                          SupportAction::kStepLeft, SupportAction::kStepRight}) {
    const bool is_step = a == SupportAction::kStepLeft || a == SupportAction::kStepRight;
    if (is_step && !config_.auto_considers_steps) continue;
    SupportPlan c = Plan(a, in, data);
    // Steps are predicted less reliably than lifts (docs/controller.md): they must win clearly.
    const bool step = a == SupportAction::kStepLeft || a == SupportAction::kStepRight;
    const double bonus_needed = step && !in.target_heading_deg ? config_.step_score_margin_deg : 0;
    if (c.action != SupportAction::kNone && c.score > best.score + bonus_needed + 1e-9) best = c;
  }
  return best;
}

}  // namespace safefall
