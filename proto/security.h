// ZeroMQ CURVE for any strider server and client (ES coordinator, A3C
// parameter server, their workers): encryption plus an allowlist of client
// public keys, enforced by a ZAP handler, and the rule that a server without
// CURVE binds loopback only.
//
// A server (two calls, before bind; the authenticator must outlive the socket's
// use and be destroyed before the context):
//
//   if (Status s = proto::CheckBindSecurity(endpoint, keys.has_value(), insecure); !s.ok()) ...
//   std::unique_ptr<proto::ZapAuthenticator> zap;   // declared after context and socket
//   if (keys) {
//     auto z = proto::SecureServer(context, socket, *keys);   // ZAP thread + CURVE options
//     if (!z.ok()) ...;                                       // z.status().message() says why
//     zap = std::move(*z);
//   }
//   socket.bind(endpoint);
//   ... zap->counts().denied   // for metrics and logs
//
// A client (one call, after creating each socket and before connect):
//
//   if (keys) proto::ApplyCurveClient(socket, *keys);
//   socket.connect(endpoint);
//
// Keys come from files (proto/curve_keys.h); app/curve_flags.h turns the
// --curve-* flags into CurveServerKeys / CurveClientKeys.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "base/status.h"
#include "proto/curve_keys.h"

namespace strider::proto {

// The ZAP domain strider servers use.
inline constexpr char kZapDomain[] = "strider";

// Makes `socket` a CURVE server with this key pair (before bind). Clients are
// then checked by the context's ZAP handler: without one, libzmq would accept
// any client key, so use SecureServer unless a ZapAuthenticator already runs.
void ApplyCurveServer(zmq::socket_t& socket, const CurveKeyPair& own);

// Makes `socket` a CURVE client of the server with that public key (before
// connect). Every new socket needs it again.
void ApplyCurveClient(zmq::socket_t& socket, const CurveKeyPair& own,
                      const std::string& server_public);
inline void ApplyCurveClient(zmq::socket_t& socket, const CurveClientKeys& keys) {
  ApplyCurveClient(socket, keys.own, keys.server_public);
}

// A ZAP 1.0 handler (ZeroMQ RFC 27) on one context: a thread serving
// inproc://zeromq.zap.01 that answers 200 to CURVE clients whose public key is
// allowed and 400 to everything else (other keys, other mechanisms, malformed
// requests), counting each. It can also watch a server socket's handshakes,
// to count the clients that fail before ZAP is asked (no CURVE, or a wrong
// server key). One per context; the counters may be read from any thread.
class ZapAuthenticator {
 public:
  struct Counts {
    uint64_t allowed = 0;           // handshakes of allowed keys
    uint64_t denied = 0;            // ZAP requests answered 400
    uint64_t handshake_failed = 0;  // of watched sockets: failures other than a denial, of which
    uint64_t no_curve = 0;          // clients that do not use CURVE
    uint64_t wrong_server_key = 0;  // clients whose messages do not decrypt
  };

  // Binds the handler on `context` (fails if another already runs there) and
  // starts its thread. `allowed` holds Z85 public keys.
  static StatusOr<std::unique_ptr<ZapAuthenticator>> Start(zmq::context_t& context,
                                                           const std::vector<std::string>& allowed);
  ~ZapAuthenticator();  // stops and joins the thread
  ZapAuthenticator(const ZapAuthenticator&) = delete;
  ZapAuthenticator& operator=(const ZapAuthenticator&) = delete;

  // Counts `server`'s failed handshakes too. Call from the thread that owns
  // `server`, before it binds.
  void Watch(zmq::socket_t& server);

  Counts counts() const;
  // The latest denial ("key Ab3... from 10.0.0.7 is not in the allowlist")
  // and the latest failed handshake, for logs; empty if none.
  std::string last_denial() const;
  std::string last_handshake_failure() const;

 private:
  ZapAuthenticator(zmq::context_t& context, std::vector<std::string> allowed_binary);
  void Loop();
  void Serve();  // one ZAP request
  void OnMonitor(zmq::socket_t& monitor);
  void SetLast(std::string* field, std::string s);

  zmq::context_t& context_;
  zmq::socket_t rep_;              // the ZAP endpoint; the thread's after Start
  std::set<std::string> allowed_;  // 32-byte binary keys
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> allowed_n_{0}, denied_n_{0}, failed_n_{0}, no_curve_n_{0}, crypto_n_{0};
  mutable std::mutex mu_;  // guards the three fields below
  std::string last_denial_, last_handshake_failure_;
  std::vector<zmq::socket_t> new_monitors_;  // handed to the thread by Watch
  std::thread thread_;
};

// Starts a ZapAuthenticator for keys.allowed on `context`, makes `socket` a
// CURVE server with keys.own and watches its handshakes. Call before bind.
StatusOr<std::unique_ptr<ZapAuthenticator>> SecureServer(zmq::context_t& context,
                                                         zmq::socket_t& socket,
                                                         const CurveServerKeys& keys);

// Whether a bind endpoint is reachable from this machine only: ipc:// and
// inproc://, and tcp:// on 127.0.0.0/8, ::1, a loopback interface or a host
// name all of whose addresses are loopback. tcp://* and tcp://0.0.0.0 are
// not. An error if the endpoint cannot be parsed.
StatusOr<bool> IsLoopbackEndpoint(const std::string& endpoint);

// OK to bind `endpoint` when it is loopback, when CURVE is on, or when
// `insecure` says the network is trusted; otherwise an error saying how to
// turn CURVE on (strider keygen, --curve-secret, --curve-allow) or to pass
// --insecure.
Status CheckBindSecurity(const std::string& endpoint, bool curve, bool insecure);

}  // namespace strider::proto
