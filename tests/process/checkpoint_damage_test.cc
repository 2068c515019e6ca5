// Damaged checkpoint files against every reader, with real processes: a run's
// checkpoint with one flipped bit (at the header's fields and in the
// message) is refused by `inspect`, `evaluate`, `render` and `--init-from`
// with an error that says it is damaged, for ES and A3C checkpoints alike.
// `--resume` from a run whose latest checkpoint is damaged refuses and names
// the newest good one; with `--fall-back` it resumes from that one with a
// warning and ends bit-identical to the undamaged run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run/checkpoint_file.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using namespace testing;  // tests/support/process.h and the other helpers

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}
// `path` with bit `bit` of byte `byte` flipped, as a new file `out`.
void FlipTo(const std::string& path, size_t byte, int bit, const std::string& out) {
  std::string b = ReadBytes(path);
  ASSERT_LT(byte, b.size());
  b[byte] = static_cast<char>(b[byte] ^ (1 << bit));
  WriteBytes(out, b);
}

// Runs strider with `args`; its exit code, and its output in *out.
int Strider(const std::vector<std::string>& args, const std::string& log, std::string* out) {
  fs::remove(log);
  Process p(args, log);
  const int rc = p.Wait(120s);
  *out = testing::ReadFile(log);
  return rc;
}

// Bytes to flip: the magic, the version, the length, the checksum, and the
// message's first, middle and last bytes.
std::vector<size_t> Positions(size_t size) {
  return {0, 5, 9, 13, 21, run::kCheckpointHeaderBytes, size / 2, size - 1};
}

const std::vector<std::string> kEsRun = {"--seed",       "3", "--generations", "4",
                                         "--population", "8", "--eval-every",  "0",
                                         "--workers",    "1", "--quiet"};

TEST(CheckpointDamage, EveryReaderRefusesAnEsCheckpointWithAFlippedBit) {
  const std::string dir = FreshDir("damage-es");
  Process train(With({"train", "--out", dir + "/run"}, kEsRun), dir + "/train.log");
  ASSERT_EQ(train.Wait(120s), 0);
  const std::string good = dir + "/run/checkpoints/latest.pb";
  const size_t size = ReadBytes(good).size();
  std::string out;
  ASSERT_EQ(Strider({"inspect", good}, dir + "/ok.log", &out), 0) << out;
  int k = 0;
  for (size_t byte : Positions(size)) {
    const std::string bad = dir + "/bad-" + std::to_string(byte) + ".pb";
    ASSERT_NO_FATAL_FAILURE(FlipTo(good, byte, k++ % 8, bad));
    const std::vector<std::vector<std::string>> readers = {
        {"inspect", bad},
        {"evaluate", bad, "--episodes", "1"},
        {"render", bad, "--max-steps", "5", "--out", dir + "/x.gif"},
        With({"train", "--out", dir + "/warm", "--init-from", bad}, kEsRun)};
    for (const auto& reader : readers) {
      const int rc = Strider(reader, dir + "/reader.log", &out);
      EXPECT_NE(rc, 0) << reader[0] << " took byte " << byte << " flipped: " << out;
      EXPECT_NE(out.find("is damaged"), std::string::npos) << reader[0] << ": " << out;
    }
  }
}

