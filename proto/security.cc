#include "proto/security.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <netinet/in.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>

namespace strider::proto {
namespace {

constexpr char kZapEndpoint[] = "inproc://zeromq.zap.01";
constexpr size_t kMaxZapFrames = 16;
constexpr size_t kMaxZapFrameBytes = 512;  // domain, address, identity: all short

std::string Z85(const std::string& binary32) {
  char out[41];
  if (binary32.size() != 32 ||
      zmq_z85_encode(out, reinterpret_cast<const uint8_t*>(binary32.data()), 32) == nullptr) {
    return "(not a 32-byte key)";
  }
  return out;
}

// Only printable characters of untrusted text, at most 64 of them, for logs.
std::string Printable(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 64)) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

bool IsLoopbackAddress(const sockaddr* a) {
  if (a->sa_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(a);
    return (ntohl(v4->sin_addr.s_addr) >> 24) == 127;
  }
  if (a->sa_family == AF_INET6) {
    const in6_addr& v6 = reinterpret_cast<const sockaddr_in6*>(a)->sin6_addr;
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;
}

// nullopt if `host` names no network interface; else whether it is loopback.
std::optional<bool> InterfaceIsLoopback(const std::string& host) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return std::nullopt;
  std::optional<bool> result;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_name == nullptr || host != i->ifa_name) continue;
    const bool lo = (i->ifa_flags & IFF_LOOPBACK) != 0;
    result = result.value_or(true) && lo;
  }
  freeifaddrs(list);
  return result;
}

}  // namespace

void ApplyCurveServer(zmq::socket_t& socket, const CurveKeyPair& own) {
  socket.set(zmq::sockopt::curve_server, true);
  socket.set(zmq::sockopt::curve_secretkey, own.secret_key);
  socket.set(zmq::sockopt::zap_domain, kZapDomain);
}

void ApplyCurveClient(zmq::socket_t& socket, const CurveKeyPair& own,
                      const std::string& server_public) {
  socket.set(zmq::sockopt::curve_serverkey, server_public);
  socket.set(zmq::sockopt::curve_publickey, own.public_key);
  socket.set(zmq::sockopt::curve_secretkey, own.secret_key);
}

ZapAuthenticator::ZapAuthenticator(zmq::context_t& context, std::vector<std::string> allowed_binary)
    : context_(context),
      rep_(context, zmq::socket_type::rep),
      allowed_(allowed_binary.begin(), allowed_binary.end()) {
  rep_.set(zmq::sockopt::linger, 0);
}

StatusOr<std::unique_ptr<ZapAuthenticator>> ZapAuthenticator::Start(
    zmq::context_t& context, const std::vector<std::string>& allowed) {
  std::vector<std::string> binary;
  for (size_t i = 0; i < allowed.size(); ++i) {
    if (Status s = ValidateZ85Key(allowed[i], "allowed key " + std::to_string(i + 1)); !s.ok()) {
      return s;
    }
    std::string b(32, '\0');
    zmq_z85_decode(reinterpret_cast<uint8_t*>(b.data()), allowed[i].c_str());
    binary.push_back(std::move(b));
  }
  if (binary.empty()) return Status::InvalidArgument("no allowed client key: nobody could connect");
  std::unique_ptr<ZapAuthenticator> z(new ZapAuthenticator(context, std::move(binary)));
  try {
    z->rep_.bind(kZapEndpoint);
  } catch (const zmq::error_t& e) {
    return Status::IoError(std::string("cannot start the ZAP handler on ") + kZapEndpoint + ": " +
                           e.what() + " (one context takes one handler)");
  }
  // The thread owns rep_ from here on (creating the thread is the barrier).
  z->thread_ = std::thread([p = z.get()] { p->Loop(); });
  return z;
}

ZapAuthenticator::~ZapAuthenticator() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void ZapAuthenticator::Watch(zmq::socket_t& server) {
  static std::atomic<int> serial{0};
  const std::string endpoint =
      "inproc://strider-zap-monitor-" + std::to_string(::getpid()) + "-" + std::to_string(++serial);
  if (zmq_socket_monitor(
          server.handle(), endpoint.c_str(),
          ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) != 0) {
    return;  // counting handshake failures is a diagnostic; CURVE works without it
  }
  zmq::socket_t monitor(context_, zmq::socket_type::pair);
  monitor.set(zmq::sockopt::linger, 0);
  monitor.connect(endpoint);
  std::lock_guard<std::mutex> l(mu_);
  new_monitors_.push_back(std::move(monitor));  // the thread takes it under the lock
}

