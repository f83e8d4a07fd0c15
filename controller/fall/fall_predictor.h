// FallPredictor: where and when the robot will fall from its current state on a given support
// polygon (paper §II-A; docs/controller.md *Parts and parameters*).
//
// Pivot: the robot rotates about the leading edge or corner of the support polygon. With the
// capture point ξ (the paper's reference point Q) outside the polygon, the pivot is the polygon's
// boundary point closest to ξ (where the CoP saturates); with ξ inside, the boundary point hit by
// the ray from the CoM projection toward ξ (SupportPolygon::LeadingEdge). A pivot within
// vertex_tolerance_m of a vertex is a corner (3-D pendulum), otherwise an edge (hinge).
//
// Dynamics: the robot as one rigid body (mass M, centroidal inertia I_G at the trigger) rotating
// about the pivot: corner — I_P ω̇ + ω × I_P ω = r × M g (spherical); edge — θ̈ = eᵀ(r × M g) /
// eᵀ I_P e (hinge). Initial rotation rate from the CoM velocity (ω = r × v / |r|², projected on
// the hinge axis for an edge). Contact change (the paper's 114° vs 90°, §V-B): while on a corner,
// when an adjacent polygon vertex is driven into the floor the contact becomes that edge and the
// motion continues as a hinge (the off-axis rate is lost). Integrated (semi-implicit Euler) until
// the CoM drops below the fallen height, like the trial's fall end.
//
// A sole that is not flat on the floor (a push tips the feet onto their toes before the trigger):
// with the vertices' heights given (counted from the lowest; within raised_vertex_m = on the
// floor), an edge with a raised end is no hinge — the robot turns about its lower end, a corner —
// and the adjacent vertices touch down from their true heights. A foot on its toes, its CoM
// behind the toe and the push gone, so first rolls back onto its heel and then falls over the
// edge it re-landed on (the paper's lift, Fig. 9: sideways, without the forward lean the push
// gave). A fall toward the raised side (the flat model's pivot is up) is predicted on the sole
// taken flat, as are heights that are not finite.
//
// Output heading: of the CoM displacement from `p_W_origin` (the CoM before the push) to the
// predicted CoM at the fall end — the quantity the trial measures.
//
// Reads:   a SupportPolygon (world x, y, on the floor), CoM state, I_G, mass.
// Writes:  FallPrediction. No heap allocation. Params: FallPredictorConfig.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "controller/solver/support_polygon.h"

namespace safefall {

struct FallPredictorConfig {
  double gravity_m_s2 = 9.81;
  double ground_z_m = 0.0;
  double step_s = 0.002;                  // integration step
  double horizon_s = 1.5;                 // give up (no fall predicted) after this
  double vertex_tolerance_m = 0.005;      // pivot this close to a vertex: corner
  bool model_contact_change = true;       // corner → edge transition (false: fixed contact)
  bool hinge_needs_com_over_edge = true;  // an edge is a hinge only with the CoM over it
  bool use_body_inertia = true;           // I_P = I_G + point mass term (false: point mass only)
  double relanding_angle_rad = 0.002;     // hinge rotated back this far: the sole re-lands
  double raised_vertex_m = 0.003;         // a vertex this far above the lowest is off the floor
};

// Heights above the floor [m] of a polygon's vertices, in its vertex order (VertexHeightsOf).
struct VertexHeights {
  std::array<double, SupportPolygon::kMaxVertices> height_m{};
};

// The heights of `polygon`'s vertices from the 3-D points it was built on (each vertex takes the
// height of the point nearest to it in x-y), above `ground_z_m`.
VertexHeights VertexHeightsOf(const SupportPolygon& polygon,
                              std::span<const Eigen::Vector3d> points_W, double ground_z_m);

struct FallPrediction {
  bool valid = false;  // a pivot could be found (non-empty polygon, CoM state given)
  bool falls = false;  // the CoM reached the fallen height within the horizon
  Eigen::Vector2d p_W_pivot = Eigen::Vector2d::Zero();
  bool pivot_is_vertex = false;
  bool contact_changed = false;  // corner → edge happened during the prediction
  Eigen::Vector2d p_W_reference = Eigen::Vector2d::Zero();  // capture point used
  double heading_deg = 0.0;     // API heading of the predicted CoM displacement
  double time_to_fall_s = 0.0;  // from now to the fall end (horizon if !falls)
  Eigen::Vector3d p_W_com_end = Eigen::Vector3d::Zero();
};

struct FallPredictorInput {
  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_W_com = Eigen::Matrix3d::Zero();  // centroidal inertia, world axes
  double mass_kg = 1.0;
  Eigen::Vector2d p_W_origin = Eigen::Vector2d::Zero();  // heading reference (CoM at rest)
  double fallen_com_height_m = 0.12;
};

class FallPredictor {
 public:
  explicit FallPredictor(const FallPredictorConfig& config = {}) : config_(config) {}
  const FallPredictorConfig& config() const { return config_; }

  // `heights`: the vertices' heights (a tilted sole; null = all on the floor).
  FallPrediction Predict(const SupportPolygon& polygon, const FallPredictorInput& in,
                         const VertexHeights* heights = nullptr) const;

  // Same model, stopped after `duration_s`: the CoM position and velocity then (used to state
  // where the robot will be when a step lands). Returns false without a pivot.
  bool Propagate(const SupportPolygon& polygon, const FallPredictorInput& in, double duration_s,
                 Eigen::Vector3d& p_W_com_out, Eigen::Vector3d& v_W_com_out) const;

  // Linearised (LIPM) time for the capture point to move `distance_m` further from the pivot:
  // t = ln(D / |ξ − p|) / ω (linear inverted pendulum, ω = √(g/z)). Cheap bound used for quick
  // checks.
  static double LipmTimeToDistance_s(double xi_offset_m, double distance_m, double omega_1_s);

  // Work accounting: how many integrations (Predict and Propagate) this predictor has run.
  std::uint64_t runs() const { return runs_; }

 private:
  FallPrediction Run(const SupportPolygon& polygon, const FallPredictorInput& in,
                     const VertexHeights* heights, double stop_after_s,
                     Eigen::Vector3d* v_out) const;
  FallPredictorConfig config_;
  mutable std::uint64_t runs_ = 0;  // one controller = one thread (not shared)
};

}  // namespace safefall
