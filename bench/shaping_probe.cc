// shaping_probe: what limits inertia shaping's CoM shift in one trial (docs/controller.md *What
// limits single-support shaping*). Runs the trial request as `safefall trial` does and prints,
// per control tick from the trigger, the CoM (commanded and measured) against the shift's target
// and the stance sole's edges in the target frame G, the joint speeds against their limits, the
// actuators at their torque limit, the shift's IK residual and speed scale; then a summary.
//   build/bench/shaping_probe --json '<trial request>' [--every N] [--set NAME=VALUE]...
// NAME: com_shift.max_speed_m_s, com_shift.gain_1_s, com_shift.margin_m, shaping_inertia (0/1),
// shaping_com_shift (0/1).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/probe_trial.h"
#include "controller/fall/fall_controller.h"
#include "controller/fall/pivot_bound.h"
#include "controller/fall/predictor_input.h"
#include "controller/heading.h"
#include "controller/joint_speed_limits.h"
#include "controller/solver/solver_data.h"
#include "controller/solver/support_polygon.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

// What any CoP on the stance sole could do from the trigger state (the project's rigid-body
// FallPredictor, the model the controller predicts with): the fall heading about each corner of
// the stance sole held as the pivot for the whole fall (the CoP at that corner: the most a
// stance ankle can bend the fall), with the CoM moved by `shift` along f_d first.
void PrintPivotBound(const FallController& c, const Eigen::Vector3d& p_W_rest, Side stance,
                     const Eigen::Vector2d& f_W) {
  const RobotState& st = c.state();
  const RobotModel& model = *c.model();
  SolverData data(model);
  const FallPredictorInput in =
      PredictorInputFrom(st, model, data, p_W_rest, c.params().fallen_com_height_fraction);
  FallPredictor predictor;
  const double z = st.p_W_com.z();
  const double omega = std::sqrt(9.81 / z);
  const Eigen::Vector2d xi = st.p_W_com.head<2>() + st.v_W_com.head<2>() / omega;
  std::printf(
      "# bound at the trigger: CoM (%.3f, %.3f, %.3f) v (%.2f, %.2f), capture point (%.3f, "
      "%.3f), rest CoM (%.3f, %.3f), world frame\n",
      st.p_W_com.x(), st.p_W_com.y(), z, st.v_W_com.x(), st.v_W_com.y(), xi.x(), xi.y(),
      p_W_rest.x(), p_W_rest.y());
  std::printf(
      "# heading [deg] about each stance-sole corner (pivot for the whole fall), CoM "
      "moved by d along f_d first:\n#   corner (x, y)      d=0    2cm    4cm    6cm    "
      "8cm\n");
  for (const Eigen::Vector3d& k : st.sole_corners_W[Index(stance)]) {
    const Eigen::Vector2d v = k.head<2>();
    std::printf("#   (%.3f, %.3f)", v.x(), v.y());
    for (double d : {0.0, 0.02, 0.04, 0.06, 0.08}) {
      const FallPrediction pr = PredictAboutCorner(predictor, v, in, d * f_W);
      std::printf(" %6.1f%s", pr.heading_deg, pr.falls ? "" : "*");
    }
    std::printf("\n");
  }
  // The whole stance sole (the predictor picks the pivot) and the current polygon.
  const std::array<Eigen::Vector2d, 4> sole = CornersXY(st.sole_corners_W[Index(stance)]);
  SupportPolygon poly;
  (void)poly.SetConvexHull(std::span<const Eigen::Vector2d>(sole.data(), 4));
  std::printf("#   the stance sole, pivot chosen by the predictor:");
  for (double d : {0.0, 0.02, 0.04, 0.06, 0.08}) {
    FallPredictorInput shifted = in;
    shifted.p_W_com.head<2>() += d * f_W;
    std::printf(" %6.1f", predictor.Predict(poly, shifted).heading_deg);
  }
  std::printf("\n");
}