ZapAuthenticator::Counts ZapAuthenticator::counts() const {
  return Counts{allowed_n_.load(), denied_n_.load(), failed_n_.load(), no_curve_n_.load(),
                crypto_n_.load()};
}

std::string ZapAuthenticator::last_denial() const {
  std::lock_guard<std::mutex> l(mu_);
  return last_denial_;
}

std::string ZapAuthenticator::last_handshake_failure() const {
  std::lock_guard<std::mutex> l(mu_);
  return last_handshake_failure_;
}

void ZapAuthenticator::SetLast(std::string* field, std::string s) {
  std::lock_guard<std::mutex> l(mu_);
  *field = std::move(s);
}

void ZapAuthenticator::Loop() {
  std::vector<zmq::socket_t> monitors;
  while (!stop_.load()) {
    {
      std::lock_guard<std::mutex> l(mu_);
      for (auto& m : new_monitors_) monitors.push_back(std::move(m));
      new_monitors_.clear();
    }
    std::vector<zmq::pollitem_t> items = {{rep_.handle(), 0, ZMQ_POLLIN, 0}};
    for (auto& m : monitors) items.push_back({m.handle(), 0, ZMQ_POLLIN, 0});
    try {
      zmq::poll(items, std::chrono::milliseconds(50));
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;
      return;  // the context is ending
    }
    try {  // an exception must not end the thread (and with it the process)
      if (items[0].revents & ZMQ_POLLIN) Serve();
      for (size_t i = 1; i < items.size(); ++i) {
        if (items[i].revents & ZMQ_POLLIN) OnMonitor(monitors[i - 1]);
      }
    } catch (const zmq::error_t& e) {
      if (e.num() == ETERM) return;
    }
  }
}

// RFC 27 request: version, request id, domain, address, identity, mechanism,
// credentials...; reply: version, request id, status code, status text,
// user id, metadata.
void ZapAuthenticator::Serve() {
  std::vector<std::string> f;
  bool oversized = false;
  zmq::message_t msg;
  for (bool more = true; more;) {
    if (!rep_.recv(msg, zmq::recv_flags::dontwait)) return;  // nothing after all
    more = msg.more();
    if (msg.size() > kMaxZapFrameBytes) oversized = true;
    if (f.size() < kMaxZapFrames) f.emplace_back(msg.to_string().substr(0, kMaxZapFrameBytes));
  }
  const std::string request_id = f.size() > 1 ? f[1] : std::string();
  const char* code = "400";
  const char* text = "key not allowed";
  std::string user;
  if (oversized || f.size() < 6 || f[0] != "1.0") {
    text = "malformed ZAP request";
  } else if (f[5] != "CURVE" || f.size() != 7 || f[6].size() != 32) {
    text = "CURVE required";
  } else if (allowed_.count(f[6]) == 0) {
    SetLast(&last_denial_,
            "key " + Z85(f[6]) + " from " + Printable(f[3]) + " is not in the allowlist");
  } else {
    code = "200";
    text = "OK";
    user = Z85(f[6]);
  }
  if (user.size() > 0) {
    allowed_n_.fetch_add(1);
  } else {
    denied_n_.fetch_add(1);
    if (std::strcmp(text, "key not allowed") != 0) {
      SetLast(&last_denial_, std::string(text) + " from " + Printable(f.size() > 3 ? f[3] : ""));
    }
  }
  try {
    rep_.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
    rep_.send(zmq::buffer(request_id), zmq::send_flags::sndmore);
    rep_.send(zmq::buffer(std::string_view(code)), zmq::send_flags::sndmore);
    rep_.send(zmq::buffer(std::string_view(text)), zmq::send_flags::sndmore);
    rep_.send(zmq::buffer(user), zmq::send_flags::sndmore);
    rep_.send(zmq::buffer(std::string()), zmq::send_flags::none);
  } catch (const zmq::error_t&) {
    // The requesting session went away; the REP socket resets itself.
  }
}

