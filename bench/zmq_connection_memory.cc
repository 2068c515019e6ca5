// What one ZeroMQ connection costs the side that holds thousands of them,
// with no strider code at all: a ROUTER (this process) echoes a 400-byte
// message to each of N DEALERs (a child process) for R round trips, and
// prints its own resident memory every 100. libzmq's pipes keep their
// message queues in chunks of 256 messages that cycle as messages pass, so
// the memory a connection holds grows with its first few hundred messages,
// then stays. The coordinator's memory at 10,000 workers is mostly this
// (docs/results/bench-load-quiet/).
//   build/bench/bench_zmq_connection_memory [connections=2000] [round_trips=700]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

namespace {

long RssMb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6)) / 1024;
  }
  return -1;
}

int Dealers(const std::string& endpoint, int n, int rounds) {
  zmq::context_t ctx(1);
  ctx.set(zmq::ctxopt::max_sockets, n + 64);
  std::vector<zmq::socket_t> dealers;
  dealers.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    dealers.emplace_back(ctx, zmq::socket_type::dealer);
    dealers.back().set(zmq::sockopt::linger, 0);
    dealers.back().connect(endpoint);
  }
  const std::string body(400, 'x');
  for (int k = 0; k < rounds; ++k) {
    for (auto& d : dealers) d.send(zmq::buffer(body));
    for (auto& d : dealers) {
      zmq::message_t m;
      (void)d.recv(m);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::stoi(argv[1]) : 2000;
  const int rounds = argc > 2 ? std::stoi(argv[2]) : 700;
  rlimit rl{};
  getrlimit(RLIMIT_NOFILE, &rl);
  rl.rlim_cur = rl.rlim_max;
  setrlimit(RLIMIT_NOFILE, &rl);
  if (static_cast<rlim_t>(2 * n + 64) > rl.rlim_cur) {
    std::fprintf(stderr,
                 "%d connections need about %d descriptors, the limit is %llu: ask for fewer\n", n,
                 2 * n + 64, static_cast<unsigned long long>(rl.rlim_cur));
    return 2;
  }
  zmq::context_t ctx(1);
  ctx.set(zmq::ctxopt::max_sockets, 64);
  zmq::socket_t router(ctx, zmq::socket_type::router);
  router.set(zmq::sockopt::linger, 0);
  router.bind("tcp://127.0.0.1:*");
  const std::string endpoint = router.get(zmq::sockopt::last_endpoint);
  std::fflush(stdout);
  const pid_t child = fork();
  if (child == 0) _exit(Dealers(endpoint, n, rounds));
  const std::string body(400, 'x');
  long first = 0;
  for (int k = 0; k < rounds; ++k) {
    for (int i = 0; i < n; ++i) {
      zmq::message_t id, m;
      (void)router.recv(id);
      (void)router.recv(m);
      router.send(id, zmq::send_flags::sndmore);
      router.send(zmq::buffer(body));
    }
    if (k == 0) {
      first = RssMb();
      std::printf("ROUTER with %d connections: %ld MB after the first round trip\n", n, first);
    }
    if ((k + 1) % 100 == 0) {
      const long now = RssMb();
      std::printf("  after %d round trips each: %ld MB (%.1f kB per connection more)\n", k + 1, now,
                  1024.0 * static_cast<double>(now - first) / n);
      std::fflush(stdout);
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  return 0;
}
