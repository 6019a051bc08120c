// The checks every record gets, in the pieces CheckRecord (format.h) and the streaming importer
// (import.cpp) share: channels and time bases, unknown units, gauge clipping.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/record.h"

namespace roughvib::io::internal {

// A channel's time base as a record can hold it: a finite interval whose rate lies in
// [1e-6, 1e12] Hz. Throws roughvib::Error naming the file, the channel, the interval and the
// file property it came from (attribute "time_base_from"). CheckRecord and the streaming
// importer both call it.
void CheckTimeBase(const std::string& file, const Channel& c);

// CheckRecord's first checks, on a record's channels whose samples are counted apart (a streamed
// header): at least one channel, and each with samples (`samples[k]` for channel k), a time
// base a record can hold (CheckTimeBase) and a finite t0_s. Throws roughvib::Error naming the
// file and the channel.
void CheckChannels(const Record& r, std::span<const std::uint64_t> samples,
                   const std::string& file);

// Throws roughvib::Error when `path` exists and is not a regular file (a FIFO would block the
// read forever, a device never end). DetectFormat, ReadRecord and the streaming import call it.
void CheckRegularFile(const std::string& path);

// The warning for a channel whose unit roughvib does not know (kept as written, samples not
// converted to SI); none for a known or empty unit.
std::optional<std::string> UnknownUnitWarning(const std::string& file, const Channel& c);

// Finds runs of >= min_run consecutive samples with |x| >= range (within 1e-9 relative: the
// gauge's output pinned at its limit). Feed the samples in order, in any number of pieces.
class ClipScanner {
 public:
  ClipScanner(std::string file, std::string channel, double range_m, std::size_t min_run);
  void Feed(const double* x, std::size_t n);
  // Closes an open run; returns the warnings (at most 10 spelled out, then a count).
  std::vector<std::string> Finish();

 private:
  void Close();
  std::string file_, channel_;
  double limit_;
  double range_;
  std::size_t min_run_;
  std::size_t index_ = 0, run_ = 0, run_start_ = 0;
  double run_value_ = 0;
  std::size_t runs_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace roughvib::io::internal
