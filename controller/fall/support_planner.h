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
// propagated on the stance sole alone until landing, turned about the stance pivot by the swing
// leg's reaction (swing_reaction.h; the stance sole spun with it), then the heading is predicted.
//
// Coarse-to-fine step search (auto): a coarse pass over every other direction (half and full
// reach, middle yaw) for each swing time, then every radius and yaw around the best refine_count
// cells; the shaped step of a foot searches only around its unshaped step's cell. An explicit
// step_* ranks the full grid and predicts its best full_grid_accurate cells at full accuracy. A
// step never lands on an object (object_clearance_m), and a step predicted to stop the fall or to
// reverse against the CoM velocity at landing (the heel or far edge becoming the pivot: a rebound
// the rigid-body model does not capture) is marked untrusted and only taken if nothing trusted is
// possible. A throw against the CoM's motion from a stance heel pivot is predicted as a stall (the
// CoM at landing at rest on the stance sole) and scored over the arc to its rigid-body prediction
// (SupportPlannerConfig::model_throw_stall).
//
// Choice (`auto`): over none, lift left/right, step left/right, each with and without inertia
// shaping (ShapingEffect, predicted by the controller). With target_heading_deg: the smallest
// |predicted − target|. With objects: the largest robust clearance [m] — the clearance of the
// fallen body (a segment of body_length_m, half width body_half_width_m) from every object,
// weighted, at the worst heading within the candidate's prediction uncertainty (a shaped
// candidate: over the arc from its unshaped twin's heading to its own, WidenToTwin) — minus a small
// cost per lift / step / shaping (ties go to the simpler action). When no candidate's robust
// clearance is ≥ 0 (nothing is predicted to avoid every object): the largest nominal clearance
// (at the predicted heading itself, i.e. the smallest predicted weighted overlap), ties within
// shaping_preference_m going to a shaped candidate (shaping keeps steering through the fall).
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
#include "controller/fall/swing_reaction.h"
#include "controller/solver/kinematics.h"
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
  int zone_radii = 4;                // fine grid over the zone
  int zone_directions = 16;
  // Swing foot yaws relative to the stance foot. Within ±22.5°: a larger turn of the shared
  // HipYawPitch spins the stance foot, which carries the robot on an edge or a corner
  // (docs/controller.md, SupportPlanner).
  std::vector<double> foot_yaws_deg = {-22.5, -11.25, 0.0, 11.25, 22.5};
  // Coarse-to-fine search: a coarse pass (every coarse_stride-th direction, radii 2 and 4, yaw 0)
  // then the fine grid around the best refine_count coarse cells (±1 direction, every radius/yaw).
  int coarse_stride = 2;
  int refine_count = 1;
  // An explicit step_* ranks every grid cell with the search predictor and predicts this many of
  // the best at full accuracy (the best of them is taken).
  int full_grid_accurate = 4;
  // The search ranks step candidates with the predictor at this multiple of its integration
  // step (ω·Δt ≈ 0.1 at 16 ms: enough to rank); the chosen step is predicted at full accuracy.
  int search_step_factor = 8;
  // Swing reaction (swing_reaction.h): the rest of the robot turns against the swing leg about
  // the stance pivot; each step candidate is predicted from the CoM state turned by it, on the
  // stance sole spun about the pivot. spin_fraction scales the spin about the vertical.
  bool model_swing_reaction = true;
  double swing_spin_fraction = 1.0;
  double lift_unload_time_s = 0.04;  // a lifted foot stops carrying load after this
  double sole_clearance_m = 0.005;   // gap kept between soles
  double object_clearance_m = 0.03;  // a landing sole keeps this gap to every object
  double body_half_width_m = 0.10;   // the falling body: half width …
  double body_length_m = 0.58;       // … and length (≈ the NAO's height) along its fall
  // Objects clearance is evaluated over heading ± the candidate's prediction uncertainty (the
  // measured spread of that kind of candidate, docs/controller.md): robust clearance.
  double uncertainty_none_deg = 5.0;
  double uncertainty_lift_deg = 12.0;
  double uncertainty_step_deg = 15.0;
  double uncertainty_shaping_deg = 15.0;  // added when shaping a fixed action (auto: WidenToTwin)
  double step_cost_m = 0.02;           // tie-breaks: a step must buy this much more clearance …
  double lift_cost_m = 0.005;          // … a lift this much …
  double shaping_preference_m = 0.02;  // no safe candidate: shaping wins ties within this
  double shaping_cost_m = 0.03;        // … and shaping this much
  double not_falling_cost_deg = 45.0;  // target mode: cost of a candidate predicted not to fall
  // Untrustworthy step (heel pivot, rebound): the predicted heading turns more than this away
  // from the CoM velocity at landing, or the step is predicted to stop the fall.
  double max_step_reversal_deg = 100.0;
  // Throw stall (docs/controller.md *Throw stall*): an unshaped step that throws the swing foot
  // at least stall_min_throw_m within stall_max_angle_deg of straight against the CoM velocity at
  // landing, while the stance sole pivots about its heel (behind the stance ankle), is the move
  // the rigid-body step model mispredicts: the leg's momentum stops the CoM's motion, the stance
  // sole rolls and the swing foot lands late. Such a candidate is predicted on the stance sole
  // alone from the CoM at landing at rest (the published heading), and scored at the worst
  // heading over the arc from the rigid-body prediction to it (± the step's uncertainty).
  bool model_throw_stall = true;
  double stall_min_throw_m = 0.15;
  double stall_max_angle_deg = 25.0;
  // Shaping model (ShapingEffect, FallController::PredictShaping): the CoM shift toward the
  // polygon's extreme feature along f_d (ComShiftTask) reaches shaping_com_gain of its kinematic
  // target by the time the pivot decides, with a swing task × shaping_swing_fraction; the
  // prediction runs with c + Δc and the desired inertia. Both measured on the shaping rows of
  // docs/reproduction.md (docs/controller.md *Shaping prediction*).
  double shaping_com_gain = 0.9;
  double shaping_swing_fraction = 1.0;
};

