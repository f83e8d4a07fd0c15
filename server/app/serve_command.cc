// `safefall serve`: the live simulation (LiveSession loop thread), the headless trial workers
// (TrialRunner) and the HTTP/WebSocket API (ApiServer, on this thread) until SIGINT/SIGTERM.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "server/api/api_server.h"
#include "server/api/api_service.h"
#include "server/api/json_codec.h"
#include "server/api/security.h"
#include "server/app/backend_registry.h"
#include "server/app/cli_util.h"
#include "server/app/commands.h"
#include "server/common/build_paths.h"
#include "server/nao/socket_util.h"
#include "server/session/live_session.h"
#include "server/session/trial_runner.h"
#include "server/session/trial_store.h"

namespace safefall {
namespace {

constexpr const char* kServeUsage =
    "usage: safefall serve [options]\n"
    "\n"
    "Runs the live NAO simulation with the HTTP/WebSocket API (docs/api.md) and the browser\n"
    "viewer on one port; with --robot, the same API and viewer against a real (or fake) NAO\n"
    "through the bridge on the robot (docs/nao.md).\n"
    "\n"
    "options:\n"
    "  --host ADDR         address to bind (default 127.0.0.1; a non-loopback address needs "
    "--token)\n"
    "  --port N            TCP port, 0 = any free one (default 8080)\n"
    "  --token T           require 'Authorization: Bearer T' on POST/PUT and ?token=T on the "
    "WebSocket\n"
    "  --web-root DIR      static files of the viewer (default: the source tree's web/)\n"
    "  --backend NAME      the live backend: sim (default) or nao (a robot behind the bridge)\n"
    "  --robot HOST:PORT   the bridge's link on the robot (selects --backend nao; default\n"
    "                      127.0.0.1:7100). The controller starts DISARMED: arm it with\n"
    "                      PUT /api/v1/controller {\"enabled\": true}; e-stop: POST "
    "/api/v1/robot/estop\n"
    "  --robot-control PORT\n"
    "                      a fake NAO's control channel (safefall fake-nao --control-port):\n"
    "                      POST /api/v1/push pushes it, a reset stands it up (a real robot has\n"
    "                      none: push answers 409)\n"
    "  --robot-wait S      at startup, retry a bridge that does not answer yet for S seconds\n"
    "                      (default 10, 0-600), then exit 1\n"
    "  --link-lost-cycles N  no sensor frame for N robot cycles: link lost (default 2.5, 1-100)\n"
    "  --link-stale-ms MS  refuse frames delayed MS more than the fastest (default 50, 1-1000)\n"
    "  --profile NAME      ideal (default) or nao_hardware (default with --robot: a robot has no\n"
    "                      ground truth)\n"
    "  --max-trials N      trial results kept, most recent first (default 100)\n"
    "  --data DIR          where trial results are kept across restarts (SQLite, DIR/trials.db;\n"
    "                      default $SAFEFALL_DATA_DIR, else $XDG_DATA_HOME/safefall, else\n"
    "                      ~/.local/share/safefall); ':memory:' keeps them in memory only\n"
    "  --max-trials-mb N   at most N MiB of stored trial results (default 256)\n"
    "  --trial-workers N   threads for POST /api/v1/trials (default 1)\n"
    "  --model-dir DIR     directory with scene.xml and nao.xml (default: models/nao)\n"
    "  --objects JSON|none objects of the live scene, e.g. '[{\"name\":\"vase\",\"x_m\":0.35,"
    "\"y_m\":0,\"radius_m\":0.06}]'\n"
    "                      (default: none; place them in the viewer or with PUT /api/v1/objects)\n"
    "  --demo-scene        the paper's Fig. 1 scene: one cylinder 'vase' 0.35 m in front of the\n"
    "                      robot (same as --objects with that object)\n"
    "  --paused            start with the simulation paused (not with --robot)\n"
    "  --max-connections N connections held at once, HTTP and WebSocket (default 256; 503 "
    "beyond)\n"
    "  --max-connections-per-client N\n"
    "                      of those from one IPv4 address or IPv6 /64 (default 64)\n"
    "  --header-timeout S  seconds for a request line + headers to arrive (default 5)\n"
    "  -h, --help          this text\n";

constexpr const char* kNoObjects = R"({"objects":[]})";
// The paper's Fig. 1: an object right in front of a robot pushed from behind.
constexpr const char* kDemoSceneObjects =
    R"({"objects":[{"name":"vase","x_m":0.35,"y_m":0.0,"radius_m":0.06,"height_m":0.3}]})";

constexpr const char* kCommand = "safefall serve";

int UsageError(const std::string& message) {
  std::fprintf(stderr, "safefall serve: %s\n(see safefall serve --help)\n", message.c_str());
  return 2;
}

bool ParseInt(std::string_view text, long lo, long hi, long* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const std::string s(text);
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace

int RunServeCommand(int argc, char** argv) {
  ApiServerOptions server_options;
  server_options.handle_signals = true;
  std::string backend = "sim";
  std::string profile_name = "ideal";
  std::string model_dir = DefaultModelDir();
  std::string objects_text = kNoObjects;
  long max_trials = static_cast<long>(TrialStore::kDefaultCapacity);
  long trial_workers = 1;
  bool paused = false;
  std::string data_dir = DefaultDataDir();
  long max_trials_mb = 256;
  bool profile_given = false;
  BackendOptions backend_options;

  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kServeUsage, stdout);
      return 0;
    }
    if (arg == "--paused") {
      paused = true;
      continue;
    }
    if (arg == "--demo-scene") {
      objects_text = kDemoSceneObjects;
      continue;
    }
    // Every other option takes a value: "--name value" or "--name=value".
    std::string name(arg), value;
    const std::size_t eq = name.find('=');
    if (name.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else if (name.rfind("--", 0) == 0) {
      if (i + 1 >= argc) return UsageError(name + " needs a value");
      value = argv[++i];
    } else {
      return UsageError("unexpected argument '" + name + "'");
    }
    long n = 0;
    if (name == "--host") {
      if (value.empty()) return UsageError("--host needs an address");
      server_options.host = value;
    } else if (name == "--port") {
      if (!ParseInt(value, 0, 65535, &n)) return UsageError("--port must be an integer 0-65535");
      server_options.port = static_cast<std::uint16_t>(n);
    } else if (name == "--token") {
      if (value.empty()) return UsageError("--token must not be empty");
      server_options.token = value;
    } else if (name == "--web-root") {
      server_options.web_root = value;
    } else if (name == "--backend") {
      backend = value;
    } else if (name == "--robot") {
      std::string host, message;
      std::uint16_t robot_port = 0;
      if (!net::SplitHostPort(value, &host, &robot_port, &message)) {
        return UsageError("--robot '" + value + "': " + message);
      }
      backend_options.robot_address = value;
      backend = "nao";
    } else if (name == "--robot-control") {
      if (!ParseInt(value, 1, 65535, &n)) {
        return UsageError(
            "--robot-control must be a port 1-65535 (the fake NAO's control channel)");
      }
      backend_options.robot_control_port = static_cast<std::uint16_t>(n);
    } else if (name == "--robot-wait") {  // seconds
      if (!cli::ParseDouble(value, name, 0.0, 600.0, &backend_options.robot_wait_s, kCommand)) {
        return 2;
      }
    } else if (name == "--link-lost-cycles") {  // robot cycles
      if (!cli::ParseDouble(value, name, 1.0, 100.0, &backend_options.link_lost_cycles, kCommand)) {
        return 2;
      }
    } else if (name == "--link-stale-ms") {
      if (!cli::ParseDouble(value, name, 1.0, 1000.0, &backend_options.link_stale_ms, kCommand)) {
        return 2;
      }
    } else if (name == "--profile") {
      profile_name = value;
      profile_given = true;
    } else if (name == "--max-trials") {
      if (!ParseInt(value, 1, 100000, &n)) return UsageError("--max-trials must be 1-100000");
      max_trials = n;
    } else if (name == "--trial-workers") {
      if (!ParseInt(value, 1, 64, &n)) return UsageError("--trial-workers must be 1-64");
      trial_workers = n;
    } else if (name == "--data") {
      if (value.empty()) return UsageError("--data needs a directory or :memory:");
      data_dir = value;
    } else if (name == "--max-trials-mb") {
      if (!ParseInt(value, 1, 1000000, &n)) return UsageError("--max-trials-mb must be 1-1000000");
      max_trials_mb = n;
    } else if (name == "--max-connections") {
      if (!ParseInt(value, 1, 100000, &n)) {
        return UsageError("--max-connections must be an integer 1-100000");
      }
      server_options.max_connections = static_cast<std::size_t>(n);
    } else if (name == "--max-connections-per-client") {
      if (!ParseInt(value, 1, 100000, &n)) {
        return UsageError("--max-connections-per-client must be an integer 1-100000");
      }
      server_options.max_connections_per_client = static_cast<std::size_t>(n);
    } else if (name == "--header-timeout") {  // seconds
      if (!cli::ParseDouble(value, name, 0.1, 300.0, &server_options.http_header_timeout_s,
                            kCommand)) {
        return 2;
      }
    } else if (name == "--model-dir") {
      model_dir = value;
    } else if (name == "--objects") {
      objects_text =
          value == "none" ? std::string(kNoObjects) : std::string(R"({"objects":)") + value + "}";
    } else {
      return UsageError("unknown option '" + name + "'");
    }
  }

