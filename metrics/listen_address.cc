#include "metrics/listen_address.h"

#include <arpa/inet.h>

#include <charconv>

namespace strider::metrics {

std::string ListenAddress::civetweb() const {
  const std::string p = std::to_string(port);
  // civetweb takes a dotted IPv4 address or [IPv6]; it does not resolve names.
  if (ipv6) return "[" + host + "]:" + p;
  return (host == "localhost" ? std::string("127.0.0.1") : host) + ":" + p;
}

bool IsLoopbackHost(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

StatusOr<ListenAddress> ParseListenAddress(const std::string& text, bool allow_remote) {
  const auto bad = [&](const std::string& why) {
    return Status::InvalidArgument(
        "--metrics-listen " + text + ": " + why +
        "; give HOST:PORT, e.g. 127.0.0.1:9464 (port 0 = any free port)");
  };
  ListenAddress a;
  std::string port;
  if (!text.empty() && text[0] == '[') {
    const size_t close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      return bad("an IPv6 address must be written [ADDRESS]:PORT");
    }
    a.host = text.substr(1, close - 1);
    a.ipv6 = true;
    port = text.substr(close + 2);
    in6_addr six{};
    if (inet_pton(AF_INET6, a.host.c_str(), &six) != 1) return bad("not an IPv6 address");
  } else {
    const size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0) return bad("no host or no port");
    a.host = text.substr(0, colon);
    port = text.substr(colon + 1);
    in_addr four{};
    if (a.host != "localhost" && inet_pton(AF_INET, a.host.c_str(), &four) != 1) {
      return bad("the host must be an IPv4 address, [IPv6] or localhost (names are not resolved)");
    }
  }
  const char* end = port.data() + port.size();
  const auto [p, ec] = std::from_chars(port.data(), end, a.port);
  if (port.empty() || ec != std::errc() || p != end || a.port < 0 || a.port > 65535) {
    return bad("the port must be a number from 0 to 65535");
  }
  if (!allow_remote && !IsLoopbackHost(a.host)) {
    return Status::InvalidArgument(
        "--metrics-listen " + text +
        ": refusing a non-loopback address (the metrics endpoint has no "
        "authentication); listen on 127.0.0.1 and scrape through a tunnel or a "
        "local Prometheus, or pass --metrics-allow-remote on a network you trust");
  }
  return a;
}

}  // namespace strider::metrics
