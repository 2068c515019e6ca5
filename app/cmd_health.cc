// `strider health FILE [--max-age S]`: the liveness probe's command. Exits 0
// if FILE (a running process's --health-file, run/health_file.h) was
// refreshed within the last S seconds, else 1 with what is wrong: the
// process's main loop has stopped turning, it has exited, or it never
// started. deploy/k8s/'s livenessProbe runs it inside the container.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "run/health_file.h"

namespace strider::app {

void RegisterHealth(CLI::App& app, Commands& commands) {
  auto file = std::make_shared<std::string>();
  auto max_age = std::make_shared<double>(30);
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "health",
      "Liveness probe: exit 0 if a coordinator's or worker's --health-file was refreshed "
      "lately, 1 (with the reason) if not");
  cmd->add_option("file", *file, "The process's --health-file")->required();
  cmd->add_option("--max-age", *max_age,
                  "Seconds since the last refresh beyond which the process counts as stuck "
                  "(its main loop refreshes the file every second)")
      ->check(CLI::Range(1.0, 86400.0));
  cmd->add_flag("--quiet", *quiet, "Print nothing when healthy");
  commands.Set(cmd, [file, max_age, quiet] {
    const auto age = run::HealthAgeSeconds(*file);
    if (!age.ok()) {
      std::fprintf(stderr, "strider health: %s\n", age.status().message().c_str());
      return 1;
    }
    if (*age > *max_age) {
      std::fprintf(stderr,
                   "strider health: %s was last refreshed %.1f s ago (more than --max-age "
                   "%.0f): the process's main loop is stuck or the process has stopped; its "
                   "log says where\n",
                   file->c_str(), *age, *max_age);
      return 1;
    }
    if (!*quiet) std::printf("healthy: %s refreshed %.1f s ago\n", file->c_str(), *age);
    return 0;
  });
}

}  // namespace strider::app