  {
    const std::vector<std::string> names = BackendNames();
    if (std::find(names.begin(), names.end(), backend) == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      return UsageError("--backend must be one of: " + list + " (not '" + backend + "')");
    }
  }
  if (backend != "nao" && backend_options.robot_control_port != 0) {
    return UsageError("--robot-control needs --robot HOST:PORT (or --backend nao)");
  }
  if (backend == "nao" && paused) {  // was accepted and ignored
    return UsageError("--paused: a robot cannot be paused (it is paced by its own frames)");
  }
  if (backend == "nao" && !profile_given) profile_name = "nao_hardware";
  Profile profile;
  if (!Profile::FromName(profile_name, profile)) {
    return UsageError("--profile must be ideal or nao_hardware");
  }
  if (backend == "nao" && profile.ground_truth_pose) {
    return UsageError("--profile " + profile_name +
                      " needs ground truth, which a robot does not have (use nao_hardware)");
  }
  std::string error;
  if (!CheckBindSecurity(server_options.host, server_options.token, &error)) {
    return UsageError(error);
  }
  std::vector<ObjectSpec> objects;
  {
    nlohmann::json body;
    ApiError e;
    if (!ParseJsonBody(objects_text, &body, &e) || !ParseObjects(body, &objects, &e)) {
      return UsageError("--objects: " + e.message);
    }
  }

