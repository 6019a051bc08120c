// Internal helpers shared by the binary importers (TDMS, MDF, MAT, WAV): bounds-checked byte
// access with a file name and byte offset in every error, endian conversion, text repair,
// record metadata from file properties and timestamps. Units: io/units.h.
#pragma once
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/internal/text.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "io/record.h"

namespace roughvib::io::binary {

// Random-access bytes: a file (pread, nothing kept in memory) or a caller's buffer (fuzzing).
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Copies `n` bytes at `offset` into `dst`. Throws roughvib::Error naming the source, offset
  // and `what` when fewer than `n` bytes are available.
  virtual void read(std::uint64_t offset, std::size_t n, void* dst,
                    std::string_view what) const = 0;
  const std::string& name() const { return name_; }

 protected:
  explicit ByteSource(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
};

// Throws roughvib::Error when the file cannot be opened.
std::unique_ptr<ByteSource> OpenFileSource(const std::string& path);
// `bytes` must outlive the source.
std::unique_ptr<ByteSource> MemorySource(std::span<const std::uint8_t> bytes, std::string name);
// Whole file into memory (small formats: MDF blocks are linked all over the file).
std::vector<std::uint8_t> ReadWholeFile(const std::string& path);

// "<name>: <message> at byte offset <offset>"
[[noreturn]] void Fail(const std::string& name, std::uint64_t offset, const std::string& message);

template <typename T>
T ByteSwap(T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// Loads a T stored with the given byte order from unaligned memory.
template <typename T>
T Load(const std::uint8_t* p, bool big_endian) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) v = ByteSwap(v);
  return v;
}

// Cursor over an in-memory block with bounds checks; offsets in errors are file offsets.
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> data, std::uint64_t file_offset, std::string name,
         bool big_endian)
      : data_(data), base_(file_offset), name_(std::move(name)), big_endian_(big_endian) {}
  template <typename T>
  T get(std::string_view what) {
    need(sizeof(T), what);
    T v = Load<T>(data_.data() + pos_, big_endian_);
    pos_ += sizeof(T);
    return v;
  }
  std::string bytes(std::size_t n, std::string_view what) {
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  void skip(std::size_t n, std::string_view what) {
    need(n, what);
    pos_ += n;
  }
  void need(std::size_t n, std::string_view what) const;
  std::uint64_t file_offset() const { return base_ + pos_; }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool big_endian() const { return big_endian_; }
  const std::string& name() const { return name_; }

 private:
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  std::uint64_t base_;
  std::string name_;
  bool big_endian_;
};

// Lower-case ASCII copy.
std::string Lower(std::string_view s);
using internal::SanitizeUtf8;  // io/internal/text.h

// Copies metadata that a file names with the record's own keys (io::MetadataKeys(), metadata.h)
// from a JSON object of properties into `record`, as stored (no MetadataRule check). Other keys are
// left alone; a key with the wrong JSON type is an error naming `where`, the key and the value.
void ApplyRecordMetadata(const nlohmann::json& properties, const std::string& where,
                         Record& record);

// Converts a seconds + 2^-64 fraction timestamp counted from 1904-01-01 UTC (LabVIEW, TDMS) to
// an ISO-8601 UTC string with microseconds.
std::string LabViewTimeToIso(std::int64_t seconds, std::uint64_t fraction);
// Unix time [s] with fraction to ISO-8601 UTC ("2015-12-09T16:40:54.000000Z").
std::string UnixTimeToIso(std::int64_t seconds, double fraction_s);

}  // namespace roughvib::io::binary
