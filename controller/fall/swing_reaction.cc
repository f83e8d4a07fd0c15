#include "controller/fall/swing_reaction.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

#include "controller/solver/leg_segments.h"

namespace safefall {

SwingLegMass SwingLegMassOf(const RobotModel& model, const SolverData& data,
                            const RobotState& state, Side swing) {
  SwingLegMass out;
  const LegSegments seg = ComputeLegSegments(model, data, swing);
  const Eigen::Vector3d p_T_ankle = data.X_T_foot[Index(swing)].translation();
  const double depth = seg.p_T_hip.z() - p_T_ankle.z();
  if (depth <= 1e-3) return out;
  const Eigen::Matrix3d R_W_T = state.R_W_torso.toRotationMatrix();
  Eigen::Vector3d S_T = Eigen::Vector3d::Zero();
  for (int k = 0; k < 6; ++k) {
    // A leg swinging from the hip: a segment moves with the foot in proportion to its depth.
    const double f = std::clamp((seg.p_T_hip.z() - seg.p_T_com[k].z()) / depth, 0.0, 1.0);
    out.moving_mass_kg += seg.mass_kg[k] * f;
    S_T += seg.mass_kg[k] * f * (seg.p_T_com[k] - p_T_ankle);
  }
  out.S_W = R_W_T * S_T;
  out.p_W_ankle0 = state.X_W_foot[Index(swing)].translation();
  out.valid = true;
  return out;
}

SwingPivot SwingPivotOf(const SupportPolygon& stance, const FallPrediction& prediction,
                        double ground_z_m) {
  SwingPivot out;
  if (!prediction.valid || stance.empty()) return out;
  out.valid = true;
  out.p_W = {prediction.p_W_pivot.x(), prediction.p_W_pivot.y(), ground_z_m};
  const int n = stance.size();
  if (prediction.pivot_is_vertex || n < 2) return out;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = stance.vertex(i), b = stance.vertex((i + 1) % n);
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp(
        (prediction.p_W_pivot - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d = (a + t * ab - prediction.p_W_pivot).norm();
    if (d < best) {
      best = d;
      out.e_W = Eigen::Vector3d(ab.x(), ab.y(), 0.0).normalized();
    }
  }
  out.hinge = true;
  return out;
}

InternalMotion SwingLegMotion(const SwingLegMass& leg, const Eigen::Vector2d& dp_W_foot) {
  InternalMotion out;
  if (!leg.valid) return out;
  const Eigen::Vector3d dp(dp_W_foot.x(), dp_W_foot.y(), 0.0);
  out.valid = true;
  out.D_W = leg.moving_mass_kg * dp;
  out.H_W = leg.S_W.cross(dp);
  out.p_W_ref = leg.p_W_ankle0;
  return out;
}

SwingReaction ComputeReaction(const InternalMotion& motion, const SwingPivot& pivot,
                              const FallPredictorInput& in, double spin_fraction) {
  SwingReaction out;
  if (!motion.valid || !pivot.valid || in.mass_kg <= 0.0) return out;
  // h = Σ m_i (p_i − P) × Δp_i = H + (a − P) × D.
  const Eigen::Vector3d h = motion.H_W + (motion.p_W_ref - pivot.p_W).cross(motion.D_W);
  const Eigen::Vector3d r = in.p_W_com - pivot.p_W;
  const Eigen::Matrix3d I_P =
      in.I_W_com + in.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  Eigen::Vector3d dtheta;
  if (pivot.hinge) {
    // Tilt about the edge and spin about the vertical; the floor stops the tilt across the edge.
    const Eigen::Vector3d& e = pivot.e_W;
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    dtheta = -(e.dot(h) / std::max(e.dot(I_P * e), 1e-9)) * e -
             spin_fraction * (z.dot(h) / std::max(I_P(2, 2), 1e-9)) * z;
  } else {
    dtheta = -(I_P.ldlt().solve(h));
    dtheta.z() *= spin_fraction;
  }
  out.dtheta_W = dtheta;
  const double angle = dtheta.norm();
  if (angle > 1e-12) out.R_W = Eigen::AngleAxisd(angle, dtheta / angle).toRotationMatrix();
  out.dp_W_com = motion.D_W / in.mass_kg;
  return out;
}

SwingReaction ComputeSwingReaction(const SwingLegMass& leg, const SwingPivot& pivot,
                                   const FallPredictorInput& in, const Eigen::Vector2d& dp_W_foot,
                                   double spin_fraction) {
  return ComputeReaction(SwingLegMotion(leg, dp_W_foot), pivot, in, spin_fraction);
}

FallPredictorInput ApplySwingReaction(const FallPredictorInput& in, const SwingPivot& pivot,
                                      const SwingReaction& reaction) {
  FallPredictorInput out = in;
  if (!pivot.valid) return out;
  const Eigen::Matrix3d& R = reaction.R_W;
  out.p_W_com = pivot.p_W + R * (in.p_W_com - pivot.p_W) + reaction.dp_W_com;
  out.v_W_com = R * in.v_W_com;
  out.I_W_com = R * in.I_W_com * R.transpose();
  return out;
}

Eigen::Vector2d SpinAboutPivot(const Eigen::Vector2d& p_W, const SwingPivot& pivot,
                               const SwingReaction& reaction) {
  if (!pivot.valid) return p_W;
  const Eigen::Rotation2Dd spin(reaction.dtheta_W.z());
  return pivot.p_W.head<2>() + spin * (p_W - pivot.p_W.head<2>());
}

}  // namespace safefall
