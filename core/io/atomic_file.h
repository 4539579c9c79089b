#pragma once

#include <string>

namespace stereovo {

// Writes `content` to a temporary file beside `path`, flushes it, then renames it into place,
// so that a reader never sees a half-written file. Throws InputError naming `path` on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Throws InputError naming `path` when a file cannot be created there (checked before a long
// run starts, so that a typo in --output fails at once).
void CheckWritable(const std::string& path);

// Creates folder `dir` and its parents (nothing when it exists). Throws InputError naming `dir`.
void CreateFolders(const std::string& dir);

}  // namespace stereovo
