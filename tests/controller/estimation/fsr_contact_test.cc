// The paper's FSR edge/vertex rule (§IV-B), one foot's 4 FSRs in NAOqi order (FL, FR, RL, RR).
#include "controller/estimation/fsr_contact.h"

#include <gtest/gtest.h>

namespace safefall {
namespace {

// Feature numbers (fsr_contact.h): corners FL 0, RL 1, RR 2, FR 3; edges left 4, rear 5,
// right 6, front 7; flat 8.
TEST(FsrContact, TwoAdjacentEqualFsrsAreTheirEdge) {
  const FsrContactRule rule;
  EXPECT_EQ(FsrContactFeature({20.0, 18.0, 0.0, 0.0}, rule), 7);  // toes: front edge
  EXPECT_EQ(FsrContactFeature({0.0, 0.0, 15.0, 16.0}, rule), 5);  // heel: rear edge
  EXPECT_EQ(FsrContactFeature({12.0, 0.0, 13.0, 0.0}, rule), 4);  // left edge
  EXPECT_EQ(FsrContactFeature({0.0, 9.0, 0.0, 11.0}, rule), 6);   // right edge
}

TEST(FsrContact, OneFsrMuchHigherThanItsNeighbourIsAVertex) {
  const FsrContactRule rule;
  EXPECT_EQ(FsrContactFeature({25.0, 3.0, 0.0, 0.0}, rule), 0);  // front-left corner
  EXPECT_EQ(FsrContactFeature({3.0, 25.0, 0.0, 0.0}, rule), 3);  // front-right corner
  EXPECT_EQ(FsrContactFeature({0.0, 0.0, 0.2, 30.0}, rule), 2);  // one ON: rear-right corner
  EXPECT_EQ(FsrContactFeature({0.0, 0.0, 30.0, 0.5}, rule), 1);  // one ON: rear-left corner
}

TEST(FsrContact, TheRuleSaysNothingWhereThePaperGivesNoRule) {
  const FsrContactRule rule;
  EXPECT_EQ(FsrContactFeature({0.0, 0.0, 0.0, 0.0}, rule), kContactFeatureUnknown);     // unloaded
  EXPECT_EQ(FsrContactFeature({0.5, 0.9, 0.3, 0.0}, rule), kContactFeatureUnknown);     // all OFF
  EXPECT_EQ(FsrContactFeature({10.0, 0.0, 0.0, 10.0}, rule), kContactFeatureUnknown);   // diagonal
  EXPECT_EQ(FsrContactFeature({10.0, 10.0, 10.0, 0.0}, rule), kContactFeatureUnknown);  // three ON
  EXPECT_EQ(FsrContactFeature({13.0, 13.0, 13.0, 13.0}, rule), kContactFeatureFlat);    // four ON
}

TEST(FsrContact, TheThresholdAndRatioAreTheRulesParameters) {
  FsrContactRule rule;
  rule.on_threshold_N = 5.0;
  EXPECT_EQ(FsrContactFeature({20.0, 4.0, 0.0, 0.0}, rule), 0);  // 4 N is OFF now: a vertex
  rule.on_threshold_N = 1.0;
  rule.vertex_ratio = 6.0;
  EXPECT_EQ(FsrContactFeature({20.0, 4.0, 0.0, 0.0}, rule), 7);  // 5× is "equivalent" at 6×
}

}  // namespace
}  // namespace safefall
