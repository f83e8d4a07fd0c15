// Strict MuJoCo test helpers shared by every test executable (linked from tests/support/).
//
// Provides: RAII owners for mjModel/mjData, LoadModelOrDie (throws after recording a GTest
// failure with MuJoCo's own error message, so the current test stops and the others run),
// ExpectNoWarnings (fails on any mjData warning counter), a fixture that turns every
// mju_warning into a test failure, and NaoScenePath(). Dependencies: MuJoCo and GTest only.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <string_view>

namespace safefall::testing {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Absolute path of the default NAO scene (models/nao/scene.xml).
std::string NaoScenePath();

// Compiles the MJCF file at `path`. On error (or a compiler warning) records a GTest failure
// carrying MuJoCo's message and throws std::runtime_error; never returns null.
MjModelPtr LoadModelOrDie(const std::string& path);

// Same for an inline MJCF string (small unit-test models).
MjModelPtr LoadModelFromStringOrDie(std::string_view xml);

// mj_makeData with a non-null check.
MjDataPtr MakeDataOrDie(const mjModel* model);

// Fails the current test for every MuJoCo warning counter (mjData::warning) that is non-zero,
// naming the warning and its first info value.
void ExpectNoWarnings(const mjData* data);

// Test fixture that installs a mju_user_warning handler for the test's lifetime: any warning
// MuJoCo emits (e.g. "Nan, Inf or huge value in QACC") becomes a non-fatal test failure.
class MujocoTest : public ::testing::Test {
 protected:
  MujocoTest();
  ~MujocoTest() override;

 private:
  void (*previous_handler_)(const char*) = nullptr;
};

}  // namespace safefall::testing
