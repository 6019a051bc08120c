#include "io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/errors.h"

namespace roughvib::io {

namespace {
std::filesystem::path TemporaryBeside(const std::filesystem::path& target) {
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::random_device rd;
  std::string name = ".";
  name.append(target.filename().string()).append(".tmp").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(rd()));
  return dir / name;
}
}  // namespace

void WriteFileAtomicWith(const std::string& path,
                         const std::function<void(const std::string& temporary_path)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = TemporaryBeside(target);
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

void WriteFileAtomic(const std::string& path, const std::string& content) {
  WriteFileAtomicWith(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(path + ": cannot create temporary file " + tmp + ": " + std::strerror(errno));
    f << content;
    f.flush();
    if (!f) throw Error(path + ": write failed (disk full?); the original file is untouched");
  });
}

}  // namespace roughvib::io
