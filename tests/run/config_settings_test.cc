// The settings tables (config/settings.h) against what they describe: every
// field of both config messages is a setting of the right type, no key or
// field number twice, every default within its range; and the conversions
// built on them change no byte: every committed checkpoint's config reads
// back to the same wire bytes, and every committed run folder's config.toml
// to the same text (but for the keys its writer did not have yet).
// Every example config in configs/ loads and validates.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "config/a3c_settings.h"
#include "config/es_settings.h"
#include "proto/convert.h"
#include "proto/settings_wire.h"
#include "run/a3c_checkpoint.h"
#include "run/checkpoint_file.h"
#include "run/config_file.h"
#include "run/run_files.h"
#include "run/settings_toml.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

namespace fs = std::filesystem;

template <typename C>
void ExpectTableMatches(const config::Settings<C>& table, const google::protobuf::Descriptor& d) {
  std::set<std::string> keys;
  std::set<int> tags;
  for (const config::Setting<C>& s : table) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.key << " twice";
    EXPECT_NE(std::string(s.help), "") << s.key << " has no help";
    if (s.wire_tag == 0) continue;
    EXPECT_TRUE(tags.insert(s.wire_tag).second) << "field " << s.wire_tag << " twice";
    EXPECT_NE(proto::SettingField(s, d), nullptr)
        << s.key << ": " << d.name() << " has no field " << s.wire_tag << " of its type";
  }
  for (int k = 0; k < d.field_count(); ++k) {
    const auto* f = d.field(k);
    EXPECT_TRUE(tags.count(f->number()) == 1)
        << d.name() << "." << f->name() << " (" << f->number() << ") is in no setting";
  }
  EXPECT_OK(config::CheckSettings(C{}, table));  // the defaults are in range
}

TEST(ConfigSettings, EveryWireFieldIsASetting) {
  ExpectTableMatches(config::EsSettings(), *wire::EsConfigMsg::descriptor());
  ExpectTableMatches(config::A3cSettings(), *wire::A3cConfigMsg::descriptor());
}

TEST(ConfigSettings, AnOutOfRangeValueIsNamedWithItsRange) {
  config::EsConfig c;
  c.sigma = 0;
  EXPECT_EQ(config::ValidateEsConfig(c).message(), "config: sigma must be in (0, 10)");
  c = {};
  c.stall_steps = 5;
  EXPECT_EQ(config::ValidateEsConfig(c).message(),
            "config: stall_steps must be 0 (never) or in [10, 100000]");
  c = {};
  c.hidden = {};
  EXPECT_EQ(config::ValidateEsConfig(c).message(), "config: hidden must list 1 to 8 entries");
  c = {};
  c.eval_every = -1;
  EXPECT_EQ(config::ValidateEsConfig(c).message(), "config: eval_every must be >= 0 (0 = never)");
  config::A3cConfig a;
  a.total_steps = 0;
  EXPECT_EQ(config::ValidateA3cConfig(a).message(),
            "config: total_steps must be in [1, 100000000000]");
}

// The committed checkpoints: what older strider builds wrote.
std::vector<fs::path> CommittedCheckpoints() {
  std::vector<fs::path> out;
  for (const char* dir : {"docs/results", "policies"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(STRIDER_SOURCE_DIR) / dir))
      if (e.path().extension() == ".pb") out.push_back(e.path());
  }
  return out;
}

TEST(ConfigSettings, CommittedCheckpointsConfigsKeepTheirBytes) {
  int es = 0, a3c = 0;
  for (const fs::path& path : CommittedCheckpoints()) {
    const std::string file = testing::ReadFile(path.string());
    auto unsealed = run::UnsealCheckpoint(file, path.string());
    ASSERT_OK(unsealed.status());
    const std::string_view bytes = unsealed->message;
    auto kind = run::CheckpointAlgorithm(bytes, path.string());
    ASSERT_OK(kind.status());
    if (*kind == run::CheckpointKind::kEs) {
      auto ckpt = run::ParseCheckpoint(bytes, path.string());
      ASSERT_OK(ckpt.status());
      auto c = proto::FromWire(ckpt->config());
      ASSERT_OK(c.status());
      wire::EsConfigMsg again;
      proto::ToWire(*c, &again);
      // Writers before field 20 sent no lstm_size; strider has sent it ever since.
      if (ckpt->config().lstm_size() == 0 && again.lstm_size() == 32) again.clear_lstm_size();
      EXPECT_EQ(again.SerializeAsString(), ckpt->config().SerializeAsString()) << path;
      ++es;
    } else {
      auto ckpt = run::ParseA3cCheckpoint(bytes, path.string());
      ASSERT_OK(ckpt.status());
      wire::A3cConfigMsg again;
      proto::ToWire(ckpt->config, &again);
      EXPECT_EQ(again.SerializeAsString(), ckpt->message.config().SerializeAsString()) << path;
      ++a3c;
    }
  }
  EXPECT_GT(es, 10);
  EXPECT_GT(a3c, 2);
}

