#include "apps/child_processes.h"

#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>

namespace stereovo {

namespace {

int ExitStatus(int wstatus) {
  return WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
}

}  // namespace

std::vector<int> RunChildProcesses(size_t count, int parallel, const StartChild& start,
                                   const WaitForChild& wait, const ChildEnded& ended) {
  std::vector<int> status(count, -1);
  std::map<pid_t, size_t> running;
  size_t next = 0;
  while (next < count || !running.empty()) {
    while (next < count && static_cast<int>(running.size()) < parallel) {
      const size_t index = next++;
      const pid_t pid = start(index);
      if (pid < 0) {
        ended(index, -1);
      } else {
        running[pid] = index;
      }
    }
    if (running.empty()) continue;
    int wstatus = 0;
    const pid_t done = wait(&wstatus);
    if (done < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      std::fprintf(stderr, "warning: waiting for %zu running job(s) failed: %s\n", running.size(),
                   std::strerror(error));
      for (const auto& [pid, index] : running) ended(index, -1);
      running.clear();
      continue;  // the jobs not started yet are started next
    }
    const auto it = running.find(done);
    if (it == running.end()) {
      std::fprintf(stderr, "warning: process %d ended, which is none of the jobs; ignored\n",
                   static_cast<int>(done));
      continue;
    }
    const size_t index = it->second;
    running.erase(it);
    status[index] = ExitStatus(wstatus);
    ended(index, status[index]);
  }
  return status;
}

}  // namespace stereovo
