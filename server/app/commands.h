// Subcommands of the `safefall` executable. Each takes the arguments after its name and returns
// the process exit code; each prints usage on --help.
#pragma once

namespace safefall {

int RunServeCommand(int argc, char** argv);  // server/app/serve_command.cc
int RunTrialCommand(int argc, char** argv);  // server/app/trial_command.cc
int RunSweepCommand(int argc, char** argv);  // server/app/sweep_command.cc
int RunSweepMergeCommand(int argc, char** argv);
int RunFakeNaoCommand(int argc, char** argv);  // server/app/fake_nao_command.cc
// sweep --avoidance: server/app/avoidance_command.cc
int RunAvoidanceCommand(int argc, char** argv);

}  // namespace safefall
