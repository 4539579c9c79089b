#include "core/frame_prefetcher.h"

namespace stereovo {

FramePrefetcher::FramePrefetcher(const KittiSequence& sequence, int first, int last, bool prefetch)
    : sequence_(sequence), next_(first), last_(last), prefetch_(prefetch), launched_(first) {
  if (prefetch_) Launch();
}

FramePrefetcher::~FramePrefetcher() {
  // Wait for decodes still running (their results or errors are dropped).
  for (auto& f : pending_) {
    if (f.valid()) f.wait();
  }
}

void FramePrefetcher::Launch() {
  while (launched_ <= last_ && static_cast<int>(pending_.size()) < kAhead) {
    const size_t index = static_cast<size_t>(launched_++);
    pending_.push_back(
        std::async(std::launch::async, [this, index] { return sequence_.Read(index); }));
  }
}

StereoFrame FramePrefetcher::Next() {
  if (!prefetch_) return sequence_.Read(static_cast<size_t>(next_++));
  std::future<StereoFrame> f = std::move(pending_.front());
  pending_.pop_front();
  ++next_;
  Launch();
  return f.get();  // rethrows the reader's InputError
}

}  // namespace stereovo
