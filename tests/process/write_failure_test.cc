// Failed writes stop a run: a disk that fills up mid-run, a checkpoints/
// folder that turns read-only mid-run, a device that fails a flush, and a
// metrics file that cannot be written. The run stops with exit code 3 and a
// message naming the write and the error; its last good checkpoint is
// unchanged and passes its checksum; once the disk has room again, --resume
// ends bit-identical to a run that never failed.
//
// Without root, through the test build's hook: STRIDER_TEST_WRITE_FAULT
// (run/write_faults.h) makes the child's writes fail with the errno a full
// disk or a read-only folder gives. And for real, the kernel's own paths: a
// small tmpfs filled up, a read-only bind mount, a metrics file on /dev/full.
// The mounts are made in a mount namespace of the test's own (unshare), so
// nothing touches the host's; they need root, and those tests are SKIPPED
// without it.
#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "app/exit_codes.h"
#include "run/run_files.h"
#include "tests/support/es_flags.h"
#include "tests/support/es_params.h"
#include "tests/support/process.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using namespace testing;  // tests/support/process.h and the other helpers

// A mount namespace of this test process's own (its children share it), in
// which mounts stay private. Empty on success, else why not.
std::string PrivateMounts() {
  if (::geteuid() != 0) return "needs root to make mounts";
  if (::unshare(CLONE_NEWNS) != 0) return std::string("unshare(CLONE_NEWNS): ") + strerror(errno);
  if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
    return std::string("making mounts private: ") + strerror(errno);
  }
  return "";
}

const std::vector<std::string> kRun = EsFlags(
    {.seed = 4, .generations = 20, .population = 16, .more = {"--workers", "1"}, .quiet = true});

// A config with a checkpoint every generation.
std::string EveryGeneration(const std::string& dir) {
  std::ofstream(dir + "/every1.toml") << "checkpoint_every = 1\n";
  return dir + "/every1.toml";
}

// The flags of kRun with a checkpoint every generation (*flags), and their
// run that never failed, into dir/clean.
void TrainCleanRun(const std::string& dir, std::vector<std::string>* flags) {
  *flags = With(kRun, {"--config", EveryGeneration(dir)});
  Process clean(With({"train", "--out", dir + "/clean"}, *flags), dir + "/clean.log");
  ASSERT_EQ(clean.Wait(120s), 0) << testing::ReadFile(dir + "/clean.log");
}

int Rows(const std::string& run) {
  return static_cast<int>(testing::Count(testing::ReadFile(run + "/metrics.jsonl"), "\n"));
}

