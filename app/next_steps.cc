#include "app/next_steps.h"

#include <algorithm>
#include <string_view>
#include <system_error>
#include <vector>

namespace strider::app {
namespace {

namespace fs = std::filesystem;

bool IsPlainShellChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         std::string_view("_./:=@%+,-").find(c) != std::string_view::npos;
}

std::string ShellQuote(const std::string& word) {
  if (!word.empty() && std::all_of(word.begin(), word.end(), IsPlainShellChar)) return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A command and what it does (printed as a comment line above it).
struct Line {
  std::string command, comment;
};

}  // namespace

std::string ShellPath(const fs::path& path, const fs::path& cwd) {
  const fs::path abs = (path.is_absolute() ? path : cwd / path).lexically_normal();
  const fs::path rel = abs.lexically_relative(cwd.lexically_normal());
  const bool inside = !rel.empty() && *rel.begin() != "..";
  std::string word = inside ? rel.string() : abs.string();
  while (word.size() > 1 && word.back() == '/') word.pop_back();
  return ShellQuote(word);
}

std::string NextSteps(const NextStepsOptions& o) {
  const fs::path run = o.cwd / o.run_dir;
  std::error_code ec;
  fs::path ckpt = o.run_dir / "checkpoints" / "best.pb";
  if (!fs::exists(o.cwd / ckpt, ec)) ckpt = o.run_dir / "checkpoints" / "latest.pb";
  if (!fs::exists(o.cwd / ckpt, ec)) return "";
  std::string program = ShellPath(o.program, o.cwd);
  // A program in the working directory itself must not be looked up on PATH.
  if (program.find('/') == std::string::npos) program = "./" + program;
  const std::string dir = ShellPath(run, o.cwd), policy = ShellPath(o.cwd / ckpt, o.cwd);
  const char* which =
      ckpt.filename() == "best.pb" ? "the best evaluated policy" : "the latest policy";
  std::vector<Line> lines;
  if (!o.finished) {
    lines.push_back(
        {program + " train" + (o.a3c ? " --algo a3c" : "") + " --out " + dir + " --resume",
         "continue the run from its latest checkpoint"});
  }
  lines.push_back({program + " evaluate " + policy,
                   std::string("score ") + which + " on the 100 test episodes"});
  lines.push_back(
      {program + " render " + policy + " --every 3 --out " + ShellPath(run / "walker.gif", o.cwd),
       "draw one test episode into a GIF"});
  lines.push_back({program + " plot " + dir + " --out " + ShellPath(run / "curves.png", o.cwd),
                   "plot the learning curves against env steps and time (gnuplot)"});
  lines.push_back({"tensorboard --logdir " + dir,
                   "open its TensorBoard events (TensorBoard is not a dependency: install it)"});
  std::string text =
      "the run in " + dir + (o.finished ? " finished" : " stopped") + "; what next:\n";
  for (const Line& l : lines) text += "  # " + l.comment + "\n  " + l.command + "\n";
  return text;
}

}  // namespace strider::app
