// Atomic output files: nothing the user had is lost when a write fails half-way.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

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

// A set of outputs replaced together (`analyze`'s five files): each is written to its temporary
// first; Commit() renames them all into place only once every one was written, so a failure
// while writing (a full disk) leaves the whole previous set as it was. Uncommitted temporaries
// are removed by the destructor.
class StagedFiles {
 public:
  StagedFiles();
  ~StagedFiles();
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  void Stage(const std::string& path, const std::string& content);
  void StageWith(const std::string& path,
                 const std::function<void(const std::string& temporary_path)>& write);
  void Commit();

 private:
  struct Entry;
  std::vector<Entry> entries_;
};

// The cause of a failed write (errno `error`) in words: strerror's ("No space left on device"),
// and for EFBIG what it means here ("File too large (the file size limit, ulimit -f, was
// reached)").
std::string WriteFailureCause(int error);

// For a SIGINT / SIGTERM handler: unlinks every temporary this process has open (async-signal-
// safe: no allocation, no locks).
void RemoveLiveTemporaries() noexcept;

// Removes the temporaries of `path` left by processes that no longer run (a SIGKILL); every
// atomic write calls it first. Returns how many it removed.
int RemoveStaleTemporaries(const std::string& path);

}  // namespace roughvib::io
