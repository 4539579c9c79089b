#include "apps/child_processes.h"

#include <sys/wait.h>

#include <cerrno>
#include <deque>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

// Children that exist only in the test: job i gets pid 100 + i; each wait() takes the next
// scripted event, and checks that it does not report a job that is not running.
class FakeChildren {
 public:
  struct Event {
    pid_t pid;    // -1: the wait fails with `error`
    int wstatus;  // as ::wait fills it
    int error = 0;
  };

  explicit FakeChildren(std::deque<Event> events) : events_(std::move(events)) {}

  pid_t Start(size_t index) {
    const pid_t pid = 100 + static_cast<pid_t>(index);
    running_.insert(pid);
    max_running_ = std::max(max_running_, running_.size());
    started_.push_back(index);
    return pid;
  }

  pid_t Wait(int* wstatus) {
    if (events_.empty()) {
      errno = ECHILD;
      return -1;
    }
    const Event e = events_.front();
    events_.pop_front();
    if (e.pid < 0) {
      errno = e.error;
      return -1;
    }
    running_.erase(e.pid);
    *wstatus = e.wstatus;
    return e.pid;
  }

  std::vector<int> Run(size_t count, int parallel) {
    return RunChildProcesses(
        count, parallel, [this](size_t i) { return Start(i); }, [this](int* w) { return Wait(w); },
        [this](size_t i, int status) { ended_.emplace_back(i, status); });
  }

  std::deque<Event> events_;
  std::set<pid_t> running_;
  size_t max_running_ = 0;
  std::vector<size_t> started_;
  std::vector<std::pair<size_t, int>> ended_;
};

constexpr int Exited(int code) { return W_EXITCODE(code, 0); }
constexpr int Killed(int signal) { return W_EXITCODE(0, signal); }

TEST(RunChildProcesses, CollectsEachJobsStatusAtMostParallelAtATime) {
  FakeChildren children({{101, Exited(0)},
                         {100, Exited(2)},
                         {102, Killed(SIGKILL)},
                         {103, Exited(0)},
                         {104, Exited(1)}});
  const std::vector<int> status = children.Run(5, 2);
  EXPECT_EQ(status, (std::vector<int>{2, 0, 128 + SIGKILL, 0, 1}));
  EXPECT_EQ(children.max_running_, 2u);
  EXPECT_EQ(children.started_, (std::vector<size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(children.ended_.size(), 5u);
  EXPECT_EQ(children.ended_[0], (std::pair<size_t, int>{1, 0}));
  EXPECT_EQ(children.ended_[1], (std::pair<size_t, int>{0, 2}));
}

// A wait() that a signal interrupts is retried; the jobs still running are waited for.
TEST(RunChildProcesses, RetriesAWaitInterruptedBySignal) {
  FakeChildren children(
      {{-1, 0, EINTR}, {100, Exited(0)}, {-1, 0, EINTR}, {-1, 0, EINTR}, {101, Exited(3)}});
  EXPECT_EQ(children.Run(2, 2), (std::vector<int>{0, 3}));
  EXPECT_TRUE(children.running_.empty());
  EXPECT_TRUE(children.events_.empty());
}

// A pid that is none of the jobs' (e.g. a child the process had before) is not filed under
// any job, least of all job 0.
TEST(RunChildProcesses, IgnoresAPidThatIsNoneOfTheJobs) {
  FakeChildren children({{999, Exited(7)}, {101, Exited(0)}, {100, Exited(4)}});
  testing::internal::CaptureStderr();
  const std::vector<int> status = children.Run(2, 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, (std::vector<int>{4, 0}));
  EXPECT_NE(err.find("process 999 ended, which is none of the jobs"), std::string::npos) << err;
  EXPECT_EQ(children.ended_.size(), 2u);
}

// With no child left to wait for while jobs run, they are reported lost (-1), and the loop
// ends.
TEST(RunChildProcesses, JobsLostWhenNoChildIsLeft) {
  FakeChildren children({{100, Exited(0)}});
  testing::internal::CaptureStderr();
  const std::vector<int> status = children.Run(3, 3);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, (std::vector<int>{0, -1, -1}));
  EXPECT_NE(err.find("waiting for 2 running job(s) failed"), std::string::npos) << err;
  EXPECT_EQ(children.ended_.size(), 3u);
}

// A job that cannot be started ends at once with -1; the others run.
TEST(RunChildProcesses, AJobThatCannotStartEndsWithMinusOne) {
  FakeChildren children({{101, Exited(0)}});
  std::vector<std::pair<size_t, int>> ended;
  const std::vector<int> status = RunChildProcesses(
      2, 1, [&](size_t i) { return i == 0 ? pid_t(-1) : children.Start(i); },
      [&](int* w) { return children.Wait(w); }, [&](size_t i, int s) { ended.emplace_back(i, s); });
  EXPECT_EQ(status, (std::vector<int>{-1, 0}));
  EXPECT_EQ(ended, (std::vector<std::pair<size_t, int>>{{0, -1}, {1, 0}}));
}

}  // namespace
}  // namespace stereovo
