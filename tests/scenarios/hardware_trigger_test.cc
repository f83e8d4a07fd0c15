// The trigger in the nao_hardware profile (30 Hz, IMU + FSR estimate, 20 ms latency) against the
// same physics sensed perfectly at 1 kHz (docs/controller.md *Trigger at 30 Hz*), and the
// detector's if-and-only-if on that profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "tests/scenarios/scenario_util.h"

namespace safefall {
namespace {

// The nao_hardware physics (curved sole, torque scale, sensor noise) with exact state at 1 kHz
// and no latency: when the detector fires with nothing lost to sensing or to the tick.
Profile PerfectSensingOnHardware() {
  Profile p = Profile::NaoHardware();
  p.control_period_s = 0.001;
  p.command_latency_s = 0.0;
  p.ground_truth_pose = true;
  p.joint_velocities = true;
  return p;
}

// Steady pushes from 8 headings (the avoidance benchmark's kind: released at the trigger): the
// nao_hardware trigger comes at most one control period plus the 5 ms debounce after the one with
// perfect sensing. Measured: 13–29 ms after (median 25 ms); before the gyro velocity and the
// interpolated debounce 46–80 ms (median 60 ms): the lagging velocity estimate and a debounce of a
// whole 33 ms tick.
TEST(HardwareTrigger, WithinOneTickOfPerfectSensing) {
  const double tick_s = Profile::NaoHardware().control_period_s;
  std::vector<double> lags;
  for (int k = 0; k < 8; ++k) {
    TrialRequest req = SteadyPush("stand", -180.0 + 45.0 * k, 18.0);
    req.push.height_m = 0.35;
    req.seed = 1;
    req.profile = Profile::NaoHardware();
    const TrialResult hw = RunScenario(req, "hw_trigger_" + std::to_string(k));
    req.profile = PerfectSensingOnHardware();
    const TrialResult ref = RunScenario(req, "hw_trigger_ref_" + std::to_string(k));
    ASSERT_TRUE(hw.fell && ref.fell) << req.push.heading_deg;
    ASSERT_TRUE(hw.trigger_time_s && ref.trigger_time_s) << req.push.heading_deg;
    const double lag = *hw.trigger_time_s - *ref.trigger_time_s;
    EXPECT_LE(lag, tick_s + 0.005) << "push " << req.push.heading_deg << "°";
    EXPECT_GE(lag, -tick_s) << "push " << req.push.heading_deg << "°";
    lags.push_back(lag);
  }
  std::nth_element(lags.begin(), lags.begin() + 4, lags.end());
  EXPECT_LE(lags[4], tick_s) << "median lag";
}

// As Scenario.RandomPushesTriggerIfAndOnlyIfTheRobotFalls, in the nao_hardware profile: random
// short pushes straddling the threshold, standing and in single support.
TEST(HardwareTrigger, RandomPushesTriggerIfAndOnlyIfTheRobotFalls) {
  ExpectRandomPushesTriggerIffFall(5, [](int i, TrialRequest& req) {
    req.pose = i % 4 == 3 ? "single_support_left" : "stand";
    req.profile = Profile::NaoHardware();
    req.seed = static_cast<std::uint64_t>(i);
  });
}

}  // namespace
}  // namespace safefall
