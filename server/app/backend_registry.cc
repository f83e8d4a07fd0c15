#include "server/app/backend_registry.h"

#include "server/sim/sim_backend.h"

namespace safefall {

std::vector<std::string> BackendNames() { return {"sim"}; }

std::unique_ptr<LiveBackend> CreateBackend(const BackendOptions& options, std::string* error) {
  if (options.name == "sim") {
    SimBackendOptions sim;
    sim.sim.model_dir = options.model_dir;
    sim.sim.profile = options.profile;
    sim.sim.controller = options.controller;
    sim.sim.objects = options.objects;
    sim.start_paused = options.start_paused;
    std::string message;
    auto backend = SimBackend::Create(sim, &message);
    if (!backend) *error = "cannot load the model from " + options.model_dir + ": " + message;
    return backend;
  }
  std::string names;
  for (const std::string& n : BackendNames()) names += (names.empty() ? "" : ", ") + n;
  *error = "--backend must be one of: " + names + " (not '" + options.name + "')";
  return nullptr;
}

}  // namespace safefall
