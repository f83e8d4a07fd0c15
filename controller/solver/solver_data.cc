#include "controller/solver/solver_data.h"

#include <mujoco/mujoco.h>

#include <stdexcept>

namespace safefall {

SolverData::SolverData(const RobotModel& model) {
  const mjModel* m = model.Mj();
  mj_ = mj_makeData(m);
  if (mj_ == nullptr) throw std::runtime_error("SolverData: mj_makeData failed");
  // qpos0 for everything; the torso at the origin with identity orientation (all results are in
  // the torso frame T).
  mju_copy(mj_->qpos, m->qpos0, m->nq);
  if (model.RootQposAdr() >= 0) {
    double* root = mj_->qpos + model.RootQposAdr();
    root[0] = root[1] = root[2] = 0.0;
    root[3] = 1.0;
    root[4] = root[5] = root[6] = 0.0;
  }
  const auto nbody = static_cast<std::size_t>(m->nbody);
  subtree_mass_kg.assign(nbody, 0.0);
  subtree_moment_T.assign(nbody, Eigen::Vector3d::Zero());
  subtree_inertia_T.assign(nbody, Eigen::Matrix3d::Zero());
}

SolverData::~SolverData() {
  if (mj_ != nullptr) mj_deleteData(mj_);
}

}  // namespace safefall
