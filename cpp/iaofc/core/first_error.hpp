// FirstError: keeps exceptions inside a parallel region. An exception leaving an OpenMP
// region calls std::terminate, so each thread runs its work through run() (or calls
// capture() from its own catch block); the first exception any thread throws is kept, later
// ones are dropped, failed() lets the threads skip what is left, and rethrow() raises the
// kept one after the region. Thread-safe; standard library only, so it is right with or
// without OpenMP.
#pragma once
#include <atomic>
#include <exception>
#include <mutex>

namespace iaofc::core {

class FirstError {
 public:
  // Runs f(); if it throws, keeps the exception (when it is the first) and returns false.
  template <class F>
  bool run(F&& f) noexcept {
    try {
      f();
      return true;
    } catch (...) {
      capture();
      return false;
    }
  }
  // Inside a catch block: keeps the exception being handled if none is kept yet.
  void capture() noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
    failed_.store(true);
  }
  bool failed() const noexcept { return failed_.load(); }
  // After the region (one thread): rethrows the kept exception, if any.
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
};

}  // namespace iaofc::core
