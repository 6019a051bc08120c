#include "io/formats/binary_common.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <optional>

#include "common/text.h"
#include "io/format.h"
#include "io/metadata.h"

namespace roughvib::io::binary {

void Fail(const std::string& name, std::uint64_t offset, const std::string& message) {
  throw Error(name + ": " + message + " at byte offset " + std::to_string(offset));
}

void Cursor::need(std::size_t n, std::string_view what) const {
  if (n > data_.size() - pos_)
    Fail(name_, base_ + pos_,
         "truncated " + std::string(what) + ": needs " + std::to_string(n) + " bytes, " +
             std::to_string(data_.size() - pos_) + " left");
}

namespace {

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : ByteSource(path) {
    if (const auto why = NotARegularFile(path))  // before open: a FIFO's open blocks
      throw Error(PrintableText(path) + ": " + *why);
    // O_NONBLOCK: a FIFO put in its place since would not block the open either.
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd_ < 0) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw Error(path + ": not a regular file (it changed while being opened)");
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~FileSource() override { ::close(fd_); }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::size_t n, void* dst, std::string_view what) const override {
    if (offset > size_ || n > size_ - offset)
      Fail(name(), offset,
           "truncated " + std::string(what) + ": needs " + std::to_string(n) + " bytes, file has " +
               std::to_string(offset > size_ ? 0 : size_ - offset));
    auto* out = static_cast<char*>(dst);
    std::size_t done = 0;
    while (done < n) {
      ssize_t r = ::pread(fd_, out + done, n - done, static_cast<off_t>(offset + done));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0)
        Fail(name(), offset + done, "read error (" + std::string(std::strerror(errno)) + ")");
      done += static_cast<std::size_t>(r);
    }
  }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

class MemSource final : public ByteSource {
 public:
  MemSource(std::span<const std::uint8_t> b, std::string name)
      : ByteSource(std::move(name)), b_(b) {}
  std::uint64_t size() const override { return b_.size(); }
  void read(std::uint64_t offset, std::size_t n, void* dst, std::string_view what) const override {
    if (offset > b_.size() || n > b_.size() - offset)
      Fail(name(), offset,
           "truncated " + std::string(what) + ": needs " + std::to_string(n) + " bytes, file has " +
               std::to_string(offset > b_.size() ? 0 : b_.size() - offset));
    if (n) std::memcpy(dst, b_.data() + offset, n);
  }

 private:
  std::span<const std::uint8_t> b_;
};

}  // namespace

std::unique_ptr<ByteSource> OpenFileSource(const std::string& path) {
  return std::make_unique<FileSource>(path);
}

std::unique_ptr<ByteSource> MemorySource(std::span<const std::uint8_t> bytes, std::string name) {
  return std::make_unique<MemSource>(bytes, std::move(name));
}

std::vector<std::uint8_t> ReadWholeFile(const std::string& path) {
  FileSource f(path);
  std::vector<std::uint8_t> out(f.size());
  f.read(0, out.size(), out.data(), "file");
  return out;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

void ApplyRecordMetadata(const nlohmann::json& p, const std::string& where, Record& r) {
  if (!p.is_object()) return;
  auto num = [&](const char* key, std::optional<double>& dst) {
    auto it = p.find(key);
    if (it == p.end()) return;
    if (!it->is_number())
      throw Error(where + ": property " + key + " = " + it->dump() + " is not a number");
    dst = it->get<double>();
  };
  auto str = [&](const char* key, std::string& dst) {
    auto it = p.find(key);
    if (it == p.end()) return;
    if (!it->is_string())
      throw Error(where + ": property " + key + " = " + it->dump() + " is not a string");
    dst = it->get<std::string>();
  };
  for (const MetadataKey& k : MetadataKeys()) {
    if (k.number)
      num(std::string(k.key).c_str(), *k.number(r));
    else
      str(std::string(k.key).c_str(), *k.text(r));
  }
}

std::string UnixTimeToIso(std::int64_t seconds, double fraction_s) {
  // Civil-from-days (H. Hinnant's algorithm), valid for the proleptic Gregorian calendar.
  std::int64_t days = seconds >= 0 ? seconds / 86400 : -((-seconds + 86399) / 86400);
  std::int64_t sod = seconds - days * 86400;
  std::int64_t z = days + 719468;
  std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  std::int64_t doe = z - era * 146097;
  std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  std::int64_t y = yoe + era * 400;
  std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  std::int64_t mp = (5 * doy + 2) / 153;
  std::int64_t d = doy - (153 * mp + 2) / 5 + 1;
  std::int64_t m = mp < 10 ? mp + 3 : mp - 9;
  if (m <= 2) ++y;
  auto us = static_cast<long long>(fraction_s * 1e6);
  if (us > 999999) us = 999999;
  if (us < 0) us = 0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lldT%02lld:%02lld:%02lld.%06lldZ",
                static_cast<long long>(y), static_cast<long long>(m), static_cast<long long>(d),
                static_cast<long long>(sod / 3600), static_cast<long long>(sod / 60 % 60),
                static_cast<long long>(sod % 60), us);
  return buf;
}

std::string LabViewTimeToIso(std::int64_t seconds, std::uint64_t fraction) {
  constexpr std::int64_t kLabViewToUnix = 2082844800;  // 1904-01-01 -> 1970-01-01 [s]
  return UnixTimeToIso(seconds - kLabViewToUnix,
                       static_cast<double>(fraction) / 18446744073709551616.0);
}

}  // namespace roughvib::io::binary
