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

#include "io/record.h"

namespace roughvib::io {

struct ImportOptions {
  // CSV/LVM text: decimal comma ("1,5") instead of point; only when the user says so.
  bool decimal_comma = false;
  // Resample a non-uniform explicit time column onto a uniform grid (linear interpolation)
  // instead of rejecting it; recorded in the record's attributes.
  bool resample = false;
  // An explicit time column (CSV/LVM/UFF abscissa, MDF master, MAT time vector, TDMS timestamp
  // channel) is a uniform time base when it increases and no time lies further than
  // max_time_jitter * dt (plus half its printed resolution) from the least-squares grid
  // t0 + i dt; the largest deviation is kept as `time_jitter_max_s`. 0.25: half the signature of
  // one missing sample (io/internal/timebase.h). Beyond it: an error, or --resample.
  double max_time_jitter = 0.25;
  // WAV and other audio containers: physical units per full-scale (samples are [-1, 1)).
  std::optional<double> calibration;  // e.g. 50e-6 m per full scale
  std::string calibration_unit;       // SI unit after calibration, e.g. "m"
  // Sample rate [Hz] for files that store samples without a time base (MAT files without a time
  // vector or fs/dt variable, TDMS channels without wf_increment). When set it overrides what the
  // file says (the record notes the override in its attributes). Must be > 0.
  std::optional<double> sample_rate_Hz;
  // Force a format instead of detecting it ("csv", "tdms", ...); empty = detect.
  std::string format;
  // CSV without a time column and without a `# rate_Hz:` / `# dt_s:` line: the sample rate [Hz].
  std::optional<double> rate_Hz;
  // CSV without a heading row: the column names (--names, campaign key "names"), one per column,
  // read like headings ("gap [um]" gives the unit). Empty = col1..colN.
  std::vector<std::string> column_names;
};

struct FormatReader {
  std::string name;                     // "csv", "tdms", ...
  std::vector<std::string> extensions;  // lower case, with dot: ".csv", ".tsv"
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

// Detects the format of `path` (or takes options.format) and reads it, then runs the checks
// every record gets (CheckRecord). Throws roughvib::Error for unreadable, unsupported or
// malformed files, naming the file and what was wrong.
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
