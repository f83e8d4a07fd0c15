// Centroidal CRB inertia (I_G) and its Jacobian J_I (Eq. 9): an independent sum over bodies,
// MuJoCo's composite inertia (mj_crb), and central finite differences for every root.
#include "controller/solver/inertia.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>

#include "controller/solver/kinematics.h"
#include "controller/solver/solver_data.h"
#include "solver_test_util.h"
#include "support/mujoco_fixture.h"

namespace safefall {
namespace {

using testing::LoadOrFail;
using testing::Perturbed;
using testing::RandomJoints;
using Matrix3Row = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Independent mjData of the MJCF at the given configuration and base pose.
void PoseMujoco(const mjModel* m, mjData* d, const JointVector& q, const BasePose& base) {
  mju_copy(d->qpos, m->qpos0, m->nq);
  const Eigen::Quaterniond quat(base.R_W_torso);
  const double root[7] = {base.p_W_torso.x(),
                          base.p_W_torso.y(),
                          base.p_W_torso.z(),
                          quat.w(),
                          quat.x(),
                          quat.y(),
                          quat.z()};
  mju_copy(d->qpos, root, 7);
  for (int j = 0; j < kNumJoints; ++j) {
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[j]).c_str())]] = q[j];
  }
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

TEST(InertiaTest, CentroidalInertiaMatchesIndependentSumAndMujocoCrb) {
  for (const std::string& source : {std::string("mini"), std::string("nao")}) {
    auto model = LoadOrFail(source == "mini" ? RobotModel::LoadFromString(testing::MiniNaoXml())
                                             : RobotModel::Load(testing::NaoModelPath()));
    ASSERT_TRUE(model);
    testing::MjModelPtr m = source == "mini"
                                ? testing::LoadModelFromStringOrDie(testing::MiniNaoXml())
                                : testing::LoadModelOrDie(testing::NaoModelPath());
    testing::MjDataPtr d = testing::MakeDataOrDie(m.get());
    SolverData data(*model);
    std::mt19937 rng(11);
    for (int trial = 0; trial < 10; ++trial) {
      const JointVector q = RandomJoints(*model, rng);
      const BasePose base = testing::RandomBase(rng);
      PoseMujoco(m.get(), d.get(), q, base);
      UpdateKinematics(*model, data, q);
      const Eigen::Matrix3d I_W = RotateInertia(base.R_W_torso, CentroidalInertia_T(data));
      // (a) Σ_i R_i Ī_i R_iᵀ + m_i(|r_i|²E − r_i r_iᵀ), r_i = p_i − c, straight from mjData.
      const int torso = mj_name2id(m.get(), mjOBJ_BODY, "torso");
      const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * torso);
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      double mass = 0.0;
      for (int b = 1; b < m->nbody; ++b) {
        const Eigen::Matrix3d R = Eigen::Map<const Matrix3Row>(d->ximat + 9 * b);
        const Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) - c;
        const Eigen::Vector3d diag = Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b);
        sum +=
            R * diag.asDiagonal() * R.transpose() +
            m->body_mass[b] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
        mass += m->body_mass[b];
      }
      EXPECT_LE((I_W - sum).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(data.mass_kg, mass, 1e-12);
      // (b) MuJoCo's composite rigid body inertia of the torso subtree: cinert/crb are in the
      // com-based frame (world axes, origin at subtree_com of the root = the whole-body CoM);
      // layout [Ixx Iyy Izz Ixy Ixz Iyz, m·offset (3), m].
      mj_crb(m.get(), d.get());
      const double* crb = d->crb + 10 * torso;
      Eigen::Matrix3d I_crb;
      I_crb << crb[0], crb[3], crb[4], crb[3], crb[1], crb[5], crb[4], crb[5], crb[2];
      EXPECT_LE((I_W - I_crb).cwiseAbs().maxCoeff(), 1e-12) << "\n" << I_W << "\n\n" << I_crb;
      EXPECT_NEAR(crb[9], mass, 1e-12);
      EXPECT_LE(Eigen::Vector3d(crb[6], crb[7], crb[8]).norm(), 1e-12);  // offset of the CoM: 0
    }
  }
}

TEST(InertiaTest, AboutPivotMatchesDirectSum) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  testing::MjModelPtr m = testing::LoadModelOrDie(testing::NaoModelPath());
  testing::MjDataPtr d = testing::MakeDataOrDie(m.get());
  SolverData data(*model);
  std::mt19937 rng(12);
  const JointVector q = RandomJoints(*model, rng);
  const BasePose base = testing::RandomBase(rng);
  PoseMujoco(m.get(), d.get(), q, base);
  UpdateKinematics(*model, data, q);
  const Eigen::Vector3d pivot =
      FootPose_W(data, Side::kLeft, base) * model->Sole(Side::kLeft).corners_A[0];
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    const Eigen::Matrix3d R = Eigen::Map<const Matrix3Row>(d->ximat + 9 * b);
    const Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) - pivot;
    const Eigen::Vector3d diag = Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b);
    sum += R * diag.asDiagonal() * R.transpose() +
           m->body_mass[b] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  const Eigen::Matrix3d I_P =
      InertiaAboutPoint(RotateInertia(base.R_W_torso, CentroidalInertia_T(data)), data.mass_kg,
                        Com_W(data, base), pivot);
  EXPECT_LE((I_P - sum).cwiseAbs().maxCoeff(), 1e-12);
}

