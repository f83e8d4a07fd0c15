// SupportPolygon: convex hull vs brute force on random point sets, containment vs hull growth,
// signed distances, the leading edge / vertex of paper §II-A.
#include "controller/solver/support_polygon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace safefall {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Brute force: (a, b) is a counter-clockwise hull edge iff every point is strictly left of it or
// on the closed segment [a, b]. The hull vertices are the ends of such edges.
std::set<std::pair<double, double>> BruteForceHullVertices(
    const std::vector<Eigen::Vector2d>& pts) {
  std::set<std::pair<double, double>> out;
  std::vector<Eigen::Vector2d> u;
  for (const auto& p : pts) {
    if (std::none_of(u.begin(), u.end(), [&](const Eigen::Vector2d& q) { return q == p; }))
      u.push_back(p);
  }
  if (u.size() == 1) out.insert({u[0].x(), u[0].y()});
  for (const auto& a : u) {
    for (const auto& b : u) {
      if (a == b) continue;
      bool edge = true;
      for (const auto& p : u) {
        const double c = Cross(a, b, p);
        if (c > 0) continue;
        if (c < 0) {
          edge = false;
          break;
        }
        const double t = (p - a).dot(b - a) / (b - a).squaredNorm();  // collinear: inside [a, b]?
        if (t < 0 || t > 1) {
          edge = false;
          break;
        }
      }
      if (edge) {
        out.insert({a.x(), a.y()});
        out.insert({b.x(), b.y()});
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector2d> RandomPoints(std::mt19937& rng, int n, bool grid) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::uniform_int_distribution<int> g(-3, 3);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    pts.push_back(grid ? Eigen::Vector2d(0.05 * g(rng), 0.05 * g(rng))
                       : Eigen::Vector2d(u(rng), u(rng)));
  }
  return pts;
}

TEST(SupportPolygonTest, ConvexHullMatchesBruteForceOnRandomPointSets) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 600; ++trial) {
    const bool grid = trial % 2 == 0;  // grids: duplicates and collinear points
    const int n = 1 + trial % SupportPolygon::kMaxVertices;
    const std::vector<Eigen::Vector2d> pts = RandomPoints(rng, n, grid);
    SupportPolygon poly;
    ASSERT_TRUE(poly.SetConvexHull(pts));
    std::set<std::pair<double, double>> ours;
    for (const auto& v : poly.vertices()) ours.insert({v.x(), v.y()});
    EXPECT_EQ(ours, BruteForceHullVertices(pts)) << "trial " << trial;
    EXPECT_EQ(ours.size(), static_cast<std::size_t>(poly.size()));
    if (poly.size() >= 3) {  // strictly convex, counter-clockwise
      for (int i = 0; i < poly.size(); ++i) {
        EXPECT_GT(Cross(poly.vertex(i), poly.vertex((i + 1) % poly.size()),
                        poly.vertex((i + 2) % poly.size())),
                  0);
      }
      for (const auto& p : pts) EXPECT_TRUE(poly.Contains(p)) << "trial " << trial;
    }
  }
}

TEST(SupportPolygonTest, ContainsAgreesWithHullGrowth) {
  // p is inside iff adding it does not grow the hull.
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Eigen::Vector2d> pts = RandomPoints(rng, 3 + trial % 20, false);
    SupportPolygon poly;
    ASSERT_TRUE(poly.SetConvexHull(pts));
    const Eigen::Vector2d p(u(rng), u(rng));
    pts.push_back(p);
    SupportPolygon grown;
    ASSERT_TRUE(grown.SetConvexHull(pts));
    const bool grows = grown.Area_m2() > poly.Area_m2() + 1e-15;
    EXPECT_EQ(poly.Contains(p), !grows) << "trial " << trial;
    EXPECT_EQ(poly.SignedDistance(p) > 0, !grows) << "trial " << trial;
  }
}

