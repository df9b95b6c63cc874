// Interrupt: stops a long native call (an episode of millions of steps, a batch, a tuning
// step) within a fraction of a second of a request such as Ctrl-C, whatever its size.
//
// The caller makes one with a check function and installs it for the call with a Scope; the
// call's loops, on any of its threads, poll() it every few steps. check runs only on the
// thread that made the Interrupt (where Python delivers signals), at most every `period`; when
// it throws, its exception is kept as the cause, a flag is raised, and every poll() on every
// thread then throws Interrupted, which the loops' FirstError keeps until after the parallel
// region. The caller catches Interrupted and rethrows the cause (rethrow_cause()). Polling
// changes no result: a call that is not interrupted is bit-identical to one without it.
#pragma once
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <stdexcept>
#include <thread>
#include <utility>

namespace iaofc::core {

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

class Interrupt {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Interrupt(std::function<void()> check, Clock::duration period = std::chrono::milliseconds(100))
      : check_(std::move(check)), period_(period), owner_(std::this_thread::get_id()), next_(Clock::now() + period) {}
  Interrupt(const Interrupt&) = delete;
  Interrupt& operator=(const Interrupt&) = delete;

  // From any thread of the call; cheap (an atomic load; on the owner also a clock read).
  // Throws Interrupted once a stop has been requested.
  void poll() {
    if (requested_.load(std::memory_order_relaxed)) throw Interrupted();
    if (!check_ || std::this_thread::get_id() != owner_) return;
    const Clock::time_point now = Clock::now();
    if (now < next_) return;
    next_ = now + period_;
    try {
      check_();
    } catch (...) {
      cause_ = std::current_exception();
      requested_.store(true);
      throw Interrupted();
    }
  }
  // A stop without a cause (from any thread): the next poll() everywhere throws.
  void request() { requested_.store(true); }
  bool requested() const { return requested_.load(); }
  bool on_owner() const { return std::this_thread::get_id() == owner_; }
  // On the owner, after its share of a parallel loop: keeps polling until done() (the other
  // threads' work is finished), so that a stop is seen while they run. Throws Interrupted.
  // The others' work usually ends within an episode (a fraction of a millisecond in tuning),
  // and a batch cannot end before it: so yield for a short while first, then sleep in short
  // steps. (A 10 ms sleep here made every small batch of a 2-thread tuning run wait out most of
  // it, which left 2 threads slower than 1.)
  template <class Done>
  void poll_until(Done&& done) {
    const Clock::time_point spin_end = Clock::now() + std::chrono::microseconds(500);
    while (!done()) {
      poll();
      if (Clock::now() < spin_end)
        std::this_thread::yield();
      else
        std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  // Rethrows what check threw, if it threw (the caller's handler of Interrupted).
  void rethrow_cause() const {
    if (cause_) std::rethrow_exception(cause_);
  }

  // The Interrupt installed on this thread (the innermost Scope), or null. A parallel loop
  // reads it on the calling thread and shares it with its threads.
  static Interrupt* current() { return current_ref(); }
  class Scope {
   public:
    explicit Scope(Interrupt& i) : previous_(current_ref()) { current_ref() = &i; }
    ~Scope() { current_ref() = previous_; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Interrupt* previous_;
  };

 private:
  static Interrupt*& current_ref() {
    thread_local Interrupt* current = nullptr;
    return current;
  }
  std::function<void()> check_;
  Clock::duration period_;
  std::thread::id owner_;
  Clock::time_point next_;  // owner only
  std::atomic<bool> requested_{false};
  std::exception_ptr cause_;  // written by the owner before requested_
};

}  // namespace iaofc::core
