// fuzz_seeds OUT_DIR: writes the seed corpus of every fuzz target into
// OUT_DIR/<target>/: valid inputs built with the project's own encoders (so
// they follow the schemas as they are now), from which the fuzzers mutate,
// and a few refused ones. Checked-in inputs (regressions, text seeds) live
// in fuzz/corpus/<target>/ beside them.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/policy_spec.h"
#include "config/a3c_shape.h"
#include "coordinator/es_state.h"
#include "fuzz/fuzz_support.h"
#include "proto/codec.h"
#include "proto/convert.h"
#include "proto/tensorboard.pb.h"
#include "proto/transport.h"
#include "run/a3c_checkpoint.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "run/tfrecord.h"

namespace strider::fuzz {
namespace {

namespace fs = std::filesystem;

class Writer {
 public:
  explicit Writer(fs::path dir) : dir_(std::move(dir)) {}
  bool Put(const std::string& target, const std::string& name, const std::string& bytes) {
    fs::create_directories(dir_ / target);
    std::ofstream out(dir_ / target / name, std::ios::binary);
    out << bytes;
    ++files_;
    return static_cast<bool>(out);
  }
  int files() const { return files_; }

 private:
  fs::path dir_;
  int files_ = 0;
};

std::string Header(wire::Kind kind, const std::string& run_id,
                   uint32_t version = proto::kProtocolVersion) {
  return proto::MakeHeader(kind, run_id, 3, version).SerializeAsString();
}

std::string Message(wire::Kind kind, const google::protobuf::MessageLite& body,
                    const std::string& run_id = kRunId) {
  return JoinFrames(Header(kind, run_id), body.SerializeAsString());
}

// Results for the coordinator fixture's units (generation 0).
void CoordinatorSeeds(Writer& w) {
  const std::string t = "wire_coordinator";
  coordinator::EsState state(CoordinatorConfig());
  for (const coordinator::UnitSpec& u : state.MakeUnits()) {
    wire::UnitResult r;
    r.set_unit_id(u.id);
    const bool train = u.kind == coordinator::UnitKindTag::kTrain;
    for (size_t k = 0; k < u.items.size() * (train ? 2 : 1); ++k) {
      auto* o = r.add_outcomes();
      o->set_ret(-12.5 + static_cast<double>(k));
      o->set_steps(80 + static_cast<uint32_t>(k));
    }
    if (train) {
      common::ObsStats s(common::kPolicyObsSize);
      for (int k = 0; k < common::kPolicyObsSize; ++k) {
        s.sum[k] = 0.25 * k - 2;
        s.sumsq[k] = 1.0 + k;
      }
      s.count = 100;
      proto::ToWire(s, r.mutable_obs_stats());
    }
    w.Put(t, "result-unit" + std::to_string(u.id), Message(wire::UNIT_RESULT, r));
  }
  wire::Hello hello;
  hello.set_worker_name("host:1234/0");
  w.Put(t, "hello", Message(wire::HELLO, hello, ""));
  w.Put(t, "work-request", Message(wire::WORK_REQUEST, wire::WorkRequest{}));
  w.Put(t, "heartbeat", Message(wire::HEARTBEAT, wire::Heartbeat{}));
  w.Put(t, "bye", Message(wire::BYE, wire::Bye{}));
  w.Put(t, "wrong-run", Message(wire::WORK_REQUEST, wire::WorkRequest{}, "other-run"));
  w.Put(t, "wrong-version", JoinFrames(Header(wire::HEARTBEAT, kRunId, 2), ""));
  w.Put(t, "unexpected-kind", Message(wire::WELCOME, wire::Welcome{}));
}

void WorkerSeeds(Writer& w) {
  const std::string t = "wire_worker";
  const config::EsConfig config = WorkerConfig();
  wire::Welcome welcome;
  welcome.set_run_id(kRunId);
  proto::ToWire(config, welcome.mutable_config());
  w.Put(t, "welcome", Message(wire::WELCOME, welcome));
  config::EsConfig lstm = config;
  lstm.policy = common::PolicyKind::kLstm;
  proto::ToWire(lstm, welcome.mutable_config());
  w.Put(t, "welcome-lstm", Message(wire::WELCOME, welcome));
  coordinator::EsState state(config);
  for (bool data : {true, false}) {
    wire::WorkUnit u;
    u.set_generation(0);
    u.set_unit_id(1);
    u.set_kind(wire::TRAIN);
    u.add_items(2);
    u.add_items(3);
    if (data) state.FillGenerationData(u.mutable_data());
    w.Put(t, data ? "unit-with-data" : "unit", Message(wire::WORK_UNIT, u));
  }
  wire::Reject r;
  r.set_reason("not registered");
  w.Put(t, "reject", Message(wire::REJECT, r));
  w.Put(t, "heartbeat", Message(wire::HEARTBEAT, wire::Heartbeat{}));
  w.Put(t, "bye", Message(wire::BYE, wire::Bye{}));
}

void CheckpointSeeds(Writer& w) {
  config::EsConfig config = CoordinatorConfig();
  for (int g : {0, 3}) {
    coordinator::EsState state(config);
    wire::EsCheckpoint c;
    c.set_format_version(run::kCheckpointFormat);
    c.set_run_id(kRunId);
    state.SaveTo(&c);
    c.set_generation(static_cast<uint64_t>(g));
    c.set_adam_t(g);
    common::ObsStats s(common::kPolicyObsSize);
    for (int k = 0; k < common::kPolicyObsSize; ++k) {
      s.sum[k] = k;
      s.sumsq[k] = 4.0 * k + 1;
    }
    s.count = 50.0 * g;
    proto::ToWire(s, c.mutable_obs_totals());
    c.set_env_steps(1000);
    w.Put("checkpoint", "gen-" + std::to_string(g) + ".pb", c.SerializeAsString());
  }
  config.policy = common::PolicyKind::kLstm;
  config.lstm_size = 4;
  coordinator::EsState lstm(config);
  wire::EsCheckpoint c;
  c.set_format_version(run::kCheckpointFormat);
  c.set_run_id(kRunId);
  lstm.SaveTo(&c);
  w.Put("checkpoint", "lstm-gen-0.pb", c.SerializeAsString());
}

void ConfigSeeds(Writer& w) {
  config::EsConfig c = CoordinatorConfig();
  c.l2_coeff = 0.0001;
  w.Put("config", "saved-small.toml", run::ConfigToToml(c));
  w.Put("config", "saved-defaults.toml", run::ConfigToToml(config::EsConfig{}));
  c.policy = common::PolicyKind::kLstm;
  c.lstm_size = 3;
  w.Put("config", "saved-lstm.toml", run::ConfigToToml(c));
  c = config::EsConfig{};
  c.hardcore = true;
  c.curriculum_start = 0.25;
  c.curriculum_generations = 30;
  c.obstacles = env::kStumpBit | env::kPitBit;
  w.Put("config", "saved-curriculum.toml", run::ConfigToToml(c));
}

// Event files as TensorBoardWriter writes them; the first byte is the
// target's mode (fuzz/tfrecord_fuzz.cc): 0 as they are, 1 CRCs recomputed.
void TfRecordSeeds(Writer& w) {
  tb::Event version;
  version.set_wall_time(1.7e9);
  version.set_file_version("brain.Event:2");
  std::string file = run::FrameTfRecord(version.SerializeAsString());
  for (int step = 0; step < 3; ++step) {
    tb::Event e;
    e.set_wall_time(1.7e9 + step);
    e.set_step(step);
    for (const char* tag : {"train/mean_return", "perf/generation_seconds"}) {
      auto* v = e.mutable_summary()->add_value();
      v->set_tag(tag);
      v->set_simple_value(0.5f * static_cast<float>(step) - 1.0f);
    }
    file += run::FrameTfRecord(e.SerializeAsString());
  }
  w.Put("tfrecord", "events-as-written", std::string(1, '\0') + file);
  w.Put("tfrecord", "events-crcs-fixed", std::string(1, '\1') + file);
  w.Put("tfrecord", "torn-last-record", std::string(1, '\0') + file.substr(0, file.size() - 3));
}

// An A3C checkpoint of config c at its initial parameters, with a little
// of everything else.
std::string A3cCheckpointBytes(const config::A3cConfig& c, const common::ObsStats& stats) {
  const std::vector<float> params = common::ActorCritic(config::A3cShape(c)).InitParams(1);
  wire::A3cCheckpoint ckpt;
  ckpt.set_format_version(run::kA3cCheckpointFormat);
  ckpt.set_run_id(kRunId);
  proto::ToWire(c, ckpt.mutable_config());
  ckpt.mutable_params()->Assign(params.begin(), params.end());
  for (size_t k = 0; k < params.size(); ++k) ckpt.add_rmsprop_v(1e-6);
  proto::ToWire(stats, ckpt.mutable_obs_totals());
  for (int k = 0; k < c.max_staleness + 2; ++k) ckpt.add_staleness_histogram(k == 0 ? 3 : 0);
  ckpt.set_version(3);
  ckpt.set_pushes_applied(3);
  return ckpt.SerializeAsString();
}

// fuzz/a3c_fuzz.cc's inputs: a mode byte, then a checkpoint (also of an LSTM
// config with a history, and of a mixture), a config, a push or parameters of its small run
// (hidden {4}, 1 walker, 4 steps).
void A3cSeeds(Writer& w) {
  config::A3cConfig c;
  c.hidden = {4};
  c.envs_per_learner = 1;
  c.n_steps = 4;
  const common::ActorCritic model(config::A3cShape(c));
  const std::vector<float> params = model.InitParams(1);
  common::ObsStats stats(common::kPolicyObsSize);
  std::vector<float> obs(common::kPolicyObsSize, 0.25f);
  for (int k = 0; k < 4; ++k) stats.Add(obs.data());
  config::A3cConfig lstm = c;
  lstm.policy = common::PolicyKind::kLstm;
  lstm.lstm_size = 3;
  lstm.history = 2;
  w.Put("a3c", "checkpoint", std::string(1, '\0') + A3cCheckpointBytes(c, stats));
  w.Put("a3c", "checkpoint-lstm", std::string(1, '\0') + A3cCheckpointBytes(lstm, stats));
  w.Put("a3c", "config-lstm.toml", std::string(1, '\1') + run::ConfigToToml(lstm));
  config::A3cConfig mixture = lstm;
  mixture.policy = common::PolicyKind::kMixture;
  mixture.gate_hidden = 2;
  w.Put("a3c", "checkpoint-mixture", std::string(1, '\0') + A3cCheckpointBytes(mixture, stats));
  w.Put("a3c", "config-mixture.toml", std::string(1, '\1') + run::ConfigToToml(mixture));
  w.Put("a3c", "config-defaults.toml",
        std::string(1, '\1') + run::ConfigToToml(config::A3cConfig{}));
  w.Put("a3c", "config-small.toml", std::string(1, '\1') + run::ConfigToToml(c));
  config::A3cConfig curriculum = c;
  curriculum.hardcore = true;
  curriculum.curriculum_start = 0.5;
  curriculum.curriculum_steps = 100000;
  curriculum.obstacles = env::kStairsBit;
  w.Put("a3c", "config-curriculum.toml", std::string(1, '\1') + run::ConfigToToml(curriculum));
  wire::A3cPush push;
  push.set_push_seq(1);
  push.set_version(0);
  for (size_t k = 0; k < params.size(); ++k)
    push.add_gradient(0.01f * (static_cast<float>(k % 5) - 2.0f));
  push.set_steps(4);
  proto::ToWire(stats, push.mutable_obs_stats());
  auto* e = push.add_episodes();
  e->set_ret(-101.5);
  e->set_steps(3);
  w.Put("a3c", "push", std::string(1, '\2') + push.SerializeAsString());
  wire::A3cParams p;
  p.set_version(1);
  p.mutable_params()->Assign(params.begin(), params.end());
  for (int k = 0; k < common::kPolicyObsSize; ++k) {
    p.add_obs_mean(0.1f * static_cast<float>(k));
    p.add_obs_std(1.0f + 0.01f * static_cast<float>(k));
  }
  w.Put("a3c", "params", std::string(1, '\3') + p.SerializeAsString());
}

}  // namespace
}  // namespace strider::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  strider::fuzz::Writer w(argv[1]);
  strider::fuzz::CoordinatorSeeds(w);
  strider::fuzz::WorkerSeeds(w);
  strider::fuzz::CheckpointSeeds(w);
  strider::fuzz::ConfigSeeds(w);
  strider::fuzz::TfRecordSeeds(w);
  strider::fuzz::A3cSeeds(w);
  std::printf("wrote %d seed inputs under %s\n", w.files(), argv[1]);
  return 0;
}
