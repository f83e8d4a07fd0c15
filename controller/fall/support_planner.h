// SupportPlanner: the paper's support-area modification (§II-B; docs/controller.md): chooses among
// none, lift left / lift right (not re-planted) and step left / step right, predicting each
// candidate's fall heading from its new support polygon with the FallPredictor.
//
// Step zone (patent US 8,332,068: "leg Jacobians and maximum joint velocities"): the swing foot's
// top Cartesian speed along a ground direction d is v_d = Σ_k |dᵀ J_k| q̇_k,max (the box-bounded
// LP max of dᵀ J q̇, closed form), J = the swing foot's rows of J_{R−L} (Eq. 4) rotated to the
// world; the step may reach v_d · zone_speed_fraction · τ with τ = time to fall − margin. Grid:
// radii × directions × foot yaws; candidates overlapping the stance sole or beyond max_step_m are
// dropped. A step's polygon is the hull of the stance sole and the landed swing sole; the CoM is
// propagated on the stance sole alone until landing, then the heading is predicted.
//
// Choice (`auto`): with target_heading_deg, the smallest |predicted − target|; with objects, the
// largest weighted angular clearance S(φ) = min_j Δ(φ, [α_j⁻, α_j⁺]) / w_j (docs/controller.md),
// "no action" kept when its clearance already exceeds safe_clearance_deg.
//
// Reads:   RobotState, RobotModel (soles, speed limits), SolverData (after UpdateKinematics at the
//          measured q), objects, config. Writes: SupportPlan. Params: SupportPlannerConfig.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "controller/estimation/robot_state.h"
#include "controller/fall/avoid_object.h"
#include "controller/fall/fall_config.h"
#include "controller/fall/fall_predictor.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"
#include "controller/solver/support_polygon.h"

namespace safefall {

struct SupportPlannerConfig {
  double margin_s = 0.08;         // τ = predicted time to fall − margin (landing before impact)
  double min_step_time_s = 0.12;  // shortest swing
  double max_step_time_s = 0.35;  // longest swing considered
  int step_times = 3;             // swing durations tried in [min_step_time_s, τ]
  double zone_speed_fraction = 0.5;  // of the no-load Cartesian speed (servos under load)
  double max_step_m = 0.20;          // stance-to-swing ankle distance limit (workspace)
  int zone_radii = 4;                // grid over the zone
  int zone_directions = 16;
  std::vector<double> foot_yaws_deg = {-45.0, -22.5, 0.0, 22.5, 45.0};  // relative to stance
  double lift_unload_time_s = 0.04;  // a lifted foot stops carrying load after this
  double sole_clearance_m = 0.005;   // gap kept between soles
  double body_half_width_m = 0.10;   // widens each object's angular interval
  double fall_radius_m = 0.65;       // objects farther than this cannot be hit (≈ height)
  double safe_clearance_deg = 35.0;  // "no action" is good enough above this
  // target mode: cost of a candidate predicted not to fall
  double not_falling_cost_deg = 45.0;
  // objects mode: a step must beat the others by this
  double step_score_margin_deg = 25.0;
  // auto among lifts only: the step outcome is predicted too poorly so far (docs/controller.md).
  bool auto_considers_steps = false;
};

struct SupportPlan {
  SupportAction action = SupportAction::kNone;
  Side swing = Side::kRight;                           // foot lifted or stepping
  Eigen::Vector2d p_W_step = Eigen::Vector2d::Zero();  // step: landed ankle position (x, y)
  double yaw_W_step_rad = 0.0;                         // step: landed foot yaw (world)
  double duration_s = 0.0;                             // step: swing time
  FallPrediction prediction;                           // after the action
  double score = 0.0;                                  // larger is better
  int support_polygon_size = 0;
  std::array<Eigen::Vector2d, 12> support_polygon_W{};  // predicted polygon (plots, tests)
};

struct PlannerInput {
  const RobotState* state = nullptr;
  FallPredictorInput predictor;       // CoM state, inertia, origin, fallen height
  SupportPolygon current;             // support polygon now
  FallPrediction default_prediction;  // on `current`
  std::optional<double> target_heading_deg;
  const std::vector<AvoidObject>* objects = nullptr;
};

class SupportPlanner {
 public:
  SupportPlanner(const RobotModel& model, const FallPredictor& predictor,
                 const SupportPlannerConfig& config = {})
      : model_(&model), predictor_(&predictor), config_(config) {}
  const SupportPlannerConfig& config() const { return config_; }

  // Plans `requested` (kAuto: the best of all). An impossible request (lifting or stepping the
  // only support foot) falls back to kNone.
  SupportPlan Plan(SupportAction requested, const PlannerInput& in, SolverData& data) const;

  // Candidate scores (larger is better), exposed for tests and the planner's own choice.
  double Score(double heading_deg, bool falls, const PlannerInput& in) const;
  // Weighted angular clearance S(φ) of a fall heading among the objects [deg] (∞ without any).
  double Clearance_deg(double heading_deg, const PlannerInput& in) const;
  // The heading with the largest clearance (grid of 1°); nullopt without objects in range.
  std::optional<double> SafestHeading_deg(const PlannerInput& in) const;

  // Swing foot's top speed along a unit world direction d (x, y) [m/s] (see header comment).
  double SwingSpeedAlong_m_s(const SolverData& data, const RobotState& state, Side swing,
                             const Eigen::Vector2d& d) const;

 private:
  SupportPlan PlanLift(Side swing, const PlannerInput& in) const;
  SupportPlan PlanStep(Side swing, const PlannerInput& in, SolverData& data) const;
  SupportPlan PlanNone(const PlannerInput& in) const;

  const RobotModel* model_;
  const FallPredictor* predictor_;
  SupportPlannerConfig config_;
};

// Sole rectangle corners (x, y) of a foot whose ankle is at p (x, y) with yaw, on the floor.
std::array<Eigen::Vector2d, 4> SoleFootprint_W(const SoleRectangle& sole, const Eigen::Vector2d& p,
                                               double yaw_rad);

}  // namespace safefall
