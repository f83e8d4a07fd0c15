// FallPredictor on hand-made polygons and states: edge hinge, corner with/without the corner →
// edge contact change (the paper's 114° vs 90°, §V-B), time to fall against the pendulum table.
#include "controller/fall/fall_predictor.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "controller/heading.h"

namespace safefall {
namespace {

SupportPolygon Foot() {  // 0.15 × 0.09 m sole, front edge at x = 0.1
  SupportPolygon p;
  const std::array<Eigen::Vector2d, 4> c = {Eigen::Vector2d(-0.05, 0.09),
                                            Eigen::Vector2d(-0.05, 0.0), Eigen::Vector2d(0.1, 0.0),
                                            Eigen::Vector2d(0.1, 0.09)};
  EXPECT_TRUE(p.SetConvexHull(c));
  return p;
}

FallPredictorInput State(const Eigen::Vector3d& c, const Eigen::Vector3d& v) {
  FallPredictorInput in;
  in.p_W_com = c;
  in.v_W_com = v;
  in.mass_kg = 5.3;
  in.I_W_com = Eigen::Vector3d(0.05, 0.05, 0.01).asDiagonal();
  in.p_W_origin = c.head<2>();
  in.fallen_com_height_m = 0.12;
  return in;
}

TEST(FallPredictor, ForwardTipAboutTheFrontEdgeFallsForward) {
  const FallPredictor predictor;
  const FallPrediction p = predictor.Predict(Foot(), State({0.09, 0.045, 0.27}, {0.2, 0, 0}));
  ASSERT_TRUE(p.valid);
  EXPECT_TRUE(p.falls);
  EXPECT_FALSE(p.pivot_is_vertex);
  EXPECT_NEAR(p.heading_deg, 0.0, 1.0);  // hinge: the outward normal of the front edge
  EXPECT_GT(p.time_to_fall_s, 0.1);
  EXPECT_LT(p.time_to_fall_s, 1.0);
}

TEST(FallPredictor, SubBarrierTiltSwingsBack) {
  const FallPredictor predictor;
  // CoM 4 cm behind the front edge, slow: the rigid body cannot get over the edge.
  const FallPrediction p = predictor.Predict(Foot(), State({0.06, 0.045, 0.27}, {0.05, 0, 0}));
  ASSERT_TRUE(p.valid);
  EXPECT_FALSE(p.falls);
}

// The paper's case: CoM just behind and right of the front-right corner, moving forward slowly
// (foot lifted on the right). A fixed corner contact sends it right-backward (> 100°, the
// paper's 114° kind of prediction when the corner is kept); with the contact change onto the
// right edge it falls right, along that edge's normal.
TEST(FallPredictor, ContactChangeFromCornerToEdgeStopsTheBackwardSwing) {
  const FallPredictorInput in = State({0.09, -0.015, 0.27}, {0.05, 0, 0});
  FallPredictorConfig fixed;
  fixed.model_contact_change = false;
  const FallPrediction f = FallPredictor(fixed).Predict(Foot(), in);
  const FallPrediction c = FallPredictor().Predict(Foot(), in);
  ASSERT_TRUE(f.pivot_is_vertex);
  ASSERT_TRUE(c.falls);
  EXPECT_TRUE(c.contact_changed);
  EXPECT_FALSE(f.contact_changed);
  EXPECT_GT(std::abs(f.heading_deg - c.heading_deg), 1.0);  // the model change matters
  EXPECT_NEAR(c.heading_deg, 90.0, 15.0);  // hinge about the right edge: its outward normal
}

// A backward fall over the inner heel corner after a lift (the stance sole at y ≥ 0, the CoM
// 1.5 cm to its right, moving back and a little left): the heel corner next to it is driven into
// the floor, but
// the CoM lies beyond the heel edge's end, so that edge cannot carry (its far corner would have
// to pull): the robot keeps turning about the corner and falls back-right. Rolling over the heel
// edge as a hinge instead gave a fall straight back (the benchmark's lifts in backward falls:
// predicted 155-175°, measured 125-150°).
TEST(FallPredictor, AnEdgeIsAHingeOnlyWithTheComOverIt) {
  const FallPredictorInput in = State({-0.02, -0.015, 0.27}, {-0.3, 0.05, 0});
  FallPredictorConfig old_rule;
  old_rule.hinge_needs_com_over_edge = false;
  const FallPrediction h = FallPredictor(old_rule).Predict(Foot(), in);
  const FallPrediction c = FallPredictor().Predict(Foot(), in);
  ASSERT_TRUE(c.valid);
  ASSERT_TRUE(c.falls);
  EXPECT_TRUE(c.pivot_is_vertex);
  EXPECT_TRUE(h.contact_changed);
  EXPECT_FALSE(c.contact_changed);
  EXPECT_LT(HeadingDistanceDeg(h.heading_deg, 180.0), 5.0) << "the heel edge as a hinge";
  EXPECT_GT(c.heading_deg, 100.0);
  EXPECT_LT(c.heading_deg, 170.0) << "about the corner: back and to the right";
}

// A foot the push has tipped onto its toes (7°: the heel corners 18 mm up), the push gone, the
// CoM 3.4 cm behind the toe and 1 cm right of the inner edge (the other foot lifted): the robot
// first rolls back about the toe's inner corner until the heel lands, then falls over the inner
// edge — with the CoM moved back by about its height × sin 7° (≈ 3.4 cm). On the sole taken flat
// the inner edge is a hinge from the start and the CoM keeps its x: the paper's lift measured 88°
// and was predicted 76° that way (docs/reproduction.md, e2).
TEST(FallPredictor, AFootOnItsToesRollsBackOntoItsHeelBeforeItFalls) {
  const FallPredictorInput in = State({0.066, -0.01, 0.275}, {0.07, 0, 0});
  const SupportPolygon foot = Foot();
  const double heel_z_m = 0.15 * std::sin(7.0 * M_PI / 180.0);
  const std::array<Eigen::Vector3d, 4> corners_W = {
      Eigen::Vector3d(-0.05, 0.09, heel_z_m), Eigen::Vector3d(-0.05, 0.0, heel_z_m),
      Eigen::Vector3d(0.1, 0.0, 0.0), Eigen::Vector3d(0.1, 0.09, 0.0)};
  const VertexHeights heights = VertexHeightsOf(foot, corners_W, 0.0);
  const FallPredictor predictor;
  const FallPrediction flat = predictor.Predict(foot, in);
  const FallPrediction tipped = predictor.Predict(foot, in, &heights);
  ASSERT_TRUE(flat.falls);
  ASSERT_TRUE(tipped.falls);
  EXPECT_FALSE(flat.pivot_is_vertex) << "flat: the inner edge is the hinge";
  EXPECT_TRUE(tipped.pivot_is_vertex) << "tipped: the toe's inner corner carries it";
  EXPECT_NEAR(tipped.p_W_pivot.x(), 0.1, 1e-9);
  EXPECT_NEAR(tipped.p_W_pivot.y(), 0.0, 1e-9);
  EXPECT_TRUE(tipped.contact_changed) << "the heel lands";
  EXPECT_LT(std::abs(flat.p_W_com_end.x() - 0.066), 0.005);
  const double back_m = 0.066 - tipped.p_W_com_end.x();
  EXPECT_GT(back_m, 0.02);
  EXPECT_LT(back_m, 0.045);
  EXPECT_GT(tipped.heading_deg, 92.0) << "to the right and a little back";
}

// Heights that do not tip the sole change nothing: the same prediction as without heights —
// corners within raised_vertex_m (3 mm) of the lowest (contact penetration under a lean), a sole
// lifted evenly, a fall toward the raised side (a foot on its toes falling back: the pivot the
// flat model picks is up), heights that are not finite.
TEST(FallPredictor, HeightsThatDoNotTipTheSolePredictAsWithout) {
  const FallPredictor predictor;
  auto heights = [](double a, double b, double c, double d) {
    VertexHeights h;
    h.height_m[0] = a;
    h.height_m[1] = b;
    h.height_m[2] = c;
    h.height_m[3] = d;
    return h;
  };
  const double heel_m = 0.018;  // a foot 7° on its toes (vertices 0, 1 are the heel's)
  struct Case {
    const char* what;
    FallPredictorInput in;
    VertexHeights h;
  };
  const Case cases[] = {
      {"mm apart, corner pivot", State({0.09, -0.015, 0.27}, {0.05, 0, 0}),
       heights(0.001, 0.0, 0.002, 0.0005)},
      {"mm apart, edge pivot", State({0.09, 0.045, 0.27}, {0.2, 0, 0}),
       heights(0.0025, 0.0, 0.001, 0.002)},
      {"lifted evenly", State({0.09, -0.015, 0.27}, {0.05, 0, 0}),
       heights(0.004, 0.004, 0.004, 0.004)},
      {"toward the raised heel", State({-0.02, -0.005, 0.27}, {-0.3, 0.1, 0}),
       heights(heel_m, heel_m, 0.0, 0.0)},
      {"not finite", State({0.09, -0.015, 0.27}, {0.05, 0, 0}),
       heights(heel_m, std::nan(""), 0.0, 0.0)},
  };
  for (const Case& c : cases) {
    const FallPrediction a = predictor.Predict(Foot(), c.in);
    const FallPrediction b = predictor.Predict(Foot(), c.in, &c.h);
    EXPECT_EQ(a.heading_deg, b.heading_deg) << c.what;
    EXPECT_EQ(a.time_to_fall_s, b.time_to_fall_s) << c.what;
    EXPECT_EQ(a.pivot_is_vertex, b.pivot_is_vertex) << c.what;
    EXPECT_EQ(a.contact_changed, b.contact_changed) << c.what;
  }
}

// An edge whose segment the CoM does not lie over is not taken as the hinge at the start either:
// the pivot is its nearer end.
TEST(FallPredictor, APivotEdgeBeyondTheComIsItsNearCorner) {
  // The capture point behind the heel edge, the CoM beyond the edge's right end.
  const FallPredictorInput in = State({-0.02, -0.005, 0.27}, {-0.3, 0.1, 0});
  FallPredictorConfig old_rule;
  old_rule.hinge_needs_com_over_edge = false;
  EXPECT_FALSE(FallPredictor(old_rule).Predict(Foot(), in).pivot_is_vertex);
  const FallPrediction c = FallPredictor().Predict(Foot(), in);
  ASSERT_TRUE(c.valid);
  EXPECT_TRUE(c.pivot_is_vertex);
  EXPECT_NEAR(c.p_W_pivot.x(), -0.05, 1e-9);
  EXPECT_NEAR(c.p_W_pivot.y(), 0.0, 1e-9);
}

// A tip over the corner of a square, exactly along its diagonal, must fall along the diagonal
// (heading −45°: toward +x +y, API headings clockwise) — with body inertia and as a point mass,
// with and without the corner → edge change (both adjacent corners land together). A point mass
// has no inertia about r = CoM − pivot: its spin about r is undetermined, and the predictor's
// pseudo-inverse keeps it at zero (a plain solve of the singular inertia spun it and bent the fall
// to −45.3° / −31.2°).
TEST(FallPredictor, DiagonalCornerTipKeepsItsSymmetryAlsoAsAPointMass) {
  SupportPolygon square;
  const std::array<Eigen::Vector2d, 4> c = {
      Eigen::Vector2d(0.05, 0.05), Eigen::Vector2d(-0.05, 0.05), Eigen::Vector2d(-0.05, -0.05),
      Eigen::Vector2d(0.05, -0.05)};
  ASSERT_TRUE(square.SetConvexHull(c));
  FallPredictorInput in = State({0.04, 0.04, 0.27}, {0.1, 0.1, 0.0});
  in.p_W_origin = Eigen::Vector2d::Zero();
  for (bool body_inertia : {true, false}) {
    for (bool contact_change : {true, false}) {
      FallPredictorConfig cfg;
      cfg.use_body_inertia = body_inertia;
      cfg.model_contact_change = contact_change;
      const FallPrediction p = FallPredictor(cfg).Predict(square, in);
      ASSERT_TRUE(p.valid);
      EXPECT_TRUE(p.pivot_is_vertex);
      EXPECT_TRUE(p.falls);
      EXPECT_NEAR(p.heading_deg, -45.0, 0.01) << body_inertia << contact_change;
    }
  }
}

TEST(FallPredictor, TimeToFallMatchesThePendulumTable) {
  // Rigid inverted pendulum (θ̈ = (g/l) sin θ): l = 0.27 m, θ0 = 10°, θ̇0 = 0.5 rad/s → 0.42 s to the
  // floor (90°); our end is the CoM at 0.12 m (≈ 64°), earlier. Point mass, hinge.
  FallPredictorConfig cfg;
  cfg.use_body_inertia = false;
  const double l = 0.27, th = 10.0 / kDegPerRad;
  const Eigen::Vector3d c(0.1 + l * std::sin(th), 0.045, l * std::cos(th));
  const Eigen::Vector3d v(0.5 * l * std::cos(th), 0.0, -0.5 * l * std::sin(th));
  const FallPrediction p = FallPredictor(cfg).Predict(Foot(), State(c, v));
  ASSERT_TRUE(p.falls);
  EXPECT_GT(p.time_to_fall_s, 0.25);
  EXPECT_LT(p.time_to_fall_s, 0.42);
}

TEST(FallPredictor, LipmTimeToDistance) {
  EXPECT_NEAR(FallPredictor::LipmTimeToDistance_s(0.01, 0.01 * std::exp(1.0), 6.0), 1.0 / 6.0,
              1e-12);
  EXPECT_TRUE(std::isinf(FallPredictor::LipmTimeToDistance_s(0.0, 0.1, 6.0)));
}

}  // namespace
}  // namespace safefall
