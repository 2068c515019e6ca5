#include "coordinator/run_reporter.h"

#include <chrono>
#include <cstdio>

#include "run/run_files.h"

namespace strider::coordinator {

StatusOr<RunReporter> RunReporter::Open(const std::string& run_dir, bool quiet,
                                        std::shared_ptr<metrics::Exporter> metrics) {
  auto tb = run::TensorBoardWriter::Open(run_dir);
  if (!tb.ok()) return tb.status();
  return RunReporter(run_dir, quiet, std::move(*tb), std::move(metrics));
}

Status RunReporter::Write(int64_t step, const RunReport& report, const std::string& where,
                          const std::string& line) {
  Status failed =
      run::AppendMetricsLine(run_dir_, report.row().dump()).Context("metrics row " + where);
  if (metrics_) metrics_->Report(report.row());
  if (failed.ok() && !report.scalars().empty()) {
    const double wall =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    Status st = tensorboard_.AddScalars(step, wall, report.scalars());
    if (st.ok()) st = tensorboard_.Flush();
    failed = st.Context("TensorBoard event " + where);
  }
  if (!quiet_ && !line.empty()) {
    std::fputs(line.c_str(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }
  return failed;
}

}  // namespace strider::coordinator
