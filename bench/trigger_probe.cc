// trigger_probe: the trigger's timeline in one trial (docs/controller.md *Trigger at 30 Hz*).
// Runs the trial request as `safefall trial` does and prints, per control tick from the push
// start (at the instant the controller reads its sensors), the controller's phase after the tick,
// the estimated and the true lean, CoM velocity and capture point (the true one from MuJoCo:
// subtree CoM and its velocity), their signed distance to the estimated support polygon, and the
// lowest sole height of each foot.
//   build/bench/trigger_probe --json '<trial request>'
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>

#include "bench/probe_trial.h"
#include "controller/fall/fall_controller.h"
#include "controller/heading.h"
#include "controller/solver/support_polygon.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

int Main(int argc, char** argv) {
  std::string json_text;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_text = argv[++i];
  }
  TrialRequest request;
  int exit_code = 0;
  auto sim = StartPushedTrial(json_text, nullptr, &request, &exit_code);
  if (!sim) return exit_code;
  const double t0 = sim->time_s();
  const FallController& c = sim->controller();
  const MujocoWorld& w = sim->world();
  const mjModel* m = w.model();
  mjData* scratch = mj_makeData(m);
  const int torso = w.scene().torso_body;
  std::printf(
      "# t-t_push phase | lean est true [deg] | v_com est (x y) true (x y) [m/s] | xi est true "
      "margin to est polygon [m] | sole low z L R [mm]\n");
  while (!sim->TrialFinished() && sim->time_s() < t0 + request.max_time_s) {
    const double t_read = sim->time_s();  // the controller reads its sensors now
    mj_copyData(scratch, m, w.data());
    mj_subtreeVel(m, scratch);
    const Eigen::Vector3d com = w.RobotCom();
    const Eigen::Vector3d v(scratch->subtree_linvel + 3 * torso);
    const Eigen::Quaterniond qt(scratch->xquat[4 * torso], scratch->xquat[4 * torso + 1],
                                scratch->xquat[4 * torso + 2], scratch->xquat[4 * torso + 3]);
    const double lean_true = std::acos(std::clamp((qt * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
    if (!sim->StepControl()) break;
    const RobotState& s = c.state();
    const Eigen::Vector2d xi_true = com.head<2>() + v.head<2>() / std::sqrt(9.81 / com.z());
    SupportPolygon poly;
    (void)poly.SetConvexHull(std::span<const Eigen::Vector2d>(
        s.support_polygon_W.data(), static_cast<std::size_t>(s.support_polygon_size)));
    double low[2] = {1e9, 1e9};
    for (int f = 0; f < 2; ++f)
      for (const Eigen::Vector3d& k : s.sole_corners_W[f]) low[f] = std::min(low[f], k.z());
    std::printf("%.3f %-9s | %5.1f %5.1f | %6.3f %6.3f  %6.3f %6.3f | %+.3f %+.3f | %4.0f %4.0f\n",
                t_read - t0, std::string(FallPhaseName(c.status().phase)).c_str(),
                s.lean_rad * kDegPerRad, lean_true * kDegPerRad, s.v_W_com.x(), s.v_W_com.y(),
                v.x(), v.y(), poly.SignedDistance(s.p_W_capture_point),
                poly.SignedDistance(xi_true), low[0] * 1e3, low[1] * 1e3);
  }
  mj_deleteData(scratch);
  return 0;
}

}  // namespace
}  // namespace safefall

int main(int argc, char** argv) { return safefall::Main(argc, argv); }
