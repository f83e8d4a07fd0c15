// An object the robot must not fall onto: a vertical cylinder on the floor (API objects, world
// frame). The support planner scores fall directions against these (docs/controller.md).
#pragma once

#include <Eigen/Core>

namespace safefall {

struct AvoidObject {
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
  double radius_m = 0.05;
  double weight = 1.0;
};

}  // namespace safefall