TEST(SupportPolygonTest, RectangleDistancesCentroidAndArea) {
  const std::vector<Eigen::Vector2d> rect = {{1, 0.5}, {-1, 0.5}, {-1, -0.5}, {1, -0.5}, {0, 0.5}};
  SupportPolygon poly;
  ASSERT_TRUE(poly.SetConvexHull(rect));
  EXPECT_EQ(poly.size(), 4);  // the collinear (0, 0.5) is dropped
  EXPECT_NEAR(poly.Area_m2(), 2.0, 1e-15);
  EXPECT_LE(poly.Centroid().norm(), 1e-15);
  EXPECT_NEAR(poly.SignedDistance({0.0, 0.0}), 0.5, 1e-15);
  EXPECT_NEAR(poly.SignedDistance({0.9, 0.0}), 0.1, 1e-15);
  EXPECT_NEAR(poly.SignedDistance({2.0, 0.0}), -1.0, 1e-15);
  EXPECT_NEAR(poly.SignedDistance({4.0, 4.5}), -5.0, 1e-15);  // (3, 4) from the corner
  EXPECT_TRUE(poly.Contains({0.7, 0.2}, 0.2));
  EXPECT_FALSE(poly.Contains({0.9, 0.2}, 0.2));
  SupportPolygon segment;  // a line support (paper §V: "a rectangle to a line")
  ASSERT_TRUE(segment.SetConvexHull(std::vector<Eigen::Vector2d>{{0, 0}, {1, 1}, {0.5, 0.5}}));
  EXPECT_EQ(segment.size(), 2);
  EXPECT_TRUE(segment.Contains({0.25, 0.25}));
  EXPECT_FALSE(segment.Contains({0.25, 0.3}));
  EXPECT_NEAR(segment.SignedDistance({1, 0}), -std::sqrt(0.5), 1e-15);
}

TEST(SupportPolygonTest, LeadingEdgeAndVertexOfAFall) {
  SupportPolygon poly;
  ASSERT_TRUE(
      poly.SetConvexHull(std::vector<Eigen::Vector2d>{{1, 0.5}, {-1, 0.5}, {-1, -0.5}, {1, -0.5}}));
  // Forward fall from the centre: the front edge, at its middle (a 2-D pendulum).
  LeadingBoundary b = poly.LeadingEdge({0, 0}, {3, 0});
  ASSERT_TRUE(b.valid);
  EXPECT_FALSE(b.is_vertex);
  EXPECT_LE((b.point - Eigen::Vector2d(1, 0)).norm(), 1e-15);
  EXPECT_NEAR(poly.SignedDistanceToEdge(b.edge, {1, 0.3}), 0.0, 1e-15);  // the front edge itself
  // Diagonal fall: the corner (a 3-D pendulum).
  b = poly.LeadingEdge({0, 0}, {2, 1});
  ASSERT_TRUE(b.valid);
  EXPECT_TRUE(b.is_vertex);
  EXPECT_LE((poly.vertex(b.vertex) - Eigen::Vector2d(1, 0.5)).norm(), 1e-15);
  // From outside (CoP estimate off the polygon): the support point in that direction.
  b = poly.LeadingEdgeInDirection({5, 5}, {-1, -0.1});
  ASSERT_TRUE(b.valid);
  EXPECT_TRUE(b.is_vertex);
  EXPECT_LE((b.point - Eigen::Vector2d(-1, -0.5)).norm(), 1e-15);
  EXPECT_FALSE(poly.LeadingEdge({0, 0}, {0, 0}).valid);
  EXPECT_FALSE(SupportPolygon().LeadingEdge({0, 0}, {1, 0}).valid);

  // Random polygons and interior origins: the reported point is on the boundary, on the ray.
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    ASSERT_TRUE(poly.SetConvexHull(RandomPoints(rng, 3 + trial % 30, false)));
    if (poly.size() < 3) continue;
    const Eigen::Vector2d from = poly.Centroid();
    const Eigen::Vector2d d(u(rng), u(rng));
    const LeadingBoundary lb = poly.LeadingEdgeInDirection(from, d, 0.0);
    ASSERT_TRUE(lb.valid);
    EXPECT_NEAR(poly.SignedDistance(lb.point), 0.0, 1e-12);
    EXPECT_NEAR(poly.SignedDistanceToEdge(lb.edge, lb.point), 0.0, 1e-12);
    const Eigen::Vector2d r = lb.point - from;
    EXPECT_NEAR(r.x() * d.y() - r.y() * d.x(), 0.0, 1e-12);
    EXPECT_GT(r.dot(d), 0.0);
  }
}

TEST(SupportPolygonTest, TooManyPointsIsReported) {
  std::vector<Eigen::Vector2d> pts(SupportPolygon::kMaxVertices + 1, Eigen::Vector2d::Zero());
  SupportPolygon poly;
  EXPECT_FALSE(poly.SetConvexHull(pts));
}

}  // namespace
}  // namespace safefall
