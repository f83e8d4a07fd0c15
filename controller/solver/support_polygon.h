// SupportPolygon: a fixed-capacity 2-D convex polygon (the support area of paper §II-A), with
// the leading edge/vertex query of the direction-changing fall controller.
//
// Reads:   2-D points (sole corners of the loaded feet, or contact points), any order, any frame
//          (the support polygon of the snapshot is in world x, y).
// Writes:  its own fixed-size vertex array. No heap allocation anywhere (per-tick use).
// Params:  the tolerance arguments below.
//
// Vertices are counter-clockwise seen from above (+z), without duplicate or collinear points.
// Degenerate hulls are kept: 1 vertex (a point), 2 vertices (a segment, e.g. two feet touching
// on one edge each, "a line" in paper §V). Edge i joins vertex i to vertex (i + 1) % size.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>

namespace safefall {

// The x-y of a sole's four corners (RobotState::sole_corners_W), the points a polygon is built on.
inline std::array<Eigen::Vector2d, 4> CornersXY(const std::array<Eigen::Vector3d, 4>& c) {
  return {c[0].head<2>(), c[1].head<2>(), c[2].head<2>(), c[3].head<2>()};
}

// Where the robot tips (paper §II-A, Fig. 2): the boundary point hit by the ray from P (the CoP
// or the centroid) toward the reference point Q (the capture point), or in a given direction.
struct LeadingBoundary {
  bool valid = false;      // false for an empty polygon or a zero direction
  int edge = -1;           // the edge the ray crosses (vertices edge, edge + 1)
  bool is_vertex = false;  // the crossing is within the tolerance of a vertex (3-D pendulum)
  int vertex = -1;         // that vertex, if is_vertex
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // the crossing (or the vertex) [m]
};

class SupportPolygon {
 public:
  // Two soles × 4 corners, or up to GroundTruth::kMaxContacts contact points plus the soles.
  static constexpr int kMaxVertices = 40;
  // Points closer than this are merged; |cross| below kCollinearTolerance drops a vertex.
  static constexpr double kMergeTolerance_m = 1e-9;

  SupportPolygon() = default;

  // Convex hull (Andrew's monotone chain) of `points`; at most kMaxVertices input points are
  // used (extra ones are ignored and reported by the return value false).
  bool SetConvexHull(std::span<const Eigen::Vector2d> points);
  void Clear() { size_ = 0; }

  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Eigen::Vector2d& vertex(int i) const { return vertices_[static_cast<std::size_t>(i)]; }
  std::span<const Eigen::Vector2d> vertices() const {
    return {vertices_.data(), static_cast<std::size_t>(size_)};
  }

  double Area_m2() const;
  // Area centroid; the midpoint of a segment; the point itself.
  Eigen::Vector2d Centroid() const;

  // Inside or on the boundary, with `margin_m` > 0 shrinking the polygon (the point must be at
  // least margin_m inside). A segment or point contains only points within 1e-9 m of it.
  bool Contains(const Eigen::Vector2d& p, double margin_m = 0.0) const;
  // Distance to the line of edge i, > 0 on the polygon's side [m].
  double SignedDistanceToEdge(int edge, const Eigen::Vector2d& p) const;
  // > 0 inside: distance to the nearest edge; < 0 outside: minus the distance to the polygon.
  // Empty polygon: −infinity.
  double SignedDistance(const Eigen::Vector2d& p) const;
  // Closest point of the polygon boundary to p.
  Eigen::Vector2d ClosestBoundaryPoint(const Eigen::Vector2d& p) const;

  // The leading edge or vertex for a fall from `from` toward `toward` (paper §II-A: from the CoP
  // P toward the capture point Q). If `from` is inside, it is where the ray from `from` leaves
  // the polygon; otherwise the boundary point farthest along the direction (the support point).
  // `vertex_tolerance_m`: a crossing this close to a vertex reports the vertex.
  LeadingBoundary LeadingEdge(const Eigen::Vector2d& from, const Eigen::Vector2d& toward,
                              double vertex_tolerance_m = 0.005) const;
  LeadingBoundary LeadingEdgeInDirection(const Eigen::Vector2d& from,
                                         const Eigen::Vector2d& direction,
                                         double vertex_tolerance_m = 0.005) const;

 private:
  std::array<Eigen::Vector2d, kMaxVertices> vertices_{};
  int size_ = 0;
};

}  // namespace safefall
