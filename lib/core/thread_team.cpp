#include "core/thread_team.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

namespace cslens {

namespace {

// How long a waiting thread spins before it sleeps: longer than the serial work between two calls
// of a training loop (an optimiser step, tens of microseconds), short against a sleeping thread's
// wake-up (about as long) so that an idle team costs nothing.
constexpr std::chrono::microseconds kSpin{200};

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins until done() or kSpin has passed; returns done(). Every 64 turns it yields the core, so that
// on a machine with more runnable threads than cores the thread it waits for can run.
template <class Done>
bool spin_until(const Done& done) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (int i = 1;; ++i) {
    if (done()) return true;
    relax();
    if (i % 64 == 0) {
      if (std::chrono::steady_clock::now() > until) return done();
      std::this_thread::yield();
    }
  }
}

}  // namespace

ThreadTeam::ThreadTeam(int threads) {
  if (threads < 1) throw std::invalid_argument("a thread team needs at least 1 thread, got " + std::to_string(threads));
  errors_.resize(size_t(threads));
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadTeam::run(int n, const std::function<void(int)>& fn) {
  n = std::max(1, std::min(n, size()));
  if (n > 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      fn_ = &fn;
      n_ = n;
      pending_.store(n - 1, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
  }
  try {
    fn(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  if (n > 1 && !spin_until([this] { return pending_.load(std::memory_order_acquire) == 0; })) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
  }
  for (int t = 0; t < n; ++t)
    if (errors_[size_t(t)]) {
      std::exception_ptr e = errors_[size_t(t)];
      for (int u = 0; u < n; ++u) errors_[size_t(u)] = nullptr;
      std::rethrow_exception(e);
    }
}

void ThreadTeam::work(int t) {
  uint64_t seen = 0;
  for (;;) {
    if (!spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; })) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
    }
    int n;
    const std::function<void(int)>* fn;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
      seen = generation_.load(std::memory_order_relaxed);
      n = n_;
      fn = fn_;
    }
    if (t >= n) continue;
    try {
      (*fn)(t);
    } catch (...) {
      errors_[size_t(t)] = std::current_exception();
    }
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);  // the caller either saw 0 or is waiting: no lost wake-up
      done_.notify_one();
    }
  }
}

}  // namespace cslens