// Monitor events (libzmq 4.x): a 6-byte frame (uint16 event, uint32 value),
// then the endpoint.
void ZapAuthenticator::OnMonitor(zmq::socket_t& monitor) {
  zmq::message_t event, where;
  if (!monitor.recv(event, zmq::recv_flags::dontwait)) return;
  if (event.more()) (void)monitor.recv(where, zmq::recv_flags::none);
  if (event.size() != 6) return;
  uint16_t id = 0;
  uint32_t value = 0;
  std::memcpy(&id, event.data(), 2);
  std::memcpy(&value, static_cast<const char*>(event.data()) + 2, 4);
  if (id != ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL && id != ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) {
    return;
  }
  failed_n_.fetch_add(1);
  if (value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) no_curve_n_.fetch_add(1);
  if (value == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC) crypto_n_.fetch_add(1);
  char code[16];
  std::snprintf(code, sizeof code, "0x%08x", value);
  // A client without CURVE that sees the server's greeting first may hang up
  // before its own reaches us: that failure has no detail (value is errno).
  const char* why = id == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL
                        ? "the connection closed mid-handshake (often a client without CURVE)"
                    : value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH
                        ? "the client does not use CURVE"
                    : value == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC
                        ? "its messages do not decrypt: the client has a wrong --curve-server-key"
                        : "a protocol error";
  SetLast(&last_handshake_failure_, std::string("a client's handshake on ") +
                                        Printable(where.to_string()) + " failed: " + why + " (" +
                                        code + ")");
}

StatusOr<std::unique_ptr<ZapAuthenticator>> SecureServer(zmq::context_t& context,
                                                         zmq::socket_t& socket,
                                                         const CurveServerKeys& keys) {
  if (Status s = ValidateZ85Key(keys.own.secret_key, "the server's secret key"); !s.ok()) return s;
  auto zap = ZapAuthenticator::Start(context, keys.allowed);
  if (!zap.ok()) return zap.status();
  ApplyCurveServer(socket, keys.own);
  (*zap)->Watch(socket);
  return zap;
}

StatusOr<bool> IsLoopbackEndpoint(const std::string& endpoint) {
  const size_t sep = endpoint.find("://");
  if (sep == std::string::npos) {
    return Status::InvalidArgument(Printable(endpoint) +
                                   " is not a ZeroMQ endpoint (tcp://HOST:PORT)");
  }
  const std::string transport = endpoint.substr(0, sep);
  if (transport == "ipc" || transport == "inproc") return true;
  if (transport != "tcp" && transport != "ws") return false;
  std::string rest = endpoint.substr(sep + 3);
  std::string host;
  if (!rest.empty() && rest.front() == '[') {
    const size_t close = rest.find(']');
    if (close == std::string::npos)
      return Status::InvalidArgument(Printable(endpoint) + ": no closing ]");
    host = rest.substr(1, close - 1);
  } else {
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos) {
      return Status::InvalidArgument(Printable(endpoint) + " has no port (tcp://HOST:PORT)");
    }
    host = rest.substr(0, colon);
  }
  if (host.empty() || host == "*") return false;
  sockaddr_storage a{};
  if (inet_pton(AF_INET, host.c_str(), &reinterpret_cast<sockaddr_in*>(&a)->sin_addr) == 1) {
    a.ss_family = AF_INET;
    return IsLoopbackAddress(reinterpret_cast<sockaddr*>(&a));
  }
  if (inet_pton(AF_INET6, host.c_str(), &reinterpret_cast<sockaddr_in6*>(&a)->sin6_addr) == 1) {
    a.ss_family = AF_INET6;
    return IsLoopbackAddress(reinterpret_cast<sockaddr*>(&a));
  }
  if (auto lo = InterfaceIsLoopback(host)) return *lo;  // libzmq binds interface names too
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* list = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &list) != 0) return false;
  bool all = list != nullptr;
  for (addrinfo* i = list; i != nullptr; i = i->ai_next) all = all && IsLoopbackAddress(i->ai_addr);
  freeaddrinfo(list);
  return all;
}

Status CheckBindSecurity(const std::string& endpoint, bool curve, bool insecure) {
  if (curve || insecure) return Status::Ok();
  auto lo = IsLoopbackEndpoint(endpoint);
  if (!lo.ok()) return lo.status();
  if (*lo) return Status::Ok();
  return Status::InvalidArgument(
      "refusing to bind " + endpoint +
      " without CURVE: other machines can reach it, and anyone who can would be able to join "
      "the run and send it results. To fix it, either (1) turn CURVE on: run `strider keygen "
      "--out server` here and `strider keygen --out worker-N` for each worker, collect the "
      "workers' .pub files in a folder ALLOWED, then pass --curve-secret server.key "
      "--curve-allow ALLOWED here and --curve-secret worker-N.key --curve-server-key server.pub "
      "to each worker; or (2) bind a loopback address (tcp://127.0.0.1:PORT); or (3) on a "
      "network you trust, pass --insecure.");
}

}  // namespace strider::proto
