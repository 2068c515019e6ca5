// A DEALER socket on a real endpoint that sends whatever frames it is given:
// what the hostile-input tests' rogue clients are made of.
#pragma once

#include <string>
#include <vector>

#include <zmq.hpp>

namespace strider::testing {

class RawDealer {
 public:
  explicit RawDealer(const std::string& endpoint) : socket_(ctx_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  // One message of `frames`, as they are.
  void Raw(const std::vector<std::string>& frames) {
    for (size_t k = 0; k < frames.size(); ++k) {
      socket_.send(zmq::buffer(frames[k]),
                   k + 1 < frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
    }
  }

 protected:
  zmq::context_t ctx_{1};
  zmq::socket_t socket_;
};

}  // namespace strider::testing
