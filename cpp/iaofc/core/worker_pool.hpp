// WorkerPool: a few threads for short parallel calls made back to back, such as a vector
// environment's steps (about a millisecond each, with the caller's Python in between). An
// OpenMP region ends with its threads either spinning (taking the cores of other processes on
// a shared machine) or, with iaofc's default OMP_WAIT_POLICY=PASSIVE, asleep, so that every
// region pays a wake-up (tens to hundreds of microseconds in a VM). A pool's idle worker spins
// for spin_us after its last task and then sleeps; the caller runs tasks too, claiming any a
// worker has not started, so a call never waits for a sleeping or descheduled worker to wake:
// at worst it runs at the speed of one thread.
//
// Which thread runs which task is not fixed, so a task must depend only on its index. One
// caller at a time (not reentrant); task must not throw (wrap it with FirstError). Like an
// OpenMP runtime's threads, the workers do not survive fork(): make pools after forking.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace iaofc::core {

class WorkerPool {
 public:
  explicit WorkerPool(int workers, double spin_us = 200.0) : spin_(std::chrono::duration<double, std::micro>(spin_us)) {
    for (int k = 0; k < workers; ++k) threads_.emplace_back([this] { worker(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true);
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  int workers() const { return static_cast<int>(threads_.size()); }

  // Runs task(i) for every i in [0, n), on the caller and the workers; returns when all are done.
  template <class F>
  void run(int n, F&& task) {
    if (n <= 0) return;
    // Close the claim word of the next generation before the task fields change: a worker can
    // only claim from a word that was published after them (see claim()).
    const std::uint64_t gen = (claims_.load() >> 32) + 1;
    claims_.store(gen << 32 | kClosed);
    call_ = [](void* f, int i) { (*static_cast<std::remove_reference_t<F>*>(f))(i); };
    ctx_ = &task;
    n_.store(n);
    done_.store(0);
    claims_.store(gen << 32);
    generation_.fetch_add(1);
    if (sleepers_.load() > 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      wake_.notify_all();
    }
    work();
    while (done_.load() < n) std::this_thread::yield();  // a worker finishing a task it claimed
  }

 private:
  static constexpr std::uint64_t kClosed = 0xffffffffu;
  // One spin: a pause, which leaves the core's resources to the other thread on it (a
  // spinning worker beside the caller's Python would otherwise slow it down).
  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
  }

  // Claims the next task of the published generation: the index, or -1 when none is left. A
  // successful claim on a word (gen, i) means the caller is still in that generation's run (it
  // returns only when every task is done), so the task fields read after it are that run's.
  int claim() {
    std::uint64_t w = claims_.load();
    for (;;) {
      const std::uint64_t i = w & 0xffffffffu;
      if (i == kClosed || i >= static_cast<std::uint64_t>(n_.load())) return -1;
      if (claims_.compare_exchange_weak(w, w + 1)) return static_cast<int>(i);
    }
  }
  void work() {
    for (int i = claim(); i >= 0; i = claim()) {
      call_(ctx_, i);
      done_.fetch_add(1);
    }
  }
  void worker() {
    std::uint64_t seen = generation_.load();
    for (;;) {
      // Spin for spin_ after the last task, then sleep until the next run (or the end).
      const auto t0 = std::chrono::steady_clock::now();
      for (int spins = 0; generation_.load(std::memory_order_relaxed) == seen && !stop_.load(); ++spins) {
        relax();
        if ((spins & 255) == 255 && std::chrono::steady_clock::now() - t0 > spin_) {
          std::unique_lock<std::mutex> lock(mutex_);
          sleepers_.fetch_add(1);
          wake_.wait(lock, [&] { return generation_.load() != seen || stop_.load(); });
          sleepers_.fetch_sub(1);
        }
      }
      if (stop_.load()) return;
      seen = generation_.load();
      work();
    }
  }

  std::vector<std::thread> threads_;
  std::chrono::duration<double, std::micro> spin_;
  std::atomic<std::uint64_t> claims_{0};  // generation << 32 | next task index
  // Bumped once a run's tasks can be claimed; on a line of its own, so that the spinning
  // workers' reads do not contend with the claims and the done count.
  alignas(64) std::atomic<std::uint64_t> generation_{0};
  alignas(64) std::atomic<int> n_{0};
  std::atomic<int> done_{0}, sleepers_{0};
  std::atomic<bool> stop_{false};
  void (*call_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
};

}  // namespace iaofc::core
