// The live backends `safefall serve --backend NAME` can run: the one place a new backend is
// registered (docs/architecture.md *Adding a backend*). Everything above (server/session,
// server/api) sees only the LiveBackend interface.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "server/backend/live_backend.h"

namespace safefall {

// What every backend is created from (`safefall serve` options).
struct BackendOptions {
  std::string name = "sim";
  std::string model_dir;  // scene.xml + nao.xml
  Profile profile;
  FallControllerConfig controller;
  std::vector<ObjectSpec> objects;
  bool start_paused = false;  // backends that can pause
};

// The names CreateBackend accepts, in the order --help lists them.
std::vector<std::string> BackendNames();

// The backend called options.name; nullptr and *error (naming the problem) on failure.
std::unique_ptr<LiveBackend> CreateBackend(const BackendOptions& options, std::string* error);

}  // namespace safefall
