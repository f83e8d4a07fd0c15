#include "controller/estimation/gyro_yaw.h"

#include <algorithm>
#include <cmath>

#include "controller/heading.h"

namespace safefall {

void GyroYaw::Reset() {
  first_ = true;
  yaw_rad_ = 0.0;
  last_rate_rad_s_ = 0.0;
  held_foot_ = -1;
  foot_yaw_W_rad_ = 0.0;
}

double GyroYaw::Update(double dt_s, const Eigen::Vector3d& gyro_T_rad_s, double roll_rad,
                       double pitch_rad, int flat_foot, double foot_yaw_level_rad) {
  const double cos_pitch = std::max(config_.min_cos_pitch, std::cos(pitch_rad));
  const double rate_rad_s =
      (gyro_T_rad_s.y() * std::sin(roll_rad) + gyro_T_rad_s.z() * std::cos(roll_rad)) / cos_pitch;
  if (first_) {
    // The initial feet frame: world x along the flat foot (or the torso without one).
    yaw_rad_ = flat_foot >= 0 ? -foot_yaw_level_rad : 0.0;
  } else if (dt_s > 0.0) {
    yaw_rad_ += 0.5 * (last_rate_rad_s_ + rate_rad_s) * dt_s;
  }
  last_rate_rad_s_ = rate_rad_s;
  first_ = false;
  if (flat_foot < 0) {
    held_foot_ = -1;
  } else if (flat_foot != held_foot_) {  // a foot just became the flat anchor: freeze its yaw
    held_foot_ = flat_foot;
    foot_yaw_W_rad_ = yaw_rad_ + foot_yaw_level_rad;
  } else {  // it does not turn: the torso's yaw follows from the kinematics
    yaw_rad_ = foot_yaw_W_rad_ - foot_yaw_level_rad;
  }
  yaw_rad_ = WrapAngle_rad(yaw_rad_);
  return yaw_rad_;
}

}  // namespace safefall
