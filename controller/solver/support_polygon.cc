#include "controller/solver/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace safefall {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return Cross(a - o, b - o);
}

Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

// Relative tolerance for "collinear" in the hull (scaled by the point spread).
constexpr double kCollinearRelTolerance = 1e-12;
// A degenerate (segment/point) polygon contains points this close to it.
constexpr double kDegenerateContainTolerance_m = 1e-9;

}  // namespace

bool SupportPolygon::SetConvexHull(std::span<const Eigen::Vector2d> points) {
  std::array<Eigen::Vector2d, kMaxVertices> pts;
  const std::size_t n = std::min(points.size(), static_cast<std::size_t>(kMaxVertices));
  std::copy_n(points.begin(), n, pts.begin());
  auto less = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  std::sort(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(n), less);
  // Merge (near-)duplicates.
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (m > 0 && (pts[i] - pts[m - 1]).norm() <= kMergeTolerance_m) continue;
    pts[m++] = pts[i];
  }
  size_ = 0;
  if (m == 0) return points.size() <= static_cast<std::size_t>(kMaxVertices);
  if (m == 1) {
    vertices_[0] = pts[0];
    size_ = 1;
    return points.size() <= static_cast<std::size_t>(kMaxVertices);
  }
  double spread = 0.0;
  for (std::size_t i = 0; i < m; ++i) spread = std::max(spread, (pts[i] - pts[0]).norm());
  const double tol = kCollinearRelTolerance * spread * spread;
  // Andrew's monotone chain: lower hull then upper hull, counter-clockwise, collinear dropped.
  std::array<Eigen::Vector2d, 2 * kMaxVertices> hull;
  int k = 0;
  for (std::size_t i = 0; i < m; ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= tol) --k;
    hull[k++] = pts[i];
  }
  const int lower = k + 1;
  for (std::size_t i = m - 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], pts[i]) <= tol) --k;
    hull[k++] = pts[i];
  }
  --k;  // the last point repeats the first
  if (k < 1) k = 1;
  // All points collinear: the chain yields the two extremes.
  for (int i = 0; i < k; ++i)
    vertices_[static_cast<std::size_t>(i)] = hull[static_cast<std::size_t>(i)];
  size_ = k;
  return points.size() <= static_cast<std::size_t>(kMaxVertices);
}

double SupportPolygon::Area_m2() const {
  double a = 0.0;
  for (int i = 0; i < size_; ++i) a += Cross(vertex(i), vertex((i + 1) % size_));
  return 0.5 * a;
}

Eigen::Vector2d SupportPolygon::Centroid() const {
  if (size_ == 0) return Eigen::Vector2d::Zero();
  if (size_ <= 2) {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    for (int i = 0; i < size_; ++i) s += vertex(i);
    return s / size_;
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double a2 = 0.0;
  for (int i = 0; i < size_; ++i) {
    const Eigen::Vector2d& p = vertex(i);
    const Eigen::Vector2d& q = vertex((i + 1) % size_);
    const double w = Cross(p, q);
    a2 += w;
    c += w * (p + q);
  }
  return c / (3.0 * a2);
}

double SupportPolygon::SignedDistanceToEdge(int edge, const Eigen::Vector2d& p) const {
  const Eigen::Vector2d& a = vertex(edge);
  const Eigen::Vector2d& b = vertex((edge + 1) % size_);
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
  if (len <= 0.0) return -(p - a).norm();
  return Cross(ab, p - a) / len;  // left of a counter-clockwise edge = inside
}

Eigen::Vector2d SupportPolygon::ClosestBoundaryPoint(const Eigen::Vector2d& p) const {
  if (size_ == 0) return p;
  if (size_ == 1) return vertex(0);
  Eigen::Vector2d best = vertex(0);
  double best_d2 = std::numeric_limits<double>::infinity();
  const int edges = size_ == 2 ? 1 : size_;
  for (int i = 0; i < edges; ++i) {
    const Eigen::Vector2d c = ClosestOnSegment(vertex(i), vertex((i + 1) % size_), p);
    const double d2 = (c - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = c;
    }
  }
  return best;
}

double SupportPolygon::SignedDistance(const Eigen::Vector2d& p) const {
  if (size_ == 0) return -std::numeric_limits<double>::infinity();
  const double boundary = (ClosestBoundaryPoint(p) - p).norm();
  if (size_ <= 2) return -boundary;
  for (int i = 0; i < size_; ++i) {
    if (SignedDistanceToEdge(i, p) < 0.0) return -boundary;
  }
  return boundary;
}

bool SupportPolygon::Contains(const Eigen::Vector2d& p, double margin_m) const {
  if (size_ == 0) return false;
  if (size_ <= 2) {
    return margin_m <= 0.0 && (ClosestBoundaryPoint(p) - p).norm() <= kDegenerateContainTolerance_m;
  }
  for (int i = 0; i < size_; ++i) {
    if (SignedDistanceToEdge(i, p) < margin_m) return false;
  }
  return true;
}

LeadingBoundary SupportPolygon::LeadingEdge(const Eigen::Vector2d& from,
                                            const Eigen::Vector2d& toward,
                                            double vertex_tolerance_m) const {
  return LeadingEdgeInDirection(from, toward - from, vertex_tolerance_m);
}

LeadingBoundary SupportPolygon::LeadingEdgeInDirection(const Eigen::Vector2d& from,
                                                       const Eigen::Vector2d& direction,
                                                       double vertex_tolerance_m) const {
  LeadingBoundary out;
  const double dn = direction.norm();
  if (size_ == 0 || !(dn > 0.0)) return out;
  const Eigen::Vector2d d = direction / dn;
  out.valid = true;
  if (size_ == 1) {
    out.edge = 0;
    out.is_vertex = true;
    out.vertex = 0;
    out.point = vertex(0);
    return out;
  }
  const bool inside = size_ >= 3 && Contains(from);
  if (inside) {
    // Exit point of the ray from + t d: the edge with the smallest positive exit parameter.
    double best_t = std::numeric_limits<double>::infinity();
    for (int i = 0; i < size_; ++i) {
      const Eigen::Vector2d& a = vertex(i);
      const Eigen::Vector2d e = vertex((i + 1) % size_) - a;
      const double denom = Cross(d, e);
      // Outward crossing of a CCW edge: the ray goes from its left to its right (denom > 0).
      if (denom <= 0.0) continue;
      const double t = Cross(a - from, e) / denom;
      if (t >= 0.0 && t < best_t) {
        best_t = t;
        out.edge = i;
      }
    }
    if (out.edge < 0) {  // numerically on a vertex; fall back to the support point
      best_t = 0.0;
      out.edge = 0;
    }
    out.point = from + best_t * d;
  } else {
    // Support point: the vertex farthest along d; an edge if both its ends tie.
    int best = 0;
    for (int i = 1; i < size_; ++i) {
      if (vertex(i).dot(d) > vertex(best).dot(d)) best = i;
    }
    out.point = vertex(best);
    out.is_vertex = true;
    out.vertex = best;
    const int next = (best + 1) % size_;
    out.edge = vertex(next).dot(d) >= vertex((best + size_ - 1) % size_).dot(d)
                   ? best
                   : (best + size_ - 1) % size_;
    return out;
  }
  const int a = out.edge, b = (out.edge + 1) % size_;
  if ((out.point - vertex(a)).norm() <= vertex_tolerance_m) {
    out.is_vertex = true;
    out.vertex = a;
  } else if ((out.point - vertex(b)).norm() <= vertex_tolerance_m) {
    out.is_vertex = true;
    out.vertex = b;
  }
  return out;
}

}  // namespace safefall
