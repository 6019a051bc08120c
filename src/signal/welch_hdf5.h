// Welch PSD of a record channel streamed from HDF5 by hyperslabs: memory is bounded by one read
// buffer plus one segment, whatever the record's length (issue 4: records larger than memory).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/progress.h"
#include "signal/welch.h"

namespace roughvib::signal {

struct WelchStreamOptions {
  std::size_t chunk_samples = std::size_t{1} << 20;  // samples per hyperslab read (8 MiB), >= 1;
                                                     // rounded up to a whole number of the
                                                     // dataset's HDF5 chunks (no chunk is
                                                     // decompressed twice)
  Progress* progress = nullptr;                      // task "welch": samples streamed of the
                                                     // record's, after each read (null: silent)
};

struct WelchStreamSummary {
  std::uint64_t samples = 0;         // samples read
  std::size_t reads = 0;             // hyperslab reads
  std::size_t buffer_samples = 0;    // the read buffer's length: the memory bound (doubles)
  double read_s = 0, compute_s = 0;  // wall time reading (incl. inflate) and in the accumulator
};

// Streams channel `channel` of record `path` through a WelchAccumulator. Same result as
// ComputeWelch on the channel in memory, up to summation order (~1e-15 relative).
// Throws roughvib::Error naming the file, channel and sample range on failure.
WelchResult StreamWelchHdf5(const std::string& path, const std::string& channel,
                            const WelchOptions& options, const WelchStreamOptions& stream = {},
                            WelchStreamSummary* summary = nullptr);

}  // namespace roughvib::signal
