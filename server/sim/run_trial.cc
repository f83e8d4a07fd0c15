// RunTrial: one headless push trial, free-running (no wall-clock pacing), deterministic.
#include "server/sim/simulation.h"

namespace safefall {

bool RunTrialOn(Simulation& sim, const TrialRequest& request, TrialResult* result,
                ApiError* error) {
  // Rebuilding the world is needed only when the profile or the objects change.
  if (sim.profile() != request.profile) {
    if (!sim.SetProfile(request.profile, error)) return false;
  }
  if (sim.objects() != request.objects && !sim.SetObjects(request.objects, error)) {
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
              ApiError* error) {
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
