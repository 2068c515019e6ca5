// strider: train and evaluate BipedalWalker policies with ES and A3C.
#include <cstdio>
#include <cstdlib>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "run/write_faults.h"

int main(int argc, char** argv) {
  CLI::App app{
      "strider: BipedalWalker-v3 / BipedalWalkerHardcore-v3 on Box2D 2.3 (the reference's "
      "physics), trained with "
      "Evolution Strategies and A3C over ZeroMQ"};
  app.require_subcommand(1);
  // Every flag's help shows its default; subcommands inherit this as they are
  // added, so it comes before the Register* calls.
  app.option_defaults()->always_capture_default();
  strider::app::Commands commands;
  strider::app::RegisterRollout(app, commands);
  strider::app::RegisterParity(app, commands);
  strider::app::RegisterBench(app, commands);
  strider::app::RegisterEs(app, commands);
  strider::app::RegisterEvaluate(app, commands);
  strider::app::RegisterSelect(app, commands);
  strider::app::RegisterInspect(app, commands);
  strider::app::RegisterMix(app, commands);
  strider::app::RegisterRender(app, commands);
  strider::app::RegisterPlot(app, commands);
  strider::app::RegisterCompare(app, commands);
  strider::app::RegisterKeygen(app, commands);
  strider::app::RegisterSeal(app, commands);
  strider::app::RegisterHealth(app, commands);
  strider::app::RegisterRelay(app, commands);
  strider::app::HideRequiredDefaults(app);
  CLI11_PARSE(app, argc, argv);
#ifdef STRIDER_TEST_HOOKS
  // A test build's hook, never in the image's or the quickstart's program
  // (app/CMakeLists.txt): fail the file writes it names, as a full disk or a
  // read-only folder would (run/write_faults.h, tests/process/write_failure_test.cc).
  if (const char* text = std::getenv("STRIDER_TEST_WRITE_FAULT")) {
    auto fault = strider::run::ParseWriteFault(text);
    if (!fault.ok()) return strider::app::Fail("STRIDER_TEST_WRITE_FAULT", fault.status());
    std::fprintf(stderr, "strider: test hook: STRIDER_TEST_WRITE_FAULT=%s armed\n", text);
    strider::run::ArmWriteFault(*fault);
  }
#endif
  return commands.RunChosen(app);
}
