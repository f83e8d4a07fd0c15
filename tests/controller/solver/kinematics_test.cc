// Foot Jacobians (Eq. 1–4), CoM and CoM Jacobian: analytic vs central finite differences, vs
// MuJoCo's own quantities on an independent mjData, and the shared-HipYawPitch bookkeeping.
#include "controller/solver/kinematics.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>

#include "controller/solver/solver_data.h"
#include "solver_test_util.h"
#include "support/mujoco_fixture.h"

namespace safefall {
namespace {

using testing::LoadOrFail;
using testing::Perturbed;
using testing::RandomJoints;
using testing::RotationVectorOf;

constexpr double kStep = 1e-6;  // central-difference step [rad]
constexpr double kFdTolerance = 1e-6;

struct Models {
  std::shared_ptr<const RobotModel> mini =
      LoadOrFail(RobotModel::LoadFromString(testing::MiniNaoXml()));
  std::shared_ptr<const RobotModel> nao = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
};

// Finite-difference twist of a pose-valued function of q along coordinate k: [ṗ; ω] in T.
template <typename PoseFn>
Eigen::Matrix<double, 6, 1> FdTwist(const RobotModel& model, SolverData& data, const JointVector& q,
                                    int k, PoseFn pose) {
  UpdateKinematics(model, data, Perturbed(model, q, k, kStep));
  const Eigen::Isometry3d Xp = pose(data);
  UpdateKinematics(model, data, Perturbed(model, q, k, -kStep));
  const Eigen::Isometry3d Xm = pose(data);
  Eigen::Matrix<double, 6, 1> t;
  t.head<3>() = (Xp.translation() - Xm.translation()) / (2 * kStep);
  t.tail<3>() = RotationVectorOf(Xp.linear() * Xm.linear().transpose()) / (2 * kStep);
  UpdateKinematics(model, data, q);
  return t;
}

TEST(JacobianTest, LegJacobiansMatchFiniteDifferences) {
  Models models;
  std::mt19937 rng(1);
  for (const auto& model : {models.mini, models.nao}) {
    ASSERT_TRUE(model);
    SolverData data(*model);
    for (int trial = 0; trial < 20; ++trial) {
      const JointVector q = RandomJoints(*model, rng);
      UpdateKinematics(*model, data, q);
      for (Side s : {Side::kLeft, Side::kRight}) {
        const LegJacobian J = ComputeLegJacobian(*model, data, s);
        for (int i = 0; i < 6; ++i) {
          const auto fd = FdTwist(*model, data, q, model->LegCoords(s)[i],
                                  [s](const SolverData& d) { return FootPose_T(d, s); });
          EXPECT_LE((J.col(i) - fd).cwiseAbs().maxCoeff(), kFdTolerance)
              << "side " << Index(s) << " column " << i << "\nJ  " << J.col(i).transpose()
              << "\nfd " << fd.transpose();
        }
      }
    }
  }
}

TEST(JacobianTest, LegJacobianMatchesMujocoBodyJacobian) {
  Models models;
  ASSERT_TRUE(models.nao);
  const RobotModel& model = *models.nao;
  testing::MjModelPtr m = testing::LoadModelOrDie(testing::NaoModelPath());
  testing::MjDataPtr d = testing::MakeDataOrDie(m.get());
  SolverData data(model);
  std::mt19937 rng(2);
  const JointVector q = RandomJoints(model, rng);
  UpdateKinematics(model, data, q);
  // Independent mjData: torso at the origin, identity (so world = T).
  mju_copy(d->qpos, m->qpos0, m->nq);
  d->qpos[0] = d->qpos[1] = d->qpos[2] = 0.0;
  d->qpos[3] = 1.0;
  d->qpos[4] = d->qpos[5] = d->qpos[6] = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, std::string(kJointNames[j]).c_str())]] =
        q[j];
  }
  mj_kinematics(m.get(), d.get());
  mj_comPos(m.get(), d.get());
  std::vector<double> jacp(3 * m->nv), jacr(3 * m->nv);
  for (Side s : {Side::kLeft, Side::kRight}) {
    const int body = mj_name2id(m.get(), mjOBJ_BODY, s == Side::kLeft ? "l_ankle" : "r_ankle");
    mj_jacBody(m.get(), d.get(), jacp.data(), jacr.data(), body);
    const LegJacobian J = ComputeLegJacobian(model, data, s);
    for (int i = 0; i < 6; ++i) {
      const JointId j = model.LegJoints(s)[i];
      const int dof =
          m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, std::string(kJointNames[j]).c_str())];
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(J(r, i), jacp[r * m->nv + dof], 1e-12);
        EXPECT_NEAR(J(3 + r, i), jacr[r * m->nv + dof], 1e-12);
      }
    }
  }
}

