#pragma once

#include <future>

#include "core/kitti_sequence.h"

namespace stereovo {

// Reads frames first..last of a sequence in order. With `prefetch`, the next pair is decoded on a
// second thread while the caller processes the current one; the frames (and so the results) are
// the same either way. Read errors (InputError) surface from Next() for the frame they belong to.
class FramePrefetcher {
 public:
  FramePrefetcher(const KittiSequence& sequence, int first, int last, bool prefetch);
  ~FramePrefetcher();
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  bool Done() const { return next_ > last_; }
  // The next frame in order. Throws InputError when it cannot be read.
  StereoFrame Next();

 private:
  void Launch();

  const KittiSequence& sequence_;
  int next_;
  int last_;
  bool prefetch_;
  std::future<StereoFrame> pending_;  // frame next_, when prefetching
};

}  // namespace stereovo
