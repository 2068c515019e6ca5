// strider seal, run as a user would: a checkpoint written before checksums
// (a bare message) gets the checksummed envelope in place; inspect then reads
// the same lines without the "no checksum" note, a second seal leaves it as it
// is, and a flipped bit in the sealed file is refused by inspect and by seal.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "app/exit_codes.h"
#include "run/checkpoint_file.h"
#include "tests/support/process.h"

namespace {

using strider::testing::FreshDir;
using strider::testing::Process;
using strider::testing::ReadFile;

const std::string kPolicies = std::string(STRIDER_SOURCE_DIR) + "/policies/";

std::string Strider(const std::vector<std::string>& args, const std::string& log, int* rc) {
  Process p(args, log);
  EXPECT_TRUE(p.started());
  *rc = p.Wait(std::chrono::seconds(30));
  return ReadFile(log);
}

// The bare message of a committed checkpoint, whether it is sealed or not.
std::string Bare(const std::string& path) {
  const std::string bytes = ReadFile(path);
  const std::string magic(strider::run::kCheckpointMagic, 8);
  return bytes.compare(0, 8, magic) == 0 ? bytes.substr(strider::run::kCheckpointHeaderBytes)
                                         : bytes;
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(Seal, AnOldCheckpointIsSealedInPlaceAndReadsTheSame) {
  const std::string dir = FreshDir("seal");
  for (const std::string name : {"es_bipedal_walker.pb", "a3c_bipedal_walker.pb"}) {
    const std::string file = dir + "/" + name;
    Write(file, Bare(kPolicies + name));
    int rc = -1;
    const std::string before = Strider({"inspect", file}, file + ".before.log", &rc);
    ASSERT_EQ(rc, 0) << before;
    const std::string note = "note: " + file + " has no checksum";
    ASSERT_NE(before.find(note), std::string::npos) << before;

    const std::string sealed = Strider({"seal", file}, file + ".seal.log", &rc);
    ASSERT_EQ(rc, 0) << sealed;
    EXPECT_NE(sealed.find("sealed"), std::string::npos) << sealed;
    const std::string bytes = ReadFile(file);
    EXPECT_EQ(bytes.compare(0, 8, std::string(strider::run::kCheckpointMagic, 8)), 0);
    EXPECT_EQ(bytes.substr(strider::run::kCheckpointHeaderBytes), Bare(kPolicies + name));

    const std::string after = Strider({"inspect", file}, file + ".after.log", &rc);
    ASSERT_EQ(rc, 0) << after;
    EXPECT_EQ(after.find("no checksum"), std::string::npos) << after;
    // The same lines, less the note.
    std::string without_note;
    std::istringstream lines(before);
    for (std::string line; std::getline(lines, line);)
      if (line.find("no checksum") == std::string::npos) without_note += line + "\n";
    EXPECT_EQ(after, without_note);

    const std::string again = Strider({"seal", file}, file + ".again.log", &rc);
    EXPECT_EQ(rc, 0) << again;
    EXPECT_NE(again.find("already checksummed"), std::string::npos) << again;
    EXPECT_EQ(ReadFile(file), bytes);

    std::string flipped = bytes;
    flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
    Write(file, flipped);
    const std::string bad = Strider({"inspect", file}, file + ".bad.log", &rc);
    EXPECT_EQ(rc, strider::app::kExitFailed) << bad;  // a damaged file
    const std::string bad_seal = Strider({"seal", file}, file + ".bad-seal.log", &rc);
    EXPECT_EQ(rc, strider::app::kExitFailed) << bad_seal;
    EXPECT_EQ(ReadFile(file), flipped);
  }
}

TEST(Seal, GarbageIsNotSealed) {
  const std::string dir = FreshDir("seal-garbage");
  const std::string file = dir + "/junk.pb";
  const std::string junk = "\x08\x01 this is not a checkpoint at all";
  Write(file, junk);
  int rc = -1;
  const std::string out = Strider({"seal", file}, dir + "/log", &rc);
  EXPECT_EQ(rc, strider::app::kExitFailed) << out;
  EXPECT_NE(out.find("strider seal: "), std::string::npos) << out;
  EXPECT_EQ(ReadFile(file), junk);
}

}  // namespace
