// Proof that FallController::Update never touches the heap per tick (issue 7, docs/performance.md):
// this test binary (fall_tests) replaces the global operator new/delete and interposes
// malloc/calloc/ realloc/aligned allocation (glibc __libc_* entry points, so MuJoCo's C allocations
// would be seen too: the positive control counts those of FallController::Create) with counting
// forwarders. Counted: N ticks of a standing robot (balancing: estimate + detect), and the ticks of
// the acting phase of a lift + inertia-shaping fall (swing-leg IK + J_I shaping) on a kinematic
// fake tilt (no physics), and the one trigger tick (prediction and planning, no avoid-objects).
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "controller/fall/fall_controller.h"
#include "controller/solver/robot_model.h"
#include "tests/controller/fall/fall_test_util.h"
#include "tests/support/counting_allocator.h"

namespace safefall {
namespace {

const std::string& kNao = testing::kNaoModelPath;

using testing::CountingScope;

TEST(FallControllerNoAllocation, CounterSeesNewAndMalloc) {  // the hooks are live: can fail
  EXPECT_GE(testing::CountProbeAllocations(), 3);  // the vector object, its buffer, the malloc
  std::string error;
  long creating = 0;
  {
    CountingScope scope;
    auto c = FallController::Create(kNao, &error);  // MuJoCo compile + mj_makeData: allocates
    creating = scope.Count();
    ASSERT_TRUE(c) << error;
  }
  EXPECT_GE(creating, 1);
}

TEST(FallControllerNoAllocation, StandingTicksDoNotAllocate) {
  SensorFrame s;
  GroundTruth t;
  auto c = testing::StandingController(s, t);
  ASSERT_TRUE(c);
  JointCommand cmd;
  constexpr int kTicks = 1000;
  long allocations = 0;
  {
    CountingScope scope;
    for (int i = 1; i <= kTicks; ++i) {
      s.time_s = 0.001 * i;
      s.q_rad[kHeadYaw] = 1e-4 * (i % 7);  // inputs change every tick (no cached shortcut)
      c->Update(s, &t, cmd);
    }
    allocations = scope.Count();
  }
  EXPECT_EQ(c->status().phase, FallPhase::kBalancing);
  EXPECT_EQ(allocations, 0) << "over " << kTicks << " standing ticks";
  // The IMU + FSR estimator (no ground truth, the nao_hardware profile's) as well.
  c->SetEstimator(MakeEstimator(EstimatorKind::kImuFsr, c->model()));
  c->Reset(s, nullptr, s.q_rad);
  long fallback = 0;
  {
    CountingScope scope;
    for (int i = kTicks + 1; i <= 2 * kTicks; ++i) {
      s.time_s = 0.001 * i;
      c->Update(s, nullptr, cmd);
    }
    fallback = scope.Count();
  }
  EXPECT_EQ(fallback, 0) << "over " << kTicks << " ticks without ground truth";
}

// `inertia_shaping`: the lift with the CoM shift and the inertia task; without it, the plain lift
// and its reaction (SwingLegTask::LiftMotion on the trigger tick).
class FallControllerNoAllocationLift : public ::testing::TestWithParam<bool> {};
INSTANTIATE_TEST_SUITE_P(ShapingOrNot, FallControllerNoAllocationLift, ::testing::Bool());

TEST_P(FallControllerNoAllocationLift, ActingTicksOfLiftDoNotAllocate) {
  FallControllerConfig config;
  config.support_action = SupportAction::kLiftRight;
  config.inertia_shaping = GetParam();
  config.target_heading_deg = 90.0;
  SensorFrame s;
  GroundTruth t;
  auto c = testing::StandingController(s, t, config);
  ASSERT_TRUE(c);
  JointCommand cmd;
  // Tilt the torso (kinematic fake, no physics) forward past the lean threshold, then on.
  long acting_allocations = 0, acting_ticks = 0, trigger_allocations = 0;
  for (int i = 1; i < 600 && c->status().phase != FallPhase::kFallen; ++i) {
    const double lean = 0.45 * (i / 400.0) * (i / 400.0);  // rad, past the 20° trigger
    s.time_s = 0.001 * i;
    t.R_W_torso = Eigen::Quaterniond(Eigen::AngleAxisd(lean, Eigen::Vector3d::UnitY()));
    t.omega_W_torso = Eigen::Vector3d(0, 0.9 * i / 400.0 / 0.4, 0);
    for (int f = 0; f < kNumFsrs; ++f) s.fsr_N[f] = (f % 4) < 2 ? 13.0 : 0.0;  // front FSRs
    if (c->status().phase == FallPhase::kActing) s.q_rad = cmd.q_target_rad;   // ideal servos
    const FallPhase before = c->status().phase;
    CountingScope scope;
    c->Update(s, &t, cmd);
    const long n = scope.Count();
    if (before == FallPhase::kBalancing && c->status().phase != FallPhase::kBalancing) {
      trigger_allocations = n;
    } else if (before == FallPhase::kActing || c->status().phase == FallPhase::kActing) {
      acting_allocations += n;
      ++acting_ticks;
    }
  }
  EXPECT_GE(acting_ticks, 10) << "the lift must run for a while";
  EXPECT_EQ(acting_allocations, 0) << "over " << acting_ticks << " acting ticks";
  EXPECT_EQ(trigger_allocations, 0) << "the trigger tick (predict + plan)";
  RecordProperty("trigger_tick_allocations", static_cast<int>(trigger_allocations));
}

}  // namespace
}  // namespace safefall
