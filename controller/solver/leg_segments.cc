#include "controller/solver/leg_segments.h"

namespace safefall {

LegSegments ComputeLegSegments(const RobotModel& model, const SolverData& data, Side side) {
  LegSegments out;
  const std::array<JointId, 6>& joints = model.LegJoints(side);
  // Segment k = the subtree of hinge k's body minus the subtree of hinge k + 1's body.
  for (int k = 0; k < 6; ++k) {
    const auto b = static_cast<std::size_t>(model.JointBody(joints[k]));
    double m = data.subtree_mass_kg[b];
    Eigen::Vector3d h = data.subtree_moment_T[b];
    if (k + 1 < 6) {
      const auto c = static_cast<std::size_t>(model.JointBody(joints[k + 1]));
      m -= data.subtree_mass_kg[c];
      h -= data.subtree_moment_T[c];
    }
    out.mass_kg[k] = m;
    out.p_T_com[k] = m > 1e-9 ? Eigen::Vector3d(h / m) : Eigen::Vector3d::Zero();
  }
  const int hip_body = model.JointBody(joints[2]);
  const std::vector<KinematicBody>& tree = model.KinematicTree();
  for (std::size_t i = 0; i < tree.size(); ++i) {
    if (tree[i].mj_body != hip_body) continue;
    out.p_T_hip = data.p_T_body[i] + data.R_T_body[i] * tree[i].anchor_B;
    break;
  }
  return out;
}

}  // namespace safefall
