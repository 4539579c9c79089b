#include "core/util/thread_attributes.h"

#include <pthread.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>

namespace stereovo {

void LowerCurrentThreadPriority(int increment) {
  const id_t tid = static_cast<id_t>(::gettid());
  errno = 0;
  const int current = ::getpriority(PRIO_PROCESS, tid);
  if (current == -1 && errno != 0) return;
  ::setpriority(PRIO_PROCESS, tid, current + increment);
}

void NameCurrentThread(const char* name) {
  char truncated[16] = {};
  for (int i = 0; i < 15 && name[i] != '\0'; ++i) truncated[i] = name[i];
  ::pthread_setname_np(::pthread_self(), truncated);
}

}  // namespace stereovo
