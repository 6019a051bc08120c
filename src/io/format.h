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
  // Relative tolerance on the spacing of an explicit time column: |dt_k - dt| <= tol * dt.
  double time_tolerance = 1e-6;
  // WAV and other audio containers: physical units per full-scale (samples are [-1, 1)).
  std::optional<double> calibration;       // e.g. 50e-6 m per full scale
  std::string calibration_unit;            // SI unit after calibration, e.g. "m"
  // Sample rate [Hz] for files that store samples without a time base (MAT files without a time
  // vector or fs/dt variable, TDMS channels without wf_increment). When set it overrides what the
  // file says (the record notes the override in its attributes). Must be > 0.
  std::optional<double> sample_rate_Hz;
  // Force a format instead of detecting it ("csv", "tdms", ...); empty = detect.
  std::string format;
};

struct FormatReader {
  std::string name;                           // "csv", "tdms", ...
  std::vector<std::string> extensions;        // lower case, with dot: ".csv", ".tsv"
  // Returns a confidence 0..100 that `head` (the first bytes of the file, up to 4 KiB) is this
  // format; `extension` is lower case with the dot. 0 = certainly not.
  int (*sniff)(std::span<const std::uint8_t> head, std::string_view extension);
  // Reads the whole file. Throws roughvib::Error naming the file, byte offset or line, field
  // and value on any malformed input; never returns a half-read record silently.
  Record (*read)(const std::string& path, const ImportOptions& options);
};

// Every reader, in the order they are tried.
const std::vector<FormatReader>& Formats();

// Detects the format of `path` (or takes options.format) and reads it, then runs the checks
// every record gets (CheckRecord). Throws roughvib::Error for unreadable, unsupported or
// malformed files, naming the file and what was wrong.
Record ReadRecord(const std::string& path, const ImportOptions& options = {});

// Name of the detected format, or throws roughvib::Error listing the supported formats.
std::string DetectFormat(const std::string& path);

// Checks shared by all importers: every channel has dt_s > 0 and finite samples (NaN/Inf is an
// error naming channel and sample index), and gauge clipping (>= 8 consecutive samples at
// +-range) becomes a warning naming channel, sample index and value.
void CheckRecord(Record& record);

}  // namespace roughvib::io
