// Sweeps: planning, sharding, determinism across thread counts, and the fall-direction map.
#include "server/sim/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "server/app/fall_map.h"
#include "server/common/build_paths.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

SweepSpec SmallSpec() {
  SweepSpec spec;
  spec.headings_deg = {0, 90, 180, -90};
  spec.forces_N = {20};
  SweepStrategy none, is;
  is.inertia_shaping = true;
  spec.strategies = {none, is};
  return spec;
}

TEST(Sweep, GridPlansEveryCombinationOnce) {
  SweepSpec spec = SmallSpec();
  spec.forces_N = {10, 20, 30};
  spec.poses = {"stand", "single_support_left"};
  const auto items = PlanSweep(spec);
  EXPECT_EQ(items.size(), 4u * 3u * 2u * 2u);
  for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i].index, static_cast<int>(i));
}

TEST(Sweep, ShardsPartitionTheSweep) {
  SweepSpec spec = SmallSpec();
  spec.random_samples = 37;
  const auto all = PlanSweep(spec);
  std::multiset<int> seen;
  for (int shard = 0; shard < 4; ++shard) {
    for (const SweepItem& item : PlanSweep(spec, shard, 4)) {
      seen.insert(item.index);
      EXPECT_EQ(item.request.push.heading_deg, all[item.index].request.push.heading_deg);
    }
  }
  ASSERT_EQ(seen.size(), all.size());
  for (const SweepItem& item : all) EXPECT_EQ(seen.count(item.index), 1u);
}

TEST(Sweep, RandomSampleIsSeededAndInRange) {
  SweepSpec spec = SmallSpec();
  spec.random_samples = 50;
  spec.forces_N = {10, 40};
  const auto a = PlanSweep(spec), b = PlanSweep(spec);
  spec.seed = 2;
  const auto c = PlanSweep(spec);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].request.push.heading_deg, b[i].request.push.heading_deg);
    differs |= a[i].request.push.heading_deg != c[i].request.push.heading_deg;
    EXPECT_GE(a[i].request.push.force_N, 10.0);
    EXPECT_LE(a[i].request.push.force_N, 40.0);
    EXPECT_GE(a[i].request.push.heading_deg, -180.0);
    EXPECT_LT(a[i].request.push.heading_deg, 180.0);
  }
  EXPECT_TRUE(differs);
}

TEST(Sweep, ResultsDoNotDependOnTheNumberOfThreads) {
  SweepSpec spec = SmallSpec();
  spec.strategies.resize(1);
  const auto items = PlanSweep(spec);
  auto run = [&](int threads) {
    std::vector<std::pair<int, double>> out;
    RunSweep(items, DefaultModelDir(), threads, [&](const SweepOutcome& o) {
      ASSERT_TRUE(o.ok) << o.error;
      out.emplace_back(o.item.index, o.result.fall_heading_deg.value_or(1e9));
    });
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto one = run(1), two = run(2);
  ASSERT_EQ(one.size(), items.size());
  EXPECT_EQ(one, two);
  // A reused Simulation gives the same result as a fresh one.
  TrialResult fresh;
  ApiError error;
  ASSERT_TRUE(RunTrial(items[2].request, DefaultModelDir(), &fresh, &error));
  EXPECT_EQ(fresh.fall_heading_deg.value_or(1e9), one[2].second);
}

TEST(FallMap, CircularMeanAcrossTheSeam) {
  std::vector<FallMapEntry> entries = {
      {"none", 180, true, 179, 0}, {"none", 180, true, -179, 0}, {"none", 0, false, 0, 0}};
  const FallMap map = BuildFallMap(entries);
  const FallMapCell* back = map.Cell("none", 180);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->fell, 2);
  EXPECT_NEAR(std::abs(back->mean_fall_heading_deg), 180.0, 1e-6);
  const FallMapCell* front = map.Cell("none", 0);
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(front->fell, 0);
  const std::string svg = FallMapSvg(map, "t");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(FallMapTable(map).find("180.0"), std::string::npos);
}

TEST(FallMap, MalformedLinesAreRejected) {
  FallMapEntry e;
  EXPECT_FALSE(FallMapEntryFromJson(nlohmann::json::parse(R"({"strategy": 1})"), &e));
  EXPECT_FALSE(FallMapEntryFromJson(
      nlohmann::json::parse(R"({"strategy": "none", "push_heading_deg": 0, "fell": true})"), &e));
  EXPECT_TRUE(FallMapEntryFromJson(
      nlohmann::json::parse(
          R"({"strategy": "none", "push_heading_deg": 0, "fell": true, "fall_heading_deg": 3})"),
      &e));
}

}  // namespace
}  // namespace safefall
