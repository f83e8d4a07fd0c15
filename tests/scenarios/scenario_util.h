// Shared helpers of the scenario tests: run a trial on the real model, keep its JSON for the
// plots (written to $SAFEFALL_TRIAL_DUMP_DIR when set), measure the smallest steady push, check
// that random short pushes trigger if and only if the robot falls.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "server/common/build_paths.h"
#include "server/sim/simulation.h"
#include "tests/scenarios/trial_json.h"

namespace safefall {

inline TrialResult RunScenario(const TrialRequest& request, const std::string& label) {
  TrialResult result;
  ApiError error;
  EXPECT_TRUE(RunTrial(request, DefaultModelDir(), &result, &error)) << error.message;
  if (const char* dir = std::getenv("SAFEFALL_TRIAL_DUMP_DIR")) {
    std::ofstream(std::string(dir) + "/" + label + ".json") << TrialToJson(result, label).dump();
  }
  return result;
}

// The paper's push: steady, "until it switches to fall control mode" (API release_on_trigger).
inline TrialRequest SteadyPush(const std::string& pose, double heading_deg, double force_N) {
  TrialRequest r;
  r.pose = pose;
  r.push.heading_deg = heading_deg;
  r.push.force_N = force_N;
  r.push.duration_s = 1.5;
  r.push.release_on_trigger = true;
  r.max_time_s = 3.0;
  return r;
}

// No trigger after pushes the robot survives, and a trigger before every fall: 16 random short
// pushes (2–35 N × 0.05–0.3 s, any heading, no release; std::mt19937 seeded `rng_seed`)
// straddling the threshold, at least 3 survived and 3 falls. `configure(i, request)` sets trial
// i's pose, profile or seed.
inline void ExpectRandomPushesTriggerIffFall(
    unsigned rng_seed, const std::function<void(int, TrialRequest&)>& configure) {
  std::mt19937 rng(rng_seed);
  std::uniform_real_distribution<double> heading(-180.0, 180.0), force(2.0, 35.0),
      duration(0.05, 0.3);
  int survived = 0, fell = 0;
  for (int i = 0; i < 16; ++i) {
    TrialRequest req;
    req.push.heading_deg = heading(rng);
    req.push.force_N = force(rng);
    req.push.duration_s = duration(rng);
    configure(i, req);
    TrialResult r;
    ApiError e;
    ASSERT_TRUE(RunTrial(req, DefaultModelDir(), &r, &e)) << e.message;
    EXPECT_EQ(r.trigger_time_s.has_value(), r.fell)
        << req.pose << " " << req.push.heading_deg << "° " << req.push.force_N << " N "
        << req.push.duration_s << " s";
    (r.fell ? fell : survived)++;
  }
  EXPECT_GE(survived, 3);  // the sample really straddles the threshold
  EXPECT_GE(fell, 3);
}

// Smallest steady push (bisection, `iterations` trials) that topples the robot without control.
inline double SmallestToppling_N(const std::string& pose, double heading_deg, double lo_N,
                                 double hi_N, int iterations) {
  for (int i = 0; i < iterations; ++i) {
    const double mid = 0.5 * (lo_N + hi_N);
    TrialResult r;
    ApiError e;
    if (!RunTrial(SteadyPush(pose, heading_deg, mid), DefaultModelDir(), &r, &e)) return hi_N;
    (r.fell ? hi_N : lo_N) = mid;
  }
  return hi_N;
}

}  // namespace safefall
