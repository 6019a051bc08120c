// Importers: one reader per file format, chosen by content (magic bytes / structure), with the
// extension only as a tie-breaker. Each reader lives in formats/<name>.cpp, opens files as a
// RecordSource (source.h) and is listed in formats/registry.cpp.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/options.h"
#include "io/record.h"
#include "io/source.h"

namespace roughvib::io {

struct FormatReader {
  std::string name;                     // "csv", "tdms", ...
  std::vector<std::string> extensions;  // lower case, with dot: ".csv", ".tsv"
  RateUse rate_use;                     // what ImportOptions::rate_Hz does for this format
  // Returns a confidence 0..100 that `head` (the first bytes of the file, up to 4 KiB) is this
  // format; `extension` is lower case with the dot. 0 = certainly not.
  int (*sniff)(std::span<const std::uint8_t> head, std::string_view extension);
  // Opens the file: reads what the header needs (a source that streams reads no more; the others
  // read the whole record). `options` are valid (OpenRecord checked them). Throws roughvib::Error
  // naming the file, byte offset or line, field and value on any malformed input; never gives a
  // half-read record silently.
  std::unique_ptr<RecordSource> (*open)(const std::string& path, const ImportOptions& options);
  // Optional: a source over `data`, the content of a file named `name` (the fuzz targets and
  // tests); `data` must outlive the source. nullptr for readers whose libraries read files only
  // (MAT: libmatio, WAV: libsndfile, HDF5).
  std::unique_ptr<RecordSource> (*open_bytes)(std::string_view data, const std::string& name,
                                              const ImportOptions& options) = nullptr;
};

// Every reader, in the order they are tried.
const std::vector<FormatReader>& Formats();

// Where every record is made: checks `options` (ImportOptions::Validate, the only check of
// them), detects the format of `path` (or takes options.format) and opens it with that reader.
// Throws roughvib::Error for unreadable, unsupported or malformed files, naming the file and
// what was wrong.
std::unique_ptr<RecordSource> OpenRecord(const std::string& path,
                                         const ImportOptions& options = {});

// OpenRecord, read whole (RecordSource::ReadAll), then the checks every record gets
// (CheckRecord).
Record ReadRecord(const std::string& path, const ImportOptions& options = {});

// Why `path` cannot be read as a recording, in words, or nullopt when it is a regular file or
// does not exist (a missing file is the caller's message): "holds a NUL byte (...)", "is a FIFO,
// not a regular file", "is a character device, not a regular file", "is a block device, ...",
// "is a socket, ...", "is a folder, not a file". stat() only: a FIFO is never opened (its open
// blocks until a writer comes). OpenRecord and the campaign manifest ask it.
std::optional<std::string> NotARegularFile(const std::string& path);

// Name of the detected format, or throws roughvib::Error listing the supported formats.
std::string DetectFormat(const std::string& path);

// Checks shared by all importers: at least one channel, every channel has samples, finite
// t0_s, dt_s > 0 and finite samples (NaN/Inf is an error naming file, channel and sample index),
// and gauge clipping (>= kClipRun consecutive samples of a length channel at or beyond
// +-gauge.range_m) becomes a warning in record.warnings naming file, channel, sample index and
// value.
void CheckRecord(Record& record);
// The same, naming the file `shown_as` in messages: the path the user gave, where a roughvib
// record's source_file names the file it was once imported from.
void CheckRecord(Record& record, const std::string& shown_as);
inline constexpr std::size_t kClipRun = 8;

}  // namespace roughvib::io
