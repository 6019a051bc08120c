#include "io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>
#include <thread>

#include "common/errors.h"

namespace roughvib::io {

namespace {

namespace fs = std::filesystem;

// The temporaries this process has open, for RemoveLiveTemporaries() (a signal handler): fixed
// slots of malloc'd paths, claimed and released with atomic exchanges, read by the handler
// without locks or allocation. More concurrent temporaries than slots are simply not tracked
// (a SIGKILL leaves them too; the next run removes them, RemoveStaleTemporaries).
std::array<std::atomic<char*>, 64> g_live{};

struct LiveTemporary {
  int slot = -1;
  explicit LiveTemporary(const std::string& path) {
    char* copy = ::strdup(path.c_str());
    if (!copy) return;
    for (int i = 0; i < static_cast<int>(g_live.size()); ++i) {
      char* expected = nullptr;
      if (g_live[i].compare_exchange_strong(expected, copy)) {
        slot = i;
        return;
      }
    }
    std::free(copy);
  }
  ~LiveTemporary() {
    if (slot >= 0) std::free(g_live[slot].exchange(nullptr));
  }
  LiveTemporary(const LiveTemporary&) = delete;
  LiveTemporary& operator=(const LiveTemporary&) = delete;
};

// The StagedFolder being committed, for the signal handler: its state and two fixed buffers
// (written before the state says they are valid). kStaging: the staging folder holds a partial
// or complete new set, the target the old one (a signal claims it, kAborting, and removes it:
// outputs unchanged). kSwitching: the one switch is under way (a signal is deferred until it is
// done). kSwitched: the new set is in place (a signal leaves the previous generation for the
// next run to remove: new outputs complete).
enum SetState : int { kIdle, kStaging, kAborting, kSwitching, kSwitched };
std::atomic<int> g_set_state{kIdle};
char g_set_staging[PATH_MAX];
char g_set_target[PATH_MAX];

void CopyToBuffer(char (&buffer)[PATH_MAX], const std::string& s) {
  const std::size_t n = std::min(s.size(), sizeof buffer - 1);
  std::memcpy(buffer, s.data(), n);
  buffer[n] = '\0';
}

// Removes the tree `name` under `dirfd` with system calls only (unlinkat, openat, getdents64,
// close): async-signal-safe, no allocation; at most 8 levels deep (a staging folder has 2).
void RemoveTreeSignalSafe(int dirfd, const char* name, int depth) noexcept {
  if (::unlinkat(dirfd, name, 0) == 0 || errno == ENOENT) return;
  if (depth >= 8) return;
  const int fd = ::openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[2048];
  // Entries removed while listing may shift the listing: list again until a pass is empty.
  for (int pass = 0; pass < 4; ++pass) {
    bool any = false;
    ::lseek(fd, 0, SEEK_SET);
    for (ssize_t n; (n = ::getdents64(fd, buf, sizeof buf)) > 0;)
      for (ssize_t off = 0; off < n;) {
        const auto* d = reinterpret_cast<const struct dirent64*>(buf + off);
        off += d->d_reclen;
        const char* e = d->d_name;
        if (e[0] == '.' && (e[1] == '\0' || (e[1] == '.' && e[2] == '\0'))) continue;
        any = true;
        RemoveTreeSignalSafe(fd, e, depth + 1);
      }
    if (!any) break;
  }
  ::close(fd);
  ::unlinkat(dirfd, name, AT_REMOVEDIR);
}

// The temporary-name prefix of `target`: ".NAME.tmp", followed by "PID-RANDOM".
std::string TemporaryPrefix(const fs::path& target) {
  return "." + target.filename().string() + ".tmp";
}

std::string PidRandom() {
  std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(rd());
}

fs::path ParentOf(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

fs::path TemporaryBeside(const fs::path& target) {
  return ParentOf(target) / (TemporaryPrefix(target) + PidRandom());
}

// The pid of a "PID-RANDOM" tail, 0 when it is not one.
long PidOfTail(const char* tail) {
  char* endp = nullptr;
  const long pid = std::strtol(tail, &endp, 10);
  return pid > 0 && endp != nullptr && *endp == '-' ? pid : 0;
}

// A process that no longer exists (a live one, or a reused pid, is left alone: kill(pid, 0)
// succeeds or fails with EPERM).
bool Dead(long pid) {
  return pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// fsync of a file or folder, so that a rename after it never exposes an empty or partial file
// after a power cut. Folders on file systems that cannot sync them (EINVAL) are accepted.
void Sync(const std::string& path, bool folder, const std::string& shown) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (folder ? O_DIRECTORY : 0));
  if (fd < 0) throw Error(shown + ": cannot open to sync it to disk: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && !(folder && (err == EINVAL || err == EROFS)))
    throw Error(shown + ": writing to disk failed (fsync: " + std::strerror(err) +
                "; disk full or failing?); the original is untouched");
}

}  // namespace

void RemoveLiveTemporaries() noexcept {
  for (auto& slot : g_live)
    if (char* p = slot.load()) ::unlink(p);  // async-signal-safe
  int s = kStaging;
  if (g_set_state.compare_exchange_strong(s, kAborting))
    RemoveTreeSignalSafe(AT_FDCWD, g_set_staging, 0);
}

const char* CommittedOutputFolder() noexcept {
  return g_set_state.load() == kSwitched ? g_set_target : nullptr;
}

int RemoveStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const std::string prefix = TemporaryPrefix(target);
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(ParentOf(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = PidOfTail(name.c_str() + prefix.size());
    if (pid == 0 || !Dead(pid)) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

// ---------------------------------------------------------------- output locations

namespace {

// Why nothing can be written under `path` (every component should be a folder): a component
// that is a regular file, a dangling symlink or a symlink loop, as a sentence naming it and
// the fix; "" when none is. *all_exist: every component exists.
std::string BlockedComponent(const fs::path& path, bool* all_exist) {
  fs::path p;
  *all_exist = true;
  for (const fs::path& part : path) {
    p /= part;
    struct stat ls {};
    if (::lstat(p.c_str(), &ls) != 0) {
      *all_exist = false;  // the rest is to be created
      return "";
    }
    struct stat st {};
    if (S_ISLNK(ls.st_mode) && ::stat(p.c_str(), &st) != 0) {
      std::error_code ec;
      const std::string to = fs::read_symlink(p, ec).string();
      if (errno == ELOOP) return p.string() + " is a symlink loop: remove or fix the link";
      return p.string() + " is a symlink to " + to +
             ", which does not exist (a dangling symlink): create " + to +
             ", remove the link, or choose another output path";
    }
    if (!S_ISLNK(ls.st_mode)) st = ls;
    if (!S_ISDIR(st.st_mode))
      return p.string() + " is a file, not a folder: remove or rename it, or choose another " +
             "output path";
  }
  return "";
}

// Throws when the existing folder `folder` cannot be written into; `what` begins the message.
void CheckWritable(const std::string& what, const std::string& folder) {
  if (::access(folder.c_str(), W_OK | X_OK) == 0) return;
  const int err = errno;
  if (err == EROFS)
    throw Error(what + ": " + folder +
                " is on a read-only file system: write to a folder on a writable disk (choose "
                "another output path)");
  if (err == EACCES || err == EPERM)
    throw Error(what + ": no permission to write in " + folder +
                ": choose a folder you can write to, or change its permissions");
  throw Error(what + ": cannot write in " + folder + ": " + std::strerror(err));
}

}  // namespace

void EnsureOutputFolder(const std::string& dir) {
  const std::string what = "cannot write outputs into " + dir;
  bool all_exist = false;
  if (const std::string why = BlockedComponent(dir, &all_exist); !why.empty())
    throw Error(what + ": " + why);
  if (all_exist) return CheckWritable(what, dir);
  // The deepest existing folder must be writable to create the rest.
  fs::path deepest = fs::path(dir).parent_path();
  std::error_code ec;
  while (!deepest.empty() && !fs::exists(deepest, ec)) deepest = deepest.parent_path();
  CheckWritable(what, deepest.empty() ? "." : deepest.string());
  fs::create_directories(dir, ec);
  if (ec) throw Error(what + ": cannot create the folder: " + ec.message());
}

void CheckOutputFile(const std::string& path) {
  const std::string what = "cannot write " + path;
  const std::string parent = ParentOf(fs::path(path)).string();
  bool all_exist = false;
  if (const std::string why = BlockedComponent(parent, &all_exist); !why.empty())
    throw Error(what + ": " + why);
  if (!all_exist)
    throw Error(what + ": the folder " + parent + " does not exist: create it first (mkdir -p " +
                parent + ") or give a path in an existing folder");
  CheckWritable(what, parent);
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(what + ": it is a folder: give a file name (e.g. " +
                (fs::path(path) / "out").string() + "...)");
}

// ---------------------------------------------------------------- single files

namespace {
// Inside a catch block: removes the temporary and rethrows; a roughvib::Error whose message
// names the temporary (a writer only knows the name it writes to) is thrown again naming the
// file the user asked for, so "out.h5: cannot write: No space left on device", not
// ".out.h5.tmp...".
[[noreturn]] void RemoveAndRethrow(const fs::path& tmp, const std::string& target) {
  std::error_code ec;
  fs::remove(tmp, ec);
  try {
    throw;
  } catch (const Error& e) {
    std::string m = e.what();
    const std::string t = tmp.string();
    if (m.find(t) == std::string::npos) throw;
    for (std::size_t p = m.find(t); p != std::string::npos; p = m.find(t, p + target.size()))
      m.replace(p, t.size(), target);
    throw Error(m + "; the original file is untouched");
  }
}

}  // namespace

void WriteFileAtomicWith(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write) {
  const fs::path target(path);
  CheckOutputFile(path);
  RemoveStaleTemporaries(path);
  const fs::path tmp = TemporaryBeside(target);
  LiveTemporary live(tmp.string());
  try {
    write(tmp.string());
    Sync(tmp.string(), false, path);
  } catch (...) {
    RemoveAndRethrow(tmp, path);
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot rename temporary file into place: " + ec.message());
  }
  Sync(ParentOf(target).string(), true, path);
}

std::string WriteFailureCause(int error) {
  if (error == EFBIG)
    return std::string(std::strerror(error)) + " (the file size limit, ulimit -f, was reached)";
  return std::strerror(error);
}

namespace {
// write(2) directly, for its errno: a stream's failure does not say whether the disk was full.
void WriteText(const std::string& path, const std::string& tmp, const std::string& content) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    throw Error(path + ": cannot create temporary file " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < content.size() && error == 0) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0)
      error = w < 0 ? errno : EIO;
    else
      done += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error)
    throw Error(path + ": cannot write: " + WriteFailureCause(error) + " (after " +
                std::to_string(done) + " of " + std::to_string(content.size()) +
                " bytes); the original file is untouched");
}
}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content) {
  WriteFileAtomicWith(path, [&](const std::string& tmp) { WriteText(path, tmp, content); });
}