TEST(JacobianTest, FootToFootMatchesFiniteDifferencesAndPaperBlockForm) {
  Models models;
  std::mt19937 rng(3);
  for (const auto& model : {models.mini, models.nao}) {
    ASSERT_TRUE(model);
    SolverData data(*model);
    for (int trial = 0; trial < 10; ++trial) {
      const JointVector q = RandomJoints(*model, rng);
      UpdateKinematics(*model, data, q);
      const FootToFootJacobian J = ComputeFootToFootJacobian(*model, data);
      for (int k = 0; k < kNumLegCoords; ++k) {
        const auto fd_R = FdTwist(*model, data, q, k,
                                  [](const SolverData& d) { return FootPose_T(d, Side::kRight); });
        const auto fd_L = FdTwist(*model, data, q, k,
                                  [](const SolverData& d) { return FootPose_T(d, Side::kLeft); });
        EXPECT_LE((J.col(k) - (fd_R - fd_L)).cwiseAbs().maxCoeff(), kFdTolerance) << "column " << k;
      }
      // Eq. 4 with the right leg as the 6-dof one: [J_R  −J_L], the shared column holding both.
      const LegJacobian J_R = ComputeLegJacobian(*model, data, Side::kRight);
      const LegJacobian J_L = ComputeLegJacobian(*model, data, Side::kLeft);
      EXPECT_LE((J.block<6, 5>(0, 1) - J_R.rightCols<5>()).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LE((J.block<6, 5>(0, 6) + J_L.rightCols<5>()).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LE((J.col(0) - (J_R.col(0) - J_L.col(0))).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(JacobianTest, SharedHipYawPitchMovesBothLegsEverywhere) {
  Models models;
  ASSERT_TRUE(models.nao);
  const RobotModel& model = *models.nao;
  SolverData data(model);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = RandomJoints(model, rng);
    UpdateKinematics(model, data, q);
    const LegJacobian J_L = ComputeLegJacobian(model, data, Side::kLeft);
    const LegJacobian J_R = ComputeLegJacobian(model, data, Side::kRight);
    EXPECT_GT(J_L.col(0).norm(), 0.1);  // ≥ the hinge's unit angular part
    EXPECT_GT(J_R.col(0).norm(), 0.1);
    // Hinge by hinge (ignoring the coupling): each hinge moves only its own foot, and the shared
    // columns are the sums of the two hinges' columns.
    auto fd_hinge = [&](JointId hinge, auto value) {
      JointVector qp = q, qm = q;
      qp[hinge] += kStep;
      qm[hinge] -= kStep;
      UpdateKinematics(model, data, qp);
      const auto vp = value(data);
      UpdateKinematics(model, data, qm);
      const auto vm = value(data);
      UpdateKinematics(model, data, q);
      return Eigen::Vector3d((vp - vm) / (2 * kStep));
    };
    auto p_L = [](const SolverData& d) {
      return Eigen::Vector3d(FootPose_T(d, Side::kLeft).translation());
    };
    auto p_R = [](const SolverData& d) {
      return Eigen::Vector3d(FootPose_T(d, Side::kRight).translation());
    };
    auto com = [](const SolverData& d) { return Com_T(d); };
    EXPECT_LE(fd_hinge(kRHipYawPitch, p_L).norm(), 1e-9);
    EXPECT_LE(fd_hinge(kLHipYawPitch, p_R).norm(), 1e-9);
    EXPECT_LE((J_L.col(0).head<3>() - fd_hinge(kLHipYawPitch, p_L)).norm(), kFdTolerance);
    EXPECT_LE((J_R.col(0).head<3>() - fd_hinge(kRHipYawPitch, p_R)).norm(), kFdTolerance);
    const FootToFootJacobian J_RL = ComputeFootToFootJacobian(model, data);
    EXPECT_LE(
        (J_RL.col(0).head<3>() - (fd_hinge(kRHipYawPitch, p_R) - fd_hinge(kLHipYawPitch, p_L)))
            .norm(),
        kFdTolerance);
    const ComJacobian J_com = ComputeComJacobian(model, data);
    const Eigen::Vector3d com_L = fd_hinge(kLHipYawPitch, com),
                          com_R = fd_hinge(kRHipYawPitch, com);
    EXPECT_GT(com_L.norm(), 1e-4);
    EXPECT_GT(com_R.norm(), 1e-4);
    EXPECT_LE((J_com.col(0) - (com_L + com_R)).norm(), kFdTolerance);
  }
}

TEST(JacobianTest, ComJacobianMatchesFiniteDifferencesForEveryRoot) {
  Models models;
  std::mt19937 rng(5);
  for (const auto& model : {models.mini, models.nao}) {
    ASSERT_TRUE(model);
    SolverData data(*model);
    for (int trial = 0; trial < 10; ++trial) {
      const JointVector q = RandomJoints(*model, rng);
      for (Root root : {Root::kTorso, Root::kLeftFoot, Root::kRightFoot}) {
        UpdateKinematics(*model, data, q);
        const ComJacobian J = ComputeComJacobian(*model, data, root);
        // CoM seen from the fixed body, expressed in the torso axes at q.
        const Eigen::Isometry3d X_T_root0 =
            root == Root::kTorso
                ? Eigen::Isometry3d::Identity()
                : FootPose_T(data, root == Root::kLeftFoot ? Side::kLeft : Side::kRight);
        auto com_in_root = [&](const SolverData& d) {
          const Eigen::Isometry3d X_T_root =
              root == Root::kTorso
                  ? Eigen::Isometry3d::Identity()
                  : FootPose_T(d, root == Root::kLeftFoot ? Side::kLeft : Side::kRight);
          return Eigen::Vector3d(X_T_root0.linear() * (X_T_root.inverse() * Com_T(d)));
        };
        for (int k = 0; k < kNumCoords; ++k) {
          UpdateKinematics(*model, data, Perturbed(*model, q, k, kStep));
          const Eigen::Vector3d cp = com_in_root(data);
          UpdateKinematics(*model, data, Perturbed(*model, q, k, -kStep));
          const Eigen::Vector3d cm = com_in_root(data);
          EXPECT_LE((J.col(k) - (cp - cm) / (2 * kStep)).cwiseAbs().maxCoeff(), kFdTolerance)
              << "root " << static_cast<int>(root) << " coordinate " << k;
        }
      }
    }
  }
}

// The solver's own forward kinematics (RobotModel::KinematicTree) against mj_kinematics: every
// body frame, hinge axis and anchor, and subtree mass/CoM, relative to the torso. Run on the NAO
// model and on the oblique mini model given a hinge reference angle and a welded body, so every
// branch of UpdateKinematics is compared.
void ExpectTreeMatchesMujoco(const RobotModel& model, const mjModel* m) {
  testing::MjDataPtr d = testing::MakeDataOrDie(m);
  SolverData data(model);
  std::mt19937 rng(11);
  const int torso = model.TorsoBody();
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = RandomJoints(model, rng);
    mju_copy(d->qpos, m->qpos0, m->nq);
    for (int j = 0; j < kNumJoints; ++j)
      d->qpos[model.JointQposAdr(static_cast<JointId>(j))] = q[j];
    mj_kinematics(m, d.get());
    mj_comPos(m, d.get());
    UpdateKinematics(model, data, q);
    using Matrix3Row = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    const Eigen::Matrix3d R_W_T = Eigen::Map<const Matrix3Row>(d->xmat + 9 * torso);
    const Eigen::Vector3d p_W_T = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * torso);
    const auto& tree = model.KinematicTree();
    ASSERT_EQ(data.R_T_body.size(), tree.size());
    for (std::size_t i = 0; i < tree.size(); ++i) {
      const int b = tree[i].mj_body;
      const Eigen::Matrix3d R = R_W_T.transpose() * Eigen::Map<const Matrix3Row>(d->xmat + 9 * b);
      const Eigen::Vector3d p =
          R_W_T.transpose() * (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b) - p_W_T);
      EXPECT_LE((data.R_T_body[i] - R).cwiseAbs().maxCoeff(), 1e-12) << "body " << b;
      EXPECT_LE((data.p_T_body[i] - p).norm(), 1e-12) << "body " << b;
      const Eigen::Vector3d c =
          R_W_T.transpose() * (Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * b) - p_W_T);
      const auto ub = static_cast<std::size_t>(b);
      EXPECT_NEAR(data.subtree_mass_kg[ub], m->body_subtreemass[b], 1e-12);
      EXPECT_LE((data.subtree_moment_T[ub] / data.subtree_mass_kg[ub] - c).norm(), 1e-12);
    }
    for (int j = 0; j < kNumJoints; ++j) {
      const int id = model.JointMjId(static_cast<JointId>(j));
      const Eigen::Vector3d axis =
          R_W_T.transpose() * Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * id);
      const Eigen::Vector3d anchor =
          R_W_T.transpose() * (Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * id) - p_W_T);
      EXPECT_LE((data.axis_T[j] - axis).norm(), 1e-12) << kJointNames[j];
      EXPECT_LE((data.anchor_T[j] - anchor).norm(), 1e-12) << kJointNames[j];
    }
  }
}

