// A one-slot mailbox between two threads of the robot: the writer puts its newest value
// (replacing one not yet taken, so the reader always gets the freshest and the writer never
// waits), the reader takes it, without waiting or waiting up to a timeout. Used for the
// percepts vision pushes to locomotion and the status locomotion leaves to monitoring.
//
// Cost: one mutex lock per put or take; no allocation beyond T's own.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

namespace qs::robot {

template <typename T>
class Mailbox {
 public:
  // Leaves `value` for the reader, replacing one it has not taken yet.
  void put(T value) {
    {
      std::lock_guard lock(mutex_);
      slot_ = std::move(value);
    }
    ready_.notify_one();
  }
  // The value left since the last take, if any; never waits.
  std::optional<T> take() {
    std::lock_guard lock(mutex_);
    return take_locked();
  }
  // Waits up to `timeout` for a value (or close()); nullopt when none came.
  std::optional<T> wait_take(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [&] { return slot_.has_value() || closed_; });
    return take_locked();
  }
  // Wakes a waiting reader for good: wait_take no longer waits.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

 private:
  std::optional<T> take_locked() {
    std::optional<T> r;
    r.swap(slot_);
    return r;
  }
  std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<T> slot_;
  bool closed_ = false;
};

}  // namespace qs::robot
