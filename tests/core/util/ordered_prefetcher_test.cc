#include "core/util/ordered_prefetcher.h"

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

std::vector<int> Drain(OrderedPrefetcher<int>* items) {
  std::vector<int> out;
  while (!items->Done()) out.push_back(items->Next());
  return out;
}

TEST(OrderedPrefetcher, HandsOutItemsInOrderWithAnyDepthAndWorkerCount) {
  std::vector<int> expected;
  for (int i = 3; i <= 40; ++i) expected.push_back(i * i);
  for (const int ahead : {0, 1, 2, 6}) {
    for (const int workers : {1, 2, 3}) {
      OrderedPrefetcher<int> items(3, 40, ahead, workers, [](int i) {
        // Later items finish first now and then, so order is not an accident of timing.
        if (i % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(300));
        return i * i;
      });
      EXPECT_EQ(Drain(&items), expected) << "ahead " << ahead << " workers " << workers;
    }
  }
}

TEST(OrderedPrefetcher, NeverProducesMoreThanAheadPastTheCaller) {
  constexpr int kAhead = 4;
  std::atomic<int> handed_out{0};
  std::atomic<int> worst_lead{0};
  OrderedPrefetcher<int> items(0, 60, kAhead, 2, [&](int i) {
    // Item i may only start once items up to i - kAhead have been handed out.
    const int lead = i - handed_out.load();
    int seen = worst_lead.load();
    while (lead > seen && !worst_lead.compare_exchange_weak(seen, lead)) {
    }
    return i;
  });
  while (!items.Done()) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // a slow consumer
    EXPECT_EQ(items.Next(), handed_out.load());
    ++handed_out;
  }
  EXPECT_LE(worst_lead.load(), kAhead);
  EXPECT_GE(worst_lead.load(), 1);  // it did run ahead
}

TEST(OrderedPrefetcher, AnErrorSurfacesForItsOwnItemOnly) {
  for (const int ahead : {0, 3}) {
    OrderedPrefetcher<int> items(0, 9, ahead, 2, [](int i) {
      if (i == 5) throw std::runtime_error("item 5 is bad");
      return i;
    });
    for (int i = 0; i < 5; ++i) EXPECT_EQ(items.Next(), i);
    EXPECT_THROW(items.Next(), std::runtime_error);
    for (int i = 6; i <= 9; ++i) EXPECT_EQ(items.Next(), i);
    EXPECT_TRUE(items.Done());
  }
}

TEST(OrderedPrefetcher, StoppingEarlyWaitsForTheWorkersAndDropsTheRest) {
  std::atomic<int> produced{0};
  {
    OrderedPrefetcher<int> items(0, 1000, 5, 2, [&](int i) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      ++produced;
      return i;
    });
    EXPECT_EQ(items.Next(), 0);
    EXPECT_EQ(items.Next(), 1);
  }  // destroyed with items pending: must neither hang nor touch freed state
  EXPECT_LE(produced.load(), 2 + 5 + 2);
}

TEST(OrderedPrefetcher, WorkersRunAtALowerPriorityThanTheCaller) {
  const int caller_nice = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  OrderedPrefetcher<int> items(
      0, 0, 1, 1, [](int) { return getpriority(PRIO_PROCESS, static_cast<id_t>(gettid())); });
  const int worker_nice = items.Next();
  // 19 is the lowest priority there is; a caller already there cannot be undercut.
  EXPECT_GT(worker_nice, std::min(caller_nice, 18));
  EXPECT_EQ(getpriority(PRIO_PROCESS, static_cast<id_t>(gettid())), caller_nice);
}

}  // namespace
}  // namespace stereovo
