// strider train / coordinator / worker: the ES cluster's entry points.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "app/a3c_flags.h"
#include "app/commands.h"
#include "app/curve_flags.h"
#include "app/es_flags.h"
#include "app/exit_codes.h"
#include "app/local_workers.h"
#include "app/metrics_flags.h"
#include "app/next_steps.h"
#include "app/stop_signals.h"
#include "coordinator/a3c_server.h"
#include "coordinator/es_coordinator.h"
#include "proto/security.h"
#include "worker/a3c_worker.h"
#include "worker/es_worker.h"

namespace strider::app {
namespace {

struct TrainOptions {
  EsFlags es;
  int workers = 0;  // 0 = one per core
  int threads = 1;  // evaluation threads per worker
  // --bind, --quiet, --insecure (a non-loopback --bind: the local workers
  // have no CURVE), --max-peers; the run folder and start are the EsFlags'.
  coordinator::ServerOptions server{.bind = "tcp://127.0.0.1:*"};
  std::string algo = "es";
  MetricsFlags metrics;           // the coordinator's (parameter server's) /metrics only
  const CLI::App* cmd = nullptr;  // which flags were given
};

// --max-peers of `strider train` and `strider coordinator`.
void AddMaxPeersFlag(CLI::App* cmd, int* max_peers) {
  cmd->add_option("--max-peers", *max_peers,
                  "The most workers held at once; more are refused, counted as rejected "
                  "\"full\" (0 = what the open-file limit allows, logged at start)")
      ->check(CLI::Range(0, 1000000));
}

// The local workers connect without CURVE: a non-loopback bind needs --insecure.
bool LocalBindAllowed(const TrainOptions& o) {
  if (Status s = proto::CheckBindSecurity(o.server.bind, false, o.server.insecure); !s.ok()) {
    std::fprintf(stderr,
                 "strider train: refusing to bind %s: its local workers connect without CURVE. "
                 "Bind a loopback address (the default, tcp://127.0.0.1:*), or run `strider "
                 "coordinator` with --curve-secret/--curve-allow for workers on other machines, "
                 "or pass --insecure on a network you trust.\n",
                 o.server.bind.c_str());
    return false;
  }
  return true;
}

int LocalWorkerCount(const TrainOptions& o) {
  return o.workers > 0 ? o.workers : static_cast<int>(std::thread::hardware_concurrency());
}

// Prints what to do with the run in `run_dir` now that it has ended
// (app/next_steps.h), with this binary's real path.
void PrintNextSteps(const std::string& run_dir, bool a3c, bool finished) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  if (exe.empty() || cwd.empty()) return;
  const std::string text =
      NextSteps({.program = exe, .run_dir = run_dir, .cwd = cwd, .a3c = a3c, .finished = finished});
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

// `strider train`'s run: `options` (what the flags resolve to, or their
// error, with TrainOptions::server) served by `run` with the local workers
// (`worker_args` appended). After a finished run the workers leave on BYE; after a stop
// (SIGINT or SIGTERM) they would wait for a resume, so they are ended at
// once. A run that ended well (finished or stopped, exit code 0) ends with
// the commands that look at it.
template <typename Options, typename RunFn>
int TrainWithLocalWorkers(const TrainOptions& o, const StatusOr<Options>& options,
                          const std::vector<std::string>& worker_args, RunFn run) {
  if (!options.ok()) return Fail("train", options.status());
  if (!LocalBindAllowed(o)) return kExitBadInput;
  auto metrics = StartMetrics(o.metrics, o.algo == "a3c" ? "parameter_server" : "coordinator");
  if (!metrics.ok()) return Fail("train", metrics.status());
  Options so = *options;
  so.server.metrics = *metrics;
  const int workers = LocalWorkerCount(o);
  LocalWorkers local;
  so.server.on_listening = [&](const std::string& endpoint) {
    local.Start(endpoint, workers, o.threads, worker_args, /*respawn=*/true);
  };
  const coordinator::RunOutcome outcome = run(so, WatchStopSignals());
  local.Reap(outcome.finished ? 5000 : 0);
  if (outcome.status.ok()) PrintNextSteps(so.server.run_dir, o.algo == "a3c", outcome.finished);
  return ExitCodeOf(outcome.status);
}

int RunTrain(const TrainOptions& o) {
  if (o.algo == "a3c") {
    return TrainWithLocalWorkers(o, A3cServerOptionsFromFlags(*o.cmd, o.es, o.server),
                                 {"--algo", "a3c"}, coordinator::RunA3cServer);
  }
  return TrainWithLocalWorkers(o, CoordinatorOptionsFromFlags(o.es, o.server), {},
                               coordinator::RunEsCoordinator);
}

// `strider coordinator`'s run: `options` (what the flags resolve to, with
// the command's coordinator::ServerOptions, or their error) served by `run`,
// with /metrics as `metrics_flags` ask, for a server in `role`.
template <typename Options, typename RunFn>
int Serve(const StatusOr<Options>& options, const MetricsFlags& metrics_flags,
          const std::string& role, RunFn run) {
  if (!options.ok()) return Fail("coordinator", options.status());
  auto metrics = StartMetrics(metrics_flags, role);
  if (!metrics.ok()) return Fail("coordinator", metrics.status());
  Options so = *options;
  so.server.metrics = *metrics;
  return ExitCodeOf(run(so, WatchStopSignals()).status);
}

}  // namespace

void RegisterEs(CLI::App& app, Commands& commands) {
  {
    auto [cmd, o] = commands.Add<TrainOptions>(
        app, "train",
        "Train with ES (or A3C with --algo a3c): a coordinator plus N local worker processes, "
        "live progress",
        RunTrain);
    AddEsFlags(cmd, &o->es);
    cmd->add_option("--workers", o->workers, "Local worker processes (0 = one per core)")
        ->check(CLI::Range(0, 1024));
    cmd->add_option("--threads", o->threads, "Evaluation threads per worker")
        ->check(CLI::Range(1, 256));
    cmd->add_option("--bind", o->server.bind, "Coordinator endpoint (port * = any free port)");
    cmd->add_flag("--quiet", o->server.quiet, "No status line per generation");
    cmd->add_flag("--insecure", o->server.insecure,
                  "Allow a non-loopback --bind without CURVE (only on a trusted network)");
    cmd->add_option("--algo", o->algo, "Algorithm: es or a3c")->check(CLI::IsMember({"es", "a3c"}));
    AddMaxPeersFlag(cmd, &o->server.max_peers);
    AddA3cFlags(cmd, &o->es);
    AddMetricsFlags(cmd, &o->metrics);
    o->cmd = cmd;
  }
  {
    auto f = std::make_shared<EsFlags>();
    // --bind, --relay-bind, --quiet, --max-peers, --health-file; CURVE below.
    auto server = std::make_shared<coordinator::ServerOptions>();
    auto curve = std::make_shared<CurveServerFlags>();
    auto algo = std::make_shared<std::string>("es");
    auto wait_workers = std::make_shared<int>(0);
    CLI::App* cmd = app.add_subcommand(
        "coordinator",
        "Run the ES coordinator (or, with --algo a3c, the A3C parameter server) alone; workers "
        "on any machine connect to it");
    AddEsFlags(cmd, f.get());
    cmd->add_option("--algo", *algo, "Algorithm: es or a3c")->check(CLI::IsMember({"es", "a3c"}));
    AddA3cFlags(cmd, f.get());
    cmd->add_option("--bind", server->bind,
                    "ZeroMQ endpoint to bind (a non-loopback one needs CURVE or --insecure)");
    cmd->add_option("--relay-bind", server->relay_bind,
                    "Also bind this endpoint for relays (`strider relay`), each carrying many "
                    "workers over one connection; the same security rule and CURVE keys");
    cmd->add_flag("--quiet", server->quiet, "No status line per generation");
    AddMaxPeersFlag(cmd, &server->max_peers);
    cmd->add_option("--wait-workers", *wait_workers,
                    "ES: start the first generation only once this many workers have joined "
                    "(0 = at once)")
        ->check(CLI::Range(0, 1000000));
    AddCurveServerFlags(cmd, curve.get());
    auto metrics = std::make_shared<MetricsFlags>();
    AddMetricsFlags(cmd, metrics.get());
    AddHealthFileFlag(cmd, &server->health_file);
    commands.Set(cmd, [f, server, curve, algo, wait_workers, metrics, cmd] {
      auto keys = LoadCurveServerKeys(*curve);
      if (!keys.ok()) return Fail("coordinator", keys.status());
      if (Status s = proto::CheckBindSecurity(server->bind, keys->has_value(), curve->insecure);
          !s.ok())
        return Fail("coordinator", s);
      server->curve = *keys;
      server->insecure = curve->insecure;
      if (*algo == "a3c") {
        return Serve(A3cServerOptionsFromFlags(*cmd, *f, *server), *metrics, "parameter_server",
                     coordinator::RunA3cServer);
      }
      auto es = CoordinatorOptionsFromFlags(*f, *server);
      if (es.ok()) es->wait_workers = *wait_workers;
      return Serve(es, *metrics, "coordinator", coordinator::RunEsCoordinator);
    });
  }
  {
    auto o = std::make_shared<worker::WorkerOptions>();
    auto curve = std::make_shared<CurveClientFlags>();
    auto algo = std::make_shared<std::string>("es");
    CLI::App* cmd = app.add_subcommand(
        "worker",
        "Run a worker: connects to a coordinator; ES: evaluates episodes, A3C (--algo a3c): "
        "learns and pushes gradients");
    cmd->add_option("--algo", *algo, "Algorithm of the run: es or a3c")
        ->check(CLI::IsMember({"es", "a3c"}));
    cmd->add_option("--connect", o->connection.connect, "The coordinator's endpoint");
    cmd->add_option("--threads", o->threads,
                    "Evaluation threads (ES, one environment each) or learner threads (A3C, one "
                    "connection each)")
        ->check(CLI::Range(1, 256));
    cmd->add_option("--name", o->connection.name,
                    "Name in the coordinator's logs (default host:pid)");
    cmd->add_option("--give-up-after-ms", o->connection.give_up_after_ms,
                    "Exit after this long without a coordinator (0 = keep trying)");
    AddCurveClientFlags(cmd, curve.get());
    auto metrics = std::make_shared<MetricsFlags>();
    AddMetricsFlags(cmd, metrics.get());
    AddHealthFileFlag(cmd, &o->connection.health_file);
    commands.Set(cmd, [o, curve, algo, metrics] {
      auto keys = LoadCurveClientKeys(*curve);
      if (!keys.ok()) return Fail("worker", keys.status());
      o->connection.curve = *keys;
      auto exporter = StartMetrics(*metrics, "worker");
      if (!exporter.ok()) return Fail("worker", exporter.status());
      o->connection.metrics = *exporter;
      if (*algo == "a3c") {
        worker::A3cWorkerOptions a;
        a.connection = o->connection;
        a.learners = o->threads;
        return ExitCodeOf(worker::RunA3cWorker(a, WatchStopSignals()));
      }
      return ExitCodeOf(worker::RunEsWorker(*o, WatchStopSignals()));
    });
  }
}

}  // namespace strider::app
