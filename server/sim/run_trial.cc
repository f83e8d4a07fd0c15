// RunTrial: one headless push trial, free-running (no wall-clock pacing), deterministic.
#include "server/sim/simulation.h"

namespace safefall {
namespace {

bool SameObjects(const std::vector<ObjectSpec>& a, const std::vector<ObjectSpec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || a[i].x_m != b[i].x_m || a[i].y_m != b[i].y_m ||
        a[i].radius_m != b[i].radius_m || a[i].height_m != b[i].height_m ||
        a[i].weight != b[i].weight) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool RunTrialOn(Simulation& sim, const TrialRequest& request, TrialResult* result,
                SimError* error) {
  // Rebuilding the world is needed only when the profile or the objects change.
  if (sim.profile().name != request.profile.name ||
      sim.profile().control_period_s != request.profile.control_period_s ||
      sim.profile().command_latency_s != request.profile.command_latency_s ||
      sim.profile().joint_angle_noise_rad != request.profile.joint_angle_noise_rad ||
      sim.profile().imu_angle_noise_rad != request.profile.imu_angle_noise_rad ||
      sim.profile().fsr_noise_N != request.profile.fsr_noise_N ||
      sim.profile().yaw_drift_rad_s != request.profile.yaw_drift_rad_s ||
      sim.profile().joint_velocities != request.profile.joint_velocities ||
      sim.profile().ground_truth_pose != request.profile.ground_truth_pose ||
      sim.profile().has_yaw != request.profile.has_yaw ||
      sim.profile().torque_scale != request.profile.torque_scale) {
    if (!sim.SetProfile(request.profile, error)) return false;
  }
  if (!SameObjects(sim.objects(), request.objects) && !sim.SetObjects(request.objects, error)) {
    return false;
  }
  if (!sim.SetController(request.controller, error)) return false;
  if (!sim.Reset(request.pose, request.seed, error)) return false;
  sim.SetTrialMaxTime(request.max_time_s);
  while (sim.time_s() + 1e-9 < request.push_delay_s) sim.StepControl();
  if (sim.Push(request.push, error) == 0) return false;
  const double end_s = sim.time_s() + request.max_time_s + 1.0;  // the recorder ends it first
  while (!sim.TrialFinished() && sim.time_s() < end_s) sim.StepControl();
  auto taken = sim.TakeFinishedTrial();
  if (!taken) {
    *error = {"conflict", "trial did not finish within max_time_s", "max_time_s"};
    return false;
  }
  *result = std::move(*taken);
  result->source = "api";
  result->request = request;
  return true;
}

bool RunTrial(const TrialRequest& request, const std::string& model_dir, TrialResult* result,
              SimError* error) {
  SimulationOptions options;
  options.model_dir = model_dir;
  options.profile = request.profile;
  options.controller = request.controller;
  options.objects = request.objects;
  std::string message;
  auto sim = Simulation::Create(options, &message);
  if (!sim) {
    *error = {"bad_request", message, ""};
    return false;
  }
  return RunTrialOn(*sim, request, result, error);
}

}  // namespace safefall
