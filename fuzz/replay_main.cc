// The driver that runs a fuzz target without libFuzzer (g++ builds, CTest):
// every file given, or every file in every folder given, is fed to
// LLVMFuzzerTestOneInput, then each file's prefixes and a fixed set of
// single-byte changes of it, so that the replay also exercises truncations
// and flipped bytes deterministically. Exits non-zero if no input was found;
// a broken invariant aborts (STRIDER_FUZZ_CHECK).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

const std::string* g_current = nullptr;  // the input being run, for OnAbort

// A broken invariant aborts: keep the input that did it, as libFuzzer would.
void OnAbort(int) {
  const char path[] = "replay-crash-input";
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0 && g_current != nullptr) {
    (void)!::write(fd, g_current->data(), g_current->size());
    ::close(fd);
  }
  const char msg[] = "the input that broke the invariant is in ./replay-crash-input\n";
  (void)!::write(2, msg, sizeof msg - 1);
  std::signal(SIGABRT, SIG_DFL);
  std::raise(SIGABRT);
}

void Run(const std::string& bytes) {
  g_current = &bytes;
  // A copy of exactly the input's size, so that a read past its end is
  // caught by a sanitizer, as under libFuzzer.
  std::vector<uint8_t> copy(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(copy.data(), copy.size());
}

// The input, up to 64 of its prefixes, and up to 64 single-byte changes.
size_t RunVariants(const std::string& bytes) {
  size_t runs = 1;
  Run(bytes);
  const size_t n = bytes.size();
  const size_t step = std::max<size_t>(1, n / 64);
  for (size_t len = 0; len < n; len += step, ++runs) Run(bytes.substr(0, len));
  uint64_t x = 0x9e3779b97f4a7c15ull ^ n;
  for (int k = 0; k < 64 && n > 0; ++k, ++runs) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;  // xorshift: the same changes every time
    std::string v = bytes;
    const size_t at = static_cast<size_t>(x % n);
    static const uint8_t kBytes[] = {0x00, 0xff, 0x7f, 0x80, 0x01};
    v[at] = static_cast<char>((k & 1) ? kBytes[(x >> 32) % 5] : (v[at] ^ (1u << (k / 2 % 8))));
    Run(v);
  }
  return runs;
}

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int k = 1; k < argc; ++k) {
    const fs::path p = argv[k];
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p, ec)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());
  std::signal(SIGABRT, OnAbort);
  size_t runs = 0;
  for (const auto& f : files) runs += RunVariants(ReadAll(f));
  std::printf("%s: replayed %zu file(s), %zu inputs with their variants\n", argv[0], files.size(),
              runs);
  if (files.empty()) {
    std::fprintf(stderr, "no input files found: pass corpus files or folders\n");
    return 1;
  }
  return 0;
}
