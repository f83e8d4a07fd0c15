// RobotModel: what it extracts from the MJCF, and that it fails loudly on a malformed one.
#include "controller/solver/robot_model.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <set>

#include "solver_test_util.h"
#include "support/mujoco_fixture.h"

namespace safefall {
namespace {

using testing::LoadOrFail;
using testing::MiniNaoXml;
using testing::NaoModelPath;

TEST(RobotModelTest, NaoChainsCoordinatesAndCoupling) {
  auto model = LoadOrFail(RobotModel::Load(NaoModelPath()));
  ASSERT_TRUE(model);
  EXPECT_EQ(model->SixDofLeg(), Side::kRight);
  EXPECT_EQ(model->Coupling().master, kLHipYawPitch);
  EXPECT_EQ(model->Coupling().slave, kRHipYawPitch);
  // Coordinates: every joint but the slave exactly once; the shared coordinate first.
  std::set<int> seen;
  for (JointId j : model->CoordJoints()) seen.insert(j);
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kNumCoords));
  EXPECT_EQ(seen.count(kRHipYawPitch), 0u);
  EXPECT_EQ(model->CoordJoints()[0], kLHipYawPitch);
  EXPECT_EQ(model->CoordOfJoint(kRHipYawPitch), 0);
  EXPECT_EQ(model->CoordOfJoint(kLHipYawPitch), 0);
  // Paper Eq. 3: θ = [θ_R (6); θ_L (5)].
  EXPECT_EQ(model->CoordJoints()[1], kRHipRoll);
  EXPECT_EQ(model->CoordJoints()[5], kRAnkleRoll);
  EXPECT_EQ(model->CoordJoints()[6], kLHipRoll);
  EXPECT_EQ(model->CoordJoints()[10], kLAnkleRoll);
  for (Side s : {Side::kLeft, Side::kRight}) {
    EXPECT_EQ(model->LegCoords(s)[0], 0);
    for (JointId j : model->LegJoints(s)) EXPECT_TRUE(model->JointMovesFoot(j, s));
    for (JointId j : model->LegJoints(OtherSide(s))) EXPECT_FALSE(model->JointMovesFoot(j, s));
    for (JointId j : model->ArmJoints(s)) EXPECT_FALSE(model->JointMovesFoot(j, s));
  }
  EXPECT_NEAR(model->TotalMass_kg(), 5.30535, 1e-4);  // SOURCES.md *Mass properties*: V5 sum
}

TEST(RobotModelTest, NaoSixDofLegCanBeTheLeft) {
  RobotModelConfig config;
  config.six_dof_leg = Side::kLeft;
  auto model = LoadOrFail(RobotModel::Load(NaoModelPath(), config));
  ASSERT_TRUE(model);
  EXPECT_EQ(model->CoordJoints()[1], kLHipRoll);
  EXPECT_EQ(model->CoordJoints()[6], kRHipRoll);
  EXPECT_EQ(model->LegCoords(Side::kRight)[1], 6);
}

