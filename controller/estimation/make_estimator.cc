#include "controller/estimation/make_estimator.h"

#include "controller/estimation/imu_fsr_estimator.h"
#include "controller/estimation/oracle_estimator.h"

namespace safefall {

std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind,
                                         std::shared_ptr<const RobotModel> model) {
  if (kind == EstimatorKind::kOracle) return std::make_unique<OracleEstimator>(std::move(model));
  return std::make_unique<ImuFsrEstimator>(std::move(model));
}

}  // namespace safefall
