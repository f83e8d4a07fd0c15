// The paper's rule for the foot/ground contact feature from one foot's 4 FSRs (§IV-B): "the
// contact is over an edge when two adjacent FSRs are ON and their values are equivalent while the
// other two are OFF. If one of them has a significantly higher value than the other, the
// controller interprets this a vertex contact." Features are numbered as the estimator's: 0–3 the
// sole corner (SoleRectangle::corners_A order: front-left, rear-left, rear-right, front-right),
// 4 + i the edge from corner i to corner i + 1 (4 left, 5 rear, 6 right, 7 front), 8 flat.
//
// Reads: one foot's FSR forces in NAOqi order (FL, FR, RL, RR) [N]. Params: FsrContactRule.
#pragma once

#include <array>

namespace safefall {

inline constexpr int kContactFeatureFlat = 8;
inline constexpr int kContactFeatureUnknown = -1;

struct FsrContactRule {
  double on_threshold_N = 1.0;  // an FSR is ON above this (the paper's "tuned threshold")
  double vertex_ratio = 2.0;    // of two ON neighbours, one this × the other is a vertex
};

// The contact feature the FSRs show, or kContactFeatureUnknown when the rule says nothing (no FSR
// ON — the foot is unloaded or pivots outside the sensors — three ON, or two diagonal ones). Four
// ON is flat.
int FsrContactFeature(const std::array<double, 4>& fsr_N, const FsrContactRule& rule);

}  // namespace safefall
