#pragma once
// Hand-over from a DDS listener thread to the service's loop thread: the latest sample plus
// a counter, so the loop can wait for a newer one (with a timeout) or read the latest value.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace hexapod::dds {

template <class T>
class Mailbox {
 public:
  /// Called from the listener: stores a copy and wakes the waiter.
  void put(const T& v) {
    {
      std::lock_guard<std::mutex> lock(m_);
      value_ = v;
      ++count_;
      arrival_ = std::chrono::steady_clock::now();
    }
    cv_.notify_one();
  }
  /// Waits until a sample newer than `seen` arrived (or `until`, or interrupt()). On success
  /// copies it to `out`, updates `seen` and returns true.
  bool waitNewer(std::uint64_t& seen, T& out, std::chrono::steady_clock::time_point until) {
    std::unique_lock<std::mutex> lock(m_);
    if (!cv_.wait_until(lock, until, [&] { return count_ != seen || interrupted_; })) return false;
    if (count_ == seen) return false;
    out = value_;
    seen = count_;
    return true;
  }
  /// Latest sample (false when none arrived yet); `age` gets the time since its arrival.
  bool latest(T& out, std::chrono::steady_clock::duration* age = nullptr) const {
    std::lock_guard<std::mutex> lock(m_);
    if (count_ == 0) return false;
    out = value_;
    if (age) *age = std::chrono::steady_clock::now() - arrival_;
    return true;
  }
  std::uint64_t count() const {
    std::lock_guard<std::mutex> lock(m_);
    return count_;
  }
  /// Wakes waiters for good (shutdown).
  void interrupt() {
    {
      std::lock_guard<std::mutex> lock(m_);
      interrupted_ = true;
    }
    cv_.notify_all();
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  T value_{};
  std::uint64_t count_ = 0;
  bool interrupted_ = false;
  std::chrono::steady_clock::time_point arrival_{};
};

}  // namespace hexapod::dds
