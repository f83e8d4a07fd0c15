// The IMU + FSR estimator without a yaw sensor (the NAO's attitude filter gives roll and pitch
// only) through the paper's lift-right fall in the simulator, at the fake NAO's 12 ms cycle with
// the robot's noise: the robot turns ≈ 55-70° while it falls (its stance foot pivots ≈ 47-59° on
// a sole corner), yet the estimated CoM displacement — in the frame the estimator tracks from the
// gyro and the flat loaded foot (gyro_yaw.h) — points where the true one does, within 5°, for
// several noise seeds, on the robot's curved sole (measured 1.3–3.6°; 0.6–1.7° on the box sole
// the estimator assumes: a corner pivot on the rounded toe is not where it puts it). A yaw-free
// estimate pointed 40° off (61.6° against 19.9°).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "controller/fall/fall_controller.h"
#include "controller/heading.h"
#include "server/backend/control_loop.h"
#include "server/common/build_paths.h"
#include "server/sim/mujoco_witness.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/sim_robot.h"
#include "tests/nao/lift_right_push.h"

namespace safefall {
namespace {

struct Headings {
  double truth_deg = NAN, estimate_deg = NAN, true_yaw_deg = NAN;
};

Headings LiftRightFall(std::uint64_t seed) {
  const TrialRequest request = testing::LiftRightRequest();  // 12 ms, no yaw sensor, noise
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error, request.profile.foot_shape);
  EXPECT_TRUE(scene) << error;
  if (!scene) return {};
  MujocoWorld world(scene);
  SimRobot robot(world, request.profile, seed);
  auto controller = FallController::Create(std::string(DefaultModelDir()) + "/nao.xml", &error,
                                           EstimatorKind::kImuFsr);
  EXPECT_TRUE(controller) << error;
  if (!controller) return {};
  FallControllerConfig config = request.controller;
  config.enabled = true;
  controller->SetConfig(config);
  ControlLoop loop(robot, *controller);
  loop.SetReleasePush([&world] { world.EndPush(); });
  world.ResetToKeyframe(scene->KeyframeOf(request.pose));
  const mjData* d = world.data();
  JointVector q{};
  for (int j = 0; j < kNumJoints; ++j) {
    q[j] = scene->actuator[j] >= 0 ? d->ctrl[scene->actuator[j]] : d->qpos[scene->joint_qpos[j]];
  }
  q[kRHipYawPitch] = q[kLHipYawPitch];
  robot.Reset(seed, q);
  loop.Reset(q);
  const int steps = static_cast<int>(std::lround(request.profile.control_period_s / 0.001));
  Eigen::Vector3d p_W_com_start = Eigen::Vector3d::Zero();
  bool pushed = false;
  for (int k = 0; k < 1000 && !loop.TrialFinished(); ++k) {  // 12 s at most
    if (!pushed && world.time_s() + 1e-9 >= request.push_delay_s) {
      const Eigen::Vector2d dir = DirectionFromHeadingDeg(request.push.heading_deg);
      world.StartPush(scene->torso_body,
                      request.push.force_N * Eigen::Vector3d(dir.x(), dir.y(), 0),
                      Eigen::Vector3d(d->xipos + 3 * scene->torso_body), request.push.duration_s);
      loop.StartTrial(MujocoWitness(world), request, TrialRecorderConfig{});
      p_W_com_start = controller->state().p_W_com;
      pushed = true;
    }
    (void)loop.Control();  // the simulated robot is always read
    for (int i = 0; i < steps; ++i) {
      robot.ApplyDueCommands();
      EXPECT_TRUE(world.Step());
    }
    loop.Record(MujocoWitness(world), world.push().active);
  }
  Headings h;
  const std::optional<TrialResult> truth = loop.TakeFinishedTrial();
  EXPECT_TRUE(truth && truth->fell && truth->fall_heading_deg);
  if (!truth || !truth->fall_heading_deg) return h;
  h.truth_deg = *truth->fall_heading_deg;
  // The estimate of the last tick, which read the robot one cycle before the truth's end.
  const Eigen::Vector3d d_W = controller->state().p_W_com - p_W_com_start;
  h.estimate_deg = HeadingDegFromVector(d_W.head<2>());
  const double* R = d->xmat + 9 * scene->torso_body;
  h.true_yaw_deg = std::atan2(R[3], R[0]) * kDegPerRad;
  return h;
}

TEST(EstimatorYaw, TheLiftRightFallIsEstimatedInTheInitialFeetFrame) {
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const Headings h = LiftRightFall(seed);
    std::printf("seed %d: true fall %.1f deg, estimated %.1f deg, torso yaw at the end %.1f deg\n",
                static_cast<int>(seed), h.truth_deg, h.estimate_deg, h.true_yaw_deg);
    EXPECT_GT(std::abs(h.true_yaw_deg), 40.0) << "the fall no longer pivots: a weaker test";
    EXPECT_LE(HeadingDistanceDeg(h.estimate_deg, h.truth_deg), 5.0) << "seed " << seed;
  }
}

}  // namespace
}  // namespace safefall
