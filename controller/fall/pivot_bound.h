// The most a stance ankle could bend a fall from a given state (a diagnostic bound,
// docs/controller.md *What limits single-support shaping*): the FallPredictor's rigid-body fall
// with one sole corner held as the pivot for the whole fall (the CoP at that corner, as far as
// the ankle can put it), the CoM first moved by `shift_W` (an instantaneous CoM shift: more than
// any joint motion gives). The corner whose heading is nearest the target is the best any CoP
// on that sole can do without angular momentum from the limbs.
//
// Reads: the predictor's input at the trigger, the sole's corners (world x-y). No allocation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>

#include "controller/fall/fall_predictor.h"
#include "controller/solver/support_polygon.h"

namespace safefall {

inline FallPrediction PredictAboutCorner(const FallPredictor& predictor,
                                         const Eigen::Vector2d& corner_W,
                                         const FallPredictorInput& in,
                                         const Eigen::Vector2d& shift_W) {
  SupportPolygon one;
  (void)one.SetConvexHull(std::span<const Eigen::Vector2d>(&corner_W, 1));
  FallPredictorInput shifted = in;
  shifted.p_W_com.head<2>() += shift_W;
  return predictor.Predict(one, shifted);
}

}  // namespace safefall