void WaitForRows(const std::string& run, int n) {
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (Rows(run) < n && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_GE(Rows(run), n) << "the run did not get to generation " << n;
}

// After the failure: exit code 3, the error named, the last checkpoint good
// (its checksum passes) and no temporary file left; then, given room again
// (`repair`), --resume finishes bit-identical to `clean`.
void ExpectStoppedThenResumes(Process& train, const std::string& run, const std::string& log,
                              const std::string& error, const std::string& clean,
                              const std::vector<std::string>& flags,
                              const std::function<void()>& repair) {
  ASSERT_EQ(train.Wait(120s), app::kExitIoFailed) << testing::ReadFile(log);
  const std::string out = testing::ReadFile(log);
  EXPECT_NE(out.find(error), std::string::npos) << out;
  EXPECT_NE(out.find("latest.pb"), std::string::npos) << out;
  EXPECT_NE(out.find("--resume"), std::string::npos) << out;
  uint64_t generation = 0;
  const std::string kept = testing::EsParams(run, &generation);
  EXPECT_EQ(kept.rfind("missing", 0), std::string::npos) << kept;
  EXPECT_LT(generation, 20u);
  for (const auto& e : fs::directory_iterator(run + "/checkpoints")) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  repair();
  Process resumed(With({"train", "--out", run, "--resume"}, flags), log + ".resumed");
  ASSERT_EQ(resumed.Wait(120s), 0) << testing::ReadFile(log + ".resumed");
  EXPECT_TRUE(testing::EsParams(run, &generation) == testing::EsParams(clean));
  EXPECT_EQ(generation, 20u);
}

// The child `strider` with the test hook armed: its writes that `fault`
// names fail (run/write_faults.h's text, e.g. "checkpoints/:write:ENOSPC").
std::unique_ptr<Process> WithFault(const std::string& fault, const std::vector<std::string>& args,
                                   const std::string& log) {
  return std::make_unique<Process>(
      args, log, std::vector<std::string>{"/usr/bin/env", "STRIDER_TEST_WRITE_FAULT=" + fault});
}

// checkpoints/latest.pb after the failure: whole, its checksum good, the very
// bytes of the numbered checkpoint of its generation.
void ExpectLatestIsALastGoodCheckpoint(const std::string& run) {
  bool checksummed = false;
  auto latest = run::LoadCheckpoint(run, &checksummed);
  ASSERT_TRUE(latest.ok()) << latest.status().message();
  EXPECT_TRUE(checksummed);
  char name[32];
  std::snprintf(name, sizeof name, "gen-%06llu.pb",
                static_cast<unsigned long long>(latest->generation()));
  EXPECT_EQ(testing::ReadFile(run + "/checkpoints/latest.pb"),
            testing::ReadFile(run + "/checkpoints/" + name));
}

// One clean run for the hook's tests to end bit-identical to.
class InjectedWriteFailure : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(FreshDir("injected"));
    flags_ = new std::vector<std::string>;
    TrainCleanRun(*dir_, flags_);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete flags_;
  }
  // A run under `fault`: it stops with exit code 3 naming `error`, its
  // latest.pb a last good checkpoint; --resume without the fault finishes it
  // bit-identical to the clean run. The stopped run's output in *out.
  static void StopsThenResumes(const std::string& name, const std::string& fault,
                               const std::string& error, std::string* out = nullptr) {
    const std::string run = *dir_ + "/" + name, log = *dir_ + "/" + name + ".log";
    auto train = WithFault(fault, With({"train", "--out", run}, *flags_), log);
    ASSERT_NO_FATAL_FAILURE(
        ExpectStoppedThenResumes(*train, run, log, error, *dir_ + "/clean", *flags_, [&] {
          ExpectLatestIsALastGoodCheckpoint(run);
          if (out != nullptr) *out = testing::ReadFile(log);
        }));
  }
  static std::string* dir_;
  static std::vector<std::string>* flags_;
};
std::string* InjectedWriteFailure::dir_ = nullptr;
std::vector<std::string>* InjectedWriteFailure::flags_ = nullptr;

// Two checkpoint files a generation (gen-N.pb, latest.pb), one write each:
// the disk is full from the fourth generation's on.
TEST_F(InjectedWriteFailure, ADiskThatFillsUpMidRunStopsItAndResumeFinishesIt) {
  std::string out;
  StopsThenResumes("disk-full", "checkpoints/:write:ENOSPC:after=6", "No space left on device",
                   &out);
  EXPECT_NE(out.find("cannot write"), std::string::npos) << out;
  EXPECT_NE(out.find("checkpoint"), std::string::npos) << out;
}

// A file made in checkpoints/ is refused as on a read-only file system: here
// the seventh, a latest.pb after its gen-N.pb was written.
TEST_F(InjectedWriteFailure, ACheckpointsFolderMadeReadOnlyMidRunStopsItAndResumeFinishesIt) {
  std::string out;
  StopsThenResumes("read-only", "checkpoints/:open:EROFS:after=7", "Read-only file system", &out);
  EXPECT_NE(out.find("cannot create"), std::string::npos) << out;
  EXPECT_NE(out.find("latest.pb.tmp"), std::string::npos) << out;
}

TEST_F(InjectedWriteFailure, ADeviceThatFailsAFlushStopsItAndResumeFinishesIt) {
  std::string out;
  StopsThenResumes("flush", "checkpoints/:fsync:EIO:after=5", "Input/output error", &out);
  EXPECT_NE(out.find("cannot flush"), std::string::npos) << out;
}