// ---------------------------------------------------------------- a folder as one set

namespace {

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads g_set_state");
std::atomic<int> g_deferred_signal{0};

constexpr const char* kStage = ".stage-";
constexpr const char* kPrev = ".prev-";

// PARENT/.X.stage-PID-RANDOM or PARENT/.X.prev-PID-RANDOM beside the folder X.
fs::path GenerationBeside(const fs::path& target, const char* kind) {
  return ParentOf(target) / ("." + target.filename().string() + kind + PidRandom());
}

// The folder the set is switched in: `dir` absolute with symlinks resolved (a link given as -o
// is followed, so the folder it points to gets the new set and the link stays).
fs::path Resolved(const std::string& dir) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(dir), ec);
  if (ec) p = fs::absolute(dir);
  return p.filename().empty() ? p.parent_path() : p;  // "out/" -> "out"
}

bool IsTemporaryOf(const std::string& name, const std::set<std::string>& set) {
  for (const std::string& s : set)
    if (name.rfind("." + s + ".tmp", 0) == 0) return true;
  return false;
}

std::vector<fs::path> Entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    out.push_back(it->path());
  return out;
}

// Hard links (copies where the file system has none) of every entry of `from` but the set's
// files and their temporaries, into `to`: folders recreated, symlinks copied as links. Cache
// entries are replaced by rename, never rewritten in place, so sharing their inodes is safe.
void CarryOver(const fs::path& from, const fs::path& to, const std::set<std::string>& set,
               const std::string& shown) {
  const auto opts = fs::copy_options::recursive | fs::copy_options::copy_symlinks;
  for (const fs::path& e : Entries(from)) {
    const std::string name = e.filename().string();
    if (set.count(name) || IsTemporaryOf(name, set)) continue;
    std::error_code ec, rm;
    fs::copy(e, to / name, opts | fs::copy_options::create_hard_links, ec);
    if (ec) {
      fs::remove_all(to / name, rm);
      ec.clear();
      fs::copy(e, to / name, opts, ec);
    }
    if (ec)
      throw Error(shown + ": cannot carry " + name + " over into the new set (" + ec.message() +
                  "); the previous set is untouched");
  }
}

