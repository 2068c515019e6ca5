// strider compare: ES and A3C for the same wall-clock budget and the same
// number of local worker processes, one after the other on this machine,
// then a table (env steps/s, updates/s, bytes/s on the wire, best and final
// evaluation return, time to evaluation returns of 100, 200 and 300) and a
// PNG plot of evaluation return against wall-clock time.
//
// Each run is the algorithm's defaults or its --es-config / --a3c-config
// (which must agree on the terrain), optionally warm-started, stopped by the
// budget exactly as SIGINT would stop it (a checkpoint is written). The
// final evaluation runs each run's last parameters on the same test seeds
// (TestEnvSeed(j) = 2^31 + j, which no run sees) with the true reward; "best"
// is the best of the runs' own periodic evaluations on validation seeds.
//
// A comparison of hours can be stopped (SIGINT, SIGTERM: a session's end, a
// Slurm time limit) and continued: the run under way checkpoints, nothing
// after it starts, and the same command with --resume keeps each run that
// spent its budget (OUT/RUN/budget-spent), resumes the one that was stopped
// for the rest of its budget, then runs what is left.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/a3c_evaluator.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/local_workers.h"
#include "app/plot.h"
#include "app/stop_signals.h"
#include "base/str_format.h"
#include "common/es_seeds.h"
#include "coordinator/a3c_server.h"
#include "coordinator/es_coordinator.h"
#include "env/spaces.h"
#include "run/a3c_checkpoint.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "worker/checkpoint_policy.h"

namespace strider::app {
namespace {

struct CompareOptions {
  double seconds = 600;  // wall-clock budget of each run
  int workers = 2;
  std::optional<uint64_t> seed;  // both runs' seed; unset: each config's own (default 1)
  int final_episodes = 100;
  std::string out = "runs/compare";
  // Each algorithm's run configuration (TOML; empty = its defaults) and warm
  // start (a checkpoint of that algorithm; empty = none).
  std::string es_config, a3c_config;
  std::string es_init_from, a3c_init_from;
  bool resume = false;  // continue the comparison in `out` (the same command's)
};

namespace fs = std::filesystem;

// Beside a run's checkpoints once it has spent its budget (or ended on its
// own): a --resume keeps the run as it is.
constexpr char kBudgetSpent[] = "budget-spent";
// In OUT: the command line of the comparison, which a --resume must repeat.
constexpr char kCommandFile[] = "compare-command.txt";

struct RunSummary {
  std::string name;
  double seconds = 0;  // the run's own elapsed time
  uint64_t env_steps = 0, updates = 0, bytes = 0;
  double best_eval = NAN, final_eval = NAN;
  std::optional<double> time_to[3];  // 100, 200, 300
  std::optional<uint64_t> steps_to[3];
  bool at_first_eval[3] = {false, false, false};  // reached by the run's first evaluation
  bool warm_start = false;                        // --es-init-from / --a3c-init-from
};

// The last metrics row's env steps and latest evaluation, for the progress line.
std::string Progress(const std::string& dir) {
  std::ifstream in(dir + "/metrics.jsonl");
  double steps = 0;
  std::optional<double> eval;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object()) continue;
    steps = std::max(steps, j.value("env_steps_total", 0.0));
    if (j.contains("eval_return") && j["eval_return"].is_number()) eval = j["eval_return"];
  }
  return StrFormat("%.2fM env steps, last evaluation %s", steps / 1e6,
                   eval ? std::to_string(*eval).c_str() : "-");
}

// Runs `run` (a coordinator or server in this process) and stops it after
// `seconds` with `stop`, printing progress every 15 s. True if `signalled`
// (the process's stop flag, app/stop_signals.h) stopped it first.
template <typename RunFn, typename StopFn>
bool RunFor(const std::string& name, const std::string& dir, double seconds, RunFn run, StopFn stop,
            const std::atomic<bool>& signalled) {
  std::atomic<bool> done{false};
  std::thread t([&] {
    run();
    done.store(true);
  });
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  auto next = start + std::chrono::seconds(15);
  // The run may end on its own (all generations / steps done) before the budget.
  while (!done.load() && !signalled.load() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() >= next) {
      next += std::chrono::seconds(15);
      std::printf("      %s %3.0f/%.0f s: %s\n", name.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                  seconds, Progress(dir).c_str());
      std::fflush(stdout);
    }
  }
  const bool interrupted = signalled.load();
  stop();
  t.join();
  return interrupted;
}

