// strider parity FILE...: checks the environment against files in the
// reference's golden format (docs/parity.md). One line per case, then a
// summary; exit code 1 if any exact check or input failed, 2 on a usage
// error.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "parity/parity.h"
#include "parity/parity_format.h"

namespace strider::app {
namespace {

struct ParityOptions {
  std::vector<std::string> files;
  bool quiet = false;  // print only failed cases and the summary
  int max_cases = 0;   // 0 = all
};

int Run(const ParityOptions& o) {
  std::vector<parity::CaseReport> all;
  for (const std::string& file : o.files) {
    int remaining = 0;
    if (o.max_cases > 0) {
      remaining = o.max_cases - static_cast<int>(all.size());
      if (remaining <= 0) break;
    }
    std::vector<parity::CaseReport> reports =
        parity::CheckGoldenFile(file, remaining, [&o](const parity::CaseReport& r) {
          if (!o.quiet || !r.ok()) std::printf("%s\n", parity::FormatCase(r).c_str());
          std::fflush(stdout);
        });
    for (parity::CaseReport& r : reports) all.push_back(std::move(r));
  }
  const parity::ParitySummary summary = parity::Summarize(all);
  std::printf("%s\n", parity::FormatSummary(summary).c_str());
  return summary.ok() ? 0 : 1;
}

}  // namespace

void RegisterParity(CLI::App& app, Commands& commands) {
  auto [cmd, opts] = commands.Add<ParityOptions>(
      app, "parity",
      "Check the environment against golden files (rng, terrain and trajectory lines): every "
      "trajectory replayed from reset(seed) and every other value compared bit for bit; exit 1 "
      "if any differs",
      Run);
  cmd->add_option("files", opts->files, "Golden JSON Lines files")->required();
  cmd->add_flag("--quiet", opts->quiet, "Print only failed cases and the summary");
  cmd->add_option("--max-cases", opts->max_cases, "Stop after N cases (0 = all)")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace strider::app
