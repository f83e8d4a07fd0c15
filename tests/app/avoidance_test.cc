// Avoidance benchmark: seeded and shard-independent cases, merging-free determinism, and a quick
// run with a stated floor (the full figures are in docs/controller.md).
#include "server/sim/avoidance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>

#include "controller/heading.h"
#include "server/common/build_paths.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

TEST(Avoidance, CasesAreSeededAndShardIndependent) {
  AvoidanceSpec spec;
  spec.cases = 23;
  const auto all = PlanAvoidance(spec);
  ASSERT_EQ(all.size(), 23u);
  std::set<int> seen;
  for (int shard = 0; shard < 3; ++shard) {
    for (const AvoidanceCase& c : PlanAvoidance(spec, shard, 3)) {
      EXPECT_TRUE(seen.insert(c.index).second);
      EXPECT_EQ(c.request.push.heading_deg, all[c.index].request.push.heading_deg);
      EXPECT_EQ(c.request.push.force_N, all[c.index].request.push.force_N);
    }
  }
  EXPECT_EQ(seen.size(), all.size());
  for (const AvoidanceCase& c : all) {
    EXPECT_GE(c.request.push.force_N, spec.min_force_N);
    EXPECT_LE(c.request.push.force_N, spec.max_force_N);
    ASSERT_TRUE(c.request.push.height_m);
    EXPECT_GE(*c.request.push.height_m, spec.min_height_m);
    EXPECT_LE(*c.request.push.height_m, spec.max_height_m);
    EXPECT_TRUE(c.request.push.release_on_trigger);
  }
  spec.seed = 2;
  EXPECT_NE(PlanAvoidance(spec)[0].request.push.heading_deg, all[0].request.push.heading_deg);
}

TEST(Avoidance, ClearanceOfTheFallenBody) {
  AvoidanceSpec spec;
  ObjectSpec o;
  o.x_m = 0.4;
  o.radius_m = 0.05;
  const std::vector<ObjectSpec> objects = {o};
  EXPECT_NEAR(MeasuredClearance_m(spec, {0, 0}, 0.0, objects), -0.15, 1e-9);  // straight onto it
  EXPECT_NEAR(MeasuredClearance_m(spec, {0, 0}, 180.0, objects), 0.4 - 0.15, 1e-9);
}

// Seed 1, case 1: the first layout puts an object where the standing robot's arm already
// touches it (the trial ended at 1 ms with no trigger, every action alike). The layout is drawn
// again until the uncontrolled fall with the objects is detected; the case is then a real one.
TEST(Avoidance, ALayoutTheStandingRobotTouchesIsDrawnAgain) {
  AvoidanceSpec spec;
  spec.cases = 2;
  spec.try_actions = false;
  SimulationOptions options;
  options.model_dir = DefaultModelDir();
  std::string error;
  std::unique_ptr<Simulation> sim = Simulation::Create(options, &error);
  ASSERT_TRUE(sim) << error;
  const AvoidanceCaseResult r = RunAvoidanceCase(*sim, spec, PlanAvoidance(spec)[1]);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(r.probe_fell);
  EXPECT_TRUE(r.probe_triggered);
  EXPECT_GE(r.layout_redraws, 1);
  EXPECT_TRUE(r.layout_valid);
  const AvoidanceRun* none = r.Find("none");
  ASSERT_NE(none, nullptr);
  EXPECT_TRUE(none->triggered);
  EXPECT_FALSE(r.objects.empty());
  EXPECT_EQ(SummarizeAvoidance({r}).falls, 1);
}

// Quick benchmark (30 cases, real physics, seed 1, ≈ 10 s): objects placed in every uncontrolled
// fall's path; auto avoids them in at least the stated floor of the avoidable cases, never hits an
// object where no control would have missed it, and its lift and step predictions hold. Measured
// on these 30 cases (layout redraws, inertia shaping's CoM shift): 16 avoidable, auto avoids 10
// (0.625), no control 0; lift |pred − meas| median 6.9° over 33 lift trials; step median 14.3°
// over 38 step trials. Without the swing leg's reaction in the step prediction (SwingReaction)
// auto avoided 8 of 16 (0.50) and the step median was 18.2° (37 trials): both step floors below
// fail without it. Before the edge-hinge rule (FallPredictor) the lift median was 13.3°. With
// the lift's own reaction in its prediction (SwingLegTask::LiftMotion): 15 avoidable, auto 10
// (0.667), lift median 5.5° (was 6.9°; 26 of 33 within 15°, was 22), step median 13.6°; the lift
// floor moved 11° -> 6.2° (fails without it). The 95 % aim is not met yet
// (docs/controller.md, "Avoidance benchmark").
TEST(Avoidance, QuickRunMeetsItsFloor) {
  AvoidanceSpec spec;
  spec.cases = 30;
  std::vector<AvoidanceCaseResult> results;
  RunAvoidance(PlanAvoidance(spec), spec, DefaultModelDir(), 2,
               [&](const AvoidanceCaseResult& c) { results.push_back(c); });
  const AvoidanceSummary s = SummarizeAvoidance(results);
  EXPECT_EQ(s.failed, 0);
  EXPECT_GE(s.falls, 20);
  EXPECT_GE(s.avoidable, 10);
  EXPECT_EQ(s.auto_worse_than_none, 0);
  EXPECT_GE(s.AutoRate(), 0.6);
  EXPECT_GT(s.auto_mean_clearance_m, s.none_mean_clearance_m);
  // Objects were really placed on the uncontrolled path: no control hits in most cases.
  EXPECT_LE(s.none_avoided_all, s.falls / 2);
  std::vector<double> lift = s.lift_errors_deg;
  ASSERT_GE(lift.size(), 15u);
  std::nth_element(lift.begin(), lift.begin() + lift.size() / 2, lift.end());
  EXPECT_LE(lift[lift.size() / 2], 6.2) << "median lift |predicted - measured| [deg]";
  std::vector<double> step = s.step_errors_deg;
  ASSERT_GE(step.size(), 20u);
  std::nth_element(step.begin(), step.begin() + step.size() / 2, step.end());
  EXPECT_LE(step[step.size() / 2], 16.0) << "median step |predicted - measured| [deg]";
}

}  // namespace
}  // namespace safefall
