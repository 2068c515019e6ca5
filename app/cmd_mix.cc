// strider mix --a CKPT --b CKPT --out FILE: two trained policies into one
// gated mixture (common/mixture_policy.h), its gate fitted by imitation of
// where the terrain holds the obstacle expert B is for (app/mixture_builder.h).
// Rollouts run on training seeds; each round's gate is scored on validation
// seeds with the true reward, and the best round's is written. The test
// seeds stay unseen: `strider evaluate` scores the result on them.
#include <chrono>
#include <cstdio>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/env_flags.h"
#include "app/exit_codes.h"
#include "app/mixture_builder.h"
#include "common/es_seeds.h"
#include "common/mixture_policy.h"
#include "common/policy_network.h"
#include "worker/checkpoint_policy.h"

namespace strider::app {
namespace {

struct MixOptions {
  std::string a, b, out;
  int gate_hidden = 16;
  std::string feature = "stump";
  std::string except;  // empty = none
  double behind = 1.0;
  double ahead = 3.0;
  int episodes = 100;  // training episodes per round
  int rounds = 4;      // round 0 with the oracle acting, then the fitted gate
  int epochs = 10;
  int validation_episodes = 100;
  uint64_t seed = 1;
  int threads = 0;
};

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

int RunMix(const MixOptions& o) {
  auto fail = [](const Status& s) { return Fail("mix", s); };
  auto a = worker::LoadCheckpointPolicy(o.a);
  if (!a.ok()) return fail(a.status());
  auto b = worker::LoadCheckpointPolicy(o.b);
  if (!b.ok()) return fail(b.status());
  GateLabel label{.behind = o.behind, .ahead = o.ahead};
  auto feature = [](const std::string& name) -> std::optional<env::CourseFeature> {
    for (auto f :
         {env::CourseFeature::kStump, env::CourseFeature::kStairs, env::CourseFeature::kPit}) {
      if (name == env::CourseFeatureName(f)) return f;
    }
    return std::nullopt;
  };
  if (auto f = feature(o.feature)) {
    label.feature = *f;
  } else {
    return fail(
        Status::InvalidArgument("--feature must be stump, stairs or pit, not '" + o.feature + "'"));
  }
  if (!o.except.empty()) {
    auto f = feature(o.except);
    if (!f || *f == label.feature)
      return fail(Status::InvalidArgument(
          "--except must be stump, stairs or pit, and not --feature's, not '" + o.except + "'"));
    label.except = *f;
  }
  auto mix = MixExperts(*a, *b, o.gate_hidden, o.seed);
  if (!mix.ok()) return fail(mix.status().Context("cannot mix " + o.a + " and " + o.b));
  if (!mix->config.hardcore)
    return fail(
        Status::InvalidArgument("expert A was not trained on hardcore; mix hardcore walkers"));
  const int threads = ThreadCount(o.threads);
  const common::PolicyNetwork net(mix->config);
  const common::Mlp& gate = net.mixture()->gate();
  std::printf(
      "mixing %s (A) and %s (B, near %s: %.1f m behind to %.1f m ahead of the hull) into %s, "
      "%d parameters; %d round(s) of %d training episodes, %d thread(s)\n",
      o.a.c_str(), o.b.c_str(), o.feature.c_str(), o.behind, o.ahead,
      common::DescribePolicy(mix->config).c_str(), net.num_params(), o.rounds, o.episodes, threads);
  std::fflush(stdout);
  std::vector<uint64_t> validation;
  for (int j = 0; j < o.validation_episodes; ++j)
    validation.push_back(common::ValidationEnvSeed(static_cast<uint64_t>(j)));
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto progress = [&](const char* what, size_t total) {
    return [&, what, total](size_t d) {
      if (d % 25 == 0 || d == total)
        std::fprintf(stderr, "  %s: %zu/%zu episodes (%.0f s)\n", what, d, total, seconds());
    };
  };
  std::vector<float> inputs;
  std::vector<uint8_t> labels;
  std::vector<float> params = GateParams(*mix), best_params;
  double best = -1e300;
  int best_round = -1;
  for (int round = 0; round < o.rounds; ++round) {
    std::vector<uint64_t> seeds;
    for (int k = 0; k < o.episodes; ++k)
      seeds.push_back(common::TrainEnvSeed(o.seed, 1'000'000 + static_cast<uint64_t>(round),
                                           static_cast<uint64_t>(k)));
    const bool oracle = round == 0;
    const GateRollouts r =
        RollOutGate(*mix, seeds, oracle, label, threads,
                    progress(oracle ? "rollouts (oracle)" : "rollouts", seeds.size()));
    inputs.insert(inputs.end(), r.inputs.begin(), r.inputs.end());
    labels.insert(labels.end(), r.labels.begin(), r.labels.end());
    const common::GateFitResult fit =
        common::FitGate(gate, inputs, labels,
                        common::GateFitOptions{.epochs = o.epochs, .seed = o.seed + round}, params);
    SetGateParams(params, &*mix);
    const auto v = worker::RunPolicyOutcomes(*mix, validation, threads,
                                             progress("validation", validation.size()));
    std::vector<double> vr;
    int finished = 0;
    for (const auto& e : v) {
      vr.push_back(e.ret);
      finished += e.end == env::EpisodeEnd::kFinished;
    }
    const double vmean = Mean(vr);
    std::printf(
        "round %d | %s acting: training return %.2f, %d/%zu finished, gate agreed on %.1f%% "
        "of steps | fit on %zu steps: loss %.4f, accuracy %.1f%% | validation %.2f "
        "(%d/%zu finished) | %.0f s\n",
        round, oracle ? "oracle" : "gate", Mean(r.returns), r.finished, seeds.size(),
        100 * r.gate_agreement, labels.size(), fit.loss, 100 * fit.accuracy, vmean, finished,
        validation.size(), seconds());
    std::fflush(stdout);
    if (vmean > best) {
      best = vmean;
      best_round = round;
      best_params = params;
    }
  }
  SetGateParams(best_params, &*mix);
  if (Status s = WriteMixtureCheckpoint(*mix, o.out); !s.ok()) return fail(s);
  std::printf(
      "wrote %s: round %d's gate, validation %.2f over %zu episodes; score it on the test "
      "seeds with `strider evaluate %s`\n",
      o.out.c_str(), best_round, best, validation.size(), o.out.c_str());
  return 0;
}

}  // namespace

void RegisterMix(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<MixOptions>(
      app, "mix",
      "Two trained hardcore policies into one gated mixture: expert B near one obstacle kind, "
      "A elsewhere, the gate fitted on training seeds and picked on validation seeds",
      RunMix);
  cmd->add_option("--a", o->a, "Expert A's checkpoint (acts away from the obstacle)")->required();
  cmd->add_option("--b", o->b, "Expert B's checkpoint (acts near the obstacle)")->required();
  cmd->add_option("--out", o->out, "The mixture's checkpoint file to write")->required();
  cmd->add_option("--feature", o->feature, "The obstacle expert B is for: stump, stairs or pit");
  cmd->add_option("--except", o->except,
                  "Not where this obstacle kind is near as well (stump, stairs or pit)");
  cmd->add_option("--behind", o->behind, "B acts from this far (m) behind the hull's origin...")
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--ahead", o->ahead, "...to this far ahead of it, where the obstacle is")
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--gate-hidden", o->gate_hidden, "The gate's hidden units")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--episodes", o->episodes, "Training episodes per round")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--rounds", o->rounds, "Rounds: the first with the oracle acting, then the gate")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--epochs", o->epochs, "Passes over the data per fit")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--validation-episodes", o->validation_episodes,
                  "Validation episodes (seeds 2^30 + j) that pick the round")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "Seed of the training seeds, the gate's start and shuffles");
  AddThreadsFlag(cmd, &o->threads);
}

}  // namespace strider::app
