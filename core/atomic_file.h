#pragma once
// Writes files so that a reader never sees a half-written one: the content goes to a temporary
// file beside the target, which is renamed over the target only once it is complete.
#include <functional>
#include <ostream>
#include <string>

namespace kitchenmap {

// Calls `write` with a stream on a temporary file next to `path`, then renames it to `path`.
// On any failure (including an exception from `write`) the temporary file is removed, `path`
// is left as it was, and the error propagates (OutputError for I/O problems).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Creates `dir` (and its parents) if needed; OutputError when that is impossible.
void ensureDirectory(const std::string& dir);

}  // namespace kitchenmap
