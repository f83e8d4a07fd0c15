// Proof that the per-tick solver calls never touch the heap (docs/performance.md): this test binary
// replaces the global operator new/delete and interposes malloc/calloc/realloc/aligned allocation
// (glibc
// __libc_* entry points, so MuJoCo's C allocations are seen too) with counting forwarders.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <random>
#include <vector>

#include "controller/solver/balance_state.h"
#include "controller/solver/inertia.h"
#include "controller/solver/inverse_kinematics.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/support.h"
#include "controller/solver/support_polygon.h"
#include "solver_test_util.h"
#include "tests/support/counting_allocator.h"

namespace safefall {
namespace {

using safefall::testing::CountingScope;

TEST(SolverNoAllocationTest, CounterSeesNewAndMalloc) {  // the hooks are live: this test can fail
  EXPECT_GE(testing::CountProbeAllocations(), 3);  // the vector object, its buffer, the malloc
  // MuJoCo's own C allocations (mj_loadXML → mju_malloc) are seen as well. (SolverData no
  // longer holds an mjData; the model compile in RobotModel::Load is MuJoCo's allocation.)
  long mujoco = 0;
  {
    CountingScope scope;
    auto model = testing::LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
    mujoco = scope.Count();
    ASSERT_TRUE(model);
  }
  EXPECT_GE(mujoco, 1);
}

TEST(SolverNoAllocationTest, PerTickCallsDoNotAllocate) {
  auto model = testing::LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);  // allocation happens here, once
  std::mt19937 rng(51);
  const JointVector q_random = testing::RandomJoints(*model, rng);
  const BasePose base = testing::RandomBase(rng);
  JointVector qdot{};
  qdot.fill(0.1);
  FsrForces fsr{};
  fsr.fill(3.0);
  std::array<Eigen::Vector2d, 30> contacts;
  for (std::size_t i = 0; i < contacts.size(); ++i)
    contacts[i] = Eigen::Vector2d(std::cos(i), std::sin(2.0 * i));
  UpdateKinematics(*model, data, model->StandJoints_rad());
  InverseKinematicsTarget target;
  target.stance = Side::kLeft;
  target.X_S_swing = SwingInStance(data, Side::kLeft);
  target.X_S_swing.translation() += Eigen::Vector3d(0.05, -0.03, 0.0);
  target.X_S_torso = TorsoInFoot(data, Side::kLeft);
  const InverseKinematicsConfig ik_config;
  BalanceInput in;
  in.q_rad = q_random;
  in.base = base;
  in.has_velocity = true;
  in.qdot_rad_s = qdot;
  in.has_fsr = true;
  in.fsr_N = fsr;
  BalanceState out;
  double sink = 0.0;

  for (int pass = 0; pass < 2; ++pass) {  // pass 0 warms up lazily initialised library state
    CountingScope scope;
    UpdateKinematics(*model, data, q_random);
    sink += ComputeLegJacobian(*model, data, Side::kLeft).sum();
    sink += ComputeLegJacobian(*model, data, Side::kRight).sum();
    sink += ComputeFootToFootJacobian(*model, data).sum();
    for (Root root : {Root::kTorso, Root::kLeftFoot, Root::kRightFoot}) {
      sink += ComputeComJacobian(*model, data, root).sum();
      sink +=
          RotateInertiaJacobian(base.R_W_torso, ComputeInertiaJacobian(*model, data, root)).sum();
    }
    sink +=
        ComVelocity_W(*model, data, base, Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones(), qdot)
            .sum();
    sink += InertiaAboutPoint(CentroidalInertia_T(data), data.mass_kg, Com_T(data),
                              Eigen::Vector3d::Zero())
                .sum();
    sink += ComputeCop(*model, data, base, fsr).p_W.sum();
    sink += CapturePoint_W(Com_W(data, base), Eigen::Vector3d::Ones(), 0.0).sum();
    const SupportPolygon feet = SupportPolygonFromFeet_W(*model, data, base, {true, true});
    sink += feet.SignedDistance(Eigen::Vector2d::Zero());
    sink += feet.LeadingEdge(feet.Centroid(), Eigen::Vector2d(1, 1)).point.sum();
    SupportPolygon hull;
    sink += hull.SetConvexHull(contacts) ? hull.Area_m2() : 0.0;
    JointVector q = model->StandJoints_rad();
    UpdateKinematics(*model, data, q);
    sink += InverseKinematicsStep(*model, data, target, ik_config, q).sum();
    q = model->StandJoints_rad();
    const InverseKinematicsResult r = SolveInverseKinematics(*model, data, target, ik_config, q);
    sink += r.iterations;
    ComputeBalanceState(*model, data, in, {}, out);
    in.contact_points_W = contacts;
    ComputeBalanceState(*model, data, in, {}, out);
    in.contact_points_W = {};
    sink += out.capture_point_W.sum();
    const long count = scope.Count();
    if (pass == 0) std::cout << "allocations in the warm-up pass: " << count << "\n";
    if (pass == 1) {
      EXPECT_EQ(count, 0) << "heap allocations in the per-tick solver calls";
    }
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace safefall
