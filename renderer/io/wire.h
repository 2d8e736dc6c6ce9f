// kaiten io: the fields kaiten and its OpenImageIO program (oiio_process.h) send each other
// over a socket: numbers as this machine holds them (both ends are the same build), texts
// and arrays as a 64-bit count and their bytes. A reader is bounded in the bytes it takes
// and, where it is given one, in time; what it cannot read whole it throws as WireError. A
// writer given a deadline is bounded in time too; what it cannot send it says by ok().
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kaiten::wire {

struct WireError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Out {
 public:
  using Clock = std::chrono::steady_clock;
  // Until `deadline`, when there is one: then each send waits for room in the socket only as
  // long as the deadline allows (a peer that stopped, or never reads, holds no one for ever).
  // An Out of fd -1 sends nothing and counts the bytes it would (a request's size, before
  // it is sent).
  explicit Out(int fd, std::optional<Clock::time_point> deadline = std::nullopt) : fd_(fd), deadline_(deadline) {}
  void bytes(const void* data, std::size_t size) {
    if (fd_ < 0) {
      sent_ += size;
      return;
    }
    const auto* p = static_cast<const std::uint8_t*>(data);
    while (ok_ && size > 0) {
      // MSG_NOSIGNAL: a closed peer is an error here, not SIGPIPE; MSG_DONTWAIT with a
      // deadline: a full socket returns at once, and poll waits for room until the deadline.
      const ssize_t n = ::send(fd_, p, size, MSG_NOSIGNAL | (deadline_ ? MSG_DONTWAIT : 0));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && deadline_) {
        const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline_ - Clock::now()).count();
        pollfd w{fd_, POLLOUT, 0};
        const int ready = ::poll(&w, 1, ms > 0 ? int(std::min<long long>(ms, 1 << 30)) : 0);
        if (ready == 0) ok_ = false, timed_out_ = true;
        else if (ready < 0 && errno != EINTR) ok_ = false;
        continue;  // room, a closed peer (send says which) or a signal: send again
      }
      if (n <= 0) ok_ = false;
      else p += n, size -= std::size_t(n), sent_ += std::uint64_t(n);
    }
  }
  template <class T> void number(T v) { bytes(&v, sizeof v); }
  void text(const std::string& t) { number(std::uint64_t(t.size())), bytes(t.data(), t.size()); }
  template <class T> void values(const std::vector<T>& v) { number(std::uint64_t(v.size())), bytes(v.data(), v.size() * sizeof(T)); }
  bool ok() const { return ok_; }
  bool timed_out() const { return timed_out_; }  // not ok because the deadline passed, the peer still there
  std::uint64_t sent() const { return sent_; }

 private:
  int fd_;
  std::optional<Clock::time_point> deadline_;
  bool ok_ = true, timed_out_ = false;
  std::uint64_t sent_ = 0;
};

class In {
 public:
  using Clock = std::chrono::steady_clock;
  // At most `max_bytes` in all; until `deadline`, when there is one.
  In(int fd, std::uint64_t max_bytes, std::optional<Clock::time_point> deadline = std::nullopt)
      : fd_(fd), left_(max_bytes), deadline_(deadline) {}
  void bytes(void* data, std::size_t size) {
    if (size > left_) throw WireError("answered more than it may");
    left_ -= size;
    auto* p = static_cast<std::uint8_t*>(data);
    while (size > 0) {
      if (deadline_) {
        const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline_ - Clock::now()).count();
        pollfd w{fd_, POLLIN, 0};
        // Past the deadline, what is already waiting is still read (kaiten itself stopped a
        // while, its answer came meanwhile).
        const int ready = ::poll(&w, 1, ms > 0 ? int(std::min<long long>(ms, 1 << 30)) : 0);
        if (ready < 0 && errno == EINTR) continue;
        if (ready == 0) throw WireError("timeout");
      }
      const ssize_t n = ::read(fd_, p, size);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw WireError("ended");
      p += n, size -= std::size_t(n);
    }
  }
  template <class T> T number() {
    T v{};
    bytes(&v, sizeof v);
    return v;
  }
  std::string text() {
    const auto n = number<std::uint64_t>();
    if (n > left_) throw WireError("answered more than it may");
    std::string t(std::size_t(n), '\0');
    bytes(t.data(), t.size());
    return t;
  }
  template <class T> std::vector<T> values() {
    const auto n = number<std::uint64_t>();
    if (n > left_ / sizeof(T)) throw WireError("answered more than it may");
    std::vector<T> v(static_cast<std::size_t>(n));
    bytes(v.data(), v.size() * sizeof(T));
    return v;
  }

 private:
  int fd_;
  std::uint64_t left_;
  std::optional<Clock::time_point> deadline_;
};

}  // namespace kaiten::wire
