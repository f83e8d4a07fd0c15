#include "controller/fall/com_shift_task.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "controller/solver/kinematics.h"

namespace safefall {

ComShiftFeature ComShiftTask::Feature_A(const Eigen::Vector2d* polygon_W, int n, double azimuth_rad,
                                        const Eigen::Isometry3d& X_W_A, double ground_z_m) const {
  const Eigen::Vector2d f(std::cos(azimuth_rad), std::sin(azimuth_rad));
  const Eigen::Vector2d a(-f.y(), f.x());  // across f_d
  double best = -1e9;
  for (int i = 0; i < n; ++i) best = std::max(best, f.dot(polygon_W[i]));
  // The extreme vertices' span across f_d.
  double lo = 1e9, hi = -1e9;
  Eigen::Vector2d p_lo = Eigen::Vector2d::Zero(), p_hi = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    if (f.dot(polygon_W[i]) <= best - config_.edge_tolerance_m) continue;
    const double s = a.dot(polygon_W[i]);
    if (s < lo) lo = s, p_lo = polygon_W[i];
    if (s > hi) hi = s, p_hi = polygon_W[i];
  }
  const Eigen::Isometry3d X_A_W = X_W_A.inverse();
  auto ToA = [&](const Eigen::Vector2d& p) {
    return (X_A_W * Eigen::Vector3d(p.x(), p.y(), ground_z_m)).head<2>().eval();
  };
  ComShiftFeature out;
  if (n == 0) return out;
  out.a_A = ToA(p_lo);
  out.b_A = ToA(p_hi);
  out.f_A = (X_A_W.linear() * Eigen::Vector3d(f.x(), f.y(), 0.0)).head<2>().normalized();
  return out;
}

Eigen::Vector2d ComShiftTask::Target_A(const ComShiftFeature& feature,
                                       const Eigen::Vector2d& c_A) const {
  const Eigen::Vector2d f = feature.f_A;
  const Eigen::Vector2d a(-f.y(), f.x());
  const double f_feature = 0.5 * (f.dot(feature.a_A) + f.dot(feature.b_A));
  const double s_lo = a.dot(feature.a_A), s_hi = a.dot(feature.b_A);
  double s = a.dot(c_A);
  const double inset = std::min(config_.edge_inset_m, 0.5 * (s_hi - s_lo));
  s = std::clamp(s, s_lo + inset, s_hi - inset);
  const double along = std::max(f.dot(c_A), f_feature + config_.margin_m);
  return along * f + s * a;
}

Eigen::Isometry3d ComShiftTask::GroundFrame_W(const Eigen::Isometry3d& X_W_A) {
  const Eigen::Matrix3d& R = X_W_A.linear();
  const double yaw_rad = std::atan2(R(1, 0), R(0, 0));
  Eigen::Isometry3d X_W_G = Eigen::Isometry3d::Identity();
  X_W_G.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_W_G.translation() = X_W_A.translation();
  return X_W_G;
}

Eigen::Vector2d ComShiftTask::Com_A(const SolverData& data, Side stance,
                                    const Eigen::Isometry3d& X_G_A) {
  const Eigen::Isometry3d& X_T_A = FootPose_T(data, stance);
  return (X_G_A * (X_T_A.inverse() * Com_T(data))).head<2>();
}

Eigen::Matrix<double, 2, kNumCoords> ComShiftTask::ComJacobian(const SolverData& data, Side stance,
                                                               const Eigen::Matrix3d& R_G_A) const {
  const Eigen::Matrix3d R_G_T = R_G_A * FootPose_T(data, stance).linear().transpose();
  Eigen::Matrix<double, 2, kNumCoords> J =
      (R_G_T * ComputeComJacobian(*model_, data, RootAtFoot(stance))).topRows<2>();
  J.rightCols<kNumHeadCoords>().setZero();
  if (!config_.use_arms) J.middleCols<2 * kNumArmCoords>(kLeftArmCoord0).setZero();
  return J;
}

CoordVector ComShiftTask::Rates(const SolverData& data, Side stance, const ComShiftFeature& feature,
                                const Eigen::Matrix<double, 6, kNumCoords>* J1,
                                const Eigen::Isometry3d& X_G_A, Trace* trace) const {
  const Eigen::Matrix<double, 2, kNumCoords> J = ComJacobian(data, stance, X_G_A.linear());
  const Eigen::Vector2d c_A = Com_A(data, stance, X_G_A);
  const Eigen::Vector2d target_A = Target_A(feature, c_A);
  Eigen::Vector2d v_d = config_.gain_1_s * (target_A - c_A);
  const double speed = v_d.norm();
  if (speed > config_.max_speed_m_s) v_d *= config_.max_speed_m_s / speed;
  using Square = Eigen::Matrix<double, kNumCoords, kNumCoords>;
  Square N = Square::Identity();
  if (J1) {
    // N₁ = E − J₁⁺J₁ (damped for safety near singularities).
    const Eigen::Matrix<double, 6, 6> JJt =
        *J1 * J1->transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    N -= J1->transpose() * JJt.ldlt().solve(*J1);
  }
  const Eigen::Matrix<double, 2, kNumCoords> JN = J * N;
  const Eigen::Matrix2d A =
      JN * JN.transpose() + config_.damping_m * config_.damping_m * Eigen::Matrix2d::Identity();
  const CoordVector rates = N * (JN.transpose() * A.ldlt().solve(v_d));
  if (trace) *trace = {c_A, target_A, v_d, J * rates};
  return rates;
}

}  // namespace safefall
