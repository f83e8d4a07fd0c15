// `safefall <command> [options]`: a thin dispatcher over the subcommands in commands.h.
#include <cstdio>
#include <cstring>
#include <string_view>

#include "server/app/commands.h"

namespace {

constexpr const char* kUsage =
    "safefall " SAFEFALL_VERSION
    " - NAO direction-changing fall control in MuJoCo\n"
    "\n"
    "usage: safefall <command> [options]     (safefall <command> --help for details)\n"
    "\n"
    "commands:\n"
    "  serve        run the live simulation with the HTTP/WebSocket API and the browser viewer\n"
    "  trial        run one headless push trial and print its result as JSON\n"
    "  sweep        run a grid or random sample of trials in parallel; JSON Lines + fall map\n"
    "  sweep-merge  join the shards of a sharded sweep\n"
    "  fake-nao     emulate a NAO (MuJoCo behind the robot's LoLA / DCM socket) for the bridge\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string_view command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "--version") {
    std::puts(SAFEFALL_VERSION);
    return 0;
  }
  if (command == "serve") return safefall::RunServeCommand(argc - 1, argv + 1);
  if (command == "trial") return safefall::RunTrialCommand(argc - 1, argv + 1);
  if (command == "sweep") return safefall::RunSweepCommand(argc - 1, argv + 1);
  if (command == "fake-nao") return safefall::RunFakeNaoCommand(argc - 1, argv + 1);
  if (command == "sweep-merge") return safefall::RunSweepMergeCommand(argc - 1, argv + 1);
  std::fprintf(stderr, "safefall: unknown command '%s'\n\n%s", argv[1], kUsage);
  return 2;
}
