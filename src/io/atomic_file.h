// Atomic output files: nothing the user had is lost when a write fails half-way.
#pragma once
#include <functional>
#include <string>

namespace roughvib::io {

// Writes `content` to `path` atomically: a temporary file in the same directory, flushed and
// renamed into place, so a failed write never leaves a half-written or clobbered output.
// Throws roughvib::Error naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// For writers that need a file name (HDF5): calls write(temporary_path), then renames the
// temporary into place. If write throws, the temporary is removed and the exception rethrown;
// `path` is untouched.
void WriteFileAtomicWith(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write);

}  // namespace roughvib::io
