#pragma once

namespace stereovo {

// Makes the calling thread yield the CPU to the process's other threads: its nice value is
// raised by `increment` (Linux keeps one per thread; threads it creates inherit it). Only a
// scheduling hint: results never depend on it, and a failure is ignored.
void LowerCurrentThreadPriority(int increment);

}  // namespace stereovo
