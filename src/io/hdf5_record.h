// roughvib's native record file (HDF5). Layout: data_schema/record.md; the machine-checkable
// description data_schema/record.layout.json drives ValidateHdf5Record.
#pragma once
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/record.h"

namespace roughvib::io {

inline constexpr const char* kRecordSchema = "roughvib.record";
inline constexpr const char* kRecordSchemaVersion = "1.0";

struct Hdf5WriteOptions {
  int deflate_level = 1;                // 0..9; 1 is the fastest level that still halves rig data
  bool shuffle = true;                  // byte shuffle before deflate (doubles compress ~2x better)
  bool deflate_rle = true;              // zlib's Z_RLE strategy: same format, several times faster
  std::size_t chunk_samples = 1 << 16;  // samples per chunk (512 KiB of doubles)
  std::string command;                  // provenance: the command line that made the file
  // Channels named here are stored as 16-bit integers, data = round(value / quantum), with NWB
  // @conversion = quantum (a quantised gauge, e.g. 1e-6 m for 1 um resolution, compresses ~4x
  // better than float64). A value outside +-32767 quanta throws. Others: float64 (default).
  // Needs the serial write path (deflate through HDF5's filter, not the threaded direct chunks).
  std::map<std::string, double> integer_quantum;
};

// Writes `record` to `path` atomically (temporary file renamed into place). Throws
// roughvib::Error naming the path on failure; `path` is then untouched.
void WriteHdf5Record(const Record& record, const std::string& path,
                     const Hdf5WriteOptions& options = {});

// Reads a record written by WriteHdf5Record (or by any tool following the layout, e.g. raw ADC
// integers with NWB `conversion`/`offset`). Throws roughvib::Error naming file and object.
Record ReadHdf5Record(const std::string& path);

// Checks `path` against the layout description (record.layout.json, parsed) and reads it back:
// returns the problems found, each naming the object path, attribute and value; empty = valid.
std::vector<std::string> ValidateHdf5Record(const std::string& path, const nlohmann::json& layout);

// The layout description compiled into the binary (data_schema/record.layout.json).
const nlohmann::json& RecordLayout();

// Streaming writer: channels are declared first, samples appended in pieces (chunked datasets
// grow), metadata and time base written at Finish. Writes to `path` directly: wrap it in
// WriteFileAtomicWith for an atomic result.
class Hdf5RecordWriter {
 public:
  Hdf5RecordWriter(const std::string& path, const Hdf5WriteOptions& options);
  ~Hdf5RecordWriter();
  Hdf5RecordWriter(const Hdf5RecordWriter&) = delete;
  Hdf5RecordWriter& operator=(const Hdf5RecordWriter&) = delete;
  // `channel.samples` is ignored here (append them); returns the channel's index.
  std::size_t AddChannel(const Channel& channel);
  void Append(std::size_t channel, const double* samples, std::size_t n);
  // Writes per-channel t0/dt/attributes from `record.channels` (same order as AddChannel) and
  // the record-level metadata and provenance, then closes the file.
  void Finish(const Record& record);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roughvib::io
