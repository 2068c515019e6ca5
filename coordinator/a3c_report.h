// What the A3C parameter server reports: every 2 s a progress row (its keys
// and their order are what `strider plot` and `compare` and the tests read),
// its TensorBoard scalars and the console status line, made from the run and
// the interval's sums; after each evaluation, its row and line. Pure: no
// files, no clock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "coordinator/a3c_evaluations.h"
#include "coordinator/a3c_run_record.h"
#include "coordinator/a3c_server.h"
#include "coordinator/run_reporter.h"
#include "coordinator/server_socket.h"
#include "proto/wire.pb.h"

namespace strider::coordinator {

// Sums over one report interval.
struct A3cInterval {
  TrafficMark start;  // when it started, and the socket's totals then
  uint64_t steps = 0, pushes = 0;
  double policy_loss = 0, value_loss = 0, entropy = 0;

  // A push taken: its steps and its losses.
  void Count(const wire::A3cPush& push) {
    steps += push.steps();
    ++pushes;
    policy_loss += push.policy_loss();
    value_loss += push.value_loss();
    entropy += push.entropy();
  }
};

// The running mean of the last 100 training episodes' returns.
class RecentReturns {
 public:
  static constexpr size_t kWindow = 100;
  // The episodes a push taken ended.
  void Add(const wire::A3cPush& push);
  double mean() const;  // 0 before any

 private:
  std::deque<double> returns_;
};

struct A3cProgressFigures {
  const A3cRunRecord& run;      // counters, parameter server, parameters, config
  const A3cInterval& interval;  // its sums
  double seconds = 0;           // the interval's length
  double elapsed_seconds = 0;   // the run's, over all sessions
  double train_return = 0;      // RecentReturns::mean
  size_t workers = 0;           // connected learners
  uint64_t bytes_in = 0;        // the interval's wire traffic
  uint64_t bytes_out = 0;
  nlohmann::ordered_json rejected{}, auth{};  // the socket's
  std::optional<double> last_eval{};          // the last evaluation's mean return, if any
};

// The progress row ("row": "progress") and scalars of `f`.
RunReport A3cProgressReport(const A3cProgressFigures& f);
// The console status line of `f` (tests grep its format).
std::string A3cProgressLine(const A3cProgressFigures& f);

// An evaluation's row ("row": "eval") and scalar.
RunReport A3cEvalReport(const A3cEvalSnapshot& s, const A3cEvalResult& r);
// Its console line, with the best evaluation so far counting this one.
std::string A3cEvalLine(const A3cEvalSnapshot& s, const A3cEvalResult& r, int episodes,
                        double best);

}  // namespace strider::coordinator
