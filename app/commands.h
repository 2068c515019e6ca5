// The `strider` program's subcommands. Each Register* adds one subcommand with
// its flags to the CLI11 app and sets the function that runs it; flags are
// parsed once, here at the edge, into options structs.
#pragma once

#include <CLI/CLI.hpp>

namespace strider::app {

// The exit code a subcommand sets for main() to return.
int& ExitCode();

void RegisterRollout(CLI::App& app);
void RegisterParity(CLI::App& app);
void RegisterBench(CLI::App& app);
void RegisterBenchA3c(CLI::App* bench);     // bench a3c-server, bench a3c (under `bench`)
void RegisterBenchVerify(CLI::App* bench);  // bench verify (under `bench`)
void RegisterEs(CLI::App& app);             // train, coordinator, worker
void RegisterEvaluate(CLI::App& app);
void RegisterInspect(CLI::App& app);
void RegisterRender(CLI::App& app);   // render (render/)
void RegisterPlot(CLI::App& app);     // plot (gnuplot)
void RegisterCompare(CLI::App& app);  // compare (ES versus A3C)
void RegisterKeygen(CLI::App& app);   // keygen (CURVE key pairs)
void RegisterSeal(CLI::App& app);     // seal (checksums for older checkpoints)

}  // namespace strider::app