// fsync of `dir` and every folder below it (a carried-over cache/).
void SyncTree(const fs::path& dir, const std::string& shown) {
  Sync(dir.string(), true, shown);
  for (const fs::path& e : Entries(dir)) {
    std::error_code ec;
    if (fs::is_directory(fs::symlink_status(e, ec))) SyncTree(e, shown);
  }
}

// Moves into `to` every entry of `from` that `to` lacks, folder by folder (a note written into
// X while the switch happened), but the top-level names in `set` (the other set's files).
void Rescue(const fs::path& from, const fs::path& to, const std::set<std::string>& set) {
  for (const fs::path& e : Entries(from)) {
    const std::string name = e.filename().string();
    if (set.count(name) || IsTemporaryOf(name, set)) continue;
    std::error_code ec;
    const fs::file_status there = fs::symlink_status(to / name, ec);
    if (!fs::exists(there))
      fs::rename(e, to / name, ec);
    else if (fs::is_directory(there) && fs::is_directory(fs::symlink_status(e, ec)))
      Rescue(e, to / name, {});
  }
}

// A generation no process will switch any more: what `target` lacks is moved into it, the rest
// removed. A .prev- generation with no target (a SIGKILL between the fallback's two renames)
// becomes the target again: the previous set, whole.
void Retire(const fs::path& old, const fs::path& target, const std::set<std::string>& set) {
  std::error_code ec;
  const bool prev = old.filename().string().find(kPrev) != std::string::npos;
  if (prev && !fs::exists(fs::symlink_status(target, ec))) {
    fs::rename(old, target, ec);
    if (!ec) return;
  }
  if (fs::is_directory(target, ec)) Rescue(old, target, set);
  fs::remove_all(old, ec);
}

