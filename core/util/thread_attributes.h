#pragma once

namespace stereovo {

// Makes the calling thread yield the CPU to the process's other threads: its nice value is
// raised by `increment` (Linux keeps one per thread; threads it creates inherit it). Only a
// scheduling hint: results never depend on it, and a failure is ignored.
void LowerCurrentThreadPriority(int increment);

// Names the calling thread (at most 15 characters are kept) for top -H, perf and debuggers.
void NameCurrentThread(const char* name);

}  // namespace stereovo
