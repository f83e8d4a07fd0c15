// ComShiftTask: the whole-body CoM motion that makes the pivot toward the desired fall direction
// the one the robot topples over (docs/controller.md *CoM shift*).
//
// Why: about an edge pivot (a hinge) inertia shaping alone turns a fall by the ratio of two
// moments at most (≈ 10°, measured). The pivot the robot falls over is decided by where the CoM
// is relative to the support polygon: over an edge (its projection between the ends) the edge is
// a hinge; beyond an end, the corner. So at the trigger, before the edge pivot sets in, the CoM
// is moved (relative to the stance foot, by hips, torso, arms and free leg) to the polygon's
// extreme point along f_d plus `margin_m` along f_d: after a lift, over the stance foot's toe
// edge (a fall forward, the paper's "shaping cancels the effect of foot lifting"); in single
// support, past the sole's front corner (a diagonal fall).
//
// Target: p_A_target (stance ankle frame A, x-y), set once at the trigger from the plan's
// polygon. Each tick, on the commanded angles (the motion is a kinematic plan; the servos follow
// it): c_A = CoM in A, v_d = K (p_A_target − c_A)_xy clipped to max_speed_m_s,
// q̇ = N₁ (J_c N₁)⁺_λ v_d, J_c the x-y rows of the CoM Jacobian rooted at the stance foot in A
// axes, N₁ the null space of the primary task (swing leg, or the feet held relative to each
// other). Legs and arms; head excluded. The caller scales the rates into the joint speeds.
//
// Reads: SolverData (kFramesAndCom at the commanded angles), stance side, target, optional J₁.
// Writes: coordinate rates (23). Params: ComShiftTaskConfig.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

struct ComShiftTaskConfig {
  double gain_1_s = 12.0;       // K of v_d = K (target − c)
  double max_speed_m_s = 0.6;   // |v_d| cap (relative to the stance foot)
  double margin_m = 0.02;       // target: this far beyond the extreme point along f_d
  double edge_inset_m = 0.015;  // an edge's target: this far inside its ends
  // Vertices within this of the extreme along f_d make the extreme feature (an edge up to ≈ 10°
  // off square to f_d over the sole's 16 cm still counts as the edge: the feet stand a few
  // degrees yawed, and a 5 mm tolerance turned a sideways target into a corner).
  double edge_tolerance_m = 0.03;
  double damping_m = 0.01;  // λ of the damped pseudo-inverse [m/rad]
  bool use_arms = true;
};

struct ComShiftFeature {
  Eigen::Vector2d a_A = Eigen::Vector2d::Zero();  // the extreme edge's ends (a = b: a corner)
  Eigen::Vector2d b_A = Eigen::Vector2d::Zero();
  Eigen::Vector2d f_A = Eigen::Vector2d::UnitX();  // desired fall direction, unit
};

class ComShiftTask {
 public:
  ComShiftTask(const RobotModel& model, const ComShiftTaskConfig& config = {})
      : model_(&model), config_(config) {}
  const ComShiftTaskConfig& config() const { return config_; }

  // The polygon's extreme feature along the azimuth φ_d (world x-y vertices on the floor): the
  // vertices within edge_tolerance_m of the extreme — an edge (a ≠ b) or a corner (a = b) — and
  // f_d, all in the stance ankle frame A (x-y) through the stance foot's pose X_W_A. Set once at
  // the trigger.
  ComShiftFeature Feature_A(const Eigen::Vector2d* polygon_W, int n, double azimuth_rad,
                            const Eigen::Isometry3d& X_W_A, double ground_z_m) const;

  // Where the CoM at c_A should go: along f_d at least margin_m beyond the feature; across f_d,
  // over the feature (a corner: its lateral coordinate; an edge: the nearest point within
  // edge_inset_m of its ends). Only what decides the pivot is asked; the rest is left as it is.
  Eigen::Vector2d Target_A(const ComShiftFeature& feature, const Eigen::Vector2d& c_A) const;

  // The gravity-aligned frame G at the stance ankle: origin at the ankle, z up, x the foot's
  // x projected on the floor (yaw only). A foot already tilted at the trigger (e4: rolling over
  // the sole's outer edge) has an ankle-frame x-y that is not the floor's (≈ 2.6 cm at 5° of
  // tilt over the CoM's 30 cm height); G's is. The controller sets the target in G at the
  // trigger and passes X_G_A (G from the measured foot pose now) each tick.
  static Eigen::Isometry3d GroundFrame_W(const Eigen::Isometry3d& X_W_A);

  // The CoM in the frame X_G_A maps the stance ankle frame A into (identity: A itself), x-y, at
  // `data`'s angles.
  static Eigen::Vector2d Com_A(const SolverData& data, Side stance,
                               const Eigen::Isometry3d& X_G_A = Eigen::Isometry3d::Identity());

  // What Rates computed (diagnostics, in G): the CoM, its target, the asked CoM velocity after
  // the speed cap [m/s], and the CoM velocity the returned rates give (J_c q̇) [m/s].
  struct Trace {
    Eigen::Vector2d c_A = Eigen::Vector2d::Zero();
    Eigen::Vector2d target_A = Eigen::Vector2d::Zero();
    Eigen::Vector2d v_d = Eigen::Vector2d::Zero();
    Eigen::Vector2d v_achieved = Eigen::Vector2d::Zero();
  };

  // Coordinate rates (23 × 1) [rad/s] toward Target_A, the target and the CoM in G. `J1`
  // (6 × 23) and `trace` may be null.
  CoordVector Rates(const SolverData& data, Side stance, const ComShiftFeature& feature,
                    const Eigen::Matrix<double, 6, kNumCoords>* J1,
                    const Eigen::Isometry3d& X_G_A = Eigen::Isometry3d::Identity(),
                    Trace* trace = nullptr) const;

 private:
  // The x-y rows of the CoM Jacobian rooted at the stance foot, in G's axes (legs and arms; the
  // head's and, without use_arms, the arms' columns zero).
  Eigen::Matrix<double, 2, kNumCoords> ComJacobian(const SolverData& data, Side stance,
                                                   const Eigen::Matrix3d& R_G_A) const;
  const RobotModel* model_;
  ComShiftTaskConfig config_;
};

}  // namespace safefall
