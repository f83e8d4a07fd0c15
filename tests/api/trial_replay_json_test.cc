// Trial results carry what the viewer's replay needs: body-pose frames on the com_track clock,
// the predicted time to fall beside the measured one, and named geoms in the model description.
#include <gtest/gtest.h>

#include "server/api/json_codec.h"
#include "server/common/build_paths.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

TEST(TrialReplayJson, FramesAndPredictedTimeAreEncoded) {
  TrialRequest request;
  request.push.force_N = 20;
  request.push.duration_s = 0.3;
  TrialResult result;
  ApiError error;
  ASSERT_TRUE(RunTrial(request, DefaultModelDir(), &result, &error)) << error.message;
  const nlohmann::json j = ToJson(result);
  ASSERT_TRUE(j["frames"].is_array());
  ASSERT_GE(j["frames"].size(), 5u);
  const auto& first = j["frames"][0];
  EXPECT_EQ(first["bodies"].size(), 25u);
  EXPECT_EQ(first["bodies"][0]["name"], "torso");
  EXPECT_EQ(first["bodies"][0]["quat"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["frames"].back()["t"].get<double>(), j["com_track"].back()[0].get<double>());
  EXPECT_TRUE(j.contains("predicted_time_to_fall_s"));
  EXPECT_TRUE(j["time_to_fall_s"].is_number());
}

TEST(TrialReplayJson, ModelGeomsAreNamed) {
  SimulationOptions options;
  options.objects.push_back({"vase", 0.4, 0.0, 0.05, 0.3, 1.0});
  std::string message;
  auto sim = Simulation::Create(options, &message);
  ASSERT_TRUE(sim) << message;
  const nlohmann::json model = ToJson(sim->DescribeModel(), sim->objects(), BackendCapabilities{});
  bool floor = false, sole = false, vase = false;
  for (const auto& g : model["geoms"]) {
    floor |= g["name"] == "floor";
    sole |= g["name"] == "l_sole";
    vase |= g["name"] == "object:vase";
  }
  EXPECT_TRUE(floor);
  EXPECT_TRUE(sole);
  EXPECT_TRUE(vase);
}

}  // namespace
}  // namespace safefall
