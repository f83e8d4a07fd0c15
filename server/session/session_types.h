// Plain types exchanged between the API layer and the live session loop (server/session):
// sim-control commands, their outcome, and session events. No behaviour, no JSON.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/backend/backend_types.h"

namespace safefall {

// The outcome of one command sent to the live session. `error.code` empty means success; the
// fields that the command produces are filled, the rest keep their defaults.
struct CommandOutcome {
  ApiError error;
  bool ok() const { return error.code.empty(); }
  int push_id = 0;                           // Push
  double applied_at_s = 0.0;                 // Push: sim time the push started
  SimStatus sim;                             // every command: pacing state after it
  FallControllerConfig controller;           // UpdateController
  std::vector<ObjectSpec> objects;           // SetObjects
  Profile profile;                           // SetProfile
  std::shared_ptr<const Snapshot> snapshot;  // Reset: the state right after it
};

// An event of the live session (docs/api.md WebSocket `event`): the simulation's own events
// ("push_started", "fall_detected", "action_started", "fallen", "sim_diverged") plus the
// session's ("reset", "trial_done").
struct SessionEvent {
  double t_s = 0.0;  // sim time
  std::string event;
  std::string detail;  // free text, may be empty
  int trial_id = 0;    // trial_done: id in the trial store
  int push_id = 0;     // push_started: the push's id, when known
  std::string cause;   // reset: request | objects | profile | sim_diverged
};

}  // namespace safefall
