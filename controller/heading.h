// Headings on the API follow the paper: 0° = robot forward (+x), +90° = robot's right (−y),
// ±180° = backward; clockwise seen from above. Inside the code directions are world-frame
// azimuths (counter-clockwise from +x, radians). This is the one place that converts.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace safefall {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Wraps an angle to (−π, π].
inline double WrapAngle_rad(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Wraps an angle to (−180, 180].
inline double WrapAngle_deg(double angle_deg) {
  return WrapAngle_rad(angle_deg / kDegPerRad) * kDegPerRad;
}

inline double HeadingDegFromAzimuthRad(double azimuth_W_rad) {
  return WrapAngle_deg(-azimuth_W_rad * kDegPerRad);
}

inline double AzimuthRadFromHeadingDeg(double heading_deg) {
  return WrapAngle_rad(-heading_deg / kDegPerRad);
}

// Unit horizontal vector (world x, y) of an API heading.
inline Eigen::Vector2d DirectionFromHeadingDeg(double heading_deg) {
  const double a = AzimuthRadFromHeadingDeg(heading_deg);
  return {std::cos(a), std::sin(a)};
}

// API heading of a horizontal world vector; 0 for a zero vector.
inline double HeadingDegFromVector(const Eigen::Vector2d& d_W) {
  if (d_W.squaredNorm() == 0.0) return 0.0;
  return HeadingDegFromAzimuthRad(std::atan2(d_W.y(), d_W.x()));
}

// Smallest absolute difference between two headings, degrees in [0, 180].
inline double HeadingDistanceDeg(double a_deg, double b_deg) {
  return std::abs(WrapAngle_deg(a_deg - b_deg));
}

}  // namespace safefall
