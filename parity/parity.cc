#include "parity/parity.h"

#include <memory>
#include <optional>

#include "parity/golden_json.h"
#include "parity/parity_episode.h"
#include "parity/parity_rng.h"
#include "parity/parity_terrain.h"

namespace strider::parity {
namespace {

CaseReport NewCase(const std::string& file, int line, const char* kind, const char* label) {
  CaseReport r;
  r.file = file;
  r.line = line;
  r.last_line = line;
  r.kind = kind;
  r.label = label;
  return r;
}

// Groups the lines of a file into cases and checks each as it completes. Only
// the lines of the episode being read are kept.
class FileChecker {
 public:
  FileChecker(int max_cases, const CaseCallback& on_case)
      : max_cases_(max_cases), on_case_(on_case) {}

  void Run(const std::string& path);
  std::vector<CaseReport> TakeReports() { return std::move(out_); }

 private:
  bool Full() const { return max_cases_ > 0 && out_.size() >= static_cast<size_t>(max_cases_); }
  void Emit(CaseReport r) {
    if (on_case_) on_case_(r);
    out_.push_back(std::move(r));
  }
  void Line(std::unique_ptr<GoldenLine> line);
  void FinishEpisode();

  int max_cases_;
  const CaseCallback& on_case_;
  std::vector<CaseReport> out_;
  // The open episode's lines (owned) and their grouping (pointers into them).
  std::vector<std::unique_ptr<GoldenLine>> episode_lines_;
  std::optional<EpisodeLines> episode_;
};

void FileChecker::Run(const std::string& path) {
  GoldenLineReader reader;
  if (Status s = reader.Open(path); !s.ok()) {
    CaseReport r = NewCase(path, 0, "input", "file");
    r.input_errors.Add(s.message());
    Emit(std::move(r));
    return;
  }
  auto line = std::make_unique<GoldenLine>();
  while (!Full() && reader.Next(*line)) {
    Line(std::move(line));
    line = std::make_unique<GoldenLine>();
  }
  if (episode_ && !Full()) FinishEpisode();
  if (!reader.status().ok() && !Full()) {
    CaseReport r = NewCase(path, 0, "input", "file");
    r.input_errors.Add(reader.status().message());
    Emit(std::move(r));
  }
}

void FileChecker::Line(std::unique_ptr<GoldenLine> line) {
  CaseReport probe = NewCase(line->file, line->number, "input", "line");
  const Field root(*line, probe.input_errors);
  const std::string type = root["type"].Str();
  if (!probe.input_errors.empty()) {
    Emit(std::move(probe));
    return;
  }
  if (type == "rng" || type == "terrain") {
    CaseReport r = NewCase(line->file, line->number, type == "rng" ? "rng" : "terrain", "");
    const Field case_root(*line, r.input_errors);
    if (type == "rng") {
      CheckRngCase(case_root, r);
    } else {
      CheckTerrainCase(case_root, r);
    }
    Emit(std::move(r));
  } else if (type == "reset") {
    if (episode_) FinishEpisode();  // it has no end line: an error in that case
    if (Full()) return;
    episode_ = EpisodeLines{line.get(), {}, nullptr};
    episode_lines_.push_back(std::move(line));
  } else if (type == "step" || type == "end") {
    if (!episode_) {
      root["type"].Error("a '" + type + "' line outside an episode (no reset line before it)");
      Emit(std::move(probe));
      return;
    }
    if (type == "step") {
      episode_->steps.push_back(line.get());
      episode_lines_.push_back(std::move(line));
    } else {
      episode_->end = line.get();
      episode_lines_.push_back(std::move(line));
      FinishEpisode();
    }
  } else {
    root["type"].Error("unknown line type '" + type + "' (rng, terrain, reset, step or end)");
    Emit(std::move(probe));
  }
}

void FileChecker::FinishEpisode() {
  CaseReport r = NewCase(episode_->reset->file, episode_->reset->number, "episode", "episode");
  r.last_line = episode_lines_.back()->number;
  CheckEpisode(*episode_, r);
  episode_.reset();
  episode_lines_.clear();
  Emit(std::move(r));
}

}  // namespace

std::vector<CaseReport> CheckGoldenFile(const std::string& path, int max_cases,
                                        const CaseCallback& on_case) {
  FileChecker checker(max_cases, on_case);
  checker.Run(path);
  return checker.TakeReports();
}

}  // namespace strider::parity