TEST(KinematicsTest, OwnForwardKinematicsMatchesMujocoForEveryBody) {
  Models models;
  ASSERT_TRUE(models.nao);
  testing::MjModelPtr nao = testing::LoadModelOrDie(testing::NaoModelPath());
  ExpectTreeMatchesMujoco(*models.nao, nao.get());

  std::string xml = testing::MiniNaoXml();
  const std::string yaw = R"(<joint name="HeadYaw" axis="0.1 0 1"/>)";
  const std::string pitch = R"(<joint name="HeadPitch" axis="0 1 0.2" range="-0.6 0.5"/>)";
  ASSERT_NE(xml.find(yaw), std::string::npos);
  ASSERT_NE(xml.find(pitch), std::string::npos);
  xml.replace(xml.find(yaw), yaw.size(), R"(<joint name="HeadYaw" axis="0.1 0 1" ref="0.3"/>)");
  xml.replace(
      xml.find(pitch), pitch.size(),
      pitch + R"(<body name="camera" pos="0.05 0.01 0.07" quat="0.9 0.1 0.3 0">)"
              R"(<inertial pos="0.01 0 0.002" mass="0.02" diaginertia="1e-6 2e-6 3e-6"/></body>)");
  std::shared_ptr<const RobotModel> mini = LoadOrFail(RobotModel::LoadFromString(xml));
  ASSERT_TRUE(mini);
  int welded = 0;
  double max_ref = 0.0;
  for (const KinematicBody& k : mini->KinematicTree()) {
    welded += k.joint < 0 ? 1 : 0;
    max_ref = std::max(max_ref, std::abs(k.q_ref_rad));
  }
  EXPECT_EQ(welded, 2);  // the torso and the camera
  EXPECT_DOUBLE_EQ(max_ref, 0.3);
  testing::MjModelPtr m = testing::LoadModelFromStringOrDie(xml);
  ExpectTreeMatchesMujoco(*mini, m.get());
}

