#include "controller/fall/predictor_input.h"

#include "controller/solver/inertia.h"
#include "controller/solver/kinematics.h"

namespace safefall {

FallPredictorInput PredictorInputFrom(const RobotState& state, const RobotModel& model,
                                      SolverData& data, const Eigen::Vector3d& p_W_com_rest,
                                      double fallen_com_height_fraction) {
  FallPredictorInput in;
  in.p_W_com = state.p_W_com;
  in.v_W_com = state.v_W_com;
  EnsureKinematics(model, data, state.q_rad, KinematicsDetail::kFull);
  in.I_W_com = RotateInertia(state.R_W_torso.toRotationMatrix(), CentroidalInertia_T(data));
  in.mass_kg = state.total_mass_kg;
  in.p_W_origin = p_W_com_rest.head<2>();
  in.fallen_com_height_m = fallen_com_height_fraction * p_W_com_rest.z();
  return in;
}

}  // namespace safefall
