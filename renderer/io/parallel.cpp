#include "parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace kaiten {

namespace {

// One call's indexes: taken by `next`, finished counted by `done`. The two counters are each
// on a cache line of their own: every index taken is an atomic addition that the threads'
// cores pass the line between for (a 720p frame of 1k triangles spent 8 % of its time there
// when they shared one with each other).
struct Job {
  std::int64_t n = 0;
  const std::function<void(std::int64_t)>* f = nullptr;
  int helpers = 0;                 // pool threads that may join, besides the caller
  alignas(64) std::atomic<std::int64_t> next{0};
  alignas(64) std::atomic<std::int64_t> done{0};  // added once by each thread as it leaves the job
  int joined = 0;                  // helpers that took it up, under the mutex
  std::exception_ptr error;        // the first, under the mutex
  std::atomic<bool> failed{false};  // an index has thrown: the rest are not run
};

class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool;  // never destroyed: workers may outlive static destructors
    return *pool;
  }

  void run(std::int64_t n, int threads, const std::function<void(std::int64_t)>& f) {
    auto job = std::make_shared<Job>();
    job->n = n, job->f = &f, job->helpers = std::max(0, threads - 1);
    {
      std::unique_lock lock(mutex_);
      grow(job->helpers);
      if (!workers_.empty()) queue_.push_back(job);
    }
    wake_.notify_all();
    work_on(*job);  // the caller takes indexes too, until none is left
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [&] { return job->done.load(std::memory_order_acquire) == job->n; });
    std::erase(queue_, job);
    if (job->error) std::rethrow_exception(job->error);
  }

 private:
  // Take indexes of a job until none is left; count them as done when leaving it. After an
  // index has thrown, the rest are counted without being run.
  void work_on(Job& job) {
    std::int64_t finished = 0;
    // Indexes are taken a few at a time: an eighth of a thread's share, so that a call of a few
    // hundred small indexes (a frame's tiles) takes its counter a few dozen times, not once an
    // index, and the last grabs still even out what is left.
    const std::int64_t grab = std::max<std::int64_t>(1, job.n / (8 * std::int64_t(job.helpers + 1)));
    for (std::int64_t i = 0, end = 0;; ++i, ++finished) {
      if (i == end) {
        i = job.next.fetch_add(grab, std::memory_order_relaxed);
        if (i >= job.n) break;
        end = std::min(job.n, i + grab);
      }
      std::exception_ptr error;
      if (!job.failed.load(std::memory_order_relaxed)) {
        try {
          (*job.f)(i);
        } catch (...) {
          error = std::current_exception();
          job.failed.store(true, std::memory_order_relaxed);
        }
      }
      if (error) {
        std::lock_guard lock(mutex_);
        if (!job.error) job.error = error;
      }
    }
    if (finished > 0 && job.done.fetch_add(finished, std::memory_order_acq_rel) + finished == job.n) {
      std::lock_guard lock(mutex_);  // so the caller, checking under the lock, cannot miss it
      finished_.notify_all();
    }
  }

  // Start workers until there are `count`, or the system refuses one.
  void grow(int count) {
    while (int(workers_.size()) < count) {
      try {
        workers_.emplace_back([this] { serve(); });
      } catch (const std::system_error&) {
        return;  // as many as there are
      }
    }
  }

  void serve() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return std::any_of(queue_.begin(), queue_.end(), [](const auto& j) { return open(*j); }); });
      const auto it = std::find_if(queue_.begin(), queue_.end(), [](const auto& j) { return open(*j); });
      std::shared_ptr<Job> job = *it;
      ++job->joined;
      lock.unlock();
      work_on(*job);
      lock.lock();
    }
  }

  // A job a pool thread may still join: indexes left, and a helper's place free.
  static bool open(const Job& job) { return job.joined < job.helpers && job.next.load(std::memory_order_relaxed) < job.n; }

  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::vector<std::thread> workers_;
};

}  // namespace

int thread_count(int threads) { return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency())); }

void parallel_for(std::int64_t n, int threads, const std::function<void(std::int64_t)>& f) {
  if (n <= 0) return;
  threads = int(std::min<std::int64_t>(thread_count(threads), n));
  if (threads <= 1) {
    for (std::int64_t i = 0; i < n; ++i) f(i);
    return;
  }
  Pool::instance().run(n, threads, f);
}

}  // namespace kaiten