void RetireDeadGenerations(const fs::path& target, const std::set<std::string>& set) {
  const std::string base = "." + target.filename().string();
  for (const fs::path& e : Entries(ParentOf(target))) {
    const std::string name = e.filename().string();
    for (const char* kind : {kStage, kPrev}) {
      const std::string prefix = base + kind;
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      const long pid = PidOfTail(name.c_str() + prefix.size());
      if (pid != 0 && Dead(pid)) Retire(e, target, set);
    }
  }
}

// TEST ONLY (tests/report/output_commit_test.py): ROUGHVIB_TEST_COMMIT_DELAY_MS = "B" or "B,A"
// makes StagedFolder::Commit sleep B ms once the new set is complete and synced, before the
// switch, and A ms after it, so that a test can deliver a signal at either point. Read here
// only; unset (no delay) in normal use.
std::pair<int, int> TestCommitDelays() {
  const char* v = std::getenv("ROUGHVIB_TEST_COMMIT_DELAY_MS");
  if (!v) return {0, 0};
  int before = 0, after = 0;
  std::sscanf(v, "%d,%d", &before, &after);
  return {std::max(before, 0), std::max(after, 0)};
}

void SleepMs(int ms) {
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

}  // namespace

bool DeferSignalDuringSwitch(int sig) noexcept {
  if (g_set_state.load() != kSwitching) return false;
  g_deferred_signal.store(sig);
  return true;
}

StagedFolder::StagedFolder(const std::string& target, std::vector<std::string> names)
    : shown_(target), names_(std::move(names)) {
  EnsureOutputFolder(target);
  const fs::path t = Resolved(target);
  target_ = t.string();
  CheckWritable("cannot write outputs into " + target +
                    " (the new set is built beside it, then switched into place in one step)",
                ParentOf(t).string());
  RetireDeadGenerations(t, {names_.begin(), names_.end()});
  const fs::path s = GenerationBeside(t, kStage);
  std::error_code ec;
  fs::create_directory(s, ec);
  if (ec)
    throw Error(target + ": cannot create the staging folder " + s.string() + ": " + ec.message());
  staging_ = s.string();
  CopyToBuffer(g_set_staging, staging_);
  CopyToBuffer(g_set_target, shown_);
  g_set_state.store(kStaging);
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  int s = kStaging;
  if (g_set_state.compare_exchange_strong(s, kIdle)) {
    std::error_code ec;
    fs::remove_all(staging_, ec);  // nothing the user had changes
  }
}

void StagedFolder::StageWith(const std::string& name,
                             const std::function<void(const std::string&)>& write) {
  const std::string shown = (fs::path(shown_) / name).string();
  if (std::find(names_.begin(), names_.end(), name) == names_.end())
    throw Error(shown + ": not one of the set's files (a program error)");
  const std::string path = (fs::path(staging_) / name).string();
  try {
    write(path);
    Sync(path, false, shown);
  } catch (...) {
    RemoveAndRethrow(path, shown);
  }
}

void StagedFolder::Stage(const std::string& name, const std::string& content) {
  const std::string shown = (fs::path(shown_) / name).string();
  StageWith(name, [&](const std::string& path) { WriteText(shown, path, content); });
}

