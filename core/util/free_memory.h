#pragma once

namespace stereovo {

// Hands the heap's free pages back to the system (glibc: malloc_trim). The binary keeps freed
// memory in the heap for speed (apps/main.cc); a phase that has just freed a large problem calls
// this so that the next one does not stack on top of its pages. Elsewhere it does nothing.
void ReturnFreeMemory();

}  // namespace stereovo
