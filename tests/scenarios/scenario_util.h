// Shared helpers of the scenario tests: run a trial on the real model, keep its JSON for the
// plots (written to $SAFEFALL_TRIAL_DUMP_DIR when set), measure the smallest steady push.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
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
