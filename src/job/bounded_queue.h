#pragma once
// A blocking queue of bounded size between two threads: push waits while full, pop while
// empty; close() wakes both and makes pop return false once drained. The bound is what
// keeps a video run's memory flat however long the clip.
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

namespace hedcut::job {

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(size_t capacity) : cap_(capacity) {}

  // Returns false (dropping the value) once the queue is closed.
  bool push(T v) {
    std::unique_lock lock(m_);
    notFull_.wait(lock, [&] { return closed_ || q_.size() < cap_; });
    if (closed_) return false;
    q_.push_back(std::move(v));
    notEmpty_.notify_one();
    return true;
  }

  std::optional<T> pop() {
    std::unique_lock lock(m_);
    notEmpty_.wait(lock, [&] { return closed_ || !q_.empty(); });
    if (q_.empty()) return std::nullopt;
    T v = std::move(q_.front());
    q_.pop_front();
    notFull_.notify_one();
    return v;
  }

  void close() {
    std::lock_guard lock(m_);
    closed_ = true;
    notEmpty_.notify_all();
    notFull_.notify_all();
  }

 private:
  size_t cap_;
  std::deque<T> q_;
  std::mutex m_;
  std::condition_variable notEmpty_, notFull_;
  bool closed_ = false;
};

}  // namespace hedcut::job