void ReadEvalRows(const std::string& dir, RunSummary* s) {
  std::ifstream in(dir + "/metrics.jsonl");
  const double marks[3] = {100, 200, 300};
  bool first = true;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("eval_return") || !j["eval_return"].is_number()) continue;
    const double e = j["eval_return"];
    if (std::isnan(s->best_eval) || e > s->best_eval) s->best_eval = e;
    for (int k = 0; k < 3; ++k) {
      if (e >= marks[k] && !s->time_to[k]) {
        s->time_to[k] = j.value("elapsed_seconds", 0.0);
        s->steps_to[k] = j.value("env_steps_total", uint64_t{0});
        s->at_first_eval[k] = first;
      }
    }
    first = false;
  }
}

double FinalEvaluation(const std::string& dir, int episodes) {
  auto policy = worker::LoadCheckpointPolicy(dir);
  if (!policy.ok()) {
    std::fprintf(stderr, "strider compare: %s\n", policy.status().message().c_str());
    return NAN;
  }
  std::vector<uint64_t> seeds;
  for (int j = 0; j < episodes; ++j) seeds.push_back(common::TestEnvSeed(static_cast<uint64_t>(j)));
  const auto returns = worker::RunPolicyEpisodes(
      *policy, seeds, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), {});
  double sum = 0;
  for (double r : returns) sum += r;
  return sum / static_cast<double>(returns.size());
}

// One algorithm's run for the budget and its figures: `so` (its options,
// with the seed set here) in OUT/`folder`, served by `run` and stopped by
// `stop`; `totals` reads the time, steps, updates and bytes from the run's
// checkpoint. With --resume, a run that spent its budget is kept and one
// that was stopped is resumed for the rest. Nullopt if a signal stopped it.
template <typename ServerOptions, typename RunFn, typename StopFn, typename TotalsFn>
std::optional<RunSummary> RunForBudget(const CompareOptions& o, const std::string& name,
                                       const std::string& folder, ServerOptions so,
                                       std::string (*to_toml)(const decltype(so.config)&),
                                       const std::vector<std::string>& worker_args, RunFn run,
                                       StopFn stop, TotalsFn totals) {
  RunSummary s;
  s.name = name;
  s.warm_start = !so.server.init_from.empty();
  const std::string dir = o.out + "/" + folder;
  if (o.seed) so.config.seed = *o.seed;
  RunSummary before;
  totals(dir, &before);  // nothing (0 s) without a checkpoint
  const bool spent = o.resume && fs::exists(dir + "/" + kBudgetSpent);
  so.server.resume = o.resume && !spent && fs::exists(dir + "/checkpoints/latest.pb");
  const double seconds = so.server.resume ? o.seconds - before.seconds : o.seconds;
  if (spent || seconds <= 0) {
    std::printf("      %s spent its budget in the comparison's earlier part: kept as it is\n",
                name.c_str());
  } else {
    if (so.server.resume) {
      std::printf("      %s resumes at %.0f s of %.0f\n", name.c_str(), before.seconds, o.seconds);
    }
    bool interrupted = false;
    auto serve = [&](const ServerOptions& options, const std::atomic<bool>& stop_flag) {
      // The folder is a run folder like any other: its config beside its checkpoints.
      std::filesystem::create_directories(dir);
      if (!options.server.resume) {
        if (Status st = run::WriteFileAtomically(dir + "/config.toml", to_toml(options.config));
            !st.ok()) {
          std::fprintf(stderr, "strider compare: %s\n", st.message().c_str());
        }
      }
      interrupted = RunFor(
          name, dir, seconds, [&] { run(options, stop_flag); }, stop, stop_flag);
    };
    RunLocalCluster(std::move(so), dir, o.workers, worker_args, 0, serve);
    if (interrupted) return std::nullopt;
    (void)run::WriteFileAtomically(dir + "/" + kBudgetSpent, "the run spent its budget\n");
  }
  totals(dir, &s);
  ReadEvalRows(dir, &s);
  s.final_eval = FinalEvaluation(dir, o.final_episodes);
  return s;
}

// A run's totals from its checkpoint message (ES's or A3C's); `updates` is
// its generation or parameter version.
template <typename CheckpointMessage>
void SetTotals(const CheckpointMessage& c, uint64_t updates, RunSummary* s) {
  s->seconds = c.elapsed_seconds();
  s->env_steps = c.env_steps();
  s->updates = updates;
  s->bytes = c.wire_bytes_in() + c.wire_bytes_out();
}

std::optional<RunSummary> RunEs(const CompareOptions& o, const config::EsConfig& config) {
  coordinator::CoordinatorOptions co;
  co.config = config;
  co.config.generations = 1000000;  // the budget ends the run
  co.server.init_from = o.es_init_from;
  return RunForBudget(o, "ES", "es", co, run::ConfigToToml<config::EsConfig>, {},
                      coordinator::RunEsCoordinator, RequestStop,
                      [](const std::string& dir, RunSummary* s) {
                        auto c = run::LoadCheckpoint(dir);
                        if (c.ok()) SetTotals(*c, c->generation(), s);
                      });
}

