// The liveness probe's health file (run/health_file.h) with real files: a
// beat writes the file and refreshes it at most once a second; a missing file
// is an error that names it; an unwritable path is counted, never fatal
// (`strider health` against real processes: tests/process/health_probe_test.cc).
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "run/health_file.h"
#include "tests/support/process.h"
#include "tests/support/status_matchers.h"

namespace strider {
namespace {

using namespace std::chrono_literals;
using namespace testing;

TEST(HealthFile, BeatWritesTheFileAndRefreshesItAtMostOnceASecond) {
  const std::string path = FreshDir("health-unit") + "/sub/health";
  run::HealthFile health(path);
  health.Beat();
  EXPECT_NE(ReadFile(path).find("pid"), std::string::npos);
  auto age = run::HealthAgeSeconds(path);
  ASSERT_TRUE(age.ok()) << age.status().message();
  EXPECT_LT(*age, 2);

  Age(path, 100);
  health.Beat();  // within a second of the last beat: nothing written
  age = run::HealthAgeSeconds(path);
  ASSERT_OK(age);
  EXPECT_GT(*age, 99);
  std::this_thread::sleep_for(1100ms);
  health.Beat();
  age = run::HealthAgeSeconds(path);
  ASSERT_OK(age);
  EXPECT_LT(*age, 2);

  std::filesystem::remove(path);  // removed under a running process: written again
  std::this_thread::sleep_for(1100ms);
  health.Beat();
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(health.failures(), 0);
}

TEST(HealthFile, AMissingFileIsAnErrorThatNamesIt) {
  const std::string path = FreshDir("health-missing") + "/none";
  const auto age = run::HealthAgeSeconds(path);
  ASSERT_FALSE(age.ok());
  EXPECT_NE(age.status().message().find(path), std::string::npos) << age.status().message();
  EXPECT_NE(age.status().message().find("--health-file"), std::string::npos);
}

TEST(HealthFile, AnUnwritablePathIsCountedNotFatal) {
  run::HealthFile health("/proc/strider-health-test/health");  // /proc takes no new files
  health.Beat();
  EXPECT_EQ(health.failures(), 1);
  health.Beat();  // within the second: not tried again
  EXPECT_EQ(health.failures(), 1);
}

}  // namespace
}  // namespace strider
