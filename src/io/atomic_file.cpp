#include "io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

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

// The temporary-name prefix of `target`: ".NAME.tmp", followed by "PID-RANDOM".
std::string TemporaryPrefix(const fs::path& target) {
  return "." + target.filename().string() + ".tmp";
}

fs::path TemporaryBeside(const fs::path& target) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device rd;
  return dir / (TemporaryPrefix(target) + std::to_string(::getpid()) + "-" + std::to_string(rd()));
}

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

void RemoveLiveTemporaries() noexcept {
  for (auto& slot : g_live)
    if (char* p = slot.load()) ::unlink(p);  // async-signal-safe
}

int RemoveStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = TemporaryPrefix(target);
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    // PID-RANDOM: stale when that process no longer exists (a live one, or a reused pid, is
    // left alone: kill(pid, 0) succeeds or fails with EPERM).
    char* endp = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &endp, 10);
    if (pid <= 0 || endp == nullptr || *endp != '-' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

void WriteFileAtomicWith(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write) {
  const fs::path target(path);
  RemoveStaleTemporaries(path);
  const fs::path tmp = TemporaryBeside(target);
  LiveTemporary live(tmp.string());
  try {
    write(tmp.string());
  } catch (...) {
    RemoveAndRethrow(tmp, path);
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot rename temporary file into place: " + ec.message());
  }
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

// ---------------------------------------------------------------- StagedFiles

struct StagedFiles::Entry {
  std::string target, tmp;
  std::unique_ptr<LiveTemporary> live;
};

StagedFiles::StagedFiles() = default;

StagedFiles::~StagedFiles() {
  for (const auto& e : entries_) {
    std::error_code ec;
    fs::remove(e.tmp, ec);  // uncommitted: nothing the user had changes
  }
}

void StagedFiles::StageWith(const std::string& path,
                            const std::function<void(const std::string&)>& write) {
  RemoveStaleTemporaries(path);
  Entry e{path, TemporaryBeside(fs::path(path)).string(), nullptr};
  e.live = std::make_unique<LiveTemporary>(e.tmp);
  try {
    write(e.tmp);
  } catch (...) {
    RemoveAndRethrow(e.tmp, path);
  }
  entries_.push_back(std::move(e));
}

void StagedFiles::Stage(const std::string& path, const std::string& content) {
  StageWith(path, [&](const std::string& tmp) { WriteText(path, tmp, content); });
}

void StagedFiles::Commit() {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    std::error_code ec;
    fs::rename(entries_[i].tmp, entries_[i].target, ec);
    if (ec) {
      // Renames in one folder do not allocate space; this is a permissions or vanished-folder
      // failure. What was renamed stays; the rest is removed by the destructor.
      entries_.erase(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(i));
      throw Error(entries_.front().target +
                  ": cannot rename temporary file into place: " + ec.message() + " (" +
                  std::to_string(i) + " of the set's files were already replaced)");
    }
  }
  entries_.clear();
}

}  // namespace roughvib::io