// A float is written in the shortest text that reads back to its bits, fixed
// from 1e-4 on and scientific below: what a user typed, not 17 digits.
TEST(ConfigSettings, AFloatIsWrittenShortestAndReadsBackToItsBits) {
  const config::Setting<config::EsConfig>* sigma =
      config::FindSetting(config::EsSettings(), "sigma");
  ASSERT_NE(sigma, nullptr);
  for (const auto& [value, text] :
       std::vector<std::pair<double, std::string>>{{0.05, "0.05"},
                                                   {0.015, "0.015"},
                                                   {1e-4, "0.0001"},
                                                   {1e-5, "1e-05"},
                                                   {0.1 + 0.2, "0.30000000000000004"},
                                                   {2.0, "2"},
                                                   {0.0, "0"}}) {
    config::EsConfig c;
    c.sigma = value;
    const std::string written = run::toml_keys::SettingToToml(*sigma, c);
    EXPECT_EQ(written, text);
    auto back = run::ParseConfig<config::EsConfig>("sigma = " + written + "\n", "test", {});
    if (value > 0) {
      ASSERT_OK(back.status());
      EXPECT_EQ(back->sigma, value) << written;
    }
  }
}

TEST(ConfigSettings, CommittedConfigFilesKeepTheirText) {
  int n = 0;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(STRIDER_SOURCE_DIR) / "docs/results")) {
    if (e.path().filename() != "config.toml") continue;
    const std::string text = testing::ReadFile(e.path().string());
    // The lines of `toml` after its first (a comment, whose pointer to the
    // keys' header moved) whose keys `text` has: files written before a key
    // existed lack it, and strider writes it now.
    auto body = [&text](const std::string& toml) {
      std::string out;
      std::istringstream lines(toml.substr(toml.find('\n') + 1));
      for (std::string line; std::getline(lines, line);) {
        const std::string key = line.substr(0, line.find(" = "));
        if (text.find("\n" + key + " = ") != std::string::npos) out += line + "\n";
      }
      return out;
    };
    if (text.find("# strider A3C run configuration") == 0) {
      auto c = run::ParseConfig<config::A3cConfig>(text, e.path().string(), {});
      ASSERT_OK(c.status());
      EXPECT_EQ(body(run::ConfigToToml(*c)), body(text)) << e.path();
    } else {
      auto c = run::ParseConfig<config::EsConfig>(text, e.path().string(), {});
      ASSERT_OK(c.status());
      EXPECT_EQ(body(run::ConfigToToml(*c)), body(text)) << e.path();
    }
    ++n;
  }
  EXPECT_GT(n, 10);
}

// Every example config in configs/ loads as its algorithm's (the file name
// says which: es_* or a3c_*) and passes validation, as `strider train
// --config` would read it: a key renamed or a range narrowed breaks no
// committed recipe unnoticed.
TEST(ConfigSettings, EveryShippedConfigLoadsAndValidates) {
  int es = 0, a3c = 0;
  for (const auto& e : fs::directory_iterator(fs::path(STRIDER_SOURCE_DIR) / "configs")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(name);
    if (name.rfind("a3c_", 0) == 0) {
      EXPECT_OK(run::LoadConfigFile<config::A3cConfig>(e.path().string()));
      ++a3c;
    } else {
      ASSERT_EQ(name.rfind("es_", 0), 0u) << "configs/ holds es_*.toml and a3c_*.toml only";
      EXPECT_OK(run::LoadConfigFile<config::EsConfig>(e.path().string()));
      ++es;
    }
  }
  EXPECT_GT(es, 10);
  EXPECT_GT(a3c, 3);
}

}  // namespace
}  // namespace strider