// The third metrics row cannot be written: the message names the row.
TEST_F(InjectedWriteFailure, AMetricsRowThatCannotBeWrittenStopsItAndResumeFinishesIt) {
  std::string out;
  StopsThenResumes("metrics", "metrics.jsonl:write:ENOSPC:after=2", "No space left on device",
                   &out);
  EXPECT_NE(out.find("metrics row of generation 2"), std::string::npos) << out;
}

// A3C's periodic checkpoint, after the first one at the start (two files).
TEST(WriteFailure, AnInjectedReadOnlyA3cCheckpointsFolderStopsIt) {
  const std::string dir = FreshDir("injected-a3c");
  std::ofstream(dir + "/fast.toml") << "checkpoint_every_s = 1\n";
  auto train =
      WithFault("checkpoints/:open:EROFS:after=2",
                {"train", "--algo", "a3c", "--config", dir + "/fast.toml", "--seed", "2",
                 "--total-steps", "10000000", "--envs-per-learner", "2", "--eval-every-steps", "0",
                 "--workers", "1", "--quiet", "--out", dir + "/run"},
                dir + "/train.log");
  ASSERT_EQ(train->Wait(60s), app::kExitIoFailed) << testing::ReadFile(dir + "/train.log");
  const std::string out = testing::ReadFile(dir + "/train.log");
  EXPECT_NE(out.find("Read-only file system"), std::string::npos) << out;
  EXPECT_NE(out.find("is unchanged"), std::string::npos) << out;
  const auto latest = run::ReadCheckpointBytes(dir + "/run");
  ASSERT_TRUE(latest.ok()) << latest.status().message();
  EXPECT_TRUE(latest->checksummed);
}