bool SetParam(FallControllerParams& p, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return false;
  const std::string k = kv.substr(0, eq);
  const double v = std::atof(kv.c_str() + eq + 1);
  if (k == "com_shift.max_speed_m_s")
    p.com_shift.max_speed_m_s = v;
  else if (k == "com_shift.gain_1_s")
    p.com_shift.gain_1_s = v;
  else if (k == "com_shift.margin_m")
    p.com_shift.margin_m = v;
  else if (k == "shaping_inertia")
    p.shaping_inertia = v != 0.0;
  else if (k == "shaping_com_shift")
    p.shaping_com_shift = v != 0.0;

  else
    return false;
  return true;
}

int Main(int argc, char** argv) {
  std::string json_text;
  int every = 1;
  FallControllerParams params;
  params.record_shaping_probe = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
      json_text = argv[++i];
    else if (!std::strcmp(argv[i], "--every") && i + 1 < argc)
      every = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--set") && i + 1 < argc) {
      if (!SetParam(params, argv[++i])) {
        std::fprintf(stderr, "unknown --set %s\n", argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: shaping_probe --json REQUEST [--every N] [--set K=V]...\n");
      return 2;
    }
  }
  TrialRequest request;
  int exit_code = 0;
  auto sim = StartPushedTrial(json_text, &params, &request, &exit_code);
  if (!sim) return exit_code;
  const FallController& c = sim->controller();
  const MujocoWorld& w = sim->world();
  const Eigen::Vector3d p_W_rest = w.RobotCom();
  bool bound_printed = false;
  const mjModel* m = w.model();
  const SceneModel& scene = w.scene();
  const double dt = sim->control_period_s();
  const double torque_scale = request.profile.torque_scale;
  JointVector q_prev{};
  bool have_prev = false;
  double t_trigger = -1.0, t_out_side = -1.0, t_front = -1.0;
  Eigen::Vector2d c0 = Eigen::Vector2d::Zero();
  double max_cmd_along = -1e9, max_meas_along = -1e9;
  int ticks = 0, ticks_speed_sat = 0, ticks_torque_sat = 0;
  double sum_shift_scale = 0.0, sum_residual = 0.0;
  std::array<int, kNumJoints> speed_sat_count{}, torque_sat_count{};
  std::printf(
      "# t[s] phase | CoM_G cmd (x,y) meas (x,y) | target (x,y) | sole_G x[min,max] "
      "y[min,max] | v_d |v_d| ach | shift_scale inertia_scale | max q̇cmd/lim (joint) "
      "n_at_lim | torque-saturated joints\n");
  const double end_s = sim->time_s() + request.max_time_s + 1.0;
  int tick = 0;
  while (!sim->TrialFinished() && sim->time_s() < end_s) {
    if (!sim->StepControl()) break;
    const FallStatus& st = c.status();
    const ShapingProbe& p = c.shaping_probe();
    if (st.phase == FallPhase::kBalancing || !p.active) continue;
    if (t_trigger < 0.0) t_trigger = st.trigger_time_s.value_or(sim->time_s());
    if (!bound_printed) {
      bound_printed = true;
      const Eigen::Vector3d f3 =
          p.X_W_frame.linear() * Eigen::Vector3d(p.feature.f_A.x(), p.feature.f_A.y(), 0.0);
      PrintPivotBound(c, p_W_rest, p.stance, f3.head<2>().normalized());
    }
    const Eigen::Isometry3d X_G_W = p.X_W_frame.inverse();
    const Eigen::Vector2d com_meas = (X_G_W * w.RobotCom()).head<2>();
    const Eigen::Vector2d f = p.feature.f_A;
    if (ticks == 0) c0 = com_meas;
    // The stance sole in G.
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (const Eigen::Vector3d& k : c.state().sole_corners_W[Index(p.stance)]) {
      const Eigen::Vector3d g = X_G_W * k;
      xmin = std::min(xmin, g.x()), xmax = std::max(xmax, g.x());
      ymin = std::min(ymin, g.y()), ymax = std::max(ymax, g.y());
    }
    // Out of the sole across f_d (the side the robot falls off) / past it along f_d.
    const Eigen::Vector2d a(-f.y(), f.x());
    if (t_out_side < 0.0 && (com_meas.y() < ymin || com_meas.y() > ymax))
      t_out_side = sim->time_s();
    if (t_front < 0.0 && f.x() > 0.5 && com_meas.x() > xmax) t_front = sim->time_s();
    max_cmd_along = std::max(max_cmd_along, f.dot(p.com_cmd));
    max_meas_along = std::max(max_meas_along, f.dot(com_meas));
    // Joint speed of the command, against the limit.
    double worst = 0.0;
    int worst_j = 0, n_at = 0;
    if (have_prev) {
      for (int j = 0; j < kNumJoints; ++j) {
        if (j == kRHipYawPitch) continue;
        const double r = std::abs(p.q_cmd_rad[j] - q_prev[j]) / dt / kJointMaxSpeed_rad_s[j];
        if (r > worst) worst = r, worst_j = j;
        if (r > 0.98) ++n_at, ++speed_sat_count[j];
      }
    }
    q_prev = p.q_cmd_rad;
    have_prev = true;
    // Torque saturation: |actuator force| at ≥ 98 % of the force range × torque scale.
    std::string sat;
    const mjData* d = w.data();
    for (int j = 0; j < kNumJoints; ++j) {
      const int act = scene.actuator[j];
      if (act < 0) continue;
      const double range =
          std::max(-m->actuator_forcerange[2 * act], m->actuator_forcerange[2 * act + 1]);
      if (range <= 0.0) continue;
      if (std::abs(d->actuator_force[act]) >= 0.98 * torque_scale * range) {
        sat += std::string(kJointNames[j]) + " ";
        ++torque_sat_count[j];
      }
    }
    // Commanded angles at their ranges; the stance leg's tracking error (measured − commanded).
    std::string at_range;
    for (int j = 0; j < kNumJoints; ++j) {
      if (j == kRHipYawPitch) continue;
      const JointLimit& lim = c.model()->Limit(static_cast<JointId>(j));
      if (p.q_cmd_rad[j] <= lim.lower_rad + 1e-4 || p.q_cmd_rad[j] >= lim.upper_rad - 1e-4)
        at_range += std::string(kJointNames[j]) + " ";
    }
    const int j0 = p.stance == Side::kLeft ? kLHipRoll : kRHipRoll;
    char track[160];
    std::snprintf(track, sizeof track, "err hipR %+.3f hipP %+.3f knee %+.3f ankP %+.3f ankR %+.3f",
                  d->qpos[scene.joint_qpos[j0]] - p.q_cmd_rad[j0],
                  d->qpos[scene.joint_qpos[j0 + 1]] - p.q_cmd_rad[j0 + 1],
                  d->qpos[scene.joint_qpos[j0 + 2]] - p.q_cmd_rad[j0 + 2],
                  d->qpos[scene.joint_qpos[j0 + 3]] - p.q_cmd_rad[j0 + 3],
                  d->qpos[scene.joint_qpos[j0 + 4]] - p.q_cmd_rad[j0 + 4]);
    // The CoM velocity and the CoP in G, the lateral and forward capture point.
    const Eigen::Vector3d v_G = X_G_W.linear() * c.state().v_W_com;
    const double z = c.state().p_W_com.z();
    const double omega = std::sqrt(9.81 / std::max(z, 0.05));
    const Eigen::Vector2d xi = com_meas + v_G.head<2>() / omega;
    Eigen::Vector2d cop(NAN, NAN);
    if (c.state().has_cop) {
      cop = (X_G_W * Eigen::Vector3d(c.state().p_W_cop.x(), c.state().p_W_cop.y(), 0.0)).head<2>();
    }
    ++ticks;
    if (n_at > 0) ++ticks_speed_sat;
    if (!sat.empty()) ++ticks_torque_sat;
    sum_shift_scale += p.shift_scale;
    const double vd = p.v_d.norm();
    const double residual = vd > 1e-6 ? (p.v_d - p.v_achieved).norm() / vd : 0.0;
    sum_residual += residual;
    if (tick++ % every == 0) {
      std::printf(
          "%.3f %s | %6.3f %6.3f  %6.3f %6.3f | %6.3f %6.3f | [%6.3f %6.3f] [%6.3f %6.3f] "
          "| %5.2f %5.2f | %4.2f %4.2f | %4.2f (%s) %d | %s| range: %s| %s | v (%.2f %.2f) "
          "xi (%.3f %.3f) cop (%.3f %.3f)\n",
          sim->time_s(), std::string(FallPhaseName(st.phase)).c_str(), p.com_cmd.x(), p.com_cmd.y(),
          com_meas.x(), com_meas.y(), p.target.x(), p.target.y(), xmin, xmax, ymin, ymax, vd,
          p.v_achieved.norm(), p.shift_scale, p.inertia_scale, worst,
          std::string(kJointNames[worst_j]).c_str(), n_at, sat.c_str(), at_range.c_str(), track,
          v_G.x(), v_G.y(), xi.x(), xi.y(), cop.x(), cop.y());
    }
  }
  auto taken = sim->TakeFinishedTrial();
  std::printf(
      "# summary: trigger %.3f s, stance %s, feature a (%.3f, %.3f) b (%.3f, %.3f), f_d "
      "(%.2f, %.2f)\n",
      t_trigger, c.shaping_probe().stance == Side::kLeft ? "left" : "right",
      c.shaping_probe().feature.a_A.x(), c.shaping_probe().feature.a_A.y(),
      c.shaping_probe().feature.b_A.x(), c.shaping_probe().feature.b_A.y(),
      c.shaping_probe().feature.f_A.x(), c.shaping_probe().feature.f_A.y());
  std::printf(
      "# CoM along f_d at the first acting tick %.3f m; max commanded %.3f, measured %.3f\n",
      c0.dot(c.shaping_probe().feature.f_A), max_cmd_along, max_meas_along);
  std::printf(
      "# CoM off the stance sole sideways at %.3f s (trigger + %.3f s); past its front "
      "edge at %.3f s\n",
      t_out_side, t_out_side >= 0 ? t_out_side - t_trigger : -1.0, t_front);
  std::printf(
      "# acting ticks %d: any joint at its speed limit on %d, torque-saturated on %d; mean "
      "shift speed scale %.2f, mean shift IK residual %.2f\n",
      ticks, ticks_speed_sat, ticks_torque_sat, ticks ? sum_shift_scale / ticks : 0.0,
      ticks ? sum_residual / ticks : 0.0);
  std::printf("# joints at the speed limit (ticks):");
  for (int j = 0; j < kNumJoints; ++j)
    if (speed_sat_count[j])
      std::printf(" %s %d", std::string(kJointNames[j]).c_str(), speed_sat_count[j]);
  std::printf("\n# joints torque-saturated (ticks):");
  for (int j = 0; j < kNumJoints; ++j)
    if (torque_sat_count[j])
      std::printf(" %s %d", std::string(kJointNames[j]).c_str(), torque_sat_count[j]);
  std::printf("\n");
  if (taken) {
    std::printf("# fall heading %.1f° (predicted %.1f°), fell %d\n",
                taken->fall_heading_deg.value_or(NAN), taken->predicted_heading_deg.value_or(NAN),
                taken->fell ? 1 : 0);
  }
  return 0;
}

}  // namespace
}  // namespace safefall

int main(int argc, char** argv) { return safefall::Main(argc, argv); }
