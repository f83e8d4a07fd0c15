#include "controller/solver/balance_state.h"

#include <algorithm>

namespace safefall {

void ComputeBalanceState(const RobotModel& model, SolverData& data, const BalanceInput& input,
                         const BalanceConfig& config, BalanceState& out) {
  EnsureKinematics(model, data, input.q_rad, KinematicsDetail::kFramesAndCom);
  out.p_W_com = Com_W(data, input.base);
  out.v_W_com = input.has_velocity ? ComVelocity_W(model, data, input.base, input.v_W_torso,
                                                   input.omega_W_torso, input.qdot_rad_s)
                                   : Eigen::Vector3d::Zero();
  out.omega_1_s = CapturePointOmega_1_s(out.p_W_com, config.ground_z_m, config.capture);
  out.capture_point_W = CapturePoint_W(out.p_W_com, out.v_W_com, config.ground_z_m, config.capture);

  out.has_cop = false;
  if (input.has_fsr) {
    const Cop cop = ComputeCop(model, data, input.base, input.fsr_N, config.cop);
    out.has_cop = cop.valid;
    if (cop.valid) out.p_W_cop = cop.p_W;
    for (Side s : {Side::kLeft, Side::kRight})
      out.foot_in_contact[Index(s)] = cop.feet[Index(s)].valid;
  } else {
    for (Side s : {Side::kLeft, Side::kRight}) {
      double lowest = 1e9;
      for (const Eigen::Vector3d& c : SoleCorners_W(model, data, s, input.base)) {
        lowest = std::min(lowest, c.z());
      }
      out.foot_in_contact[Index(s)] = lowest - config.ground_z_m <= config.sole_contact_height_m;
    }
  }
  if (!input.contact_points_W.empty()) {
    (void)out.support_polygon_W.SetConvexHull(input.contact_points_W);
  } else {
    out.support_polygon_W = SupportPolygonFromFeet_W(model, data, input.base, out.foot_in_contact);
  }
}

}  // namespace safefall
