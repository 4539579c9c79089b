#pragma once

#include <deque>
#include <functional>
#include <future>
#include <utility>

namespace stereovo {

// Produces items first..last in order. With `ahead` > 0, up to that many items are produced on
// other threads while the caller works on the current one; `produce` must then be safe to call
// concurrently for different indices. The items (and so the results) are the same either way;
// an exception thrown while producing an item surfaces from Next() for that item.
template <typename Item>
class OrderedPrefetcher {
 public:
  OrderedPrefetcher(int first, int last, int ahead, std::function<Item(int)> produce)
      : next_(first), launched_(first), last_(last), ahead_(ahead), produce_(std::move(produce)) {
    Launch();
  }
  ~OrderedPrefetcher() {
    // Wait for items still being produced (their results or errors are dropped).
    for (auto& f : pending_) {
      if (f.valid()) f.wait();
    }
  }
  OrderedPrefetcher(const OrderedPrefetcher&) = delete;
  OrderedPrefetcher& operator=(const OrderedPrefetcher&) = delete;

  bool Done() const { return next_ > last_; }

  // The next item in order; rethrows what producing it threw.
  Item Next() {
    if (ahead_ <= 0) return produce_(next_++);
    std::future<Item> f = std::move(pending_.front());
    pending_.pop_front();
    ++next_;
    Launch();
    return f.get();
  }

 private:
  void Launch() {
    while (ahead_ > 0 && launched_ <= last_ && static_cast<int>(pending_.size()) < ahead_) {
      const int index = launched_++;
      pending_.push_back(std::async(std::launch::async, [this, index] { return produce_(index); }));
    }
  }

  int next_;      // next item handed out
  int launched_;  // next item to start producing
  int last_;
  int ahead_;
  std::function<Item(int)> produce_;
  std::deque<std::future<Item>> pending_;  // items next_, next_ + 1, ... in order
};

}  // namespace stereovo
