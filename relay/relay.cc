#include "relay/relay.h"

#include <set>
#include <vector>

#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/clock.h"
#include "proto/security.h"
#include "proto/transport.h"
#include "run/atomic_file.h"

namespace strider::relay {

int RunRelay(const RelayOptions& o, const std::atomic<bool>& stop) {
  const proto::WireLimits limits;
  coordinator::ServerSocket front(limits);
  coordinator::ServerSocketOptions fo = o.front;
  fo.peers = "worker";
  if (Status s = front.Bind(fo); !s.ok()) {
    spdlog::error("{}", s.message());
    return 2;
  }
  zmq::context_t context(1);
  zmq::socket_t up(context, zmq::socket_type::dealer);
  proto::ConfigureSocket(up, limits);
  up.set(zmq::sockopt::sndhwm, proto::kRelayHwm);
  up.set(zmq::sockopt::rcvhwm, proto::kRelayHwm);
  up.set(zmq::sockopt::tcp_keepalive, 1);
  // Nothing queued while the coordinator is not connected: its workers'
  // heartbeats and HELLOs would pile up, and reach a restarted coordinator
  // as a flood of stale messages. Dropped instead (counted, in the progress
  // line); the workers keep saying HELLO until it is back.
  up.set(zmq::sockopt::immediate, 1);
  if (o.upstream_curve) proto::ApplyCurveClient(up, *o.upstream_curve);
  try {
    up.connect(o.connect);
  } catch (const zmq::error_t& e) {
    spdlog::error(
        "cannot connect to the coordinator's relay endpoint {}: {}; give the endpoint "
        "its --relay-bind announced (its run folder's relay-endpoint)",
        o.connect, e.what());
    return 2;
  }
  if (!o.endpoint_file.empty()) {
    if (Status s = run::WriteFileAtomically(o.endpoint_file, front.endpoint() + "\n"); !s.ok()) {
      spdlog::error("cannot write the endpoint file: {}", s.message());
      return 2;
    }
  }
  spdlog::info("relay: workers connect to {}; carrying them to {}{}", front.endpoint(), o.connect,
               o.upstream_curve ? " (CURVE)" : "");

  RelayCounts c, reported;
  std::set<std::string> heard;  // workers heard from since the last progress line
  int64_t reported_ms = common::NowMs();
  std::vector<zmq::message_t> frames;
  while (!stop.load()) {
    zmq::pollitem_t items[] = {front.PollItem(), {up.handle(), 0, ZMQ_POLLIN, 0}};
    proto::PollIn(items, 2, 5);
    front.Drain(1000, [&](proto::RawMessage& m) {
      frames.clear();
      frames.emplace_back(m.identity.data(), m.identity.size());
      frames.emplace_back(m.header.data(), m.header.size());
      frames.emplace_back(m.body.data(), m.body.size());
      if (proto::SendFrames(up, frames) == 0) {
        ++c.dropped_up;
      } else {
        ++c.up;
        heard.insert(m.identity);
      }
      return true;
    });
    for (int k = 0; k < 1000; ++k) {
      size_t bytes = 0;
      const proto::RecvStatus st = proto::ReceiveFrames(up, &frames, &bytes);
      if (st == proto::RecvStatus::kNone) break;
      // [worker, header, body] or [worker, header, body, shared tail].
      if (st != proto::RecvStatus::kOk || frames.size() < 3 || frames.size() > 4) {
        ++c.bad_frames;
        continue;
      }
      if (front.Forward(frames) > 0) ++c.down;
    }
    const int64_t now = common::NowMs();
    front.LogAuthFailures(now);
    if (now - reported_ms >= o.report_every_ms) {
      const double s = static_cast<double>(now - reported_ms) / 1000.0;
      spdlog::info(
          "relay: {} worker(s) heard from in the last {:.0f} s; {} message(s) up ({:.0f}/s), {} "
          "down ({:.0f}/s){}{}",
          heard.size(), s, c.up, static_cast<double>(c.up - reported.up) / s, c.down,
          static_cast<double>(c.down - reported.down) / s,
          c.dropped_up > reported.dropped_up
              ? "; " + std::to_string(c.dropped_up - reported.dropped_up) +
                    " dropped: the coordinator is not connected, or its connection is full (is it "
                    "up, at --connect?)"
              : "",
          c.bad_frames > reported.bad_frames
              ? "; " + std::to_string(c.bad_frames - reported.bad_frames) +
                    " malformed from the coordinator (is --connect its --relay-bind endpoint?)"
              : "");
      heard.clear();
      reported = c;
      reported_ms = now;
    }
  }
  spdlog::info("relay: stopping; {} message(s) carried up, {} down, {} dropped", c.up, c.down,
               c.dropped_up);
  front.LogAuthSummary();
  return 0;
}

}  // namespace strider::relay
