#pragma once

#include <deque>
#include <future>

#include "core/kitti_sequence.h"

namespace stereovo {

// Reads frames first..last of a sequence in order. With `prefetch`, the next kAhead pairs are
// decoded on other threads while the caller processes the current one (two in flight fill the
// gaps the frontend leaves on the second core); the frames (and so the results) are the same
// either way. Read errors (InputError) surface from Next() for the frame they belong to.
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
  static constexpr int kAhead = 2;
  int launched_;                                  // next frame to launch a decode for
  std::deque<std::future<StereoFrame>> pending_;  // frames next_, next_ + 1, ... in order
};

}  // namespace stereovo
