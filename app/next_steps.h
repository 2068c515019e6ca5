// What `strider train` prints when its run ends: the commands that look at the
// run it just made (evaluate, render, plot, TensorBoard; after a stop, resume
// first), with the real paths of the program and the run folder, ready to
// paste into the shell the run was started from.
#pragma once

#include <filesystem>
#include <string>

namespace strider::app {

struct NextStepsOptions {
  std::filesystem::path program;  // the strider binary (absolute, e.g. /proc/self/exe's target)
  std::filesystem::path run_dir;  // the run folder the run wrote (as given to --out)
  std::filesystem::path cwd;      // the working directory the paths are made relative to
  bool a3c = false;               // the run was `train --algo a3c` (how to resume it)
  bool finished = true;           // false: stopped (SIGINT/SIGTERM), resumable
};

// `path` as a shell word: relative to `cwd` when it lies inside it, else
// absolute, single-quoted when it holds anything but [A-Za-z0-9_./:=@%+,-].
std::string ShellPath(const std::filesystem::path& path, const std::filesystem::path& cwd);

// The lines to print, or "" when the run folder holds no checkpoint (nothing
// to look at). The policy they evaluate and render is checkpoints/best.pb
// (the best evaluated one) when the folder has it, else checkpoints/latest.pb.
std::string NextSteps(const NextStepsOptions& o);

}  // namespace strider::app
