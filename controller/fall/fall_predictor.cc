#include "controller/fall/fall_predictor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "controller/heading.h"

namespace safefall {

double FallPredictor::LipmTimeToDistance_s(double xi_offset_m, double distance_m,
                                           double omega_1_s) {
  if (xi_offset_m <= 0.0 || omega_1_s <= 0.0) return std::numeric_limits<double>::infinity();
  if (distance_m <= xi_offset_m) return 0.0;
  return std::log(distance_m / xi_offset_m) / omega_1_s;
}

VertexHeights VertexHeightsOf(const SupportPolygon& polygon,
                              std::span<const Eigen::Vector3d> points_W, double ground_z_m) {
  VertexHeights out;
  for (int i = 0; i < polygon.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : points_W) {
      const double d = (p.head<2>() - polygon.vertex(i)).squaredNorm();
      if (d < best) {
        best = d;
        out.height_m[static_cast<std::size_t>(i)] = p.z() - ground_z_m;
      }
    }
  }
  return out;
}

FallPrediction FallPredictor::Predict(const SupportPolygon& polygon, const FallPredictorInput& in,
                                      const VertexHeights* heights) const {
  return Run(polygon, in, heights, config_.horizon_s, nullptr);
}

bool FallPredictor::Propagate(const SupportPolygon& polygon, const FallPredictorInput& in,
                              double duration_s, Eigen::Vector3d& p_W_com_out,
                              Eigen::Vector3d& v_W_com_out) const {
  const FallPrediction p = Run(polygon, in, nullptr, duration_s, &v_W_com_out);
  if (!p.valid) return false;
  p_W_com_out = p.p_W_com_end;
  return true;
}