// A step's place in the planner's grid (swing time, direction, radius 1..n, yaw index).
struct StepCell {
  int ti = -1, a = 0, ri = 0, yi = 0;
};

struct SupportPlan {
  SupportAction action = SupportAction::kNone;
  Side swing = Side::kRight;                           // foot lifted or stepping
  Eigen::Vector2d p_W_step = Eigen::Vector2d::Zero();  // step: landed ankle position (x, y)
  double yaw_W_step_rad = 0.0;                         // step: landed foot yaw (world)
  double duration_s = 0.0;                             // step: swing time
  StepCell step_cell;                                  // step: its grid cell (ti < 0: none)
  bool shaping = false;                                // inertia shaping is part of the plan
  bool trusted = true;                                 // the prediction can be relied on
  bool throw_stall = false;                            // step: predicted as a stalled throw
  FallPrediction prediction;                           // after the action (and shaping)
  double clearance_m = 0.0;          // robust clearance of the prediction (objects; +inf without)
  double nominal_clearance_m = 0.0;  // clearance at the predicted heading itself
  double score = 0.0;                // larger is better
  int support_polygon_size = 0;
  std::array<Eigen::Vector2d, 12> support_polygon_W{};  // predicted polygon (plots, tests)
};

// What inertia shaping will do (computed once at the trigger by the controller).
struct ShapingEffect {
  bool valid = false;
  bool moves_com = true;     // the CoM shift runs (it replaces the swing IK's body task)
  double azimuth_rad = 0.0;  // desired fall direction (world)
  std::array<Eigen::Vector3d, 2> dp_W_com{};  // CoM shift, left / right foot as stance, on the
                                              // current polygon (no swing)
  std::array<Eigen::Vector3d, 2> dp_W_com_swing{};    // … on the stance sole (a lift, a step)
  Eigen::Matrix3d I_W_com = Eigen::Matrix3d::Zero();  // the desired centroidal inertia
};

struct PlannerInput {
  const RobotState* state = nullptr;
  FallPredictorInput predictor;       // CoM state, inertia, origin, fallen height
  SupportPolygon current;             // support polygon now
  FallPrediction default_prediction;  // on `current`
  std::optional<double> target_heading_deg;
  const std::vector<AvoidObject>* objects = nullptr;
  ShapingEffect shaping;  // valid: shaped candidates can be predicted
  // What lifting each foot moves (SwingLegTask::LiftMotion), by swing side; invalid: not
  // modelled.
  std::array<InternalMotion, 2> lift_motion{};
};

// The best candidate of each action kind (fall_config.h PlanCandidate; status / viewer).
using CandidateSummary = PlanCandidate;
inline constexpr int kMaxCandidateSummaries = kMaxPlanCandidates;
using CandidateSummaries = std::array<PlanCandidate, kMaxPlanCandidates>;

class SupportPlanner {
 public:
  SupportPlanner(const RobotModel& model, const FallPredictor& predictor,
                 const SupportPlannerConfig& config = {})
      : model_(&model),
        predictor_(&predictor),
        config_(config),
        search_predictor_(SearchConfig(predictor.config(), config.search_step_factor)) {}
  const SupportPlannerConfig& config() const { return config_; }
  // Integrations run by the step search's coarse predictor (work accounting).
  std::uint64_t search_runs() const { return search_predictor_.runs(); }

