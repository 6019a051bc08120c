// NI TDMS reader, written from NI's "TDMS File Format Internal Structure" description:
// segments (28-byte lead-in, ToC flags), incremental metadata, raw-data index reuse
// (0x00000000 = as before, 0xFFFFFFFF = no data), contiguous and interleaved raw data, several
// chunks per segment, big-endian segments, DAQmx raw data (format-changing and digital-line
// scalers) with NI_Scale linear/polynomial scaling, properties of every type.
//
// File::Open parses only the metadata; samples are read on demand, in blocks, so a file of any
// size is imported in bounded memory (ReadChannel with a callback; OpenSource streams).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/options.h"
#include "io/source.h"

namespace roughvib::io::binary {
class ByteSource;
}

namespace roughvib::io::tdms {

// tdsDataType codes (NI). DAQmx raw channels report the scaler's stored type mapped to these.
enum class DataType : std::uint32_t {
  kVoid = 0,
  kI8 = 1,
  kI16 = 2,
  kI32 = 3,
  kI64 = 4,
  kU8 = 5,
  kU16 = 6,
  kU32 = 7,
  kU64 = 8,
  kSingle = 9,
  kDouble = 10,
  kExtended = 11,
  kSingleWithUnit = 0x19,
  kDoubleWithUnit = 0x1A,
  kExtendedWithUnit = 0x1B,
  kString = 0x20,
  kBoolean = 0x21,
  kTimeStamp = 0x44,
  kFixedPoint = 0x4F,
  kComplexSingle = 0x08000c,
  kComplexDouble = 0x10000d,
  kDaqmxRaw = 0xFFFFFFFF,
};
// Name for messages ("I16", "DBL", "String", ...).
const char* DataTypeName(std::uint32_t type);

struct ChannelInfo {
  std::string group;
  std::string name;
  std::string path;             // "/'group'/'name'"
  std::uint32_t data_type = 0;  // tdsDataType of the stored values
  bool daqmx = false;           // DAQmx raw data (scaled through NI_Scale properties)
  bool numeric = false;         // readable as double by ReadChannel
  bool timestamp = false;       // tdsTypeTimeStamp values: readable by ReadTimeStamps
  std::uint64_t values = 0;     // samples stored in the file (all segments)
  nlohmann::json properties = nlohmann::json::object();
};

// Layout of one channel's values inside one segment (internal, exposed for the reader only).
struct Run {
  std::uint64_t offset = 0;      // file offset of the first value
  std::uint64_t chunks = 0;      // repetitions
  std::uint64_t chunk_step = 0;  // bytes from one chunk's first value to the next
  std::uint64_t per_chunk = 0;   // values per chunk
  std::uint32_t stride = 0;      // bytes between consecutive values within a chunk
  std::uint32_t type = 0;        // tdsDataType of the stored value
  bool big_endian = false;
  std::int8_t bit = -1;  // digital-line scaler: bit within the byte at offset, else -1
};

class File {
 public:
  // Parses every segment's lead-in and metadata. Throws roughvib::Error naming the file, byte
  // offset, segment and field for corrupt or unsupported structure. An incomplete final segment
  // (writer stopped mid-segment) is read up to the last complete value with a warning.
  static File Open(const std::string& path);
  static File FromBytes(std::span<const std::uint8_t> bytes, const std::string& name);
  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  ~File();

  const std::vector<ChannelInfo>& channels() const { return channels_; }
  const nlohmann::json& file_properties() const { return root_properties_; }
  // group name -> properties
  const nlohmann::json& group_properties() const { return group_properties_; }
  const std::string& name() const;  // the path or buffer name given to Open/FromBytes
  std::uint32_t version() const { return version_; }
  std::size_t segments() const { return segments_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // A ".tdms_index" file (tag "TDSh"): metadata only, channels have no values.
  bool is_index_file() const { return index_file_; }
  // Byte offset of each segment's lead-in in this file, and in the data file (equal for data
  // files; for an index file, where the segment sits in the .tdms it indexes).
  const std::vector<std::uint64_t>& segment_offsets() const { return segment_offsets_; }
  const std::vector<std::uint64_t>& data_segment_offsets() const { return data_segment_offsets_; }

  // Streams channel `index` as doubles in blocks of at most `block_values` samples, in file
  // order; scaling (NI_Scale linear/polynomial chain) applied when `scaled` and the channel
  // carries an unscaled NI_Scale description. Throws roughvib::Error for non-numeric channels
  // and unsupported scale types (naming the channel and the type).
  void ReadChannel(std::size_t index, std::size_t block_values,
                   const std::function<void(std::span<const double>)>& sink,
                   bool scaled = true) const;
  std::vector<double> ReadChannel(std::size_t index, bool scaled = true) const;
  // A timestamp channel's values as seconds after its first value (exact to ~1e-16 s: the
  // difference is taken in the stored integer seconds and 2^-64 s fractions), and that first
  // value as ISO 8601 UTC in `start` (when not null). Throws for other channel types.
  std::vector<double> ReadTimeStamps(std::size_t index, std::string* start = nullptr) const;

 private:
  struct Parser;  // tdms.cpp: the segment-by-segment reading behind Parse
  File() = default;
  void Parse();

  std::unique_ptr<binary::ByteSource> src_;
  std::vector<ChannelInfo> channels_;
  std::vector<std::vector<Run>> runs_;
  nlohmann::json root_properties_ = nlohmann::json::object();
  nlohmann::json group_properties_ = nlohmann::json::object();
  std::vector<std::string> warnings_;
  std::vector<std::uint64_t> segment_offsets_, data_segment_offsets_;
  bool index_file_ = false;
  std::uint32_t version_ = 0;
  std::size_t segments_ = 0;
};

// --rate-Hz replaces every channel's time base (wf_increment, rate properties, timestamps).
inline constexpr RateUse kRateUse = RateUse::kOverrides;

// The source behind TdmsFormat(): numeric channels on their wf_increment / wf_start_offset time
// base, units from unit_string mapped to SI, properties into attributes. It streams: the header
// from the metadata, then each channel in SI (scaled and unit-converted) in pieces of
// ImportOptions::piece_bytes (at most 64 Ki values), channel after channel, from the file as it is
// read (an irregular timestamp base with --resample: each channel whole, interpolated onto its
// grid).
std::unique_ptr<RecordSource> OpenSource(File file, const ImportOptions& options);

}  // namespace roughvib::io::tdms
