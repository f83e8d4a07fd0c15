// The scene's preallocated contact and constraint buffers (models/nao/scene.xml <size nconmax
// njmax>) against what falls really use. MuJoCo 2.2.2 sizes its mjData stack from njmax
// (quadratically), and mj_resetData clears it per trial, so the sizes are kept small — this test
// keeps them honest: the hardest falls we can think of, robot then left lying among objects, use
// at most half of each capacity (a step beyond a capacity is a MuJoCo warning: divergence).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "server/sim/simulation.h"
#include "server/sim/sweep.h"

namespace safefall {
namespace {

TEST(ContactLoad, HardFallsAmongObjectsUseAtMostHalfTheSceneBuffers) {
  SimulationOptions options;
  // A ring of objects around the robot, near enough that every fall lands on or among them.
  for (int k = 0; k < 6; ++k) {
    const double a = 1.0472 * k;
    options.objects.push_back(
        {"obj" + std::to_string(k), 0.3 * std::cos(a), 0.3 * std::sin(a), 0.08, 0.35, 1.0});
  }
  std::string error;
  auto sim = Simulation::Create(options, &error);
  ASSERT_TRUE(sim) << error;
  Simulation::ContactLoad worst;
  int trials = 0;
  for (const char* strategy : {"none", "lift_right", "step_left+is", "auto"}) {
    SweepStrategy s;
    ASSERT_TRUE(SweepStrategy::Parse(strategy, &s));
    FallControllerConfig config;
    config.support_action = s.action;
    config.inertia_shaping = s.inertia_shaping;
    ApiError err;
    ASSERT_TRUE(sim->SetController(config, &err)) << err.message;
    for (const char* pose : {"stand", "single_support_left"}) {
      for (double heading = -180.0; heading < 180.0; heading += 90.0) {
        ASSERT_TRUE(sim->Reset(pose, 1, &err)) << err.message;
        PushSpec push;
        push.heading_deg = heading + 30.0;
        push.force_N = 40.0;
        push.duration_s = 0.3;
        ASSERT_GT(sim->Push(push, &err), 0) << err.message;
        // The fall, then 1.5 s lying on the floor / the objects (most contacts).
        const double end_s = sim->time_s() + 3.0;
        while (sim->time_s() < end_s) ASSERT_TRUE(sim->StepControl()) << strategy << " " << heading;
        const Simulation::ContactLoad load = sim->contact_load();
        worst.peak_contacts = std::max(worst.peak_contacts, load.peak_contacts);
        worst.peak_constraints = std::max(worst.peak_constraints, load.peak_constraints);
        worst.contact_capacity = load.contact_capacity;
        worst.constraint_capacity = load.constraint_capacity;
        ++trials;
      }
    }
  }
  std::cout << trials << " falls: peak contacts " << worst.peak_contacts << " of "
            << worst.contact_capacity << ", peak constraint rows " << worst.peak_constraints
            << " of " << worst.constraint_capacity << "\n";
  // The robot did lie on the floor (the test can see contacts). ≥ 8: since `auto` also steps and
  // shapes away from the objects (issue 15) its falls no longer pile onto the ring; the peak over
  // the 32 falls is now 8 (the check was > 8 before).
  EXPECT_GE(worst.peak_contacts, 8);
  EXPECT_LE(2 * worst.peak_contacts, worst.contact_capacity);
  EXPECT_LE(2 * worst.peak_constraints, worst.constraint_capacity);
}

}  // namespace
}  // namespace safefall
