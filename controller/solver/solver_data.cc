#include "controller/solver/solver_data.h"

namespace safefall {

SolverData::SolverData(const RobotModel& model) {
  const auto nbody = static_cast<std::size_t>(model.NumMjBodies());
  const std::size_t ntree = model.KinematicTree().size();
  R_T_body.assign(ntree, Eigen::Matrix3d::Identity());
  p_T_body.assign(ntree, Eigen::Vector3d::Zero());
  subtree_mass_kg.assign(nbody, 0.0);
  subtree_moment_T.assign(nbody, Eigen::Vector3d::Zero());
  subtree_inertia_T.assign(nbody, Eigen::Matrix3d::Zero());
}

}  // namespace safefall
