// Importers: one reader per file format, chosen by content (magic bytes / structure), with the
// extension only as a tie-breaker. Each reader lives in formats/<name>.cpp and is listed in
// formats/registry.cpp.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/options.h"
#include "io/record.h"

namespace roughvib::io {

struct FormatReader {
  std::string name;                     // "csv", "tdms", ...
  std::vector<std::string> extensions;  // lower case, with dot: ".csv", ".tsv"
  RateUse rate_use;                     // what ImportOptions::rate_Hz does for this format
  // Returns a confidence 0..100 that `head` (the first bytes of the file, up to 4 KiB) is this
  // format; `extension` is lower case with the dot. 0 = certainly not.
  int (*sniff)(std::span<const std::uint8_t> head, std::string_view extension);
  // Reads the whole file. Throws roughvib::Error naming the file, byte offset or line, field
  // and value on any malformed input; never returns a half-read record silently.
  Record (*read)(const std::string& path, const ImportOptions& options);
  // Optional in-memory entry point (text readers; used by the fuzz targets): parses `data` as
  // the content of a file named `source`. nullptr when the reader only works on files.
  Record (*parse)(std::string_view data, const std::string& source,
                  const ImportOptions& options) = nullptr;
};

// Every reader, in the order they are tried.
const std::vector<FormatReader>& Formats();

// Checks `options` (ImportOptions::Validate), detects the format of `path` (or takes
// options.format) and reads it, then runs the checks every record gets (CheckRecord). Throws
// roughvib::Error for unreadable, unsupported or malformed files, naming the file and what was
// wrong.
Record ReadRecord(const std::string& path, const ImportOptions& options = {});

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