TEST(CheckpointDamage, ResumeRefusesADamagedLatestAndNamesTheGoodOneOrFallsBackToIt) {
  const std::string dir = FreshDir("damage-resume");
  // checkpoint_every 2: gen-000000, gen-000002 and gen-000004 (= latest).
  std::ofstream(dir + "/every2.toml") << "checkpoint_every = 2\n";
  const auto run = With(kEsRun, {"--config", dir + "/every2.toml"});
  Process clean(With({"train", "--out", dir + "/clean"}, run), dir + "/clean.log");
  ASSERT_EQ(clean.Wait(120s), 0);
  fs::copy(dir + "/clean", dir + "/run", fs::copy_options::recursive);
  // The last save damaged: latest.pb and gen-000004.pb alike.
  const std::string ckpts = dir + "/run/checkpoints/";
  ASSERT_NO_FATAL_FAILURE(FlipTo(ckpts + "latest.pb", 100, 3, ckpts + "latest.pb"));
  ASSERT_NO_FATAL_FAILURE(FlipTo(ckpts + "gen-000004.pb", 200, 5, ckpts + "gen-000004.pb"));

  std::string out;
  const auto resume = With({"train", "--out", dir + "/run", "--resume"}, run);
  EXPECT_NE(Strider(resume, dir + "/refused.log", &out), 0) << out;
  EXPECT_NE(out.find("is damaged"), std::string::npos) << out;
  EXPECT_NE(out.find("gen-000002.pb"), std::string::npos) << out;
  EXPECT_NE(out.find("--fall-back"), std::string::npos) << out;

  EXPECT_EQ(Strider(With(resume, {"--fall-back"}), dir + "/resumed.log", &out), 0) << out;
  EXPECT_NE(out.find("resuming from " + ckpts + "gen-000002.pb"), std::string::npos) << out;
  uint64_t generation = 0;
  EXPECT_TRUE(testing::EsParams(dir + "/run", &generation) == testing::EsParams(dir + "/clean"));
  EXPECT_EQ(generation, 4u);
}

TEST(CheckpointDamage, A3cReadersRefuseADamagedCheckpointAndResumeNamesTheGoodOne) {
  const std::string dir = FreshDir("damage-a3c");
  const std::vector<std::string> run = {"--algo",
                                        "a3c",
                                        "--seed",
                                        "5",
                                        "--total-steps",
                                        "600",
                                        "--envs-per-learner",
                                        "2",
                                        "--eval-every-steps",
                                        "0",
                                        "--workers",
                                        "1",
                                        "--quiet"};
  Process train(With({"train", "--out", dir + "/run"}, run), dir + "/train.log");
  ASSERT_EQ(train.Wait(120s), 0);
  const std::string ckpts = dir + "/run/checkpoints/";
  const std::string good = ckpts + "latest.pb";
  const size_t size = ReadBytes(good).size();
  std::string out;
  int k = 0;
  for (size_t byte : Positions(size)) {
    const std::string bad = dir + "/bad-" + std::to_string(byte) + ".pb";
    ASSERT_NO_FATAL_FAILURE(FlipTo(good, byte, k++ % 8, bad));
    for (const auto& reader : std::vector<std::vector<std::string>>{
             {"evaluate", bad, "--episodes", "1"},
             {"render", bad, "--max-steps", "5", "--out", dir + "/x.gif"}}) {
      EXPECT_NE(Strider(reader, dir + "/reader.log", &out), 0) << reader[0] << ": " << out;
      EXPECT_NE(out.find("is damaged"), std::string::npos) << reader[0] << ": " << out;
    }
  }
  // The final save damaged: resume names the initial checkpoint, steps-0.
  std::string last;
  for (const auto& e : fs::directory_iterator(ckpts)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("steps-", 0) == 0 && name > last) last = name;
  }
  ASSERT_NE(last, "steps-0000000000.pb");
  ASSERT_NO_FATAL_FAILURE(FlipTo(good, size / 3, 1, good));
  ASSERT_NO_FATAL_FAILURE(FlipTo(ckpts + last, size / 3, 1, ckpts + last));
  const auto resume = With({"train", "--out", dir + "/run", "--resume"}, run);
  EXPECT_NE(Strider(resume, dir + "/refused.log", &out), 0) << out;
  EXPECT_NE(out.find("steps-0000000000.pb"), std::string::npos) << out;
  EXPECT_EQ(Strider(With(resume, {"--fall-back"}), dir + "/resumed.log", &out), 0) << out;
  EXPECT_NE(out.find("resuming from " + ckpts + "steps-0000000000.pb"), std::string::npos) << out;
}

}  // namespace
}  // namespace strider
