#pragma once

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "core/util/thread_attributes.h"

namespace stereovo {

// Produces items first..last in order. With `ahead` > 0, `workers` threads produce the next
// items, in index order, while the caller works on the current one, never more than `ahead`
// items past the one the caller is at; `produce` must then be safe to call concurrently for
// different indices. The items (and so the results) are the same either way; an exception
// thrown while producing an item surfaces from Next() for that item.
//
// The workers run at a lower priority (nice + kWorkerNice) than the caller. The caller's work
// is the critical path (in the odometry: tracking, then the window solve it waits for);
// workers that compete with it on equal terms only delay it, while at a lower priority they
// fill the CPU time it leaves, and a deep enough `ahead` keeps them busy meanwhile.
template <typename Item>
class OrderedPrefetcher {
 public:
  OrderedPrefetcher(int first, int last, int ahead, int workers, std::function<Item(int)> produce,
                    const char* worker_name = "prefetch")
      : next_(first),
        launched_(first),
        last_(last),
        ahead_(ahead),
        produce_(std::move(produce)),
        worker_name_(worker_name) {
    if (ahead_ <= 0) return;
    for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { Work(); });
  }
  ~OrderedPrefetcher() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    space_.notify_all();
    for (std::thread& t : threads_) t.join();  // items being produced are finished, then dropped
  }
  OrderedPrefetcher(const OrderedPrefetcher&) = delete;
  OrderedPrefetcher& operator=(const OrderedPrefetcher&) = delete;

  bool Done() const { return next_ > last_; }

  // The next item in order; rethrows what producing it threw.
  Item Next() {
    if (ahead_ <= 0) return produce_(next_++);
    std::unique_lock<std::mutex> lock(mutex_);
    ready_cv_.wait(lock, [this] { return ready_.count(next_) > 0; });
    Slot slot = std::move(ready_.at(next_));
    ready_.erase(next_);
    ++next_;
    lock.unlock();
    space_.notify_one();
    if (slot.error) std::rethrow_exception(slot.error);
    return std::move(*slot.item);
  }

 private:
  static constexpr int kWorkerNice = 10;

  struct Slot {
    std::optional<Item> item;
    std::exception_ptr error;
  };

  void Work() {
    NameCurrentThread(worker_name_);
    LowerCurrentThreadPriority(kWorkerNice);
    while (true) {
      std::unique_lock<std::mutex> lock(mutex_);
      space_.wait(lock,
                  [this] { return stop_ || launched_ > last_ || launched_ - next_ < ahead_; });
      if (stop_ || launched_ > last_) return;
      const int index = launched_++;
      lock.unlock();
      Slot slot;
      try {
        slot.item.emplace(produce_(index));
      } catch (...) {
        slot.error = std::current_exception();
      }
      lock.lock();
      ready_.emplace(index, std::move(slot));
      lock.unlock();
      ready_cv_.notify_one();
    }
  }

  int next_;      // next item handed out (changed by the caller only, read under mutex_)
  int launched_;  // next item a worker starts producing
  const int last_;
  const int ahead_;
  std::function<Item(int)> produce_;
  const char* worker_name_;
  std::mutex mutex_;
  std::condition_variable ready_cv_;  // an item was stored in ready_
  std::condition_variable space_;     // the caller took an item, or stop_
  std::map<int, Slot> ready_;         // produced items not yet handed out
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace stereovo