// A hook whose text does not parse stops the program before it does anything.
TEST(WriteFailure, AWriteFaultHookThatDoesNotParseIsRefused) {
  const std::string dir = FreshDir("bad-hook");
  auto train = WithFault("checkpoints/:write", With({"train", "--out", dir + "/run"}, kRun),
                         dir + "/train.log");
  ASSERT_EQ(train->Wait(30s), app::kExitBadInput) << testing::ReadFile(dir + "/train.log");
  const std::string out = testing::ReadFile(dir + "/train.log");
  EXPECT_NE(out.find("STRIDER_TEST_WRITE_FAULT"), std::string::npos) << out;
  EXPECT_NE(out.find("3 or 4 parts"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/run/checkpoints"));
}

// Remounts the bind mount `path` read-only; 0 or -1 (errno set). A remount
// fails with EBUSY while a file in it is open for writing (a checkpoint being
// written): it is tried again, for up to 5 s, until that write is done.
int RemountReadOnly(const std::string& path) {
  for (int attempt = 0;; ++attempt) {
    const int rc =
        ::mount(nullptr, path.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr);
    if (rc == 0 || errno != EBUSY || attempt == 500) return rc;
    std::this_thread::sleep_for(10ms);
  }
}

TEST(WriteFailure, ADiskThatFillsUpMidRunStopsItAndResumeFinishesIt) {
  const std::string dir = FreshDir("disk-full");
  std::vector<std::string> flags;
  ASSERT_NO_FATAL_FAILURE(TrainCleanRun(dir, &flags));
  if (const std::string why = PrivateMounts(); !why.empty()) GTEST_SKIP() << why;
  const std::string disk = dir + "/disk";
  fs::create_directories(disk);
  ASSERT_EQ(::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=4m"), 0) << strerror(errno);
  const std::string run = disk + "/run";
  Process train(With({"train", "--out", run}, flags), dir + "/train.log");
  ASSERT_NO_FATAL_FAILURE(WaitForRows(run, 3));
  // Fill the disk to the last byte.
  const std::string filler = disk + "/filler";
  {
    const int fd = ::open(filler.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    const std::string block(4096, 'x');
    while (::write(fd, block.data(), block.size()) > 0) {
    }
    for (char c = 'x'; ::write(fd, &c, 1) == 1;) {
    }
    ::close(fd);
  }
  ExpectStoppedThenResumes(train, run, dir + "/train.log", "No space left on device",
                           dir + "/clean", flags, [&] { fs::remove(filler); });
  ::umount(disk.c_str());
}

TEST(WriteFailure, ACheckpointsFolderMadeReadOnlyMidRunStopsItAndResumeFinishesIt) {
  const std::string dir = FreshDir("read-only");
  std::vector<std::string> flags;
  ASSERT_NO_FATAL_FAILURE(TrainCleanRun(dir, &flags));
  if (const std::string why = PrivateMounts(); !why.empty()) GTEST_SKIP() << why;
  const std::string run = dir + "/run", ckpts = run + "/checkpoints";
  fs::create_directories(ckpts);
  ASSERT_EQ(::mount(ckpts.c_str(), ckpts.c_str(), nullptr, MS_BIND, nullptr), 0) << strerror(errno);
  Process train(With({"train", "--out", run}, flags), dir + "/train.log");
  ASSERT_NO_FATAL_FAILURE(WaitForRows(run, 3));
  ASSERT_EQ(RemountReadOnly(ckpts), 0) << strerror(errno);
  ExpectStoppedThenResumes(
      train, run, dir + "/train.log", "Read-only file system", dir + "/clean", flags, [&] {
        ASSERT_EQ(::mount(nullptr, ckpts.c_str(), nullptr, MS_BIND | MS_REMOUNT, nullptr), 0)
            << strerror(errno);
      });
  ::umount(ckpts.c_str());
}

TEST(WriteFailure, AnA3cCheckpointsFolderMadeReadOnlyMidRunStopsIt) {
  const std::string dir = FreshDir("read-only-a3c");
  if (const std::string why = PrivateMounts(); !why.empty()) GTEST_SKIP() << why;
  std::ofstream(dir + "/fast.toml") << "checkpoint_every_s = 1\n";
  const std::string run = dir + "/run", ckpts = run + "/checkpoints";
  fs::create_directories(ckpts);
  ASSERT_EQ(::mount(ckpts.c_str(), ckpts.c_str(), nullptr, MS_BIND, nullptr), 0) << strerror(errno);
  Process train({"train", "--algo", "a3c", "--config", dir + "/fast.toml", "--seed", "2",
                 "--total-steps", "10000000", "--envs-per-learner", "2", "--eval-every-steps", "0",
                 "--workers", "1", "--quiet", "--out", run},
                dir + "/train.log");
  ASSERT_GT(testing::WaitFor(run + "/metrics.jsonl", "progress", 1, 60s), 0);
  ASSERT_EQ(RemountReadOnly(ckpts), 0) << strerror(errno);
  ASSERT_EQ(train.Wait(60s), app::kExitIoFailed) << testing::ReadFile(dir + "/train.log");
  const std::string out = testing::ReadFile(dir + "/train.log");
  EXPECT_NE(out.find("Read-only file system"), std::string::npos) << out;
  EXPECT_NE(out.find("is unchanged"), std::string::npos) << out;
  ::umount(ckpts.c_str());
}

// Without root: metrics.jsonl is /dev/full, whose every write fails with
// ENOSPC. The first metrics row stops the run; generation 0's checkpoint stays.
TEST(WriteFailure, AMetricsFileThatCannotBeWrittenStopsTheRun) {
  const std::string dir = FreshDir("dev-full");
  const std::string run = dir + "/run";
  fs::create_directories(run);
  fs::create_symlink("/dev/full", run + "/metrics.jsonl");
  Process train(With({"train", "--out", run}, kRun), dir + "/train.log");
  ASSERT_EQ(train.Wait(120s), app::kExitIoFailed) << testing::ReadFile(dir + "/train.log");
  const std::string out = testing::ReadFile(dir + "/train.log");
  EXPECT_NE(out.find("metrics row of generation 0"), std::string::npos) << out;
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  uint64_t generation = 99;
  EXPECT_EQ(testing::EsParams(run, &generation).rfind("missing", 0), std::string::npos);
  EXPECT_EQ(generation, 0u);
}

}  // namespace
}  // namespace strider
