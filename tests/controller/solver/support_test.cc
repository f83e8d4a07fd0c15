// CoP from the FSRs, capture point, support polygon of the loaded soles, and the one-call
// BalanceState (the snapshot's com / cop / capture_point / support_polygon).
#include "controller/solver/support.h"

#include <gtest/gtest.h>

#include <random>

#include "controller/solver/balance_state.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/solver_data.h"
#include "solver_test_util.h"

namespace safefall {
namespace {

using testing::LoadOrFail;

BasePose StandBase(const RobotModel& model) {
  BasePose base;
  base.p_W_torso = model.StandTorsoPosition_W();
  base.R_W_torso = model.StandTorsoRotation_W();
  return base;
}

TEST(CapturePointTest, RobotAtRestHasItsCapturePointAtTheComProjection) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  std::mt19937 rng(41);
  for (int trial = 0; trial < 10; ++trial) {
    BalanceInput in;
    in.q_rad = trial == 0 ? model->StandJoints_rad() : testing::RandomJoints(*model, rng);
    in.base = trial == 0 ? StandBase(*model) : testing::RandomBase(rng);
    in.has_velocity = true;  // all rates zero
    BalanceState out;
    ComputeBalanceState(*model, data, in, {}, out);
    EXPECT_LE(out.v_W_com.norm(), 1e-15);
    EXPECT_LE((out.capture_point_W - out.p_W_com.head<2>()).norm(), 1e-15);
  }
}

TEST(CapturePointTest, LipmWithItsCopAtTheCapturePointComesToRest) {
  // ẍ = ω²(x − p) (LIPM): with p = ξ = x + ẋ/ω the divergent component vanishes and the CoM
  // comes to rest over p. Integrated numerically (RK4), independent of the formula.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const CapturePointConfig config;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d com(0.1 * u(rng), 0.1 * u(rng), 0.25 + 0.05 * u(rng));
    const Eigen::Vector3d v(0.5 * u(rng), 0.5 * u(rng), 0.0);
    const Eigen::Vector2d p = CapturePoint_W(com, v, 0.0, config);
    const double w2 = config.gravity_m_s2 / com.z();
    EXPECT_NEAR(CapturePointOmega_1_s(com, 0.0, config), std::sqrt(w2), 1e-15);
    Eigen::Vector2d x = com.head<2>(), xd = v.head<2>();
    const double dt = 1e-3;
    for (int i = 0; i < 1500; ++i) {
      auto f = [&](const Eigen::Vector2d& pos) { return Eigen::Vector2d(w2 * (pos - p)); };
      const Eigen::Vector2d k1v = f(x), k1x = xd;
      const Eigen::Vector2d k2v = f(x + 0.5 * dt * k1x), k2x = xd + 0.5 * dt * k1v;
      const Eigen::Vector2d k3v = f(x + 0.5 * dt * k2x), k3x = xd + 0.5 * dt * k2v;
      const Eigen::Vector2d k4v = f(x + dt * k3x), k4x = xd + dt * k3v;
      x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      xd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    EXPECT_LE((x - p).norm(), 1e-4) << trial;
    EXPECT_LE(xd.norm(), 1e-3) << trial;
  }
}

TEST(CopTest, FsrCopIsTheForceWeightedMeanAndLiesOnTheSole) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> force(0.0, 25.0);  // FSR range, SOURCES.md *Sensors*
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = testing::RandomJoints(*model, rng);
    const BasePose base = testing::RandomBase(rng);
    UpdateKinematics(*model, data, q);
    FsrForces fsr{};
    for (double& f : fsr) f = force(rng);
    if (trial % 5 == 0)
      fsr[kRFsrFL] = fsr[kRFsrFR] = fsr[kRFsrRL] = fsr[kRFsrRR] = 0.0;  // right foot off
    const Cop cop = ComputeCop(*model, data, base, fsr);
    ASSERT_TRUE(cop.valid);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (int f = 0; f < kNumFsrs; ++f) {
      const Side s = model->FsrSide(static_cast<FsrId>(f));
      sum += fsr[f] * (FootPose_W(data, s, base) * model->FsrPosition_A(static_cast<FsrId>(f)));
      total += fsr[f];
    }
    EXPECT_LE((cop.p_W - sum / total).norm(), 1e-12);
    EXPECT_NEAR(cop.force_N, total, 1e-12);
    EXPECT_EQ(cop.feet[Index(Side::kRight)].valid, trial % 5 != 0);
    // Each foot's CoP lies on its own sole rectangle (FSRs are under the sole).
    for (Side s : {Side::kLeft, Side::kRight}) {
      if (!cop.feet[Index(s)].valid) continue;
      const Eigen::Vector3d& p = cop.feet[Index(s)].p_A;
      const SoleRectangle& sole = model->Sole(s);
      EXPECT_LE(std::abs(p.x() - sole.center_A.x()), sole.half_size.x());
      EXPECT_LE(std::abs(p.y() - sole.center_A.y()), sole.half_size.y());
    }
  }
  FsrForces light{};
  light[kLFsrFL] = 0.5;  // below min_foot_force_N
  UpdateKinematics(*model, data, model->StandJoints_rad());
  EXPECT_FALSE(ComputeCop(*model, data, BasePose{}, light).valid);
}