// KinematicsDetail::kFramesAndCom skips the inertias (the estimator's per-tick pass): frames and
// CoM are the same as with kFull, and the inertia readers say "not computed" with NaN instead of
// returning the previous configuration's values.
TEST(InertiaTest, FramesOnlyKinematicsLeaveNoStaleInertia) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData full(*model), frames(*model);
  std::mt19937 rng(21);
  const JointVector q = RandomJoints(*model, rng);
  UpdateKinematics(*model, full, q, KinematicsDetail::kFull);
  UpdateKinematics(*model, frames, RandomJoints(*model, rng), KinematicsDetail::kFull);
  UpdateKinematics(*model, frames, q, KinematicsDetail::kFramesAndCom);
  EXPECT_TRUE(full.inertia_valid());
  EXPECT_FALSE(frames.inertia_valid());
  EXPECT_EQ(frames.p_T_com, full.p_T_com);
  for (Side s : {Side::kLeft, Side::kRight}) {
    EXPECT_TRUE(FootPose_T(frames, s).isApprox(FootPose_T(full, s), 0.0));
  }
  EXPECT_TRUE(CentroidalInertia_T(full).allFinite());
  EXPECT_TRUE(CentroidalInertia_T(frames).array().isNaN().all());
  EXPECT_TRUE(ComputeInertiaJacobian(*model, full, Root::kLeftFoot).allFinite());
  EXPECT_TRUE(ComputeInertiaJacobian(*model, frames, Root::kLeftFoot).array().isNaN().all());
}

TEST(InertiaTest, StringOutOrderAndRoundTrip) {
  Eigen::Matrix3d I;
  I << 1, 4, 6, 4, 2, 5, 6, 5, 3;
  const StrungOutInertia v = StringOut(I);
  EXPECT_EQ(v, (StrungOutInertia() << 1, 2, 3, 4, 5, 6).finished());  // Ixx Iyy Izz Ixy Iyz Izx
  EXPECT_EQ(UnstringInertia(v), I);
}

TEST(InertiaTest, JacobianMatchesFiniteDifferencesForEveryRoot) {
  for (const std::string& source : {std::string("mini"), std::string("nao")}) {
    auto model = LoadOrFail(source == "mini" ? RobotModel::LoadFromString(testing::MiniNaoXml())
                                             : RobotModel::Load(testing::NaoModelPath()));
    ASSERT_TRUE(model);
    SolverData data(*model);
    std::mt19937 rng(13);
    for (int trial = 0; trial < 8; ++trial) {
      const JointVector q = RandomJoints(*model, rng);
      for (Root root : {Root::kTorso, Root::kLeftFoot, Root::kRightFoot}) {
        UpdateKinematics(*model, data, q);
        const InertiaJacobian J = ComputeInertiaJacobian(*model, data, root);
        auto R_T_root = [root](const SolverData& d) -> Eigen::Matrix3d {
          if (root == Root::kTorso) return Eigen::Matrix3d::Identity();
          return FootPose_T(d, root == Root::kLeftFoot ? Side::kLeft : Side::kRight).linear();
        };
        const Eigen::Matrix3d R0 = R_T_root(data);
        // I_G with the root body's orientation held fixed, in the torso axes at q.
        auto inertia = [&](const SolverData& d) {
          const Eigen::Matrix3d R = R0 * R_T_root(d).transpose();
          return StringOut(R * CentroidalInertia_T(d) * R.transpose());
        };
        const double h = 1e-6;
        for (int k = 0; k < kNumCoords; ++k) {
          UpdateKinematics(*model, data, Perturbed(*model, q, k, h));
          const StrungOutInertia ip = inertia(data);
          UpdateKinematics(*model, data, Perturbed(*model, q, k, -h));
          const StrungOutInertia im = inertia(data);
          const StrungOutInertia fd = (ip - im) / (2 * h);
          EXPECT_LE((J.col(k) - fd).cwiseAbs().maxCoeff(), 1e-9)
              << source << " root " << static_cast<int>(root) << " coordinate " << k << "\nJ  "
              << J.col(k).transpose() << "\nfd " << fd.transpose();
        }
        // Not trivially zero: every column moves the inertia.
        for (int k = 0; k < kNumCoords; ++k) EXPECT_GT(J.col(k).norm(), 1e-8) << k;
      }
    }
  }
}

TEST(InertiaTest, JacobianRotatesLikeTheInertia) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  std::mt19937 rng(14);
  const JointVector q = RandomJoints(*model, rng);
  const BasePose base = testing::RandomBase(rng);
  UpdateKinematics(*model, data, q);
  const InertiaJacobian J_T = ComputeInertiaJacobian(*model, data, Root::kLeftFoot);
  const InertiaJacobian J_W = RotateInertiaJacobian(base.R_W_torso, J_T);
  const double h = 1e-6;
  const int k = model->CoordOfJoint(kLShoulderPitch);
  auto I_W = [&](double dq) {
    UpdateKinematics(*model, data, testing::Perturbed(*model, q, k, dq));
    return StringOut(RotateInertia(base.R_W_torso, CentroidalInertia_T(data)));
  };
  const StrungOutInertia fd = (I_W(h) - I_W(-h)) / (2 * h);  // an arm joint: no re-rooting effect
  EXPECT_LE((J_W.col(k) - fd).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace safefall
