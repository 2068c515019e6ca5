// strider: train and evaluate BipedalWalker policies with ES and A3C.
#include <CLI/CLI.hpp>

#include "app/commands.h"

namespace strider::app {
int& ExitCode() {
  static int code = 0;
  return code;
}
}  // namespace strider::app

int main(int argc, char** argv) {
  CLI::App app{
      "strider: BipedalWalker-v3 / BipedalWalkerHardcore-v3 on Box2D 2.4, trained with "
      "Evolution Strategies and A3C over ZeroMQ"};
  app.require_subcommand(1);
  strider::app::RegisterRollout(app);
  strider::app::RegisterParity(app);
  strider::app::RegisterBench(app);
  strider::app::RegisterEs(app);
  strider::app::RegisterEvaluate(app);
  strider::app::RegisterInspect(app);
  strider::app::RegisterRender(app);
  strider::app::RegisterPlot(app);
  strider::app::RegisterCompare(app);
  strider::app::RegisterKeygen(app);
  strider::app::RegisterSeal(app);
  CLI11_PARSE(app, argc, argv);
  return strider::app::ExitCode();
}