  // Plans `requested` (kAuto: the best of all, each with and without shaping when
  // in.shaping.valid; `force_shaping`: every candidate shaped). A fixed action is predicted
  // with shaping when `force_shaping`. An impossible request (lifting or stepping the only
  // support foot) falls back to kNone. `summaries` (optional) receives the best candidate of
  // each action kind.
  SupportPlan Plan(SupportAction requested, const PlannerInput& in, SolverData& data,
                   bool force_shaping = false, CandidateSummaries* summaries = nullptr) const;

  // Candidate score (larger is better): target mode −|pred − target|; objects mode the robust
  // clearance [m] (weighted, see Clearance_m) over heading ± uncertainty_deg.
  double Score(double heading_deg, bool falls, double uncertainty_deg,
               const PlannerInput& in) const;
  // Clearance [m] of a fall toward heading_deg: min over objects j of s_j, with c_j the distance
  // from the object's axis to the fallen body (segment of body_length_m from the rest CoM) −
  // radius − body half width, s_j = c_j / w_j if c_j ≥ 0 else c_j · w_j (a heavier object needs
  // more room and is worse to hit). +inf without objects. Maximising it minimises the worst hit
  // when nothing avoids every object.
  double Clearance_m(double heading_deg, const PlannerInput& in) const;
  // The same, the worst over [heading − u, heading + u].
  double RobustClearance_m(double heading_deg, double uncertainty_deg,
                           const PlannerInput& in) const;
  // Weighted angular clearance [deg] (the gap between the heading and the widened object
  // interval; ∞ without objects in reach).
  double Clearance_deg(double heading_deg, const PlannerInput& in) const;
  // The heading with the largest clearance (grid of 1°); nullopt without objects in range.
  std::optional<double> SafestHeading_deg(const PlannerInput& in) const;

  // Swing foot's top speed along a unit world direction d (x, y) [m/s] (see header comment).
  double SwingSpeedAlong_m_s(const SolverData& data, const RobotState& state, Side swing,
                             const Eigen::Vector2d& d) const;
  // The same with J_{R−L} already computed (one per step search, not one per direction).
  double SwingSpeedAlong_m_s(const FootToFootJacobian& J, const RobotState& state, Side swing,
                             const Eigen::Vector2d& d) const;

 private:
  SupportPlan PlanLift(Side swing, const PlannerInput& in, bool shaping) const;
  // full_grid: every grid point (an explicit step_* request); else the coarse-to-fine search
  // (auto), or with `seed` (the unshaped step of the same foot) only the seed's neighbourhood —
  // or, with seed_cell_only, the seed's own cell (a shaped step's unshaped twin).
  SupportPlan PlanStep(Side swing, const PlannerInput& in, SolverData& data, bool shaping,
                       bool full_grid, const SupportPlan* seed = nullptr,
                       bool seed_cell_only = false) const;
  SupportPlan PlanNone(const PlannerInput& in, bool shaping) const;
  // The predictor input with the shaping effect applied (stance side's CoM shift).
  FallPredictorInput Shaped(const PlannerInput& in, const FallPredictorInput& p, Side stance,
                            bool shaping, bool with_swing) const;
  double Uncertainty_deg(SupportAction a, bool shaping) const;
  double Cost_m(SupportAction a, bool shaping) const;
  void Finish(SupportPlan& plan, const PlannerInput& in) const;
  // A shaped candidate's robust clearance over the arc from its unshaped twin's heading (the same
  // action, for a step the same landing, without shaping) to its own — the shaping may do
  // anything from nothing to all it is predicted to do — ± the action's uncertainty. The score
  // moves by the clearance's change (the other terms stay). Objects mode only.
  void WidenToTwin(SupportPlan& shaped, const SupportPlan& twin, const PlannerInput& in) const;
  // The same over the arc from `plan`'s predicted heading to other_heading_deg, ± the plan's own
  // uncertainty; in target mode the score is the worse of the two headings'. Objects or target.
  void WidenToHeading(SupportPlan& plan, double other_heading_deg, const PlannerInput& in) const;
  // Both: the robust clearance over the arc from from_deg to to_deg, ± uncertainty_deg beyond
  // its ends; the score moves by the clearance's change.
  void WidenOverArc(SupportPlan& plan, double from_deg, double to_deg, double uncertainty_deg,
                    const PlannerInput& in) const;

  static FallPredictorConfig SearchConfig(FallPredictorConfig c, int factor) {
    c.step_s *= std::max(factor, 1);
    return c;
  }

  const RobotModel* model_;
  const FallPredictor* predictor_;
  SupportPlannerConfig config_;
  FallPredictor search_predictor_;  // coarser integration step for the step search
};

// Sole rectangle corners (x, y) of a foot whose ankle is at p (x, y) with yaw, on the floor.
std::array<Eigen::Vector2d, 4> SoleFootprint_W(const SoleRectangle& sole, const Eigen::Vector2d& p,
                                               double yaw_rad);

}  // namespace safefall
