#include "core/frame_prefetcher.h"

namespace stereovo {

FramePrefetcher::FramePrefetcher(const KittiSequence& sequence, int first, int last,
                                 bool prefetch)
    : sequence_(sequence), next_(first), last_(last), prefetch_(prefetch) {
  if (prefetch_ && !Done()) Launch();
}

FramePrefetcher::~FramePrefetcher() {
  // Wait for a decode still running (its result or error is dropped).
  if (pending_.valid()) pending_.wait();
}

void FramePrefetcher::Launch() {
  const size_t index = static_cast<size_t>(next_);
  pending_ = std::async(std::launch::async, [this, index] { return sequence_.Read(index); });
}

StereoFrame FramePrefetcher::Next() {
  if (!prefetch_) return sequence_.Read(static_cast<size_t>(next_++));
  StereoFrame frame = pending_.get();  // rethrows the reader's InputError
  ++next_;
  if (!Done()) Launch();
  return frame;
}

}  // namespace stereovo
