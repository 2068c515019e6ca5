#include "metrics/push_histograms.h"

namespace strider::metrics {

PushHistograms PushHistograms::Register(prometheus::Registry& registry) {
  auto& seconds = prometheus::BuildHistogram()
                      .Name("strider_a3c_push_seconds")
                      .Help(
                          "A3C: the parameter server's time for one push it takes, from the "
                          "decoded message to the answer sent")
                      .Register(registry);
  auto& staleness = prometheus::BuildHistogram()
                        .Name("strider_a3c_push_staleness")
                        .Help(
                            "A3C: parameter versions between a push's and the server's when it "
                            "arrived (pushes dropped as too stale included)")
                        .Register(registry);
  return {&seconds.Add({}, prometheus::Histogram::BucketBoundaries{1e-5, 3e-5, 1e-4, 3e-4, 1e-3,
                                                                   3e-3, 0.01, 0.03, 0.1, 0.3, 1}),
          &staleness.Add({}, prometheus::Histogram::BucketBoundaries{0, 1, 2, 3, 4, 6, 8, 12, 16,
                                                                     24, 32, 64})};
}

}  // namespace strider::metrics
