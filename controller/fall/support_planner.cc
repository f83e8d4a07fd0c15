#include "controller/fall/support_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "controller/fall/swing_reaction.h"
#include "controller/heading.h"
#include "controller/solver/kinematics.h"

namespace safefall {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSoleOnFloor_m = 0.005;  // a sole this close to the floor touches it
// Below this CoM speed at landing the velocity has no direction to compare a step with.
constexpr double kMinDirectedSpeed_m_s = 0.05;

// A foot carries the robot when its FSRs say so or its sole touches the floor: tipping over a
// sole's outer edge, the load sits outside the FSR rectangle and the FSRs read almost nothing
// (nao_hardware, single support pushed from the left: the left FSRs "unloaded" at the trigger,
// so the requested step was refused).
bool CarriesLoad(const RobotState& s, Side side, double ground_z_m) {
  if (s.foot_loaded[Index(side)]) return true;
  double lowest = kInf;
  for (const Eigen::Vector3d& c : s.sole_corners_W[Index(side)]) lowest = std::min(lowest, c.z());
  return lowest - ground_z_m <= kSoleOnFloor_m;
}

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

// Distance from a point to a convex quadrilateral (0 inside).
double QuadCircleDistance(const std::array<Eigen::Vector2d, 4>& q, const Eigen::Vector2d& p) {
  bool inside = true;
  double best = kInf;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = q[i], b = q[(i + 1) % 4];
    const Eigen::Vector2d ab = b - a;
    const double cross = ab.x() * (p - a).y() - ab.y() * (p - a).x();
    if (cross < 0.0) inside = false;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  // Orientation-independent inside test: all cross products of one sign.
  if (!inside) {
    bool all_neg = true;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d ab = q[(i + 1) % 4] - q[i];
      if (ab.x() * (p - q[i]).y() - ab.y() * (p - q[i]).x() > 0.0) all_neg = false;
    }
    inside = all_neg;
  }
  return inside ? 0.0 : best;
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

double SupportPlanner::Clearance_m(double heading_deg, const PlannerInput& in) const {
  if (!in.objects || in.objects->empty()) return kInf;
  const Eigen::Vector2d a = in.predictor.p_W_origin;
  const Eigen::Vector2d ab = config_.body_length_m * DirectionFromHeadingDeg(heading_deg);
  double best = kInf;
  for (const AvoidObject& o : *in.objects) {
    const double t = std::clamp((o.p_W - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double c = (a + t * ab - o.p_W).norm() - o.radius_m - config_.body_half_width_m;
    const double w = std::max(o.weight, 1e-6);
    best = std::min(best, c >= 0.0 ? c / w : c * w);
  }
  return best;
}

double SupportPlanner::RobustClearance_m(double heading_deg, double uncertainty_deg,
                                         const PlannerInput& in) const {
  if (!in.objects || in.objects->empty()) return kInf;
  // The clearance from one object falls as the heading turns toward it: the worst heading of
  // the interval is the one nearest each object's direction (checked per object, plus ends).
  double best = std::min(Clearance_m(heading_deg - uncertainty_deg, in),
                         Clearance_m(heading_deg + uncertainty_deg, in));
  for (const AvoidObject& o : *in.objects) {
    const double dir = HeadingDegFromVector(o.p_W - in.predictor.p_W_origin);
    const double delta = std::remainder(dir - heading_deg, 360.0);
    if (std::abs(delta) <= uncertainty_deg) best = std::min(best, Clearance_m(dir, in));
  }
  return best;
}

double SupportPlanner::Clearance_deg(double heading_deg, const PlannerInput& in) const {
  if (!in.objects) return kInf;
  double best = kInf;
  for (const AvoidObject& o : *in.objects) {
    const Eigen::Vector2d d = o.p_W - in.predictor.p_W_origin;
    const double dist = d.norm();
    if (dist - o.radius_m > config_.body_length_m) continue;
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
  double best_h = 0.0, best_s = -kInf;
  for (int h = -179; h <= 180; ++h) {
    const double s = Clearance_m(h, in);
    if (s > best_s) {
      best_s = s;
      best_h = h;
    }
  }
  return best_h;
}

double SupportPlanner::Score(double heading_deg, bool falls, double uncertainty_deg,
                             const PlannerInput& in) const {
  if (in.target_heading_deg) {
    const double cost = falls ? HeadingDistanceDeg(heading_deg, *in.target_heading_deg)
                              : config_.not_falling_cost_deg;
    return -cost;
  }
  // A candidate predicted not to fall is scored by where it leans (conservative).
  (void)falls;
  const double s = RobustClearance_m(heading_deg, uncertainty_deg, in);
  return std::isinf(s) ? 1e6 : s;
}

double SupportPlanner::Uncertainty_deg(SupportAction a, bool shaping) const {
  double u = config_.uncertainty_none_deg;
  if (a == SupportAction::kLiftLeft || a == SupportAction::kLiftRight)
    u = config_.uncertainty_lift_deg;
  if (a == SupportAction::kStepLeft || a == SupportAction::kStepRight)
    u = config_.uncertainty_step_deg;
  return u + (shaping ? config_.uncertainty_shaping_deg : 0.0);
}

double SupportPlanner::Cost_m(SupportAction a, bool shaping) const {
  double c = 0.0;
  if (a == SupportAction::kLiftLeft || a == SupportAction::kLiftRight) c = config_.lift_cost_m;
  if (a == SupportAction::kStepLeft || a == SupportAction::kStepRight) c = config_.step_cost_m;
  return c + (shaping ? config_.shaping_cost_m : 0.0);
}

void SupportPlanner::Finish(SupportPlan& plan, const PlannerInput& in) const {
  const double u = Uncertainty_deg(plan.action, plan.shaping);
  plan.clearance_m = RobustClearance_m(plan.prediction.heading_deg, u, in);
  plan.nominal_clearance_m = Clearance_m(plan.prediction.heading_deg, in);
  plan.score = Score(plan.prediction.heading_deg, plan.prediction.falls, u, in);
  if (!in.target_heading_deg) plan.score -= Cost_m(plan.action, plan.shaping);
  if (!plan.trusted) plan.score -= 1e3;  // only when nothing trusted is possible
}

void SupportPlanner::WidenOverArc(SupportPlan& plan, double from_deg, double to_deg,
                                  double uncertainty_deg, const PlannerInput& in) const {
  const double arc = std::remainder(to_deg - from_deg, 360.0);
  const double center = from_deg + 0.5 * arc;
  const double before_m = plan.clearance_m;
  plan.clearance_m = RobustClearance_m(center, uncertainty_deg + 0.5 * std::abs(arc), in);
  if (std::isfinite(before_m)) plan.score += plan.clearance_m - before_m;
}

void SupportPlanner::WidenToTwin(SupportPlan& shaped, const SupportPlan& twin,
                                 const PlannerInput& in) const {
  if (in.target_heading_deg || !in.objects || in.objects->empty()) return;
  WidenOverArc(shaped, twin.prediction.heading_deg, shaped.prediction.heading_deg,
               Uncertainty_deg(shaped.action, false), in);
}

void SupportPlanner::WidenToHeading(SupportPlan& plan, double other_heading_deg,
                                    const PlannerInput& in) const {
  if (in.target_heading_deg) {
    const double own = HeadingDistanceDeg(plan.prediction.heading_deg, *in.target_heading_deg);
    const double other = HeadingDistanceDeg(other_heading_deg, *in.target_heading_deg);
    if (plan.prediction.falls && other > own) plan.score -= other - own;
    return;
  }
  if (!in.objects || in.objects->empty()) return;
  WidenOverArc(plan, plan.prediction.heading_deg, other_heading_deg,
               Uncertainty_deg(plan.action, plan.shaping), in);
}

FallPredictorInput SupportPlanner::Shaped(const PlannerInput& in, const FallPredictorInput& p,
                                          Side stance, bool shaping, bool with_swing) const {
  if (!shaping || !in.shaping.valid) return p;
  FallPredictorInput out = p;
  out.p_W_com += with_swing ? Eigen::Vector3d(in.shaping.dp_W_com_swing[Index(stance)] *
                                              config_.shaping_swing_fraction)
                            : in.shaping.dp_W_com[Index(stance)];
  out.I_W_com = in.shaping.I_W_com;
  return out;
}

double SupportPlanner::SwingSpeedAlong_m_s(const SolverData& data, const RobotState& state,
                                           Side swing, const Eigen::Vector2d& d) const {
  return SwingSpeedAlong_m_s(ComputeFootToFootJacobian(*model_, data), state, swing, d);
}

double SupportPlanner::SwingSpeedAlong_m_s(const FootToFootJacobian& J, const RobotState& state,
                                           Side swing, const Eigen::Vector2d& d) const {
  // J_{R−L} rows 0–2: d(p_R − p_L) in T; the swing foot relative to the stance one.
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

SupportPlan SupportPlanner::PlanNone(const PlannerInput& in, bool shaping) const {
  SupportPlan plan;
  plan.action = SupportAction::kNone;
  plan.prediction = in.default_prediction;
  if (shaping && in.shaping.valid && in.state) {
    const RobotState& s = *in.state;
    // The foot carrying the fall: the loaded one, or the one nearer the capture point.
    Side stance = Side::kLeft;
    if (s.foot_loaded[0] != s.foot_loaded[1]) {
      stance = s.foot_loaded[0] ? Side::kLeft : Side::kRight;
    } else {
      const double dl = (s.X_W_foot[0].translation().head<2>() - s.p_W_capture_point).norm();
      const double dr = (s.X_W_foot[1].translation().head<2>() - s.p_W_capture_point).norm();
      stance = dl <= dr ? Side::kLeft : Side::kRight;
    }
    plan.prediction =
        predictor_->Predict(in.current, Shaped(in, in.predictor, stance, true, false));
  }
  plan.shaping = shaping && in.shaping.valid;
  Finish(plan, in);
  StorePolygon(in.current, plan);
  return plan;
}

SupportPlan SupportPlanner::PlanLift(Side swing, const PlannerInput& in, bool shaping) const {
  const RobotState& s = *in.state;
  if (!CarriesLoad(s, OtherSide(swing), predictor_->config().ground_z_m))
    return PlanNone(in, shaping);
  SupportPolygon stance;
  const std::array<Eigen::Vector3d, 4>& corners_W = s.sole_corners_W[Index(OtherSide(swing))];
  const auto corners = CornersXY(corners_W);
  (void)stance.SetConvexHull(corners);
  const double ground_z_m = predictor_->config().ground_z_m;
  // The stance sole as it is (tipped onto its toes by the push, it first rolls back onto its heel).
  VertexHeights heights = VertexHeightsOf(stance, corners_W, ground_z_m);
  SupportPlan plan;
  plan.action = swing == Side::kLeft ? SupportAction::kLiftLeft : SupportAction::kLiftRight;
  plan.swing = swing;
  plan.shaping = shaping && in.shaping.valid;
  FallPredictorInput p = in.predictor;
  Eigen::Vector3d c, v;
  if (predictor_->Propagate(in.current, p, config_.lift_unload_time_s, c, v)) {
    p.p_W_com = c;
    p.v_W_com = v;
  }
  p = Shaped(in, p, OtherSide(swing), plan.shaping, true);
  // The lift's own motion (the IK rolls the pelvis) turns the robot about the stance pivot
  // (swing_reaction.h): predicted from the CoM state turned by it, on the sole spun about the
  // pivot, the whole motion at once after the unload time (the ramp lasts lift_time_s, 0.12 s;
  // the pelvis has rolled most of the way by 0.08 s). Not while the CoM shift runs: it then
  // moves the body instead of the IK's body task.
  const InternalMotion& motion = in.lift_motion[Index(swing)];
  if (config_.model_swing_reaction && motion.valid && !(plan.shaping && in.shaping.moves_com)) {
    const SwingPivot pivot =
        SwingPivotOf(stance, search_predictor_.Predict(stance, p, &heights), ground_z_m);
    SwingReaction reaction = ComputeReaction(motion, pivot, p, config_.swing_spin_fraction);
    reaction.dp_W_com.z() = 0.0;  // the fallen-height test stays on the measured CoM height
    p = ApplySwingReaction(p, pivot, reaction);
    std::array<Eigen::Vector2d, 4> spun;
    std::array<Eigen::Vector3d, 4> spun_W;
    for (int i = 0; i < 4; ++i) {
      spun[i] = SpinAboutPivot(corners[i], pivot, reaction);
      spun_W[i] << spun[i], corners_W[i].z();
    }
    (void)stance.SetConvexHull(spun);
    heights = VertexHeightsOf(stance, spun_W, ground_z_m);
  }
  plan.prediction = predictor_->Predict(stance, p, &heights);
  plan.prediction.time_to_fall_s += config_.lift_unload_time_s;
  Finish(plan, in);
  StorePolygon(stance, plan);
  return plan;
}

SupportPlan SupportPlanner::PlanStep(Side swing, const PlannerInput& in, SolverData& data,
                                     bool shaping, bool full_grid, const SupportPlan* seed,
                                     bool seed_cell_only) const {
  const RobotState& s = *in.state;
  const Side stance_side = OtherSide(swing);
  if (!CarriesLoad(s, stance_side, predictor_->config().ground_z_m)) return PlanNone(in, shaping);
  shaping = shaping && in.shaping.valid;
  const auto stance_xy = CornersXY(s.sole_corners_W[Index(stance_side)]);
  SupportPolygon stance;
  (void)stance.SetConvexHull(stance_xy);
  const Eigen::Isometry3d& X_W_stance = s.X_W_foot[Index(stance_side)];
  const Eigen::Isometry3d& X_W_swing = s.X_W_foot[Index(swing)];
  const Eigen::Vector2d p_stance = X_W_stance.translation().head<2>();
  const Eigen::Vector2d p_swing = X_W_swing.translation().head<2>();
  const double yaw_stance = YawOf(X_W_stance);
  const double tau_max = std::clamp(in.default_prediction.time_to_fall_s - config_.margin_s,
                                    config_.min_step_time_s, config_.max_step_time_s);
  const SupportAction action =
      swing == Side::kLeft ? SupportAction::kStepLeft : SupportAction::kStepRight;
  const int n_times = std::clamp(config_.step_times, 1, 8);
  const int n_dirs = std::clamp(config_.zone_directions, 1, 64);
  const int n_radii = std::max(config_.zone_radii, 1);
  const int n_yaws = static_cast<int>(config_.foot_yaws_deg.size());
  // Per swing time: the CoM at landing (on the stance sole alone during the swing) and the
  // zone reach per direction.
  std::array<double, 8> taus{};
  std::array<FallPredictorInput, 8> at_landing{};
  std::array<double, 64> speed{};
  const FootToFootJacobian J = ComputeFootToFootJacobian(*model_, data);
  for (int a = 0; a < n_dirs; ++a) {
    const double ang = 2.0 * std::numbers::pi * a / n_dirs;
    speed[a] = SwingSpeedAlong_m_s(J, s, swing, {std::cos(ang), std::sin(ang)});
  }
  // The shaped search around a seed keeps the seed's swing time: only that landing is propagated.
  const bool seeded = !full_grid && seed && seed->step_cell.ti >= 0 && seed->step_cell.ti < n_times;
  for (int ti = 0; ti < n_times; ++ti) {
    taus[ti] = n_times == 1 ? tau_max
                            : config_.min_step_time_s +
                                  (tau_max - config_.min_step_time_s) * ti / (n_times - 1);
    FallPredictorInput p = Shaped(in, in.predictor, stance_side, shaping, true);
    Eigen::Vector3d c, v;
    if ((!seeded || ti == seed->step_cell.ti) && predictor_->Propagate(stance, p, taus[ti], c, v)) {
      p.p_W_com = c;
      p.v_W_com = v;
    }
    at_landing[ti] = p;
  }
  // The swing leg's reaction turns the robot about the stance pivot (swing_reaction.h).
  SwingLegMass leg;
  SwingPivot pivot;
  if (config_.model_swing_reaction) leg = SwingLegMassOf(*model_, data, s, swing);
  if (config_.model_swing_reaction || config_.model_throw_stall) {
    pivot = SwingPivotOf(
        stance,
        search_predictor_.Predict(stance, Shaped(in, in.predictor, stance_side, shaping, true)),
        predictor_->config().ground_z_m);
  }
  // Throw stall: the stance sole pivots about its heel (the stance pivot behind the ankle).
  bool heel_pivot = false;
  if (config_.model_throw_stall && !shaping && pivot.valid) {
    const Eigen::Vector2d piv_S =
        Eigen::Rotation2Dd(-yaw_stance) * (pivot.p_W.head<2>() - p_stance);
    heel_pivot = piv_S.x() < 0.0;
  }
  const double stall_cos = std::cos(config_.stall_max_angle_deg / kDegPerRad);
  std::array<Eigen::Vector2d, 8> pts;
  // One grid cell: (swing time, direction, radius index 1..n_radii, yaw index). Scores it with
  // the search predictor (coarse) or the full one; fills *out when given and the cell is possible.
  auto evaluate = [&](const StepCell& cell, bool accurate, SupportPlan* out) -> double {
    const int ti = cell.ti, ri = cell.ri, yi = cell.yi;
    const int a = ((cell.a % n_dirs) + n_dirs) % n_dirs;
    const double ang = 2.0 * std::numbers::pi * a / n_dirs;
    const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
    const double reach = speed[a] * config_.zone_speed_fraction * taus[ti];
    const Eigen::Vector2d target = p_swing + d * reach * ri / n_radii;
    if ((target - p_stance).norm() > config_.max_step_m) return -kInf;
    // Positive API yaw = toe outward for that foot (right: clockwise).
    const double yaw_out =
        (swing == Side::kRight ? -1.0 : 1.0) * config_.foot_yaws_deg[yi] / kDegPerRad;
    const double yaw = yaw_stance + yaw_out;
    const auto foot = SoleFootprint_W(model_->Sole(swing), target, yaw);
    if (Overlap(foot, stance_xy, config_.sole_clearance_m)) return -kInf;
    // The swing foot must stay on its own side of the stance foot.
    const Eigen::Vector2d rel = Eigen::Rotation2Dd(-yaw_stance) * (target - p_stance);
    if ((swing == Side::kLeft ? rel.y() : -rel.y()) < 0.0) return -kInf;
    // Free floor only: the landed sole keeps object_clearance_m from every object.
    if (in.objects) {
      for (const AvoidObject& o : *in.objects) {
        if (QuadCircleDistance(foot, o.p_W) < o.radius_m + config_.object_clearance_m) return -kInf;
      }
    }
    FallPredictorInput p = at_landing[ti];
    SwingReaction reaction;
    if (leg.valid && pivot.valid) {
      reaction = ComputeSwingReaction(leg, pivot, p, target - p_swing, config_.swing_spin_fraction);
      p = ApplySwingReaction(p, pivot, reaction);
    }
    for (int i = 0; i < 4; ++i) {
      pts[i] = SpinAboutPivot(stance_xy[i], pivot, reaction);
      pts[4 + i] = foot[i];
    }
    SupportPolygon poly;
    (void)poly.SetConvexHull(pts);
    FallPrediction pred = (accurate ? *predictor_ : search_predictor_).Predict(poly, p);
    pred.time_to_fall_s += taus[ti];
    SupportPlan c;
    c.action = action;
    c.swing = swing;
    c.shaping = shaping;
    c.prediction = pred;
    // Trust: a step predicted to stop the fall, or to send the robot back against its motion
    // at landing (the heel or the far edge becoming the pivot: a rebound the rigid-body model
    // does not capture), is not relied on.
    const Eigen::Vector2d v_land = p.v_W_com.head<2>();
    c.trusted = pred.falls;
    if (c.trusted && v_land.norm() > kMinDirectedSpeed_m_s) {
      const double v_heading = HeadingDegFromVector(v_land);
      c.trusted = HeadingDistanceDeg(pred.heading_deg, v_heading) <= config_.max_step_reversal_deg;
    }
    // Trust (above) is judged on the rigid-body prediction; a stalled throw keeps that verdict.
    // A throw against the CoM's motion from a heel pivot (docs/controller.md *Throw stall*;
    // measured: the CoM's motion stops within 0.06 s of the foot leaving, the stance sole rolls
    // onto its edge, the swing foot lands 0.26 s late): predicted on the stance sole alone from
    // the CoM at landing at rest, scored over the arc to the rigid-body prediction.
    const Eigen::Vector2d throw_m = target - p_swing;
    const Eigen::Vector2d v_at_landing = at_landing[ti].v_W_com.head<2>();
    const double rigid_heading_deg = pred.heading_deg;
    if (heel_pivot && throw_m.norm() >= config_.stall_min_throw_m &&
        v_at_landing.norm() > kMinDirectedSpeed_m_s &&
        throw_m.dot(v_at_landing) <= -stall_cos * throw_m.norm() * v_at_landing.norm()) {
      FallPredictorInput at_rest = at_landing[ti];
      at_rest.v_W_com.setZero();
      FallPrediction stalled =
          (accurate ? *predictor_ : search_predictor_).Predict(stance, at_rest);
      if (stalled.falls) {
        stalled.time_to_fall_s += taus[ti];
        c.prediction = stalled;
        c.throw_stall = true;
      }
    }
    Finish(c, in);
    if (c.throw_stall) WidenToHeading(c, rigid_heading_deg, in);
    c.score -= 1e-3 * (target - p_swing).norm();  // prefer shorter steps on ties
    if (out) {
      c.p_W_step = target;
      c.yaw_W_step_rad = yaw;
      c.duration_s = taus[ti];
      c.step_cell = {ti, a, ri, yi};
      StorePolygon(poly, c);
      *out = c;
    }
    return c.score;
  };
  // The best few cells of a search (search predictor scores), kept sorted.
  struct Ranked {
    double score = -kInf;
    StepCell cell;
  };
  std::array<Ranked, 8> top{};
  int n_top = 1;
  auto rank = [&](const StepCell& cell, double score) {
    for (int k = 0; k < n_top; ++k) {
      if (score > top[k].score) {
        for (int m = n_top - 1; m > k; --m) top[m] = top[m - 1];
        top[k] = {score, cell};
        return;
      }
    }
  };
  const int stride = std::max(config_.coarse_stride, 1);
  // Every radius and yaw of the directions within ±(stride − 1) of each cell in `seeds`.
  auto refine = [&](const std::array<Ranked, 8>& seeds, int n_seeds) {
    for (int k = 0; k < n_seeds; ++k) {
      if (seeds[k].score == -kInf) continue;
      const StepCell& c = seeds[k].cell;
      for (int da = -(stride - 1); da <= stride - 1; ++da) {
        for (int ri = std::max(1, c.ri - 1); ri <= std::min(n_radii, c.ri + 1); ++ri) {
          for (int yi = 0; yi < n_yaws; ++yi) {
            const StepCell f{c.ti, c.a + da, ri, yi};
            rank(f, evaluate(f, false, nullptr));
          }
        }
      }
    }
  };
  if (full_grid) {
    // An explicitly requested step: every grid point ranked, the best full_grid_accurate cells
    // predicted at full accuracy, the best of those taken.
    n_top = std::clamp(config_.full_grid_accurate, 1, 8);
    for (int ti = 0; ti < n_times; ++ti)
      for (int a = 0; a < n_dirs; ++a)
        for (int ri = 1; ri <= n_radii; ++ri)
          for (int yi = 0; yi < n_yaws; ++yi) {
            const StepCell c{ti, a, ri, yi};
            rank(c, evaluate(c, false, nullptr));
          }
  } else if (seeded && seed_cell_only) {
    rank(seed->step_cell, evaluate(seed->step_cell, false, nullptr));
  } else if (seeded) {
    // Shaped: the unshaped search's step is the seed; only its neighbourhood is searched again
    // (shaping moves the predicted heading, rarely the best place to land).
    std::array<Ranked, 8> seeds{};
    seeds[0] = {0.0, seed->step_cell};
    refine(seeds, 1);
  } else {
    // Coarse pass: every coarse_stride-th direction, half and full radius, the middle yaw; then
    // every radius and yaw around the best refine_count coarse cells.
    n_top = std::clamp(config_.refine_count, 1, 8);
    const int mid_yaw = n_yaws / 2;
    for (int ti = 0; ti < n_times; ++ti) {
      for (int a = 0; a < n_dirs; a += stride) {
        Ranked cell;
        for (int ri : {std::max(1, n_radii / 2), n_radii}) {
          const StepCell c{ti, a, ri, mid_yaw};
          const double v = evaluate(c, false, nullptr);
          if (v > cell.score) cell = {v, c};
        }
        rank(cell.cell, cell.score);
      }
    }
    const std::array<Ranked, 8> coarse = top;
    const int n_coarse = n_top;
    n_top = 1;
    top = {};
    refine(coarse, n_coarse);
  }
  // The chosen cells at full accuracy (what is published and executed).
  SupportPlan best;
  best.score = -kInf;
  bool found = false;
  SupportPlan c;
  c.support_polygon_W.fill(Eigen::Vector2d::Zero());
  for (int k = 0; k < n_top; ++k) {
    if (top[k].score == -kInf) continue;
    const double score = evaluate(top[k].cell, true, &c);
    if (score == -kInf) continue;
    if (!found || score > best.score) {
      best = c;
      found = true;
    }
  }
  if (!found) return PlanNone(in, shaping);
  return best;
}

SupportPlan SupportPlanner::Plan(SupportAction requested, const PlannerInput& in, SolverData& data,
                                 bool force_shaping, CandidateSummaries* summaries) const {
  const bool shaped = force_shaping && in.shaping.valid;
  if (summaries) *summaries = CandidateSummaries{};
  switch (requested) {
    case SupportAction::kNone:
      return PlanNone(in, shaped);
    case SupportAction::kLiftLeft:
      return PlanLift(Side::kLeft, in, shaped);
    case SupportAction::kLiftRight:
      return PlanLift(Side::kRight, in, shaped);
    case SupportAction::kStepLeft:
      return PlanStep(Side::kLeft, in, data, shaped, true);
    case SupportAction::kStepRight:
      return PlanStep(Side::kRight, in, data, shaped, true);
    case SupportAction::kAuto:
      break;
  }
  SupportPlan best = PlanNone(in, shaped);
  const bool have_goal = in.target_heading_deg || (in.objects && !in.objects->empty());
  if (!have_goal) return best;
  best.score = -kInf;
  int n = 0;
  std::array<SupportPlan, kMaxPlanCandidates> cands;  // every valid candidate (fallback rule)
  int n_cands = 0;
  // Per action (none, lifts, steps): the unshaped candidate, which seeds the shaped step's search
  // and is a shaped candidate's twin (WidenToTwin).
  static_assert(static_cast<int>(SupportAction::kStepRight) == 4);
  std::array<SupportPlan, 5> unshaped_of{};
  std::array<bool, 5> have_unshaped{};
  const bool objects_mode = !in.target_heading_deg && in.objects && !in.objects->empty();
  for (int sh = 0; sh < 2; ++sh) {
    const bool shaping = sh == 1;
    if (shaping && !in.shaping.valid) continue;
    if (force_shaping && in.shaping.valid && !shaping) continue;
    for (SupportAction a :
         {SupportAction::kNone, SupportAction::kLiftLeft, SupportAction::kLiftRight,
          SupportAction::kStepLeft, SupportAction::kStepRight}) {
      SupportPlan c;
      switch (a) {
        case SupportAction::kLiftLeft:
          c = PlanLift(Side::kLeft, in, shaping);
          break;
        case SupportAction::kLiftRight:
          c = PlanLift(Side::kRight, in, shaping);
          break;
        case SupportAction::kStepLeft:
        case SupportAction::kStepRight: {
          const Side swing = a == SupportAction::kStepLeft ? Side::kLeft : Side::kRight;
          const SupportPlan* seed = shaping && have_unshaped[static_cast<std::size_t>(a)]
                                        ? &unshaped_of[static_cast<std::size_t>(a)]
                                        : nullptr;
          c = PlanStep(swing, in, data, shaping, false, seed);
          break;
        }
        default:
          c = PlanNone(in, shaping);
          break;
      }
      const bool valid = c.action == a;
      const std::size_t ai = static_cast<std::size_t>(a);
      if (!shaping && valid) {
        unshaped_of[ai] = c;
        have_unshaped[ai] = true;
      }
      if (valid && shaping && objects_mode && !shaped) {  // forced shaping has no twins
        // The twin: the same action without shaping; for a step, at the shaped step's landing.
        if (a == SupportAction::kStepLeft || a == SupportAction::kStepRight) {
          const SupportPlan own = PlanStep(c.swing, in, data, false, false, &c, true);
          if (own.action == a) WidenToTwin(c, own, in);
        } else if (have_unshaped[ai]) {
          WidenToTwin(c, unshaped_of[ai], in);
        }
      }
      if (valid && n_cands < static_cast<int>(cands.size())) cands[n_cands++] = c;
      if (summaries && n < kMaxCandidateSummaries) {
        CandidateSummary& cs = (*summaries)[n++];
        cs.action = a;
        cs.shaping = shaping;
        cs.valid = valid;
        cs.trusted = c.trusted;
        cs.predicted_heading_deg = c.prediction.heading_deg;
        cs.clearance_m = c.clearance_m;
        cs.score = c.score;
      }
      if (valid && c.score > best.score + 1e-9) best = c;
    }
  }
  // Nothing predicted to clear every object: the smallest predicted overlap (nominal clearance),
  // shaping preferred on ties within shaping_preference_m.
  if (objects_mode && best.trusted && best.clearance_m < 0.0) {
    SupportPlan fallback = best;
    double fallback_value = -kInf;
    for (int i = 0; i < n_cands; ++i) {
      const SupportPlan& c = cands[i];
      if (!c.trusted) continue;
      const double v = c.nominal_clearance_m + (c.shaping ? config_.shaping_preference_m : 0.0);
      if (v > fallback_value) {
        fallback_value = v;
        fallback = c;
      }
    }
    best = fallback;
  }
  if (summaries) {
    for (CandidateSummary& cs : *summaries) {
      cs.chosen = cs.valid && cs.action == best.action && cs.shaping == best.shaping;
    }
  }
  return best;
}

}  // namespace safefall