FallPrediction FallPredictor::Run(const SupportPolygon& polygon, const FallPredictorInput& in,
                                  const VertexHeights* heights, double stop_after_s,
                                  Eigen::Vector3d* v_out) const {
  ++runs_;
  FallPrediction out;
  if (polygon.empty()) return out;
  const double g = config_.gravity_m_s2;
  const double z0 = in.p_W_com.z() - config_.ground_z_m;
  if (z0 <= 0.0) return out;
  const double omega = std::sqrt(g / z0);
  const Eigen::Vector2d c_xy = in.p_W_com.head<2>();
  const Eigen::Vector2d xi = c_xy + in.v_W_com.head<2>() / omega;  // capture point
  out.p_W_reference = xi;

  // Pivot: leading edge / corner (paper §II-A).
  Eigen::Vector2d pivot;
  int vertex = -1, edge = -1;
  const int n = polygon.size();
  if (n == 1) {
    pivot = polygon.vertex(0);
    vertex = 0;
  } else if (!polygon.Contains(xi)) {
    pivot = polygon.ClosestBoundaryPoint(xi);
  } else {
    const LeadingBoundary lb = polygon.LeadingEdge(c_xy, xi, config_.vertex_tolerance_m);
    if (!lb.valid) return out;
    pivot = lb.point;
  }
  if (vertex < 0) {
    for (int i = 0; i < n; ++i) {
      if ((polygon.vertex(i) - pivot).norm() <= config_.vertex_tolerance_m) {
        vertex = i;
        pivot = polygon.vertex(i);
        break;
      }
    }
  }
  if (vertex < 0) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d a = polygon.vertex(i), b = polygon.vertex((i + 1) % n);
      const Eigen::Vector2d ab = b - a;
      const double t = std::clamp((pivot - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const double d = (a + t * ab - pivot).norm();
      if (d < best) {
        best = d;
        edge = i;
      }
    }
    // An edge carries the robot as a hinge only with the CoM over the segment (its projection
    // along the edge between the ends): beyond an end, the far end's reaction would have to
    // pull, so the robot turns about the near end, a corner.
    if (config_.hinge_needs_com_over_edge && n >= 2) {
      const Eigen::Vector2d a = polygon.vertex(edge), b = polygon.vertex((edge + 1) % n);
      const double s = (c_xy - a).dot(b - a) / (b - a).squaredNorm();
      if (s < 0.0 || s > 1.0) {
        vertex = s < 0.0 ? edge : (edge + 1) % n;
        pivot = polygon.vertex(vertex);
        edge = -1;
      }
    }
  }
  // A tilted sole. Heights count from the lowest vertex, and a vertex within raised_vertex_m of it
  // is on the floor (contact penetration differs by a millimetre or two under a lean). An edge
  // with one end raised is carried by its lower end alone. If the flat model's pivot is itself up
  // (a raised corner, or an edge with both ends raised: a fall toward the raised side, which
  // re-lands the sole and then tips over the side it re-landed on), or a height is not finite,
  // the sole is taken flat.
  std::array<double, SupportPolygon::kMaxVertices> h_m{};
  bool tilted = false;
  if (heights) {
    double h_min = std::numeric_limits<double>::infinity();
    bool finite = true;
    for (int i = 0; i < n; ++i) {
      const double h = heights->height_m[static_cast<std::size_t>(i)];
      finite = finite && std::isfinite(h);
      h_min = std::min(h_min, h);
    }
    for (int i = 0; finite && i < n; ++i) {
      const double h = heights->height_m[static_cast<std::size_t>(i)] - h_min;
      h_m[static_cast<std::size_t>(i)] = h > config_.raised_vertex_m ? h : 0.0;
      tilted = tilted || h > config_.raised_vertex_m;
    }
    tilted = tilted && finite;
  }
  auto height = [&](int i) { return h_m[static_cast<std::size_t>(i)]; };
  if (tilted && vertex >= 0 && height(vertex) > 0.0) tilted = false;
  if (tilted && edge >= 0) {
    const int a = edge, b = (edge + 1) % n;
    if (height(a) > 0.0 && height(b) > 0.0) {
      tilted = false;
    } else if (height(a) > 0.0 || height(b) > 0.0) {
      vertex = height(a) <= height(b) ? a : b;
      pivot = polygon.vertex(vertex);
      edge = -1;
    }
  }
  if (!tilted) h_m.fill(0.0);
  out.valid = true;
  out.p_W_pivot = pivot;
  out.pivot_is_vertex = vertex >= 0;

  const Eigen::Vector3d P(pivot.x(), pivot.y(), config_.ground_z_m);
  const Eigen::Vector3d r0 = in.p_W_com - P;
  const double m = in.mass_kg;
  const Eigen::Matrix3d I_G = config_.use_body_inertia ? in.I_W_com : Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d I_P0 =
      I_G + m * (r0.squaredNorm() * Eigen::Matrix3d::Identity() - r0 * r0.transpose());
  const Eigen::Vector3d gravity_force(0.0, 0.0, -m * g);

  auto EdgeAxis = [&](int i) {
    const Eigen::Vector2d a = polygon.vertex(i), b = polygon.vertex((i + 1) % n);
    return Eigen::Vector3d(b.x() - a.x(), b.y() - a.y(), 0.0).normalized();
  };
  bool hinge = false;
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = r0.cross(in.v_W_com) / r0.squaredNorm();
  if (edge >= 0) {
    hinge = true;
    e = EdgeAxis(edge);
    const Eigen::Vector3d exr = e.cross(r0);
    w = e * (in.v_W_com.dot(exr) / std::max(exr.squaredNorm(), 1e-12));
  }
  // Adjacent vertices (offsets from the pivot) watched for touch-down.
  std::array<Eigen::Vector3d, 2> adj_offset{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<int, 2> adj_edge{-1, -1};
  if (vertex >= 0 && n >= 2) {
    const int prev = (vertex + n - 1) % n, next = (vertex + 1) % n;
    const Eigen::Vector2d dp = polygon.vertex(prev) - pivot, dn = polygon.vertex(next) - pivot;
    adj_offset[0] = Eigen::Vector3d(dp.x(), dp.y(), height(prev) - height(vertex));
    adj_edge[0] = prev;  // edge prev → vertex
    adj_offset[1] = Eigen::Vector3d(dn.x(), dn.y(), height(next) - height(vertex));
    adj_edge[1] = vertex;  // edge vertex → next
    if (n == 2) adj_edge = {0, 0};
  }

  // Integration (semi-implicit Euler, step_s) of the rigid body about the pivot P; r = CoM − P.
  // Free pivot (a corner): Euler's equations I_P ω̇ = τ − ω × I_P ω with I_P = R I_P0 Rᵀ, applied
  // as R (I_P0 (Rᵀ x)) and inverted as R · I_P0⁺ · Rᵀ (I_P0⁺ computed once; no 3×3 products per
  // step). I_P0⁺ is the pseudo-inverse: a point mass (use_body_inertia = false) has no inertia
  // about r, and its undetermined spin about r is kept at zero. Hinge (an edge e): a rotation
  // about e leaves e · I_P e unchanged, so one angle suffices: φ̈ = e · τ / I_e, r turned about e
  // by Δφ = φ̇ Δt each step (Rodrigues).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_P0);
  Eigen::Vector3d inv_moments = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const double lambda = eig.eigenvalues()[i];
    if (lambda > 1e-9 * eig.eigenvalues().maxCoeff()) inv_moments[i] = 1.0 / lambda;
  }
  const Eigen::Matrix3d I_P0_pinv =
      eig.eigenvectors() * inv_moments.asDiagonal() * eig.eigenvectors().transpose();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // body rotation since t = 0 (free phase)
  Eigen::Vector3d r = r0;
  double I_e = 1.0, phi_dot_rad_s = 0.0;
  auto start_hinge = [&] {
    const Eigen::Vector3d u = R.transpose() * e;
    I_e = std::max(u.dot(I_P0 * u), 1e-12);
    phi_dot_rad_s = w.dot(e);
  };
  if (hinge) start_hinge();
  const double dt = config_.step_s;
  double t = 0.0;
  double hinge_angle_rad = 0.0;
  const double fallen_z = in.fallen_com_height_m - config_.ground_z_m;
  while (t < stop_after_s) {
    if (r.z() < fallen_z) {
      out.falls = true;
      break;
    }
    const Eigen::Vector3d tau = r.cross(gravity_force);
    if (hinge) {
      phi_dot_rad_s += e.dot(tau) / I_e * dt;
      const double dphi = phi_dot_rad_s * dt;
      // r advanced by Rot(e, Δφ). Δφ ≲ 0.02 rad per step: there the Taylor series to Δφ⁶ / Δφ⁷
      // are exact in double precision (next terms < 1e-18); larger steps use sin/cos.
      double c, sn;
      if (std::abs(dphi) < 0.02) {
        const double x2 = dphi * dphi;
        c = 1.0 - x2 * (0.5 - x2 * (1.0 / 24.0 - x2 * (1.0 / 720.0)));
        sn = dphi * (1.0 - x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0))));
      } else {
        c = std::cos(dphi);
        sn = std::sin(dphi);
      }
      r = c * r + sn * e.cross(r) + (1.0 - c) * e.dot(r) * e;
    } else {
      const Eigen::Vector3d Iw = R * (I_P0 * (R.transpose() * w));
      w += R * (I_P0_pinv * (R.transpose() * (tau - w.cross(Iw)))) * dt;
      const double angle = w.norm() * dt;
      if (angle > 0.0) R = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * R;
      r = R * r0;
    }
    t += dt;
    if (!hinge && config_.model_contact_change && vertex >= 0 && n >= 2) {
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d a = R * adj_offset[k];
        if (a.z() < -1e-6) {  // adjacent corner driven into the floor
          // The CoM beyond the pivot along that edge (outside the segment): the edge cannot
          // carry (the corner's reaction would pull). The touch-down is an inelastic impulse
          // j ẑ at that corner, I_P Δω = a × j ẑ, which stops its downward speed; the pivot
          // stays the corner (a backward fall over the inner heel corner after a lift keeps
          // turning about that corner, and the foot spins about it, instead of rolling over the
          // heel edge: docs/controller.md).
          if (config_.hinge_needs_com_over_edge && r.head<2>().dot(a.head<2>()) < 0.0) {
            const Eigen::Vector3d u = a.cross(Eigen::Vector3d::UnitZ());
            const Eigen::Vector3d Iinv_u = R * (I_P0_pinv * (R.transpose() * u));
            const double down = w.dot(u);  // (ω × a)·ẑ = ω·(a × ẑ)
            const double k_u = u.dot(Iinv_u);
            if (down < 0.0 && k_u > 1e-12) w -= (down / k_u) * Iinv_u;
            continue;
          }
          hinge = true;
          out.contact_changed = true;
          e = EdgeAxis(adj_edge[k]);
          w = e * w.dot(e);
          start_hinge();
          hinge_angle_rad = 0.0;
          break;
        }
      }
    }
    if (hinge) {
      // Rotated back past the start about the hinge: the sole lands flat again, no fall.
      hinge_angle_rad += phi_dot_rad_s * dt;
      if (hinge_angle_rad < -config_.relanding_angle_rad) break;
    }
  }
  if (hinge) w = phi_dot_rad_s * e;
  out.time_to_fall_s = t;
  out.p_W_com_end = P + r;
  if (v_out) *v_out = w.cross(r);
  out.heading_deg = HeadingDegFromVector(out.p_W_com_end.head<2>() - in.p_W_origin);
  return out;
}

}  // namespace safefall
