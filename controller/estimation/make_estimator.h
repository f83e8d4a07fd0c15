// Which estimator runs, chosen by configuration: the profile's `ground_truth_pose` selects the
// oracle (exact body pose from a backend with ground truth, the paper's simulation) or the IMU +
// FSR anchor-foot estimator (Eq. 10–13, the paper's experiment, the only one a real robot runs).
#pragma once

#include <memory>
#include <string_view>

#include "controller/estimation/estimator.h"
#include "controller/profile.h"
#include "controller/solver/robot_model.h"

namespace safefall {

enum class EstimatorKind { kOracle, kImuFsr };

inline constexpr std::string_view EstimatorName(EstimatorKind kind) {
  return kind == EstimatorKind::kOracle ? "oracle" : "imu_fsr";
}

inline EstimatorKind EstimatorFor(const Profile& profile) {
  return profile.ground_truth_pose ? EstimatorKind::kOracle : EstimatorKind::kImuFsr;
}

std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind,
                                         std::shared_ptr<const RobotModel> model);

}  // namespace safefall
