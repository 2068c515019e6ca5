// strider: train and evaluate BipedalWalker policies with ES and A3C.
#include <CLI/CLI.hpp>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "strider: BipedalWalker-v3 / BipedalWalkerHardcore-v3 on Box2D 2.4, trained with "
      "Evolution Strategies and A3C over ZeroMQ"};
  app.require_subcommand(1);
  strider::app::Commands commands;
  strider::app::RegisterRollout(app, commands);
  strider::app::RegisterParity(app, commands);
  strider::app::RegisterBench(app, commands);
  strider::app::RegisterEs(app, commands);
  strider::app::RegisterEvaluate(app, commands);
  strider::app::RegisterInspect(app, commands);
  strider::app::RegisterMix(app, commands);
  strider::app::RegisterRender(app, commands);
  strider::app::RegisterPlot(app, commands);
  strider::app::RegisterCompare(app, commands);
  strider::app::RegisterKeygen(app, commands);
  strider::app::RegisterSeal(app, commands);
  strider::app::RegisterHealth(app, commands);
  strider::app::RegisterRelay(app, commands);
  CLI11_PARSE(app, argc, argv);
  return commands.RunChosen(app);
}
