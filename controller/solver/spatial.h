// Small 3-D helpers shared by the solver's algorithms: the cross-product matrix and the
// point-mass inertia term of the parallel-axis theorem.
#pragma once

#include <Eigen/Core>

namespace safefall {

// [v]×: Skew(v) · x = v × x.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// |p|²E − p pᵀ: the inertia of a unit point mass at p about the origin.
inline Eigen::Matrix3d PointInertia(const Eigen::Vector3d& p) {
  return p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose();
}

}  // namespace safefall
