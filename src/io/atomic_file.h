// Atomic output files: nothing the user had is lost when a write fails half-way, and a set of
// outputs (analyze's folder) is replaced as one set.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace roughvib::io {

// ---------------------------------------------------------------- output locations
// One check for every command that writes (issue 34): the message names the path, the cause and
// the fix, and is a roughvib::Error (exit 2), never a std::filesystem::filesystem_error.
//
// Makes `dir` a folder outputs can be written into: creates it and its missing parents. Throws
// when it cannot be: a component is a regular file ("-o somefile/out"), a dangling symlink, on a
// read-only file system, or not writable by this user.
void EnsureOutputFolder(const std::string& dir);

// The folder of the output file `path` exists and is writable, and `path` is not a folder.
// Throws as EnsureOutputFolder (and "folder ... does not exist: create it" for a missing one:
// a file's folders are not created, a typo would be). Every atomic write calls it first.
void CheckOutputFile(const std::string& path);

// ---------------------------------------------------------------- single files
// Writes `content` to `path` atomically: a temporary file in the same directory, written, fsynced
// and renamed into place (the folder fsynced after), so a failed write or a power cut never
// leaves a half-written, empty or clobbered output. Throws roughvib::Error naming the path.
void WriteFileAtomic(const std::string& path, const std::string& content);

// For writers that need a file name (HDF5): calls write(temporary_path), then fsyncs and renames
// the temporary into place. If write throws, the temporary is removed and the exception
// rethrown; `path` is untouched.
void WriteFileAtomicWith(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write);

// ---------------------------------------------------------------- a folder as one set
// Layout (issue 34, choice (b)): the output folder X stays a plain folder; a new generation is
// built in a staging folder beside it, PARENT/.X.stage-PID-RANDOM (same file system), each file
// fsynced, every other entry of X (cache/, a note the user put there) carried over as hard links
// (copied where the file system has none), the staging folder fsynced; then ONE name is switched:
// renameat2(RENAME_EXCHANGE) swaps X and the staging folder in one step (Linux; where the file
// system cannot, X is renamed to .X.prev-PID-RANDOM and the staging folder to X, with signals
// blocked between the two). The previous generation, now at the staging name, is removed after
// anything that appeared in X during the switch was moved over. X/summary.json stays a path
// that works; readers that had a file open keep the old one. A generation left by a dead process
// (SIGKILL, power cut) is cleaned up by the next StagedFolder: a .prev- folder with no X becomes
// X again (the previous set, whole); otherwise what X lacks is moved into it and the rest removed.
// The parent folder must be writable. Use under an OutputFolderLock: one writer at a time.
class StagedFolder {
 public:
  // `target`: the output folder (created if absent; a symlink to a folder is followed: the
  // generation is switched where it points). `names`: the set's files, the ones replaced (every
  // other entry of the folder is carried over). Cleans up generations left by dead processes.
  StagedFolder(const std::string& target, std::vector<std::string> names);
  ~StagedFolder();  // not committed: the staging folder is removed, the target untouched
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  // Writes the file `name` (no folders) of the new set; errors name target/name.
  void Stage(const std::string& name, const std::string& content);
  void StageWith(const std::string& name,
                 const std::function<void(const std::string& staging_path)>& write);
  // Carries the other entries over, fsyncs, switches, removes the previous generation.
  void Commit();

 private:
  std::string shown_, target_, staging_;  // shown_: the name the user gave, for messages
  std::vector<std::string> names_;
  bool committed_ = false;
};

// The cause of a failed write (errno `error`) in words: strerror's ("No space left on device"),
// and for EFBIG what it means here ("File too large (the file size limit, ulimit -f, was
// reached)").
std::string WriteFailureCause(int error);

// An exclusive lock on the output folder `dir` (flock on PARENT/.X.lock beside it, which holds
// the owner's pid; the file stays, the lock goes with the process), held for a whole run so two
// runs into one folder cannot mix their files or caches. Refuses at once with a message naming
// the other run's pid when it is held. `dir` is resolved as StagedFolder resolves it.
class OutputFolderLock {
 public:
  explicit OutputFolderLock(const std::string& dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

// ---------------------------------------------------------------- signals
// For a SIGINT / SIGTERM handler (async-signal-safe: no allocation, no locks): unlinks every
// temporary this process has open, and a StagedFolder's staging folder if it was not switched.
void RemoveLiveTemporaries() noexcept;

// For the handler, first: true while a StagedFolder switches its one name (a few system calls);
// the signal is then raised again as soon as the switch is done, so its message is true.
bool DeferSignalDuringSwitch(int sig) noexcept;

// For the handler's message: the folder whose new set this process switched into place, or
// nullptr while none was (outputs unchanged). Async-signal-safe.
const char* CommittedOutputFolder() noexcept;

// Removes the temporaries of `path` left by processes that no longer run (a SIGKILL); every
// atomic write calls it first. Returns how many it removed.
int RemoveStaleTemporaries(const std::string& path);

}  // namespace roughvib::io