TEST(RobotModelTest, NaoSolesFsrsAndLimitsComeFromTheMjcf) {
  auto model = LoadOrFail(RobotModel::Load(NaoModelPath()));
  ASSERT_TRUE(model);
  // Independently: read the geoms/sites straight from a compiled copy of the same file.
  testing::MjModelPtr m = testing::LoadModelOrDie(NaoModelPath());
  for (Side s : {Side::kLeft, Side::kRight}) {
    const char* name = s == Side::kLeft ? "l_sole" : "r_sole";
    const int g = mj_name2id(m.get(), mjOBJ_GEOM, name);
    ASSERT_GE(g, 0);
    const SoleRectangle& sole = model->Sole(s);
    EXPECT_NEAR(sole.center_A.x(), m->geom_pos[3 * g], 1e-12);
    EXPECT_NEAR(sole.center_A.y(), m->geom_pos[3 * g + 1], 1e-12);
    EXPECT_NEAR(sole.half_size.x(), m->geom_size[3 * g], 1e-12);
    EXPECT_NEAR(sole.half_size.y(), m->geom_size[3 * g + 1], 1e-12);
    EXPECT_NEAR(sole.bottom_z_A, -0.04519, 1e-9);  // FootHeight (SOURCES.md *Kinematics*)
    // Corners counter-clockwise seen from above.
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d e1 = sole.corners_A[(i + 1) % 4] - sole.corners_A[i];
      const Eigen::Vector3d e2 = sole.corners_A[(i + 2) % 4] - sole.corners_A[(i + 1) % 4];
      EXPECT_GT(e1.cross(e2).z(), 0.0);
    }
  }
  for (int f = 0; f < kNumFsrs; ++f) {
    const int site = mj_name2id(m.get(), mjOBJ_SITE, std::string(kFsrNames[f]).c_str());
    ASSERT_GE(site, 0);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(model->FsrPosition_A(static_cast<FsrId>(f))[i], m->site_pos[3 * site + i], 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(model->Limit(kLHipYawPitch).speed_rad_s, 4.32);  // SOURCES.md *Actuators*
  EXPECT_DOUBLE_EQ(model->Limit(kRKneePitch).speed_rad_s, 6.64);
  EXPECT_DOUBLE_EQ(model->Limit(kLWristYaw).speed_rad_s, 17.38);
  EXPECT_DOUBLE_EQ(model->Limit(kHeadPitch).speed_rad_s, 6.47);
  for (int j = 0; j < kNumJoints; ++j) {
    const int id = mj_name2id(m.get(), mjOBJ_JOINT, std::string(kJointNames[j]).c_str());
    EXPECT_DOUBLE_EQ(model->Limit(static_cast<JointId>(j)).lower_rad, m->jnt_range[2 * id]);
    EXPECT_DOUBLE_EQ(model->Limit(static_cast<JointId>(j)).upper_rad, m->jnt_range[2 * id + 1]);
    EXPECT_GT(model->Limit(static_cast<JointId>(j)).torque_Nm, 0.0) << kJointNames[j];
  }
  // The slave has no actuator: it inherits the master's torque.
  EXPECT_DOUBLE_EQ(model->Limit(kRHipYawPitch).torque_Nm, model->Limit(kLHipYawPitch).torque_Nm);
  ASSERT_TRUE(model->HasStandPose());
  EXPECT_DOUBLE_EQ(model->StandJoints_rad()[kLHipYawPitch],
                   model->StandJoints_rad()[kRHipYawPitch]);
}

TEST(RobotModelTest, CoordinatesRoundTripAndClamp) {
  auto model = LoadOrFail(RobotModel::LoadFromString(MiniNaoXml()));
  ASSERT_TRUE(model);
  CoordVector x;
  for (int k = 0; k < kNumCoords; ++k) x[k] = 0.01 * (k + 1);
  JointVector q{};
  JointsFromCoords(*model, x, q);
  EXPECT_EQ(q[kRHipYawPitch], q[kLHipYawPitch]);
  EXPECT_EQ(CoordsFromJoints(*model, q), x);
  q[kLKneePitch] = 10.0;
  q[kLHipYawPitch] = -10.0;
  ClampToLimits(*model, q);
  EXPECT_DOUBLE_EQ(q[kLKneePitch], model->Limit(kLKneePitch).upper_rad);
  EXPECT_DOUBLE_EQ(q[kLHipYawPitch], model->CoordLower_rad(0));
  EXPECT_DOUBLE_EQ(q[kRHipYawPitch], q[kLHipYawPitch]);
}

TEST(RobotModelTest, FailsLoudlyOnMalformedModels) {
  {
    const RobotModelLoad load = RobotModel::Load("/nonexistent/robot.xml");
    EXPECT_FALSE(load);
    EXPECT_NE(load.error.find("/nonexistent/robot.xml"), std::string::npos) << load.error;
  }
  {
    std::string xml = MiniNaoXml();
    xml.replace(xml.find("name=\"LKneePitch\""), 17, "name=\"LKnee\"");
    const RobotModelLoad load = RobotModel::LoadFromString(xml);
    EXPECT_FALSE(load);
    EXPECT_NE(load.error.find("LKneePitch"), std::string::npos) << load.error;
  }
  {
    std::string xml = MiniNaoXml();
    xml.replace(xml.find("name=\"r_sole\""), 13, "name=\"r_foot\"");
    const RobotModelLoad load = RobotModel::LoadFromString(xml);
    EXPECT_FALSE(load);
    EXPECT_NE(load.error.find("r_sole"), std::string::npos) << load.error;
  }
  {
    std::string xml = MiniNaoXml();
    xml.replace(xml.find("polycoef=\"0 1 0 0 0\""), 20, "polycoef=\"0 -1 0 0 0\"");
    const RobotModelLoad load = RobotModel::LoadFromString(xml);
    EXPECT_FALSE(load);
    EXPECT_NE(load.error.find("equality"), std::string::npos) << load.error;
  }
  {
    const RobotModelLoad load = RobotModel::LoadFromString("<mujoco><worldbody></mujoco>");
    EXPECT_FALSE(load);
    EXPECT_FALSE(load.error.empty());
  }
}

}  // namespace
}  // namespace safefall
