// InertiaShaper: whole-body motion toward a desired centroidal inertia chosen from the desired
// fall direction (paper §II-C, Eq. 9; docs/solver.md *J_I analytically*).
//
// Desired inertia: with f_d the desired fall direction and a_d = ẑ × f_d the rotation axis that
// topples the robot toward f_d, the current I_G (world) expressed in the basis [a_d, f_d, ẑ] gets
// its a_d moment scaled by small_axis_scale, its f_d moment by large_axis_scale and the a_d–f_d
// product zeroed: gravity's torque then accelerates the body preferentially about a_d (α = I⁻¹τ is
// pulled toward the low-inertia axis).
// Motion: q̇ = N₁ (J_I N₁)⁺_λ K_I (Î_d − Î) with J_I the 6 × 23 inertia Jacobian re-rooted at the
// stance foot (legs and arms; head excluded), damped least squares (λ), N₁ the null space of the
// primary swing-leg task (SwingLegTask::TaskJacobian) or of the foot-to-foot constraint in double
// support; rates clamped to the joint speed limits by the caller.
//
// Reads:   SolverData after UpdateKinematics, torso attitude, stance side, desired azimuth,
//          optional primary Jacobian. Writes: coordinate rates (23). Params: InertiaShaperConfig.
#pragma once

#include <Eigen/Core>

#include "controller/solver/inertia.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

struct InertiaShaperConfig {
  double gain_1_s = 15.0;         // K_I
  double damping = 0.004;         // λ of the damped pseudo-inverse [kg·m²/rad]
  double small_axis_scale = 0.4;  // desired I about a_d relative to now
  double large_axis_scale = 1.6;  // desired I about f_d relative to now
  bool use_legs = true;
  bool use_arms = true;
};

class InertiaShaper {
 public:
  InertiaShaper(const RobotModel& model, const InertiaShaperConfig& config = {})
      : model_(&model), config_(config) {}
  const InertiaShaperConfig& config() const { return config_; }

  // Desired centroidal inertia (world) for a fall toward azimuth φ_d (world, radians).
  Eigen::Matrix3d DesiredInertia_W(const Eigen::Matrix3d& I_W, double azimuth_rad) const;

  // Coordinate rates (23 × 1) [rad/s]. `J1` (6 × 23, world-independent task) may be null.
  CoordVector Rates(const SolverData& data, const Eigen::Matrix3d& R_W_T, Side stance,
                    double azimuth_rad, const Eigen::Matrix<double, 6, kNumCoords>* J1) const;

 private:
  const RobotModel* model_;
  InertiaShaperConfig config_;
};

}  // namespace safefall