std::optional<RunSummary> RunA3c(const CompareOptions& o, const config::A3cConfig& config) {
  coordinator::A3cServerOptions so;
  so.config = config;
  so.server.init_from = o.a3c_init_from;
  so.evaluate = MakeA3cEvaluator();
  return RunForBudget(o, "A3C", "a3c", so, run::ConfigToToml<config::A3cConfig>, {"--algo", "a3c"},
                      coordinator::RunA3cServer, RequestStop,
                      [](const std::string& dir, RunSummary* s) {
                        auto c = run::LoadA3cCheckpoint(dir);
                        if (c.ok()) SetTotals(c->message, c->message.version(), s);
                      });
}

std::string Table(const std::vector<RunSummary>& runs, const CompareOptions& o,
                  const config::EsConfig& es, const config::A3cConfig& a3c) {
  std::ostringstream t;
  // A warm-started run that is past a mark at its first evaluation (ES's is
  // stamped at the end of generation 0, A3C's at step 0) did not get there
  // in this comparison: its time would only say when that evaluation ran.
  auto to = [&](const RunSummary& r, int k) {
    if (!r.time_to[k]) return std::string("not reached");
    if (r.at_first_eval[k] && r.warm_start) return std::string("at the start (warm start)");
    return StrFormat("%.0f s (%.2fM steps)", *r.time_to[k],
                     static_cast<double>(*r.steps_to[k]) / 1e6);
  };
  t << "| | " << runs[0].name << " | " << runs[1].name << " |\n|---|---|---|\n";
  auto row = [&](const char* what, auto cell) {
    t << "| " << what << " | " << cell(runs[0]) << " | " << cell(runs[1]) << " |\n";
  };
  row("wall-clock time", [&](const RunSummary& r) { return StrFormat("%.0f s", r.seconds); });
  row("env steps", [&](const RunSummary& r) {
    return StrFormat("%.2fM", static_cast<double>(r.env_steps) / 1e6);
  });
  row("env steps/s", [&](const RunSummary& r) {
    return StrFormat("%.0f", static_cast<double>(r.env_steps) / r.seconds);
  });
  row("updates/s (ES: generations, A3C: applied pushes)", [&](const RunSummary& r) {
    return StrFormat("%.2f", static_cast<double>(r.updates) / r.seconds);
  });
  row("wire bytes/s (in + out)", [&](const RunSummary& r) {
    return StrFormat("%.2f MB/s", static_cast<double>(r.bytes) / r.seconds / 1e6);
  });
  const std::string best_label =
      StrFormat("best in-run evaluation return (validation seeds, %d / %d episodes)",
                es.eval_episodes, a3c.eval_episodes);
  row(best_label.c_str(), [&](const RunSummary& r) { return StrFormat("%.2f", r.best_eval); });
  const std::string final_label =
      StrFormat("final evaluation return (%d episodes)", o.final_episodes);
  row(final_label.c_str(), [&](const RunSummary& r) { return StrFormat("%.2f", r.final_eval); });
  row("time to evaluation return 100", [&](const RunSummary& r) { return to(r, 0); });
  row("time to evaluation return 200", [&](const RunSummary& r) { return to(r, 1); });
  row("time to evaluation return 300", [&](const RunSummary& r) { return to(r, 2); });
  return t.str();
}

// The command line that reproduces this comparison, for comparison.md.
std::string CommandLine(const CompareOptions& o) {
  std::ostringstream c;
  c << "strider compare --seconds " << o.seconds << " --workers " << o.workers;
  if (o.seed) c << " --seed " << *o.seed;
  if (!o.es_config.empty()) c << " --es-config " << o.es_config;
  if (!o.a3c_config.empty()) c << " --a3c-config " << o.a3c_config;
  if (!o.es_init_from.empty()) c << " --es-init-from " << o.es_init_from;
  if (!o.a3c_init_from.empty()) c << " --a3c-init-from " << o.a3c_init_from;
  return c.str();
}

// A new comparison empties OUT's run folders and writes its command line in
// OUT; a --resume checks that OUT holds this command's comparison.
Status StartOrContinue(const CompareOptions& o) {
  const std::string file = o.out + "/" + kCommandFile;
  if (!o.resume) {
    for (const char* run : {"es", "a3c"}) fs::remove_all(o.out + "/" + run);
    std::error_code ec;
    fs::create_directories(o.out, ec);
    return run::WriteFileAtomically(file, CommandLine(o) + "\n");
  }
  std::ifstream in(file);
  std::string saved;
  if (!in || !std::getline(in, saved)) {
    return Status::InvalidArgument(o.out + " holds no comparison to resume (no " + kCommandFile +
                                   "): start one without --resume");
  }
  if (saved != CommandLine(o)) {
    return Status::InvalidArgument(o.out + " holds the comparison `" + saved +
                                   "`: resume it with that command and --resume, or give "
                                   "another --out");
  }
  return Status::Ok();
}

