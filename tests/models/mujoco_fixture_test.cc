// Checks that the shared strict fixture (tests/support/mujoco_fixture.h) really fails.
#include "support/mujoco_fixture.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace safefall::testing {
namespace {

constexpr const char* kPendulum = R"(
<mujoco>
  <worldbody>
    <body name="link">
      <joint name="hinge" type="hinge" axis="0 1 0"/>
      <geom type="capsule" size="0.02" fromto="0 0 0 0.3 0 0" mass="1"/>
    </body>
  </worldbody>
</mujoco>)";

TEST(MujocoFixture, LoadsInlineModel) {
  const MjModelPtr model = LoadModelFromStringOrDie(kPendulum);
  EXPECT_EQ(model->njnt, 1);
  const MjDataPtr data = MakeDataOrDie(model.get());
  for (int i = 0; i < 100; ++i) mj_step(model.get(), data.get());
  ExpectNoWarnings(data.get());
}

TEST(MujocoFixture, LoadFailureCarriesMuJoCoMessage) {
  EXPECT_NONFATAL_FAILURE(
      EXPECT_THROW(LoadModelFromStringOrDie("<mujoco><worldbody><body><joint type=\"bogus\"/>"
                                            "</body></worldbody></mujoco>"),
                   std::runtime_error),
      "bogus");
}

TEST(MujocoFixture, ExpectNoWarningsFailsOnAnyWarning) {
  const MjModelPtr model = LoadModelFromStringOrDie(kPendulum);
  const MjDataPtr data = MakeDataOrDie(model.get());
  data->qpos[0] = NAN;
  auto* const previous = mju_user_warning;
  mju_user_warning = [](const char*) {};  // the counter, not the message, is under test
  mj_step(model.get(), data.get());
  mju_user_warning = previous;
  EXPECT_NONFATAL_FAILURE(ExpectNoWarnings(data.get()), "mjWARN_BADQPOS");
}

class StrictFixture : public MujocoTest {};

TEST_F(StrictFixture, MujocoWarningHandlerIsInstalled) {
  EXPECT_NONFATAL_FAILURE(mju_warning("deliberate warning"), "deliberate warning");
}

TEST(MujocoFixture, NaoScenePathPointsAtTheModelDir) {
  EXPECT_NE(NaoScenePath().find("models/nao/scene.xml"), std::string::npos);
}

}  // namespace
}  // namespace safefall::testing
