#include "app/a3c_flags.h"

#include <utility>

#include "app/a3c_evaluator.h"
#include "app/run_config.h"
#include "config/a3c_settings.h"
#include "run/config_file.h"

namespace strider::app {

void AddA3cFlags(CLI::App* cmd, EsFlags* f) {
  AddSettingFlags(cmd, config::A3cSettings(), &f->settings, "A3C (with --algo a3c)");
}

StatusOr<coordinator::A3cServerOptions> A3cServerOptionsFromFlags(
    const CLI::App& cmd, const EsFlags& es, coordinator::ServerOptions server) {
  coordinator::A3cServerOptions o;
  o.server = std::move(server);
  o.server.run_dir = cmd.count("--out") > 0 ? es.out : "runs/a3c";
  o.server.resume = es.resume;
  o.server.init_from = es.init_from;
  o.server.fall_back = es.fall_back;
  o.evaluate = MakeA3cEvaluator();
  if (Status s = RunConfigFromFlags(es, o.server.run_dir, &o.config, &o.resume_request); !s.ok()) {
    return s;
  }
  return o;
}

}  // namespace strider::app
