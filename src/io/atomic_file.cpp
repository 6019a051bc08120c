#include "io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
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
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot rename temporary file into place: " + ec.message());
  }
}

namespace {
void WriteText(const std::string& path, const std::string& tmp, const std::string& content) {
  std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
  if (!f) throw Error(path + ": cannot create temporary file " + tmp + ": " + std::strerror(errno));
  f << content;
  f.flush();
  if (!f) throw Error(path + ": write failed (disk full?); the original file is untouched");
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
    std::error_code ec;
    fs::remove(e.tmp, ec);
    throw;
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