int RunCompare(const CompareOptions& o) {
  config::EsConfig es_config;
  config::A3cConfig a3c_config;
  if (!o.es_config.empty()) {
    auto c = run::LoadConfigFile<config::EsConfig>(o.es_config, es_config);
    if (!c.ok()) return Fail("compare", c.status());
    es_config = *c;
  }
  if (!o.a3c_config.empty()) {
    auto c = run::LoadConfigFile<config::A3cConfig>(o.a3c_config, a3c_config);
    if (!c.ok()) return Fail("compare", c.status());
    a3c_config = *c;
  }
  if (es_config.hardcore != a3c_config.hardcore) {
    return Fail(
        "compare",
        Status::InvalidArgument(
            "the ES config trains on " + std::string(es_config.hardcore ? "hardcore" : "normal") +
            " terrain and the A3C config on " + (a3c_config.hardcore ? "hardcore" : "normal") +
            ": set `hardcore` the same in both, so that they are compared on one task"));
  }
  if (Status s = StartOrContinue(o); !s.ok()) return Fail("compare", s);
  const char* task = env::EnvId(es_config.hardcore);
  std::printf(
      "comparing ES and A3C on %s: %.0f s each, %d local worker process(es), results in %s%s\n",
      task, o.seconds, o.workers, o.out.c_str(), o.resume ? " (continued)" : "");
  const auto stopped = [&](const char* name) {
    std::printf(
        "%s was stopped: its checkpoint is written and nothing after it ran; continue "
        "the comparison with\n  %s --out %s --resume\n",
        name, CommandLine(o).c_str(), o.out.c_str());
    return kExitFinished;
  };
  // One run, between the lines that say what it is and what it reached.
  const auto phase = [&](const char* step, const char* name, auto run) {
    std::printf("[%s] %s for %.0f s ...\n", step, name, o.seconds);
    std::fflush(stdout);
    const std::optional<RunSummary> r = run();
    if (r) {
      std::printf("      %s: %.2fM env steps, best evaluation %.2f, final %.2f\n", name,
                  static_cast<double>(r->env_steps) / 1e6, r->best_eval, r->final_eval);
    }
    return r;
  };
  const auto es = phase("1/2", "ES", [&] { return RunEs(o, es_config); });
  if (!es) return stopped("ES");
  const auto a3c = phase("2/2", "A3C", [&] { return RunA3c(o, a3c_config); });
  if (!a3c) return stopped("A3C");
  const std::string table = Table({*es, *a3c}, o, es_config, a3c_config);
  std::printf("\n%s\n", table.c_str());
  std::ostringstream md;
  md << "# ES versus A3C on " << task << ", on this machine\n\n`" << CommandLine(o) << "`: "
     << (o.es_config.empty() && o.a3c_config.empty() ? "each algorithm's defaults, "
                                                     : "each algorithm's config, ")
     << o.workers << " local worker process(es), one run after the other.\n\n"
     << table << "\n![evaluation return against wall-clock time](comparison.png)\n";
  if (Status s = run::WriteFileAtomically(o.out + "/comparison.md", md.str()); !s.ok()) {
    return Fail("compare", s);
  }
  const int rc = PlotRuns({o.out + "/es", o.out + "/a3c"}, o.out + "/comparison.png", "time");
  std::printf("table: %s/comparison.md, plot: %s/comparison.png\n", o.out.c_str(), o.out.c_str());
  return rc;
}

}  // namespace

void RegisterCompare(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<CompareOptions>(
      app, "compare",
      "ES versus A3C: the same wall-clock budget and local workers each; a table and a plot",
      RunCompare);
  cmd->add_option("--seconds", o->seconds, "Wall-clock budget of each run")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--workers", o->workers, "Local worker processes of each run")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--seed", o->seed, "Run seed of both (default: each config's own)");
  cmd->add_option("--es-config", o->es_config, "ES run configuration (TOML, config/es_config.h)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--a3c-config", o->a3c_config,
                  "A3C run configuration (TOML, config/a3c_config.h)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--es-init-from", o->es_init_from,
                  "Warm-start ES from this checkpoint (ES's, or an A3C one's policy)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--a3c-init-from", o->a3c_init_from, "Warm-start A3C from this A3C checkpoint")
      ->check(CLI::ExistingFile);
  cmd->add_option("--final-episodes", o->final_episodes,
                  "Held-out episodes of the final evaluation")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--out", o->out, "Folder: es/, a3c/, comparison.md, comparison.png");
  cmd->add_flag("--resume", o->resume,
                "Continue the stopped comparison in --out (the same command): a run that spent "
                "its budget is kept, the one that was stopped resumes for the rest");
}

}  // namespace strider::app