// KinematicsDetail::kLegFrames (the IK's per-iteration pass): the legs' frames exactly as the
// full pass computes them, and everything it skipped NaN rather than the previous configuration's.
TEST(KinematicsTest, LegFramesOnlyMatchTheFullPassAndMarkTheRestNaN) {
  Models models;
  ASSERT_TRUE(models.nao);
  const RobotModel& model = *models.nao;
  SolverData full(model), legs(model);
  std::mt19937 rng(5);
  const JointVector q = RandomJoints(model, rng);
  UpdateKinematics(model, full, q, KinematicsDetail::kFull);
  UpdateKinematics(model, legs, RandomJoints(model, rng), KinematicsDetail::kFull);
  UpdateKinematics(model, legs, q, KinematicsDetail::kLegFrames);
  for (Side s : {Side::kLeft, Side::kRight}) {
    EXPECT_TRUE(FootPose_T(legs, s).isApprox(FootPose_T(full, s), 0.0));
    for (JointId j : model.LegJoints(s)) {
      EXPECT_EQ(legs.axis_T[j], full.axis_T[j]) << kJointNames[j];
      EXPECT_EQ(legs.anchor_T[j], full.anchor_T[j]) << kJointNames[j];
    }
  }
  EXPECT_EQ(model.NonLegJoints().size(), 12u);  // 2 × 5 arm + 2 head hinges
  for (JointId j : model.NonLegJoints()) EXPECT_TRUE(legs.axis_T[j].array().isNaN().all());
  EXPECT_TRUE(legs.p_T_com.array().isNaN().all());
  EXPECT_FALSE(legs.inertia_valid());
  EXPECT_TRUE(ComputeLegJacobian(model, legs, Side::kRight)
                  .isApprox(ComputeLegJacobian(model, full, Side::kRight), 0.0));
}

