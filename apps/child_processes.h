#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <vector>

namespace stereovo {

// The loop of `benchmark` that runs jobs as child processes, a few at a time. The process calls
// are passed in, so that the loop can be tested without processes.

// Starts job `index` as a child process: its pid, or -1 when it could not be started.
using StartChild = std::function<pid_t(size_t index)>;
// Waits for any child, as ::wait does: its pid and *wstatus, or -1 with errno set.
using WaitForChild = std::function<pid_t(int* wstatus)>;
// Job `index` has ended with exit status `status` (see RunChildProcesses).
using ChildEnded = std::function<void(size_t index, int status)>;

// Runs jobs 0 to count - 1, at most `parallel` at a time, in index order; returns each job's exit
// status: the child's, 128 + the signal that ended it, or -1 when it could not be started or
// was lost. A wait interrupted by a signal (EINTR) is retried; a pid that is none of the jobs'
// is reported on stderr and ignored; when no child is left to wait for (ECHILD, or another
// error) while jobs still run, those are lost and reported.
std::vector<int> RunChildProcesses(size_t count, int parallel, const StartChild& start,
                                   const WaitForChild& wait, const ChildEnded& ended);

}  // namespace stereovo