TEST(SupportPolygonTest, StandOnTwoFeetAndOnOne) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  BalanceInput in;
  in.q_rad = model->StandJoints_rad();
  in.base = StandBase(*model);
  BalanceState out;
  ComputeBalanceState(*model, data, in, {}, out);
  // The stand keyframe has both soles flat on z = 0 (geometric contact without FSRs).
  EXPECT_TRUE(out.foot_in_contact[0]);
  EXPECT_TRUE(out.foot_in_contact[1]);
  EXPECT_FALSE(out.has_cop);
  ASSERT_EQ(out.support_polygon_W.size(), 4);  // two parallel soles: one rectangle
  const SoleRectangle& sole = model->Sole(Side::kLeft);
  const double sole_area = 4 * sole.half_size.x() * sole.half_size.y();
  EXPECT_GT(out.support_polygon_W.Area_m2(), 2 * sole_area);
  EXPECT_TRUE(out.support_polygon_W.Contains(out.p_W_com.head<2>(), 0.02));
  // FSRs: only the left foot loaded → the left sole rectangle, the CoP on it.
  in.has_fsr = true;
  in.fsr_N = {5, 5, 5, 5, 0, 0, 0, 0};
  ComputeBalanceState(*model, data, in, {}, out);
  EXPECT_TRUE(out.has_cop);
  EXPECT_TRUE(out.foot_in_contact[0]);
  EXPECT_FALSE(out.foot_in_contact[1]);
  EXPECT_NEAR(out.support_polygon_W.Area_m2(), sole_area, 1e-12);
  EXPECT_TRUE(out.support_polygon_W.Contains(out.p_W_cop.head<2>()));
  // Given contact points win over the soles.
  const std::array<Eigen::Vector2d, 3> contacts = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0),
                                                   Eigen::Vector2d(0, 1)};
  in.contact_points_W = contacts;
  ComputeBalanceState(*model, data, in, {}, out);
  EXPECT_NEAR(out.support_polygon_W.Area_m2(), 0.5, 1e-15);
}

TEST(CapturePointTest, BalanceStateCaptureUsesTheComVelocity) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  BalanceInput in;
  in.q_rad = model->StandJoints_rad();
  in.base = StandBase(*model);
  in.has_velocity = true;
  in.v_W_torso = Eigen::Vector3d(0.3, -0.1, 0.0);
  BalanceState out;
  ComputeBalanceState(*model, data, in, {}, out);
  EXPECT_LE((out.v_W_com - in.v_W_torso).norm(), 1e-15);  // pure translation
  const double omega = std::sqrt(9.81 / out.p_W_com.z());
  EXPECT_NEAR(out.omega_1_s, omega, 1e-12);
  EXPECT_LE((out.capture_point_W - (out.p_W_com.head<2>() + in.v_W_torso.head<2>() / omega)).norm(),
            1e-12);
}

}  // namespace
}  // namespace safefall
