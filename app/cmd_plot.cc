// strider plot RUN_DIR... --out FILE.png: learning curves from each run's
// metrics.jsonl, drawn by gnuplot (pngcairo terminal), so that runs of any
// algorithm (ES, A3C) can be compared in one picture.
//
// Two panels side by side by default (--x both): returns against environment
// steps (env_steps_total) and against wall-clock time (elapsed_seconds).
// --x steps or --x time draws only one of them. Each run is one colour,
// labelled with its folder's name: the evaluation return (eval_return, rows
// where it is not null) as a solid line with points, the mean return of the
// training episodes (mean_return: ES's population, A3C's finished training
// episodes) as a thin dashed line.
//
// The data and the gnuplot script are written to a fresh temporary folder,
// which is removed afterwards unless gnuplot fails (its messages are shown).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/plot.h"
#include "base/status.h"
#include "bench/child_process.h"

namespace strider::app {
namespace {

// gnuplot draws a few runs in well under a second; past this it is stuck.
constexpr int64_t kGnuplotDeadlineMs = 120000;

namespace fs = std::filesystem;

struct PlotOptions {
  std::vector<std::string> runs;
  std::string out;
  std::string x = "both";  // steps | time | both
};

struct MetricsRow {
  double steps = 0;    // env_steps_total
  double seconds = 0;  // elapsed_seconds
  double mean = 0;     // mean_return
  bool has_eval = false;
  double eval = 0;  // eval_return
};

struct Run {
  std::string label;
  std::vector<MetricsRow> rows;
};

// Reads RUN_DIR/metrics.jsonl (or a metrics file given directly).
StatusOr<Run> ReadRun(const std::string& dir) {
  fs::path path = dir;
  if (fs::is_directory(path)) path /= "metrics.jsonl";
  std::ifstream in(path);
  if (!in) {
    const std::string what =
        "cannot read " + path.string() +
        "; give run folders that hold a metrics.jsonl (as `strider train` writes)";
    return fs::exists(path) ? Status::IoError(what) : Status::NotFound(what);
  }
  Run run;
  fs::path label_of = fs::is_directory(dir) ? fs::path(dir) : fs::path(dir).parent_path();
  run.label = fs::weakly_canonical(label_of).filename().string();
  if (run.label.empty()) run.label = dir;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path.string() + " line " + std::to_string(n);
    nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) {
      return Status::CorruptData(where +
                                 " is not a JSON object; the metrics file is damaged "
                                 "(remove or fix that line)");
    }
    MetricsRow r;
    for (auto [key, dst] :
         {std::pair{"env_steps_total", &r.steps}, std::pair{"elapsed_seconds", &r.seconds},
          std::pair{"mean_return", &r.mean}}) {
      if (!j.contains(key) || !j[key].is_number()) {
        return Status::CorruptData(where + " has no numeric \"" + key +
                                   "\"; is this a strider metrics.jsonl?");
      }
      *dst = j[key].get<double>();
    }
    if (j.contains("eval_return") && !j["eval_return"].is_null()) {
      if (!j["eval_return"].is_number()) {
        return Status::CorruptData(where +
                                   " has an \"eval_return\" that is neither a number nor null");
      }
      r.has_eval = true;
      r.eval = j["eval_return"].get<double>();
    }
    run.rows.push_back(r);
  }
  if (run.rows.empty())
    return Status::InvalidArgument(path.string() + " has no rows; nothing to plot yet");
  // In step order: an A3C run writes each evaluation's row when it finishes,
  // a little after the progress rows of the steps it was taken at.
  std::stable_sort(run.rows.begin(), run.rows.end(),
                   [](const MetricsRow& a, const MetricsRow& b) { return a.steps < b.steps; });
  return run;
}

// A gnuplot single-quoted string.
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string FindOnPath(const std::string& program) {
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env != nullptr ? env : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string full = (dir.empty() ? "." : dir) + "/" + program;
    if (access(full.c_str(), X_OK) == 0) return full;
  }
  return "";
}

