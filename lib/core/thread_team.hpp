// A team of threads kept alive between fork-join calls.
//
// A training step of about a millisecond (the MTRNN's, on two threads) paid for starting and joining
// a thread at every step; the team's threads wait between calls instead, spinning for a short while
// (the next step usually comes within microseconds) and then sleeping. Thread 0 is the caller.
#pragma once
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cslens {

class ThreadTeam {
 public:
  // threads - 1 waiting threads beside the caller. Throws std::invalid_argument if threads < 1.
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return int(workers_.size()) + 1; }
  // fn(t) for t = 0 .. n-1 side by side, t = 0 on the calling thread; returns when every call has
  // returned, then rethrows the exception of the lowest t that threw, if any. n is clamped to
  // [1, size()]. Not reentrant: fn must not call run on the same team.
  void run(int n, const std::function<void(int)>& fn);

 private:
  void work(int t);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<uint64_t> generation_{0};  // one more per call of run
  std::atomic<int> pending_{0};          // calls of fn on the team's threads not yet returned
  bool stop_ = false;
  int n_ = 0;
  const std::function<void(int)>* fn_ = nullptr;
  std::vector<std::exception_ptr> errors_;  // (size)
};

// Every index i in [0, n) handed out in turn to min(threads, n) threads (the caller one of them).
// Each thread first makes its own worker, make_worker(), a callable of i holding that thread's state
// by value (a renderer, a robot; it need not be copyable), and calls it on each index it takes. An
// exception thrown for one index does not stop the others; when all are done, the one of the lowest
// index is rethrown. So what is thrown, like results stored by index, does not depend on the thread
// count.
template <class MakeWorker>
void for_each_index(long n, int threads, const MakeWorker& make_worker) {
  if (n <= 0) return;
  const int T = int(std::max(1L, std::min<long>(threads, n)));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  std::atomic<long> next{0};
  ThreadTeam team(T);
  team.run(T, [&](int) {
    auto work = make_worker();
    for (long i; (i = next++) < n;) {
      try {
        work(i);
      } catch (...) {
        errors[size_t(i)] = std::current_exception();
      }
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace cslens