namespace {

// The one switch: exchange `staging` and `target` (or rename staging to a target that does not
// exist). Where the file system has no exchange, target is renamed aside to a .prev- folder and
// staging into its place. Returns where the previous generation now is ("" when there was
// none), or throws with the previous set untouched. The signal handler defers a signal while
// the state is kSwitching (DeferSignalDuringSwitch); if it claimed the staging folder first
// (kAborting), this thread waits to be ended by it.
std::string SwitchGeneration(const std::string& staging, const std::string& target, bool had,
                             const std::string& shown) {
  int s = kStaging;
  if (!g_set_state.compare_exchange_strong(s, kSwitching))
    for (;;) ::pause();  // the handler is removing the staging folder and ends the process
  std::string previous = had ? staging : "";
  int rc = had ? ::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE)
               : ::rename(staging.c_str(), target.c_str());
  int err = errno;
  if (had && rc != 0 && (err == EINVAL || err == ENOSYS || err == ENOTSUP)) {
    previous = GenerationBeside(fs::path(target), kPrev).string();
    rc = ::rename(target.c_str(), previous.c_str());
    if (rc != 0) {
      err = errno;
    } else if (::rename(staging.c_str(), target.c_str()) != 0) {
      err = errno;
      ::rename(previous.c_str(), target.c_str());  // back: the previous set in place
      rc = -1;
    }
  }
  g_set_state.store(rc == 0 ? kSwitched : kStaging);
  if (const int sig = g_deferred_signal.exchange(0)) ::raise(sig);  // its message is true now
  if (rc != 0)
    throw Error(shown + ": cannot switch the new set into place (" + std::strerror(err) +
                "); the previous set is untouched");
  return previous;
}

}  // namespace

void StagedFolder::Commit() {
  const std::set<std::string> set(names_.begin(), names_.end());
  std::error_code ec;
  const bool had = fs::is_directory(fs::symlink_status(target_, ec));
  if (had) {
    CarryOver(target_, staging_, set, shown_);
    fs::permissions(staging_, fs::status(target_, ec).permissions(), ec);
  }
  SyncTree(staging_, shown_);
  const auto [before_ms, after_ms] = TestCommitDelays();
  SleepMs(before_ms);
  const std::string previous = SwitchGeneration(staging_, target_, had, shown_);
  committed_ = true;
  // The switch is durable once the parent folder is synced; a failure here cannot be undone
  // and leaves a consistent set either way (old or new after a power cut), so it is not fatal.
  try {
    Sync(ParentOf(fs::path(target_)).string(), true, shown_);
  } catch (const Error&) {
  }
  SleepMs(after_ms);
  if (!previous.empty()) Retire(previous, target_, set);
}

// ---------------------------------------------------------------- the lock

OutputFolderLock::OutputFolderLock(const std::string& dir) {
  const fs::path target = Resolved(dir);
  const fs::path lock = ParentOf(target) / ("." + target.filename().string() + ".lock");
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    CheckWritable("cannot write outputs into " + dir + " (its lock file " + lock.string() +
                      " goes beside it)",
                  ParentOf(target).string());
    throw Error(dir + ": cannot create its lock file " + lock.string() + ": " + std::strerror(err));
  }
  // Held: the holder's pid, read from the file. The holder writes it just after taking the lock
  // and clears it before letting go (a SIGKILLed holder's pid is dead), so an empty or dead pid
  // is a moment between two runs: try again for up to 2 s.
  std::string who;
  for (int attempt = 0; attempt < 200; ++attempt) {
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) {
      const std::string me = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
      }  // the pid is for the other run's message only
      return;
    }
    if (errno != EWOULDBLOCK) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      throw Error(dir + ": cannot lock " + lock.string() + ": " + std::strerror(err));
    }
    char pid[32] = {};
    if (::pread(fd_, pid, sizeof pid - 1, 0) > 0 && std::atol(pid) > 0 && !Dead(std::atol(pid))) {
      who = std::to_string(std::atol(pid));
      break;
    }
    SleepMs(10);
  }
  ::close(fd_);
  fd_ = -1;
  throw Error(dir + ": another roughvib run (pid " + (who.empty() ? "unknown" : who) +
              ") is writing this output folder (lock " + lock.string() +
              "); wait for it to end, or give another -o");
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ < 0) return;
  if (::ftruncate(fd_, 0) != 0) {
  }              // no pid: the next run does not name a finished one
  ::close(fd_);  // releases the flock
}

}  // namespace roughvib::io