// Writes the data files and the script into `tmp`; returns the script's path.
std::string WriteScript(const std::vector<Run>& runs, const PlotOptions& o, const fs::path& tmp) {
  const bool both = o.x == "both";
  std::ostringstream s;
  s << "set terminal pngcairo size " << (both ? "1200,450" : "800,500")
    << " noenhanced font 'DejaVu Sans,10'\n"
    << "set output " << Quote(fs::absolute(o.out).string()) << "\n"
    << "set grid\nset key bottom right\nset ylabel 'return'\n";
  if (both) s << "set multiplot layout 1,2\n";
  for (size_t k = 0; k < runs.size(); ++k) {
    std::ofstream mean(tmp / ("run" + std::to_string(k) + ".mean"));
    std::ofstream eval(tmp / ("run" + std::to_string(k) + ".eval"));
    mean.precision(10);
    eval.precision(10);
    for (const MetricsRow& r : runs[k].rows) {
      mean << r.steps << ' ' << r.seconds << ' ' << r.mean << '\n';
      if (r.has_eval) eval << r.steps << ' ' << r.seconds << ' ' << r.eval << '\n';
    }
  }
  auto panel = [&](const char* title, const char* xlabel, int column) {
    s << "set title " << Quote(title) << "\nset xlabel " << Quote(xlabel) << "\n";
    s << (column == 1 ? "set format x '%.1s%c'\n" : "set format x '% g'\n");
    s << "plot ";
    bool first = true;
    for (size_t k = 0; k < runs.size(); ++k) {
      const std::string base = (tmp / ("run" + std::to_string(k))).string();
      const int lc = static_cast<int>(k) + 1;
      const bool any_eval =
          std::any_of(runs[k].rows.begin(), runs[k].rows.end(), [](auto& r) { return r.has_eval; });
      if (any_eval) {
        s << (first ? "" : ", \\\n     ") << Quote(base + ".eval") << " using " << column
          << ":3 with linespoints lw 2 pt 7 ps 0.6 lc " << lc << " title "
          << Quote(runs[k].label + " evaluation");
        first = false;
      }
      s << (first ? "" : ", \\\n     ") << Quote(base + ".mean") << " using " << column
        << ":3 with lines lw 1 dt 2 lc " << lc << " title "
        << Quote(runs[k].label + " training mean");
      first = false;
    }
    s << "\n";
  };
  if (o.x != "time") panel("return against environment steps", "environment steps", 1);
  if (o.x != "steps") panel("return against wall-clock time", "wall-clock time (s)", 2);
  if (both) s << "unset multiplot\n";
  const fs::path script = tmp / "plot.gp";
  std::ofstream(script) << s.str();
  return script.string();
}

int RunPlot(const PlotOptions& o) {
  const fs::path out(o.out);
  if (out.extension() != ".png") {
    std::fprintf(stderr, "strider plot: --out %s must end in .png\n", o.out.c_str());
    return 2;
  }
  std::vector<Run> runs;
  for (const std::string& dir : o.runs) {
    auto r = ReadRun(dir);
    if (!r.ok()) {
      return Fail("plot", r.status());
    }
    runs.push_back(std::move(*r));
  }
  const std::string gnuplot = FindOnPath("gnuplot");
  if (gnuplot.empty()) {
    std::fprintf(stderr,
                 "strider plot: the gnuplot program is not on PATH; install it (Debian: "
                 "apt-get install gnuplot-nox, or bash scripts/install-deps.sh)\n");
    return 1;
  }
  std::string tmpl = (fs::temp_directory_path() / "strider-plot-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) {
    std::fprintf(stderr, "strider plot: cannot create a temporary folder in %s: %s\n",
                 fs::temp_directory_path().c_str(), std::strerror(errno));
    return 1;
  }
  const fs::path tmp = tmpl;
  const std::string script = WriteScript(runs, o, tmp);
  const std::string log = (tmp / "gnuplot.log").string();
  const pid_t pid = bench::Spawn({gnuplot, script}, log);
  const char* failure = nullptr;
  if (pid < 0) {
    failure = "it could not be started";
  } else {
    const bench::ChildExit exit = bench::WaitChild(pid, bench::SteadyMs() + kGnuplotDeadlineMs);
    if (exit.timed_out)
      failure = "it ran past 2 minutes and was stopped";
    else if (exit.code != 0)
      failure = "non-zero exit";
  }
  std::error_code ec;
  if (failure == nullptr && !fs::exists(out, ec)) failure = "it wrote no image";
  if (failure != nullptr) {
    std::ifstream in(log);
    const std::string msg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr,
                 "strider plot: gnuplot failed (%s); its script and data are kept in %s\n%s",
                 failure, tmp.c_str(), msg.c_str());
    return 1;
  }
  fs::remove_all(tmp, ec);
  size_t rows = 0;
  for (const Run& r : runs) rows += r.rows.size();
  std::printf("plotted %zu run(s), %zu rows, to %s\n", runs.size(), rows, o.out.c_str());
  return 0;
}

}  // namespace

int PlotRuns(const std::vector<std::string>& runs, const std::string& out, const std::string& x) {
  return RunPlot(PlotOptions{runs, out, x});
}

void RegisterPlot(CLI::App& app, Commands& commands) {
  auto [cmd, o] = commands.Add<PlotOptions>(
      app, "plot", "Learning curves (evaluation and training mean return) of runs, with gnuplot",
      RunPlot);
  cmd->add_option("runs", o->runs, "Run folders (each with a metrics.jsonl)")->required();
  cmd->add_option("--out", o->out, "The picture, FILE.png")->required();
  cmd->add_option("--x", o->x,
                  "x axis: steps (environment steps), time (wall-clock seconds) or both "
                  "(two panels)")
      ->check(CLI::IsMember({"steps", "time", "both"}));
}

}  // namespace strider::app
