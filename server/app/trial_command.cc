// `safefall trial`: one headless push trial, request as in POST /api/v1/trials, result JSON on
// stdout (docs/api.md *Trial result*).
#include <cstdio>
#include <cstring>
#include <string>

#include "server/api/json_codec.h"
#include "server/app/cli_util.h"
#include "server/app/commands.h"
#include "server/common/build_paths.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

constexpr const char* kCmd = "safefall trial";
constexpr const char* kUsage =
    "usage: safefall trial (--json '<request>' | --file request.json) [options]\n"
    "\n"
    "Runs one headless push trial (as POST /api/v1/trials) and prints the trial result JSON.\n"
    "\n"
    "  --json TEXT       the request, e.g.\n"
    "                    '{\"push\": {\"heading_deg\": 0, \"force_N\": 20, \"duration_s\": 0.3},\n"
    "                      \"controller\": {\"support_action\": \"lift_right\"}}'\n"
    "                    or with the linear actuator's rod:\n"
    "                    '{\"push\": {\"kind\": \"actuator\", \"heading_deg\": 0, \"speed_mps\": "
    "0.1,\n"
    "                      \"stroke_m\": 0.2, \"duration_s\": 3, \"release_on_trigger\": true}}'\n"
    "  --file PATH       read the request from a file ('-' = stdin)\n"
    "  --model-dir DIR   directory with scene.xml and nao.xml (default: the built-in models/nao)\n"
    "  --pretty          indent the JSON output\n"
    "  --summary         print only the outcome (no com_track / track / events)\n"
    "  -h, --help        this help\n"
    "\n"
    "Exit status: 0 on success, 2 on a bad request (the message names the field), 1 on a\n"
    "simulation failure (e.g. the model does not load).\n";

}  // namespace

int RunTrialCommand(int argc, char** argv) {
  std::string json_text, file, model_dir = DefaultModelDir();
  bool pretty = false, summary = false, bad = false, have_json = false, have_file = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    std::string value;
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--pretty") {
      pretty = true;
    } else if (arg == "--summary") {
      summary = true;
    } else if (cli::TakeValue(argc, argv, &i, "--json", &json_text, &bad, kCmd)) {
      have_json = true;
    } else if (cli::TakeValue(argc, argv, &i, "--file", &file, &bad, kCmd)) {
      have_file = true;
    } else if (cli::TakeValue(argc, argv, &i, "--model-dir", &model_dir, &bad, kCmd)) {
    } else {
      std::fprintf(stderr, "%s: unknown option '%s'\n\n%s", kCmd, argv[i], kUsage);
      return 2;
    }
    if (bad) return 2;
  }
  if (have_json == have_file) {
    std::fprintf(stderr, "%s: give exactly one of --json or --file\n\n%s", kCmd, kUsage);
    return 2;
  }
  if (have_file) {
    if (file == "-") {
      std::string all;
      char buf[4096];
      std::size_t n;
      while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0) all.append(buf, n);
      json_text = std::move(all);
    } else {
      auto text = cli::ReadFileOrComplain(file, kCmd);
      if (!text) return 2;
      json_text = std::move(*text);
    }
  }
  nlohmann::json body;
  ApiError error;
  TrialRequest request;
  if (!ParseJsonBody(json_text, &body, &error) ||
      !ParseTrialRequest(body, TrialRequest{}, &request, &error)) {
    std::fprintf(stderr, "%s: bad request: %s\n", kCmd, error.message.c_str());
    return 2;
  }
  TrialResult result;
  if (!RunTrial(request, model_dir, &result, &error)) {
    std::fprintf(stderr, "%s: %s\n", kCmd, error.message.c_str());
    return error.code == "bad_request" && !error.field.empty() ? 2 : 1;
  }
  result.source = "cli";
  const nlohmann::json out = summary ? TrialSummaryToJson(result) : ToJson(result);
  std::puts(pretty ? out.dump(2).c_str() : DumpJson(out).c_str());
  return 0;
}

}  // namespace safefall
