// The address a /metrics endpoint listens on (--metrics-listen HOST:PORT):
// parsed, and refused when it is not a loopback address unless the user
// allowed remote scrapers (--metrics-allow-remote). Port 0 picks a free one.
//
//   auto a = metrics::ParseListenAddress("127.0.0.1:9464", /*allow_remote=*/false);
//   a->civetweb()   // "127.0.0.1:9464" (IPv6: "[::1]:9464")
#pragma once

#include <string>

#include "base/status.h"

namespace strider::metrics {

struct ListenAddress {
  std::string host;  // 127.0.0.1, localhost, ::1, 0.0.0.0, a name ...
  int port = 0;      // 0 = any free port
  bool ipv6 = false;
  // civetweb's listening_ports form of it.
  std::string civetweb() const;
};

// True for 127.0.0.0/8, ::1 and localhost.
bool IsLoopbackHost(const std::string& host);

// "HOST:PORT" ("[::1]:PORT" for IPv6). A non-loopback host is an error unless
// `allow_remote`; the error says which flag to use.
StatusOr<ListenAddress> ParseListenAddress(const std::string& text, bool allow_remote);

}  // namespace strider::metrics
