// The probes' shared start (bench/*_probe.cc): a trial request as POST /api/v1/trials takes it,
// its simulation built (the controller's params replaced first when given), reset, stepped to the
// push and pushed — what `safefall trial` does before it runs the trial. The caller then steps
// it and reads what it measures.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "controller/fall/fall_controller.h"
#include "server/api/json_codec.h"
#include "server/sim/simulation.h"

namespace safefall {

// Null on failure, with the reason printed and *exit_code set (2 a bad request, 1 otherwise).
inline std::unique_ptr<Simulation> StartPushedTrial(const std::string& json_text,
                                                    const FallControllerParams* params,
                                                    TrialRequest* request, int* exit_code) {
  nlohmann::json body;
  ApiError error;
  if (!ParseJsonBody(json_text, &body, &error) ||
      !ParseTrialRequest(body, TrialRequest{}, request, &error)) {
    std::fprintf(stderr, "bad request: %s\n", error.message.c_str());
    *exit_code = 2;
    return nullptr;
  }
  *exit_code = 1;
  SimulationOptions options;
  options.profile = request->profile;
  options.controller = request->controller;
  options.objects = request->objects;
  std::string message;
  auto sim = Simulation::Create(options, &message);
  if (!sim) {
    std::fprintf(stderr, "%s\n", message.c_str());
    return nullptr;
  }
  if (params) sim->controller().SetParams(*params);
  if (!sim->SetController(request->controller, &error) ||
      !sim->Reset(request->pose, request->seed, &error)) {
    std::fprintf(stderr, "%s\n", error.message.c_str());
    return nullptr;
  }
  sim->SetTrialMaxTime(request->max_time_s);
  while (sim->time_s() + 1e-9 < request->push_delay_s) {
    if (!sim->StepControl()) {
      std::fprintf(stderr, "the simulation stopped before the push\n");
      return nullptr;
    }
  }
  if (sim->Push(request->push, &error) == 0) {
    std::fprintf(stderr, "%s\n", error.message.c_str());
    return nullptr;
  }
  *exit_code = 0;
  return sim;
}

}  // namespace safefall
