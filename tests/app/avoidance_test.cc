// Avoidance benchmark: seeded and shard-independent cases, merging-free determinism, and a quick
// run with a stated floor (the full figures are in docs/controller.md).
#include "server/sim/avoidance.h"

#include <gtest/gtest.h>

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

// Quick benchmark (10 cases, real physics, seed 1): objects placed in every uncontrolled fall's
// path; auto avoids them in at least the stated floor of the avoidable cases and never hits an
// object where no control would have missed it. Measured on these 10 cases: 9 falls, 5
// avoidable, auto avoids 3 (0.6), no control 0. The floor (0.4) is below the 95 % aim,
// which is not met yet (docs/controller.md, "Avoidance benchmark").
TEST(Avoidance, QuickRunMeetsItsFloor) {
  AvoidanceSpec spec;
  spec.cases = 10;
  std::vector<AvoidanceCaseResult> results;
  RunAvoidance(PlanAvoidance(spec), spec, DefaultModelDir(), 2,
               [&](const AvoidanceCaseResult& c) { results.push_back(c); });
  const AvoidanceSummary s = SummarizeAvoidance(results);
  EXPECT_EQ(s.failed, 0);
  EXPECT_GE(s.falls, 7);
  EXPECT_GE(s.avoidable, 3);
  EXPECT_EQ(s.auto_worse_than_none, 0);
  EXPECT_GE(s.AutoRate(), 0.4);
  EXPECT_GT(s.auto_mean_clearance_m, s.none_mean_clearance_m);
  // Objects were really placed on the uncontrolled path: no control hits in most cases.
  EXPECT_LE(s.none_avoided_all, s.falls / 2);
}

}  // namespace
}  // namespace safefall
