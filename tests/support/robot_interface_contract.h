// The contract every RobotInterface implementation must pass (docs/architecture.md
// *The backend seam*: one contract test run over every RobotInterface). A backend's test
// instantiates it with a factory:
//
//   INSTANTIATE_TEST_SUITE_P(SimRobot, RobotInterfaceContract, ::testing::Values(MakeSimBackend));
//
// The factory returns a Backend: the interface plus a way to let time pass on it (the
// controller never needs that; the test does).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "controller/robot_interface.h"

namespace safefall::testing {

struct ContractBackend {
  std::shared_ptr<RobotInterface> robot;
  std::function<void(double seconds)> advance;  // let the backend run for `seconds`
  std::string name;
};
using ContractBackendFactory = ContractBackend (*)();

class RobotInterfaceContract : public ::testing::TestWithParam<ContractBackendFactory> {};

}  // namespace safefall::testing
