#include "app/commands.h"

#include <cstdio>

namespace strider::app {

int Commands::RunChosen(const CLI::App& app) const {
  const CLI::App* chosen = &app;
  for (;;) {
    const auto subs = chosen->get_subcommands();
    if (subs.empty()) break;
    chosen = subs.front();
  }
  const auto it = runs_.find(chosen);
  if (it == runs_.end()) {
    std::fprintf(stderr, "%s\nstrider %s: choose one of the subcommands above\n",
                 chosen->help().c_str(), chosen->get_name().c_str());
    return 2;
  }
  return it->second();
}

void HideRequiredDefaults(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_required()) opt->default_str("");
  }
  for (CLI::App* sub : app.get_subcommands({})) HideRequiredDefaults(*sub);
}

}  // namespace strider::app
