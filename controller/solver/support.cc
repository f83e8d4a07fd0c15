#include "controller/solver/support.h"

#include <algorithm>
#include <cmath>

namespace safefall {

FootCop ComputeFootCop(const RobotModel& model, Side side, const FsrForces& fsr_N,
                       const CopConfig& config) {
  FootCop cop;
  const int first = side == Side::kLeft ? kLFsrFL : kRFsrFL;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int f = first; f < first + 4; ++f) {
    const double force = std::max(0.0, fsr_N[f]);  // FSRs cannot pull
    cop.force_N += force;
    moment += force * model.FsrPosition_A(static_cast<FsrId>(f));
  }
  cop.valid = cop.force_N >= config.min_foot_force_N && cop.force_N > 0.0;
  if (cop.valid) cop.p_A = moment / cop.force_N;
  return cop;
}

Cop ComputeCop(const RobotModel& model, const SolverData& data, const BasePose& base,
               const FsrForces& fsr_N, const CopConfig& config) {
  Cop cop;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (Side s : {Side::kLeft, Side::kRight}) {
    FootCop& foot = cop.feet[Index(s)];
    foot = ComputeFootCop(model, s, fsr_N, config);
    if (!foot.valid) continue;
    cop.p_W_foot[Index(s)] = FootPose_W(data, s, base) * foot.p_A;
    cop.force_N += foot.force_N;
    moment += foot.force_N * cop.p_W_foot[Index(s)];
  }
  cop.valid = cop.force_N > 0.0;
  if (cop.valid) cop.p_W = moment / cop.force_N;
  return cop;
}

double CapturePointOmega_1_s(const Eigen::Vector3d& p_W_com, double ground_z_m,
                             const CapturePointConfig& config) {
  const double z = std::max(p_W_com.z() - ground_z_m, config.min_height_m);
  return std::sqrt(config.gravity_m_s2 / z);
}

Eigen::Vector2d CapturePoint_W(const Eigen::Vector3d& p_W_com, const Eigen::Vector3d& v_W_com,
                               double ground_z_m, const CapturePointConfig& config) {
  const double omega = CapturePointOmega_1_s(p_W_com, ground_z_m, config);
  return p_W_com.head<2>() + v_W_com.head<2>() / omega;  // ξ = x + ẋ/ω
}

std::array<Eigen::Vector3d, 4> SoleCorners_W(const RobotModel& model, const SolverData& data,
                                             Side side, const BasePose& base) {
  const Eigen::Isometry3d X_W_A = FootPose_W(data, side, base);
  std::array<Eigen::Vector3d, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = X_W_A * model.Sole(side).corners_A[i];
  return out;
}

SupportPolygon SupportPolygonFromFeet_W(const RobotModel& model, const SolverData& data,
                                        const BasePose& base, const std::array<bool, 2>& loaded) {
  std::array<Eigen::Vector2d, 8> pts;
  std::size_t n = 0;
  for (Side s : {Side::kLeft, Side::kRight}) {
    if (!loaded[Index(s)]) continue;
    for (const Eigen::Vector3d& c : SoleCorners_W(model, data, s, base)) pts[n++] = c.head<2>();
  }
  SupportPolygon poly;
  (void)poly.SetConvexHull(std::span<const Eigen::Vector2d>(pts.data(), n));  // 8 ≤ capacity
  return poly;
}

}  // namespace safefall
