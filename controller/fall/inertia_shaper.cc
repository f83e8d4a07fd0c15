#include "controller/fall/inertia_shaper.h"

#include <Eigen/Dense>
#include <cmath>

#include "controller/solver/kinematics.h"

namespace safefall {

Eigen::Matrix3d InertiaShaper::DesiredInertia_W(const Eigen::Matrix3d& I_W,
                                                double azimuth_rad) const {
  const Eigen::Vector3d f(std::cos(azimuth_rad), std::sin(azimuth_rad), 0.0);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a = z.cross(f);
  Eigen::Matrix3d B;
  B << a, f, z;
  Eigen::Matrix3d I_B = B.transpose() * I_W * B;
  I_B(0, 0) *= config_.small_axis_scale;
  I_B(1, 1) *= config_.large_axis_scale;
  I_B(0, 1) = I_B(1, 0) = 0.0;
  return B * I_B * B.transpose();
}

CoordVector InertiaShaper::Rates(const SolverData& data, const Eigen::Matrix3d& R_W_T, Side stance,
                                 double azimuth_rad,
                                 const Eigen::Matrix<double, 6, kNumCoords>* J1) const {
  const Eigen::Matrix3d I_W = RotateInertia(R_W_T, CentroidalInertia_T(data));
  const StrungOutInertia error = StringOut(DesiredInertia_W(I_W, azimuth_rad) - I_W);
  InertiaJacobian J = RotateInertiaJacobian(
      R_W_T, ComputeInertiaJacobian(*model_, data, RootAtFoot(stance)));  // Eq. 9, world axes
  J.rightCols<kNumHeadCoords>().setZero();
  if (!config_.use_legs) J.leftCols<kNumLegCoords>().setZero();
  if (!config_.use_arms) J.middleCols<2 * kNumArmCoords>(kLeftArmCoord0).setZero();
  using Square = Eigen::Matrix<double, kNumCoords, kNumCoords>;
  Square N = Square::Identity();
  if (J1) {
    // N₁ = E − J₁⁺J₁ (J₁ has full row rank away from singularities; damped for safety).
    const Eigen::Matrix<double, 6, 6> JJt =
        *J1 * J1->transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    N -= J1->transpose() * JJt.ldlt().solve(*J1);
  }
  const InertiaJacobian JN = J * N;
  const Eigen::Matrix<double, 6, 6> A =
      JN * JN.transpose() +
      config_.damping * config_.damping * Eigen::Matrix<double, 6, 6>::Identity();
  const CoordVector rates = N * (JN.transpose() * A.ldlt().solve(config_.gain_1_s * error));
  return rates;
}

}  // namespace safefall
