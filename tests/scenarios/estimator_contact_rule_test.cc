// The nao_hardware estimator's contact feature from the FSRs (the paper's edge/vertex rule, §IV-B)
// against the true contacts of the simulation, on the real model at 30 Hz with the profile's
// sensor noise and its curved sole: pushes from eight headings topple the standing robot over an
// edge or a corner of a sole. Truth: the anchor foot's MuJoCo contacts carrying > 1 N, each at the
// nearest corner of the box the estimator assumes (one corner = vertex, two adjacent = edge, four
// = flat). Compared on every tick from the push
// until 40° of lean where the truth is one of those.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "controller/estimation/imu_fsr_estimator.h"
#include "controller/heading.h"
#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/sim_robot.h"

namespace safefall {
namespace {

// The true contact feature of one sole (fsr_contact.h numbering), or kContactFeatureUnknown.
int TrueContactFeature(const mjModel* m, const mjData* d, int sole_geom,
                       const SoleRectangle& sole) {
  const int body = m->geom_bodyid[sole_geom];
  std::set<int> corners;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (m->geom_bodyid[con.geom1] != body && m->geom_bodyid[con.geom2] != body) continue;
    mjtNum wrench[6];
    mj_contactForce(m, d, c, wrench);
    if (wrench[0] <= 1.0) continue;
    // The contact point in the ankle frame A (the sole geom's body).
    Eigen::Vector3d p_W(con.pos[0], con.pos[1], con.pos[2]);
    Eigen::Vector3d p_B(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
    Eigen::Matrix3d R_W_B;
    for (int i = 0; i < 9; ++i) R_W_B(i / 3, i % 3) = d->xmat[9 * body + i];
    const Eigen::Vector3d p_A = R_W_B.transpose() * (p_W - p_B);
    int nearest = 0;
    for (int i = 1; i < 4; ++i) {
      if ((p_A - sole.corners_A[i]).head<2>().norm() <
          (p_A - sole.corners_A[nearest]).head<2>().norm()) {
        nearest = i;
      }
    }
    corners.insert(nearest);
  }
  if (corners.size() == 4) return kContactFeatureFlat;
  if (corners.size() == 1) return *corners.begin();
  if (corners.size() != 2) return kContactFeatureUnknown;
  const int a = *corners.begin(), b = *corners.rbegin();
  if (b - a == 1) return 4 + a;
  if (a == 0 && b == 3) return 7;
  return kContactFeatureUnknown;
}

struct Agreement {
  int ticks = 0;   // compared ticks
  int agreed = 0;  // the estimator's feature was the true one
};

Agreement RunFall(double push_heading_deg, std::uint64_t seed, bool contact_from_fsr) {
  Agreement out;
  std::string error;
  const Profile hw = Profile::NaoHardware();  // on its curved sole
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error, hw.foot_shape);
  EXPECT_TRUE(scene) << error;
  if (!scene) return out;
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  SimRobot robot(world, hw, seed);
  auto load = RobotModel::Load(std::string(DefaultModelDir()) + "/nao.xml");
  EXPECT_TRUE(load) << load.error;
  if (!load) return out;
  ImuFsrEstimatorConfig config;
  config.contact_from_fsr = contact_from_fsr;
  ImuFsrEstimator estimator(load.model, config);
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const std::array<int, 2> sole_geom = {mj_name2id(m, mjOBJ_GEOM, "l_sole"),
                                        mj_name2id(m, mjOBJ_GEOM, "r_sole")};
  JointCommand hold;
  for (int j = 0; j < kNumJoints; ++j) hold.q_target_rad[j] = d->qpos[scene->joint_qpos[j]];
  robot.Reset(seed, hold.q_target_rad);
  SensorFrame s;
  RobotState est;
  (void)robot.ReadSensors(s);  // the simulated robot is always read
  estimator.Reset(s, nullptr, est);
  const int steps = static_cast<int>(std::lround(hw.control_period_s / world.timestep_s()));
  const double force_N = 14.0;
  const Eigen::Vector2d direction = DirectionFromHeadingDeg(push_heading_deg);  // API heading
  world.StartPush(scene->torso_body,
                  Eigen::Vector3d(force_N * direction.x(), force_N * direction.y(), 0.0),
                  Eigen::Vector3d(d->xipos + 3 * scene->torso_body), 1.0);
  for (int k = 0; k < 90 && est.lean_rad < 40.0 * M_PI / 180.0; ++k) {
    (void)robot.ReadSensors(s);  // the simulated robot is always read
    estimator.Update(s, nullptr, est);
    const int side = estimator.anchor_side();
    const Side sole_side = side == 0 ? Side::kLeft : Side::kRight;
    const int truth = TrueContactFeature(m, d, sole_geom[side], load.model->Sole(sole_side));
    if (truth != kContactFeatureUnknown) {
      ++out.ticks;
      if (estimator.contact_feature() == truth) ++out.agreed;
    }
    robot.WriteCommand(hold);
    for (int i = 0; i < steps; ++i) {
      robot.ApplyDueCommands();
      EXPECT_TRUE(world.Step());
    }
  }
  return out;
}

// The paper's FSR rule finds the true contact feature on at least 90 % of the ticks, and more
// often than the sole's lowest points in the noisy IMU attitude (measured: see the output).
TEST(EstimatorContactRule, TheFsrRuleFindsTheTrueEdgeOrVertex) {
  Agreement fsr, geometry;
  for (double heading : {0.0, 45.0, 90.0, 135.0, 180.0, -135.0, -90.0, -45.0}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const Agreement a = RunFall(heading, seed, true), b = RunFall(heading, seed, false);
      std::printf("push %6.1f deg seed %d: FSR rule %d/%d, geometry %d/%d\n", heading,
                  static_cast<int>(seed), a.agreed, a.ticks, b.agreed, b.ticks);
      fsr.ticks += a.ticks;
      fsr.agreed += a.agreed;
      geometry.ticks += b.ticks;
      geometry.agreed += b.agreed;
    }
  }
  ASSERT_GT(fsr.ticks, 100);
  const double fsr_rate = static_cast<double>(fsr.agreed) / fsr.ticks;
  const double geometry_rate = static_cast<double>(geometry.agreed) / geometry.ticks;
  std::printf("agreement with the true contact feature: FSR rule %.3f, geometry %.3f\n", fsr_rate,
              geometry_rate);
  EXPECT_GE(fsr_rate, 0.9);
  EXPECT_GT(fsr_rate, geometry_rate);
}

}  // namespace
}  // namespace safefall
