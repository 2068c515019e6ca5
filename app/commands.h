// The `strider` program's subcommands. Each Register* adds one subcommand with
// its flags to the CLI11 app and gives `commands` the function that runs it;
// flags are parsed once, here at the edge, into options structs. main()
// parses the command line, then runs the chosen subcommand's function and
// returns its exit code: no global carries it.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>

namespace strider::app {

// What a subcommand does once the whole command line is parsed; returns the
// process exit code.
using CommandRun = std::function<int()>;

// Each subcommand's run function, by the CLI11 subcommand it belongs to.
class Commands {
 public:
  void Set(const CLI::App* cmd, CommandRun run) { runs_[cmd] = std::move(run); }
  // Adds subcommand `name` under `parent`, whose flags fill an Options that
  // run(options) is given once the command line is parsed. Returns the
  // subcommand (to add its flags to) and the options they fill.
  template <class Options, class Run>
  std::pair<CLI::App*, std::shared_ptr<Options>> Add(CLI::App& parent, std::string name,
                                                     std::string description, Run run) {
    auto options = std::make_shared<Options>();
    CLI::App* cmd = parent.add_subcommand(std::move(name), std::move(description));
    Set(cmd, [options, run] { return run(*options); });
    return {cmd, options};
  }
  // Runs the subcommand the parsed command line chose (the innermost one:
  // `bench load`, not `bench`) and returns its exit code; 2, with the
  // subcommand's help on stderr, when that one has nothing to run.
  int RunChosen(const CLI::App& app) const;

 private:
  std::map<const CLI::App*, CommandRun> runs_;
};

// Clears the shown default of every required option in `app` and its
// subcommands (main() has every flag capture its default, and a required one
// has none worth showing: `files TEXT ...`, not `files TEXT=[] ...`).
void HideRequiredDefaults(CLI::App& app);

void RegisterRollout(CLI::App& app, Commands& commands);
void RegisterParity(CLI::App& app, Commands& commands);
void RegisterBench(CLI::App& app, Commands& commands);
void RegisterBenchA3c(CLI::App* bench,
                      Commands& commands);  // bench a3c-server, bench a3c (under `bench`)
void RegisterBenchVerify(CLI::App* bench, Commands& commands);  // bench verify (under `bench`)
void RegisterEs(CLI::App& app, Commands& commands);             // train, coordinator, worker
void RegisterEvaluate(CLI::App& app, Commands& commands);
void RegisterSelect(CLI::App& app, Commands& commands);  // select (a checkpoint on validation)
void RegisterInspect(CLI::App& app, Commands& commands);
void RegisterMix(CLI::App& app, Commands& commands);      // mix (mixture_builder.h)
void RegisterRender(CLI::App& app, Commands& commands);   // render (render/)
void RegisterPlot(CLI::App& app, Commands& commands);     // plot (gnuplot)
void RegisterCompare(CLI::App& app, Commands& commands);  // compare (ES versus A3C)
void RegisterKeygen(CLI::App& app, Commands& commands);   // keygen (CURVE key pairs)
void RegisterSeal(CLI::App& app, Commands& commands);     // seal (checksums for older checkpoints)
void RegisterHealth(CLI::App& app, Commands& commands);   // health (the liveness probe)
void RegisterRelay(CLI::App& app, Commands& commands);    // relay (relay/)

}  // namespace strider::app
