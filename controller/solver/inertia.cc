#include "controller/solver/inertia.h"

#include <limits>

#include "controller/solver/spatial.h"

namespace safefall {

StrungOutInertia StringOut(const Eigen::Matrix3d& I) {
  StrungOutInertia v;
  v << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(1, 2), I(2, 0);
  return v;
}

Eigen::Matrix3d UnstringInertia(const StrungOutInertia& v) {
  Eigen::Matrix3d I;
  I << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
  return I;
}

const Eigen::Matrix3d& CentroidalInertia_T(const SolverData& data) { return data.I_T_com; }

Eigen::Matrix3d InertiaAboutPoint(const Eigen::Matrix3d& I_G, double mass_kg,
                                  const Eigen::Vector3d& p_com, const Eigen::Vector3d& p_pivot) {
  return I_G + mass_kg * PointInertia(p_com - p_pivot);
}

Eigen::Matrix3d RotateInertia(const Eigen::Matrix3d& R_B_A, const Eigen::Matrix3d& I_A) {
  return R_B_A * I_A * R_B_A.transpose();
}

InertiaJacobian ComputeInertiaJacobian(const RobotModel& model, const SolverData& data, Root root) {
  if (!data.inertia_valid()) {
    return InertiaJacobian::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  InertiaJacobian J = InertiaJacobian::Zero();
  const double M = data.mass_kg;
  const Eigen::Vector3d h = M * data.p_T_com;  // whole-body first moment about the torso origin
  const auto ut = static_cast<std::size_t>(model.TorsoBody());
  const Eigen::Matrix3d& S = data.subtree_inertia_T[ut];  // whole-body second moment, same point
  const JointCoupling& coupling = model.Coupling();
  for (int j = 0; j < kNumJoints; ++j) {
    const JointId jid = static_cast<JointId>(j);
    const auto b = static_cast<std::size_t>(model.JointBody(jid));
    const bool on_stance_chain =
        (root == Root::kLeftFoot && model.JointMovesFoot(jid, Side::kLeft)) ||
        (root == Root::kRightFoot && model.JointMovesFoot(jid, Side::kRight));
    // The moving part D (docs/solver.md *J_I analytically*): the subtree below the hinge, or — with
    // the tree re-rooted at the stance foot — everything else, which turns the opposite way.
    double M_D;
    Eigen::Vector3d h_D;
    Eigen::Matrix3d S_D;
    Eigen::Vector3d a = data.axis_T[j];
    if (!on_stance_chain) {
      M_D = data.subtree_mass_kg[b];
      h_D = data.subtree_moment_T[b];
      S_D = data.subtree_inertia_T[b];
    } else {
      M_D = M - data.subtree_mass_kg[b];
      h_D = h - data.subtree_moment_T[b];
      S_D = S - data.subtree_inertia_T[b];
      a = -a;
    }
    if (!(M_D > 0.0)) continue;
    const double M_R = M - M_D;
    const Eigen::Vector3d c_D = h_D / M_D;
    const Eigen::Matrix3d I_D = S_D - M_D * PointInertia(c_D);  // centroidal inertia of D
    const Eigen::Matrix3d A = Skew(a);
    Eigen::Matrix3d dI = A * I_D - I_D * A;  // D's own inertia turning
    if (M_R > 1e-12 * M) {
      // The two-CoM "dumbbell" μ(|d|²E − d dᵀ) stretching: d = c_D − c_R, ḋ = u.
      const Eigen::Vector3d c_R = (h - h_D) / M_R;
      const Eigen::Vector3d d = c_D - c_R;
      const Eigen::Vector3d u = a.cross(c_D - data.anchor_T[j]);
      const double mu = M_D * M_R / M;
      dI += mu *
            (2.0 * d.dot(u) * Eigen::Matrix3d::Identity() - u * d.transpose() - d * u.transpose());
    }
    const double factor = jid == coupling.slave ? coupling.multiplier : 1.0;
    J.col(model.CoordOfJoint(jid)) += factor * StringOut(dI);
  }
  return J;
}

InertiaJacobian RotateInertiaJacobian(const Eigen::Matrix3d& R_B_A, const InertiaJacobian& J_A) {
  InertiaJacobian J_B;
  for (int k = 0; k < kNumCoords; ++k) {
    J_B.col(k) = StringOut(RotateInertia(R_B_A, UnstringInertia(J_A.col(k))));
  }
  return J_B;
}

}  // namespace safefall
