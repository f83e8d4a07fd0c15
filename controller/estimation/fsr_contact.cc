#include "controller/estimation/fsr_contact.h"

#include <utility>

namespace safefall {
namespace {

// NAOqi FSR order (FL, FR, RL, RR) → sole corner (FL, RL, RR, FR counter-clockwise).
constexpr std::array<int, 4> kCornerOfFsr = {0, 3, 1, 2};

}  // namespace

int FsrContactFeature(const std::array<double, 4>& fsr_N, const FsrContactRule& rule) {
  int on_count = 0;
  std::array<int, 4> on_corner{};
  std::array<double, 4> force_at_corner{};
  for (int f = 0; f < 4; ++f) {
    force_at_corner[kCornerOfFsr[f]] = fsr_N[f];
    if (fsr_N[f] > rule.on_threshold_N) on_corner[on_count++] = kCornerOfFsr[f];
  }
  if (on_count == 4) return kContactFeatureFlat;
  if (on_count == 1) return on_corner[0];
  if (on_count != 2) return kContactFeatureUnknown;
  int a = on_corner[0], b = on_corner[1];
  if (a > b) std::swap(a, b);
  const bool adjacent = b - a == 1 || (a == 0 && b == 3);
  if (!adjacent) return kContactFeatureUnknown;
  const double f_a = force_at_corner[a], f_b = force_at_corner[b];
  if (f_a > rule.vertex_ratio * f_b) return a;
  if (f_b > rule.vertex_ratio * f_a) return b;
  // Edge i runs from corner i to corner i + 1 (mod 4): (0,1) → 4, (1,2) → 5, (2,3) → 6, (0,3) → 7.
  return (a == 0 && b == 3) ? 7 : 4 + a;
}

}  // namespace safefall