  TrialStore store(static_cast<std::size_t>(max_trials));
  if (data_dir != ":memory:") {
    if (data_dir.empty()) {
      return UsageError("no data directory: set HOME or pass --data DIR (or --data :memory:)");
    }
    TrialDbOptions db_options;
    db_options.dir = data_dir;
    db_options.max_trials = static_cast<std::size_t>(max_trials);
    db_options.max_bytes = static_cast<std::size_t>(max_trials_mb) * 1024 * 1024;
    std::unique_ptr<TrialDb> db = TrialDb::Open(db_options, &error);
    if (!db) {
      std::fprintf(stderr, "safefall serve: %s\n", error.c_str());
      return 1;
    }
    std::fprintf(stderr, "safefall serve: trials in %s (%zu stored)\n", db->path().c_str(),
                 db->Count());
    store.AttachDatabase(std::move(db),
                         {[](const TrialResult& r) { return DumpJson(TrialSummaryToJson(r)); },
                          [](const TrialResult& r) { return DumpJson(ToJson(r)); }});
  }
  backend_options.name = backend;
  backend_options.model_dir = model_dir;
  backend_options.profile = profile;
  backend_options.objects = objects;
  backend_options.start_paused = paused;
  std::unique_ptr<LiveBackend> live_backend = CreateBackend(backend_options, &error);
  if (!live_backend) {
    std::fprintf(stderr, "safefall serve: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<LiveSession> live =
      LiveSession::Create(LiveSessionOptions{}, std::move(live_backend), &store);
  TrialRunnerOptions runner_options;
  runner_options.model_dir = model_dir;
  runner_options.worker_threads = static_cast<int>(trial_workers);
  TrialRunner runner(runner_options, &store);

  ApiServiceOptions service_options;
  service_options.trial_defaults.profile = profile;
  ApiService service(service_options, live.get(), &store, &runner);
  {
    ApiServer server(server_options, &service);
    if (!server.Listen(&error)) {
      std::fprintf(stderr, "safefall serve: %s\n", error.c_str());
      return 1;
    }
    live->Start();
    std::string shown = server_options.host;
    if (shown.find(':') != std::string::npos && shown.front() != '[') shown = "[" + shown + "]";
    std::printf("safefall serve: listening on http://%s:%u/ (API under /api/v1/, Ctrl-C to stop)\n",
                shown.c_str(), static_cast<unsigned>(server.port()));
    std::fflush(stdout);
    server.Run();  // returns after the graceful shutdown
    runner.Stop();
    live->Stop();
  }
  std::fputs("safefall serve: stopped\n", stderr);
  return 0;
}

}  // namespace safefall
