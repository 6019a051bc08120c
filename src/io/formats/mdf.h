// ASAM MDF reader, written from the published block structure: MDF 3.x (ID, HD, DG, CG, CN,
// CC, TX; 16-bit block ids, 32-bit links) and MDF 4.x (##ID/HD/DG/CG/CN/CC/TX/MD/DT/DL/DZ/HL;
// 64-bit links), sorted files (one channel group per data group; a record id in front of each
// record is skipped), DZ with deflate and transposed deflate (zlib).
//
// Conversions applied: identity, linear, rational (MDF3 and 4), MDF3 polynomial, value-to-value
// tables with and without interpolation. Value-to-text and range-to-text conversions keep the
// raw numbers and put the table into the channel attributes. Other conversions (algebraic text
// formulas, exponential, logarithmic, text-to-value, bitfield) are reported as unsupported,
// naming the channel and the conversion type.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/format.h"

namespace roughvib::io::mdf {

struct ChannelInfo {
  std::string name;
  std::string unit;  // as written (CC or CN unit)
  std::string comment;
  std::size_t group = 0;  // channel group index (0-based, file order)
  bool master = false;    // master channel of its group (time / angle / ...)
  int sync_type = 0;      // MDF4 sync type (1 time, 2 angle, 3 distance, 4 index); MDF3 time = 1
  bool numeric = false;
  std::string conversion = "identity";  // "linear", "rational", ... or "unsupported: <why>"
  nlohmann::json attributes = nlohmann::json::object();
};

struct GroupInfo {
  std::uint64_t records = 0;
  std::uint32_t record_bytes = 0;  // without the record id
  std::uint32_t record_id_bytes = 0;
  std::string acquisition_name;
  std::size_t master = static_cast<std::size_t>(-1);  // channel index, or -1
};

class File {
 public:
  // Parses the block tree and decodes every data group's records (DT, DL of DT, DZ). Throws
  // roughvib::Error naming the file, the block (type and byte offset), the field and the value.
  static File Open(const std::string& path);
  static File FromBytes(std::vector<std::uint8_t> bytes, const std::string& name);

  int version() const { return version_; }  // 320, 410, ...
  const std::string& name() const { return name_; }
  const std::vector<ChannelInfo>& channels() const { return channels_; }
  const std::vector<GroupInfo>& groups() const { return groups_; }
  const nlohmann::json& header() const { return header_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Stored values as doubles (no conversion).
  std::vector<double> ReadRaw(std::size_t channel) const;
  // Physical values (conversion applied). Throws for unsupported conversions and non-numeric
  // channels, naming the channel.
  std::vector<double> ReadPhysical(std::size_t channel) const;

  struct Conversion {
    int kind = 0;  // internal code; 0: identity
    std::vector<double> p;
    nlohmann::json table;  // text tables
    std::string why;       // unsupported: reason
  };
  struct Layout {
    std::uint32_t byte_offset = 0;
    std::uint32_t bit_offset = 0;
    std::uint32_t bits = 0;
    int type = 0;  // 0 uint, 1 int, 2 float, 3 other
    bool big_endian = false;
    // Readable as a number (MDF 3 and 4 alike): an integer of 1..64 bits within 8 bytes from
    // its first, or a 32/64-bit float starting on a byte.
    bool numeric() const {
      return type < 2 ? bits >= 1 && bit_offset + bits <= 64
                      : type == 2 && (bits == 32 || bits == 64) && bit_offset == 0;
    }
    // The value's bits lie within a record of `record_bytes` bytes.
    bool fits(std::uint32_t record_bytes) const {
      return std::uint64_t{byte_offset} * 8 + bit_offset + bits <= std::uint64_t{record_bytes} * 8;
    }
  };

 private:
  struct Parser3;  // mdf.cpp: the block-by-block reading behind Parse
  struct Parser4;
  File() = default;
  void Parse();
  // Appends a channel of `group`; the group's first numeric master channel becomes its master.
  void AddChannel(ChannelInfo ci, const Layout& layout, Conversion conv, GroupInfo& group);

  std::string name_;
  std::vector<std::uint8_t> bytes_;
  int version_ = 0;
  std::vector<ChannelInfo> channels_;
  std::vector<Layout> layouts_;
  std::vector<Conversion> conversions_;
  std::vector<GroupInfo> groups_;
  std::vector<std::vector<std::uint8_t>> data_;  // per group: records, back to back
  nlohmann::json header_ = nlohmann::json::object();
  std::vector<std::string> warnings_;
};

// --rate-Hz replaces every group's master channel as its time base.
inline constexpr RateUse kRateUse = RateUse::kOverrides;

// Record from an MDF file: per channel group, the master time channel must be uniform within
// ImportOptions::max_time_jitter (else an error naming the group, the sample index and the
// spacing, or linear resampling when ImportOptions::resample). Groups without a time master
// need ImportOptions::rate_Hz.
Record ReadRecordFromFile(const File& file, const ImportOptions& options);

}  // namespace roughvib::io::mdf