// EnsureKinematics recomputes exactly when the angles differ or more detail is asked for.
TEST(KinematicsTest, EnsureKinematicsSkipsOnlyWhatIsAlreadyThere) {
  Models models;
  ASSERT_TRUE(models.nao);
  const RobotModel& model = *models.nao;
  SolverData data(model), fresh(model);
  std::mt19937 rng(8);
  const JointVector q = RandomJoints(model, rng), q2 = RandomJoints(model, rng);
  UpdateKinematics(model, data, q, KinematicsDetail::kFramesAndCom);
  const Eigen::Vector3d marker(1, 2, 3);
  data.p_T_com = marker;  // a skipped call leaves it, a recomputation overwrites it
  EnsureKinematics(model, data, q, KinematicsDetail::kLegFrames);
  EnsureKinematics(model, data, q, KinematicsDetail::kFramesAndCom);
  EXPECT_EQ(data.p_T_com, marker);
  EnsureKinematics(model, data, q, KinematicsDetail::kFull);  // more detail: recomputed
  EXPECT_TRUE(data.inertia_valid());
  EXPECT_NE(data.p_T_com, marker);
  EnsureKinematics(model, data, q2, KinematicsDetail::kFramesAndCom);  // new angles
  UpdateKinematics(model, fresh, q2, KinematicsDetail::kFramesAndCom);
  EXPECT_EQ(data.p_T_com, fresh.p_T_com);
  EXPECT_TRUE(FootPose_T(data, Side::kLeft).isApprox(FootPose_T(fresh, Side::kLeft), 0.0));
  EXPECT_FALSE(data.inertia_valid());
}

TEST(KinematicsTest, ComAndFeetMatchMujocoAtAnyBasePose) {
  Models models;
  ASSERT_TRUE(models.nao);
  const RobotModel& model = *models.nao;
  testing::MjModelPtr m = testing::LoadModelOrDie(testing::NaoModelPath());
  testing::MjDataPtr d = testing::MakeDataOrDie(m.get());
  SolverData data(model);
  std::mt19937 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = RandomJoints(model, rng);
    const BasePose base = testing::RandomBase(rng);
    mju_copy(d->qpos, m->qpos0, m->nq);
    const Eigen::Quaterniond quat(base.R_W_torso);
    d->qpos[0] = base.p_W_torso.x();
    d->qpos[1] = base.p_W_torso.y();
    d->qpos[2] = base.p_W_torso.z();
    d->qpos[3] = quat.w();
    d->qpos[4] = quat.x();
    d->qpos[5] = quat.y();
    d->qpos[6] = quat.z();
    for (int j = 0; j < kNumJoints; ++j) {
      d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT,
                                        std::string(kJointNames[j]).c_str())]] = q[j];
    }
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    UpdateKinematics(model, data, q);
    const int torso = mj_name2id(m.get(), mjOBJ_BODY, "torso");
    const Eigen::Vector3d mj_com = Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * torso);
    EXPECT_LE((Com_W(data, base) - mj_com).norm(), 1e-12);
    for (Side s : {Side::kLeft, Side::kRight}) {
      const int body = mj_name2id(m.get(), mjOBJ_BODY, s == Side::kLeft ? "l_ankle" : "r_ankle");
      const Eigen::Isometry3d X = FootPose_W(data, s, base);
      EXPECT_LE((X.translation() - Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body)).norm(),
                1e-12);
      const Eigen::Matrix3d R =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
      EXPECT_LE((X.linear() - R).cwiseAbs().maxCoeff(), 1e-12);
    }
    testing::ExpectNoWarnings(d.get());
  }
}

TEST(KinematicsTest, ComVelocityMatchesFiniteDifferenceOfMotion) {
  Models models;
  ASSERT_TRUE(models.nao);
  const RobotModel& model = *models.nao;
  SolverData data(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const JointVector q0 = RandomJoints(model, rng, 0.1);
    const BasePose base0 = testing::RandomBase(rng);
    const Eigen::Vector3d v(u(rng), u(rng), u(rng)), w(u(rng), u(rng), u(rng));
    JointVector qdot{};
    for (int j = 0; j < kNumJoints; ++j) qdot[j] = u(rng);
    auto com_at = [&](double t) {
      JointVector q = q0;
      for (int j = 0; j < kNumJoints; ++j) q[j] += qdot[j] * t;  // slave rate as given
      BasePose b;
      b.p_W_torso = base0.p_W_torso + v * t;
      b.R_W_torso =
          Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix() * base0.R_W_torso;
      UpdateKinematics(model, data, q);
      return Com_W(data, b);
    };
    const double h = 1e-6;
    const Eigen::Vector3d fd = (com_at(h) - com_at(-h)) / (2 * h);
    UpdateKinematics(model, data, q0);
    const Eigen::Vector3d v_com = ComVelocity_W(model, data, base0, v, w, qdot);
    EXPECT_LE((v_com - fd).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace safefall
