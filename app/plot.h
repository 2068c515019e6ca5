// Learning curves of runs as a PNG, drawn by gnuplot (what `strider plot`
// does), for other subcommands (`strider compare`).
#pragma once

#include <string>
#include <vector>

namespace strider::app {

// Each run folder's metrics.jsonl as one labelled series; x is "steps",
// "time" or "both". Returns an exit code (errors are printed).
int PlotRuns(const std::vector<std::string>& runs, const std::string& out, const std::string& x);

}  // namespace strider::app
