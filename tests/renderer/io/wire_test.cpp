// The socket fields kaiten and kaiten-oiio send each other (renderer/io/wire.h): a writer
// given a deadline never waits past it on a peer that does not read, and one of fd -1
// measures a request without sending it.
#include "renderer/io/wire.h"

#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "test_support.h"

using namespace kaiten;
using Clock = std::chrono::steady_clock;

namespace {
struct SocketPair {
  int fd[2] = {-1, -1};
  SocketPair() { REQUIRE(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fd) == 0); }
  ~SocketPair() {
    for (int f : fd)
      if (f >= 0) ::close(f);
  }
};
}  // namespace

TEST_CASE("wire::Out: a peer that never reads holds a send no longer than its deadline", "[wire]") {
  SocketPair s;
  const std::vector<std::uint8_t> request(std::size_t(8) << 20, 7);  // far more than a socket holds
  const auto start = Clock::now();
  wire::Out out(s.fd[0], start + std::chrono::milliseconds(300));
  out.values(request);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  CHECK_FALSE(out.ok());
  CHECK(out.timed_out());
  CHECK(seconds >= 0.29);
  CHECK(seconds < 5);  // blocked for ever without the deadline
  CHECK(out.sent() < request.size());
}

TEST_CASE("wire::Out: a peer that reads takes the whole request under a deadline", "[wire]") {
  SocketPair s;
  const std::vector<std::uint8_t> request(std::size_t(4) << 20, 9);
  std::vector<std::uint8_t> got;
  std::thread reader([&] {
    wire::In in(s.fd[1], request.size() + 8, Clock::now() + std::chrono::seconds(30));
    got = in.values<std::uint8_t>();
  });
  wire::Out out(s.fd[0], Clock::now() + std::chrono::seconds(30));
  out.values(request);
  reader.join();
  CHECK(out.ok());
  CHECK_FALSE(out.timed_out());
  CHECK(out.sent() == request.size() + 8);
  CHECK(got == request);
}

TEST_CASE("wire::Out: a closed peer is an error, not a timeout or SIGPIPE", "[wire]") {
  SocketPair s;
  ::close(s.fd[1]), s.fd[1] = -1;
  wire::Out out(s.fd[0], Clock::now() + std::chrono::seconds(30));
  out.text("hello");
  CHECK_FALSE(out.ok());
  CHECK_FALSE(out.timed_out());
}

TEST_CASE("wire::Out: fd -1 counts a request's bytes and sends nothing", "[wire]") {
  wire::Out size(-1);
  size.number('D'), size.values(std::vector<float>(1000)), size.text("abc");
  CHECK(size.ok());
  CHECK(size.sent() == 1 + 8 + 4000 + 8 + 3);
}
