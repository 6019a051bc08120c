// NI TDMS importer. Format: NI, "TDMS File Format Internal Structure" (lead-in, ToC bits,
// metadata, raw-data index, raw data; incremental metadata example), DAQmx raw-data index
// (format-changing scaler 0x1269, digital-line scaler 0x126A).
#include "io/formats/tdms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "common/json_optional.h"
#include "io/formats/binary_common.h"
#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/time_names.h"
#include "io/internal/timebase.h"

namespace roughvib::io::tdms {

using binary::Cursor;
using binary::Fail;

namespace {

constexpr std::uint32_t kTocMetaData = 1u << 1;
constexpr std::uint32_t kTocNewObjList = 1u << 2;
constexpr std::uint32_t kTocRawData = 1u << 3;
constexpr std::uint32_t kTocInterleavedData = 1u << 5;
constexpr std::uint32_t kTocBigEndian = 1u << 6;
constexpr std::uint32_t kTocDAQmxRawData = 1u << 7;
constexpr std::uint32_t kNoRawData = 0xFFFFFFFFu;
constexpr std::uint32_t kSameAsPrevious = 0x00000000u;
constexpr std::uint32_t kDaqmxFormatChanging = 0x00001269u;
constexpr std::uint32_t kDaqmxDigitalLine = 0x0000126Au;
constexpr std::uint64_t kLeadIn = 28;
constexpr std::uint64_t kIncompleteSegment = 0xFFFFFFFFFFFFFFFFull;
constexpr std::uint64_t kMaxBytes = std::uint64_t{1} << 62;  // chunk sizes beyond this are corrupt

[[noreturn]] void TooBig(const std::string& name, std::uint64_t off, const std::string& seg) {
  Fail(
      name, off,
      seg + ": the raw-data indexes declare a chunk larger than 2^62 bytes (corrupt value counts)");
}

// Size in bytes of one stored value, 0 for variable-size (string) or unknown types.
std::uint32_t TypeSize(std::uint32_t t) {
  switch (static_cast<DataType>(t)) {
    case DataType::kI8:
    case DataType::kU8:
    case DataType::kBoolean:
      return 1;
    case DataType::kI16:
    case DataType::kU16:
      return 2;
    case DataType::kI32:
    case DataType::kU32:
    case DataType::kSingle:
    case DataType::kSingleWithUnit:
      return 4;
    case DataType::kI64:
    case DataType::kU64:
    case DataType::kDouble:
    case DataType::kDoubleWithUnit:
    case DataType::kComplexSingle:
      return 8;
    case DataType::kExtended:
    case DataType::kExtendedWithUnit:
    case DataType::kTimeStamp:
    case DataType::kComplexDouble:
      return 16;
    default:
      return 0;
  }
}

bool IsNumeric(std::uint32_t t) {
  switch (static_cast<DataType>(t)) {
    case DataType::kI8:
    case DataType::kU8:
    case DataType::kBoolean:
    case DataType::kI16:
    case DataType::kU16:
    case DataType::kI32:
    case DataType::kU32:
    case DataType::kSingle:
    case DataType::kSingleWithUnit:
    case DataType::kI64:
    case DataType::kU64:
    case DataType::kDouble:
    case DataType::kDoubleWithUnit:
      return true;
    default:
      return false;
  }
}

// DAQmx scaler data types (NI-DAQmx raw data) -> tdsDataType.
std::uint32_t DaqmxType(std::uint32_t t, const std::string& name, std::uint64_t off,
                        const std::string& path) {
  switch (t) {
    case 0:
      return static_cast<std::uint32_t>(DataType::kU8);
    case 1:
      return static_cast<std::uint32_t>(DataType::kI8);
    case 2:
      return static_cast<std::uint32_t>(DataType::kU16);
    case 3:
      return static_cast<std::uint32_t>(DataType::kI16);
    case 4:
      return static_cast<std::uint32_t>(DataType::kU32);
    case 5:
      return static_cast<std::uint32_t>(DataType::kI32);
    case 6:
      return static_cast<std::uint32_t>(DataType::kU64);
    case 7:
      return static_cast<std::uint32_t>(DataType::kI64);
    case 8:
      return static_cast<std::uint32_t>(DataType::kSingle);
    case 9:
      return static_cast<std::uint32_t>(DataType::kDouble);
    default:
      Fail(name, off,
           "object " + path + ": unsupported DAQmx scaler data type " + std::to_string(t) +
               " (supported 0..9: U8, I8, U16, I16, U32, I32, U64, I64, SGL, DBL)");
  }
}

struct Scaler {
  std::uint32_t type = 0;    // tdsDataType
  std::uint32_t buffer = 0;  // raw buffer index
  std::uint32_t byte_offset = 0;
  std::int8_t bit = -1;
};

// Raw-data index of one object in one segment.
struct Index {
  std::uint32_t type = 0;
  std::uint64_t values = 0;
  std::uint64_t bytes = 0;  // total bytes per chunk (strings), else values * size
  bool daqmx = false;
  std::vector<Scaler> scalers;
  std::vector<std::uint32_t> widths;
};

struct SegObject {
  std::size_t channel = 0;
  bool has_data = false;
  Index index;
};

std::string ReadString(Cursor& c, std::string_view what) {
  auto n = c.get<std::uint32_t>(what);
  return c.bytes(n, what);
}

nlohmann::json ReadValue(Cursor& c, std::uint32_t type, const std::string& prop) {
  std::string what = "property '" + prop + "'";
  switch (static_cast<DataType>(type)) {
    case DataType::kI8:
      return c.get<std::int8_t>(what);
    case DataType::kI16:
      return c.get<std::int16_t>(what);
    case DataType::kI32:
      return c.get<std::int32_t>(what);
    case DataType::kI64:
      return c.get<std::int64_t>(what);
    case DataType::kU8:
      return c.get<std::uint8_t>(what);
    case DataType::kU16:
      return c.get<std::uint16_t>(what);
    case DataType::kU32:
      return c.get<std::uint32_t>(what);
    case DataType::kU64:
      return c.get<std::uint64_t>(what);
    case DataType::kSingle:
    case DataType::kSingleWithUnit: {
      float v = c.get<float>(what);
      return JsonOrNull(static_cast<double>(v));
    }
    case DataType::kDouble:
    case DataType::kDoubleWithUnit: {
      return JsonOrNull(c.get<double>(what));
    }
    case DataType::kString:
      return binary::SanitizeUtf8(ReadString(c, what));
    case DataType::kBoolean:
      return c.get<std::uint8_t>(what) != 0;
    case DataType::kTimeStamp: {
      // Little-endian: u64 fraction (2^-64 s) then i64 seconds since 1904-01-01 UTC; big-endian
      // segments store the seconds first.
      std::int64_t s;
      std::uint64_t f;
      if (c.big_endian()) {
        s = c.get<std::int64_t>(what);
        f = c.get<std::uint64_t>(what);
      } else {
        f = c.get<std::uint64_t>(what);
        s = c.get<std::int64_t>(what);
      }
      return binary::LabViewTimeToIso(s, f);
    }
    case DataType::kComplexSingle: {
      float re = c.get<float>(what), im = c.get<float>(what);
      return nlohmann::json::array({re, im});
    }
    case DataType::kComplexDouble: {
      double re = c.get<double>(what), im = c.get<double>(what);
      return nlohmann::json::array({re, im});
    }
    default:
      Fail(
          c.name(), c.file_offset() - 4,
          "property '" + prop + "' has unsupported data type 0x" + [&] {
            char b[16];
            std::snprintf(b, sizeof b, "%X", type);
            return std::string(b);
          }());
  }
}

// Splits "/'group'/'channel'" into its components ('' inside a name is a quote).
std::vector<std::string> SplitPath(const std::string& path, const std::string& file,
                                   std::uint64_t off) {
  std::vector<std::string> parts;
  if (path == "/") return parts;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] != '/' || i + 1 >= path.size() || path[i + 1] != '\'')
      Fail(file, off, "malformed object path \"" + binary::SanitizeUtf8(path) + "\"");
    i += 2;
    std::string part;
    for (;;) {
      if (i >= path.size())
        Fail(file, off, "unterminated name in object path \"" + binary::SanitizeUtf8(path) + "\"");
      if (path[i] == '\'') {
        if (i + 1 < path.size() && path[i + 1] == '\'') {
          part += '\'';
          i += 2;
          continue;
        }
        ++i;
        break;
      }
      part += path[i++];
    }
    parts.push_back(binary::SanitizeUtf8(part));
  }
  if (parts.size() > 2)
    Fail(file, off, "object path \"" + binary::SanitizeUtf8(path) + "\" has more than two levels");
  return parts;
}

}  // namespace

const char* DataTypeName(std::uint32_t type) {
  switch (static_cast<DataType>(type)) {
    case DataType::kVoid:
      return "Void";
    case DataType::kI8:
      return "I8";
    case DataType::kI16:
      return "I16";
    case DataType::kI32:
      return "I32";
    case DataType::kI64:
      return "I64";
    case DataType::kU8:
      return "U8";
    case DataType::kU16:
      return "U16";
    case DataType::kU32:
      return "U32";
    case DataType::kU64:
      return "U64";
    case DataType::kSingle:
      return "SGL";
    case DataType::kDouble:
      return "DBL";
    case DataType::kExtended:
      return "EXT";
    case DataType::kSingleWithUnit:
      return "SGL with unit";
    case DataType::kDoubleWithUnit:
      return "DBL with unit";
    case DataType::kExtendedWithUnit:
      return "EXT with unit";
    case DataType::kString:
      return "String";
    case DataType::kBoolean:
      return "Boolean";
    case DataType::kTimeStamp:
      return "TimeStamp";
    case DataType::kFixedPoint:
      return "FixedPoint";
    case DataType::kComplexSingle:
      return "ComplexSingle";
    case DataType::kComplexDouble:
      return "ComplexDouble";
    case DataType::kDaqmxRaw:
      return "DAQmxRawData";
  }
  return "unknown";
}

File::File(File&&) noexcept = default;
File& File::operator=(File&&) noexcept = default;
File::~File() = default;

File File::Open(const std::string& path) {
  File f;
  f.src_ = binary::OpenFileSource(path);
  f.Parse();
  return f;
}

File File::FromBytes(std::span<const std::uint8_t> bytes, const std::string& name) {
  File f;
  f.src_ = binary::MemorySource(bytes, name);
  f.Parse();
  return f;
}

namespace {

// One segment's lead-in, checked (File::Parser::LeadIn).
struct SegmentLayout {
  std::uint64_t pos = 0;         // byte offset of the lead-in
  std::string seg;               // "segment N (lead-in at byte P)", for messages
  std::uint32_t toc = 0;         // ToC flags
  bool be = false;               // big-endian segment
  std::uint64_t raw_offset = 0;  // metadata bytes after the lead-in
  std::uint64_t body = 0;        // first byte after the lead-in
  std::uint64_t end = 0;         // first byte after the segment
  bool incomplete = false;       // the writer stopped inside this segment
};

// Where one object's values sit in each chunk of a segment's raw data.
struct Place {
  const SegObject* obj;
  std::uint64_t start;   // byte offset of the first value within the chunk
  std::uint32_t stride;  // bytes between consecutive values
  std::uint32_t type;    // tdsDataType of the stored values
  std::int8_t bit;       // digital-line scaler: bit within the byte, else -1
};

}  // namespace

// The segment-by-segment reading behind File::Parse, with what carries over from one segment
// to the next. Errors are roughvib::Error naming the file, byte offset, segment or object and
// field (binary::Fail).
struct File::Parser {
  explicit Parser(File& file) : f(file), name(file.src_->name()), size(file.src_->size()) {}

  File& f;
  const std::string& name;
  const std::uint64_t size;
  std::map<std::string, std::size_t> channel_by_path;
  std::map<std::string, Index> last_index;  // per object path, for raw-data index 0
  std::vector<SegObject> list;              // object list of the previous segment
  std::uint64_t data_pos = 0;  // where this segment sits in the data file (index files)

  // Reads the lead-in at `pos`, records the segment's offsets (and the file's tag and version
  // from the first one) and works out where the segment ends. Returns nullopt, with a warning,
  // when fewer than 28 bytes are left. Throws for a wrong tag or version and for offsets beyond
  // the file or the segment; an unfinished last segment is a warning (read to the end).
  std::optional<SegmentLayout> LeadIn(std::uint64_t pos) {
    SegmentLayout s;
    s.pos = pos;
    s.seg =
        "segment " + std::to_string(f.segments_) + " (lead-in at byte " + std::to_string(pos) + ")";
    if (size - pos < kLeadIn) {
      f.warnings_.push_back(
          name + ": " + std::to_string(size - pos) +
          " trailing bytes after the last complete segment ignored (byte offset " +
          std::to_string(pos) + ")");
      return std::nullopt;
    }
    std::uint8_t lead[kLeadIn];
    f.src_->read(pos, kLeadIn, lead, "lead-in");
    std::string tag(reinterpret_cast<char*>(lead), 4);
    if (f.segments_ == 0) f.index_file_ = tag == "TDSh";
    const char* want = f.index_file_ ? "TDSh" : "TDSm";
    if (tag != want)
      Fail(name, pos,
           s.seg + ": lead-in tag is \"" + binary::SanitizeUtf8(tag) + "\", expected \"" + want +
               "\"");
    s.toc = binary::Load<std::uint32_t>(lead + 4, false);  // always little-endian
    s.be = s.toc & kTocBigEndian;
    const auto version = binary::Load<std::uint32_t>(lead + 8, s.be);
    if (version != 4712 && version != 4713)
      Fail(name, pos + 8,
           s.seg + ": version " + std::to_string(version) + ", expected 4712 or 4713");
    if (f.version_ == 0) f.version_ = version;
    const auto next = binary::Load<std::uint64_t>(lead + 12, s.be);
    s.raw_offset = binary::Load<std::uint64_t>(lead + 20, s.be);
    s.body = pos + kLeadIn;
    f.segment_offsets_.push_back(pos);
    f.data_segment_offsets_.push_back(data_pos);
    data_pos += kLeadIn + next;
    if (f.index_file_) {
      // Index file: lead-in and metadata only; each segment is 28 + raw-data offset bytes.
      if (s.raw_offset > size - s.body)
        Fail(name, pos + 20,
             s.seg + ": raw-data offset " + std::to_string(s.raw_offset) +
                 " runs past the end of the index file");
      s.end = s.body + s.raw_offset;
    } else if (next == kIncompleteSegment || next > size - s.body) {
      // The writer stopped before finishing this segment (NI: next-segment offset left at
      // 0xFFFFFFFFFFFFFFFF, or the file ends early). Only legal for the last segment.
      s.end = size;
      s.incomplete = true;
      f.warnings_.push_back(
          name + ": " + s.seg + " is incomplete (next-segment offset " +
          (next == kIncompleteSegment ? std::string("0xFFFFFFFFFFFFFFFF") : std::to_string(next)) +
          ", " + std::to_string(size - s.body) +
          " bytes present); values up to the end of the file are read");
    } else {
      s.end = s.body + next;
    }
    if (!f.index_file_ && s.raw_offset > s.end - s.body)
      Fail(name, pos + 20,
           s.seg + ": raw-data offset " + std::to_string(s.raw_offset) +
               " lies beyond the segment end (" + std::to_string(s.end - s.body) +
               " bytes after the lead-in)");
    return s;
  }

  // Reads segment `s`'s metadata: each object's raw-data index and properties, into the
  // object list (cleared first when the segment starts a new list). Throws for malformed object
  // paths, indexes and properties.
  void Metadata(const SegmentLayout& s) {
    std::vector<std::uint8_t> meta(s.raw_offset);
    f.src_->read(s.body, meta.size(), meta.data(), "metadata");
    Cursor c(meta, s.body, name, s.be);
    if (s.toc & kTocNewObjList) list.clear();
    const auto n_objects = c.get<std::uint32_t>("number of objects");
    for (std::uint32_t k = 0; k < n_objects; ++k) Object(c, s);
  }

  // One object of the metadata at `c`: path, raw-data index (none, same as before, DAQmx or
  // plain), properties. A channel with an index joins (or replaces its entry in) the list.
  void Object(Cursor& c, const SegmentLayout& s) {
    const std::uint64_t obj_off = c.file_offset();
    std::string path = ReadString(c, "object path");
    auto parts = SplitPath(path, name, obj_off);
    const auto idx_word = c.get<std::uint32_t>("raw-data index of " + path);
    SegObject so;
    bool is_channel = parts.size() == 2;
    std::string clean_path = binary::SanitizeUtf8(path);
    if (idx_word == kNoRawData) {
      so.has_data = false;
    } else if (idx_word == kSameAsPrevious) {
      auto it = last_index.find(path);
      if (it == last_index.end())
        Fail(name, obj_off,
             s.seg + ": object " + clean_path +
                 " has raw-data index 0 (same as previous) but no earlier index");
      so.has_data = true;
      so.index = it->second;
    } else if (idx_word == kDaqmxFormatChanging || idx_word == kDaqmxDigitalLine) {
      so.index = DaqmxIndex(c, idx_word, clean_path);
      so.has_data = true;
    } else {
      so.index = ValueIndex(c, idx_word, clean_path);
      so.has_data = true;
    }
    if (so.has_data) last_index[path] = so.index;

    nlohmann::json& props = Properties(parts, path, clean_path, so);
    const auto n_props = c.get<std::uint32_t>("number of properties of " + path);
    for (std::uint32_t p = 0; p < n_props; ++p) {
      std::string pname = binary::SanitizeUtf8(ReadString(c, "property name"));
      auto ptype = c.get<std::uint32_t>("property data type");
      props[pname] = ReadValue(c, ptype, pname);
    }
    if (is_channel) {
      auto same = std::find_if(list.begin(), list.end(),
                               [&](const SegObject& o) { return o.channel == so.channel; });
      if (same != list.end())
        *same = so;
      else
        list.push_back(so);
    }
  }

  // A DAQmx raw-data index (format-changing or digital-line scaler, `idx_word`) at `c`. Throws
  // for a wrong data type or dimension, an unknown scaler type and counts beyond the metadata.
  Index DaqmxIndex(Cursor& c, std::uint32_t idx_word, const std::string& clean_path) const {
    Index ix;
    ix.daqmx = true;
    ix.type = c.get<std::uint32_t>("DAQmx data type");
    if (ix.type != static_cast<std::uint32_t>(DataType::kDaqmxRaw))
      Fail(name, c.file_offset() - 4,
           "object " + clean_path + ": DAQmx index data type 0x" + std::to_string(ix.type) +
               ", expected 0xFFFFFFFF");
    auto dim = c.get<std::uint32_t>("array dimension");
    if (dim != 1)
      Fail(name, c.file_offset() - 4,
           "object " + clean_path + ": array dimension " + std::to_string(dim) + ", expected 1");
    ix.values = c.get<std::uint64_t>("number of values");
    auto n_scalers = c.get<std::uint32_t>("DAQmx scaler count");
    if (std::uint64_t{n_scalers} * 17 > c.remaining())
      Fail(name, c.file_offset() - 4,
           "object " + clean_path + ": DAQmx scaler count " + std::to_string(n_scalers) +
               " exceeds the metadata left (" + std::to_string(c.remaining()) + " bytes)");
    for (std::uint32_t s = 0; s < n_scalers; ++s) {
      Scaler sc;
      const std::uint64_t sc_off = c.file_offset();
      auto dtype = c.get<std::uint32_t>("DAQmx scaler data type");
      sc.type = DaqmxType(dtype, name, sc_off, clean_path);
      sc.buffer = c.get<std::uint32_t>("DAQmx raw buffer index");
      if (idx_word == kDaqmxFormatChanging) {
        sc.byte_offset = c.get<std::uint32_t>("DAQmx raw byte offset");
        c.get<std::uint32_t>("DAQmx sample format bitmap");
      } else {
        auto bit_offset = c.get<std::uint32_t>("DAQmx raw bit offset");
        sc.byte_offset = bit_offset / 8;
        sc.bit = static_cast<std::int8_t>(bit_offset % 8);
        c.get<std::uint8_t>("DAQmx sample format bitmap");
      }
      c.get<std::uint32_t>("DAQmx scale id");
      ix.scalers.push_back(sc);
    }
    auto n_widths = c.get<std::uint32_t>("DAQmx raw data width count");
    if (std::uint64_t{n_widths} * 4 > c.remaining())
      Fail(name, c.file_offset() - 4,
           "object " + clean_path + ": DAQmx raw data width count " + std::to_string(n_widths) +
               " exceeds the metadata left (" + std::to_string(c.remaining()) + " bytes)");
    for (std::uint32_t w = 0; w < n_widths; ++w)
      ix.widths.push_back(c.get<std::uint32_t>("DAQmx raw data width"));
    return ix;
  }

  // A plain raw-data index of `idx_word` bytes at `c` (type, dimension, value count, string
  // bytes); the rest of its length is skipped. Throws for a dimension other than 1, an
  // unsupported type, an implausible count and a length shorter than the fields.
  Index ValueIndex(Cursor& c, std::uint32_t idx_word, const std::string& clean_path) const {
    const std::size_t start = c.pos() - 4;
    Index ix;
    ix.type = c.get<std::uint32_t>("data type");
    auto dim = c.get<std::uint32_t>("array dimension");
    if (dim != 1)
      Fail(name, c.file_offset() - 4,
           "object " + clean_path + ": array dimension " + std::to_string(dim) + ", expected 1");
    ix.values = c.get<std::uint64_t>("number of values");
    if (ix.type == static_cast<std::uint32_t>(DataType::kString)) {
      ix.bytes = c.get<std::uint64_t>("total size of string data");
    } else {
      std::uint32_t ts = TypeSize(ix.type);
      if (ts == 0)
        Fail(name, c.file_offset() - 16,
             "object " + clean_path + ": unsupported data type 0x" + std::to_string(ix.type) +
                 " (" + DataTypeName(ix.type) + ")");
      if (ix.values > (std::uint64_t{1} << 62) / ts)
        Fail(name, c.file_offset() - 8,
             "object " + clean_path + ": number of values " + std::to_string(ix.values) +
                 " is implausible");
      ix.bytes = ix.values * ts;
    }
    const std::size_t used = c.pos() - start;
    if (idx_word < used)
      Fail(name, c.file_offset() - used,
           "object " + clean_path + ": raw-data index length " + std::to_string(idx_word) +
               " shorter than its fields (" + std::to_string(used) + " bytes)");
    c.skip(idx_word - used, "raw-data index");
    return ix;
  }

  // The properties of the object `parts` names: the root's, a group's (created empty) or a
  // channel's. A channel seen for the first time is added to the file; so.channel is set.
  nlohmann::json& Properties(const std::vector<std::string>& parts, const std::string& path,
                             const std::string& clean_path, SegObject& so) {
    if (parts.empty()) return f.root_properties_;
    if (parts.size() == 1) {
      if (!f.group_properties_.contains(parts[0]))
        f.group_properties_[parts[0]] = nlohmann::json::object();
      return f.group_properties_[parts[0]];
    }
    auto it = channel_by_path.find(path);
    if (it == channel_by_path.end()) {
      ChannelInfo ci;
      ci.group = parts[0];
      ci.name = parts[1];
      ci.path = clean_path;
      it = channel_by_path.emplace(path, f.channels_.size()).first;
      f.channels_.push_back(std::move(ci));
      f.runs_.emplace_back();
    }
    so.channel = it->second;
    return f.channels_[it->second].properties;
  }

  // Segment `s`'s raw data: where each listed object's values lie in a chunk, then the runs
  // of every channel over the whole chunks and the complete values of a partial last chunk.
  // Throws for DAQmx data mixed with plain channels, inconsistent layouts and chunks beyond
  // 2^62 bytes.
  void RawData(const SegmentLayout& s) {
    const std::uint64_t raw_start = s.body + s.raw_offset;
    const std::uint64_t raw_size = s.end - raw_start;
    std::vector<const SegObject*> data;
    for (const auto& o : list)
      if (o.has_data) data.push_back(&o);
    bool any_daqmx = std::any_of(data.begin(), data.end(), [](auto* o) { return o->index.daqmx; });
    bool all_daqmx = std::all_of(data.begin(), data.end(), [](auto* o) { return o->index.daqmx; });
    if (any_daqmx && !all_daqmx)
      Fail(name, s.pos, s.seg + ": mixes DAQmx raw data and standard channels (unsupported)");
    if (any_daqmx && !(s.toc & kTocDAQmxRawData))
      f.warnings_.push_back(name + ": " + s.seg +
                            " has DAQmx indexes but no kTocDAQmxRawData flag");

    std::vector<Place> places;
    const std::uint64_t chunk = any_daqmx                       ? DaqmxPlaces(data, s, places)
                                : (s.toc & kTocInterleavedData) ? InterleavedPlaces(data, s, places)
                                                                : ContiguousPlaces(data, s, places);
    if (chunk == 0) {
      if (raw_size > 0)
        f.warnings_.push_back(name + ": " + s.seg + ": " + std::to_string(raw_size) +
                              " raw bytes but the objects declare no values; bytes ignored");
      return;
    }
    const std::uint64_t n_chunks = raw_size / chunk;
    const std::uint64_t rest = raw_size % chunk;
    if (rest != 0 && !s.incomplete)
      f.warnings_.push_back(name + ": " + s.seg + ": raw data size " + std::to_string(raw_size) +
                            " is not a multiple of the chunk size " + std::to_string(chunk) +
                            "; the last partial chunk is read as far as it goes");
    for (const Place& p : places) AddRuns(p, s, raw_start, chunk, n_chunks, rest);
  }

  // DAQmx raw data: the raw buffers follow each other, each `values` rows of `width` bytes; a
  // channel's values are at its scaler's byte offset in its buffer. Returns the chunk size.
  std::uint64_t DaqmxPlaces(const std::vector<const SegObject*>& data, const SegmentLayout& s,
                            std::vector<Place>& places) const {
    std::uint64_t chunk = 0;
    const auto& widths = data.front()->index.widths;
    std::uint64_t values = data.front()->index.values;
    std::vector<std::uint64_t> buffer_start(widths.size());
    for (std::size_t b = 0; b < widths.size(); ++b) {
      buffer_start[b] = chunk;
      if (widths[b] && values > kMaxBytes / widths[b]) TooBig(name, s.pos, s.seg);
      chunk += std::uint64_t{widths[b]} * values;
      if (chunk > kMaxBytes) TooBig(name, s.pos, s.seg);
    }
    for (auto* o : data) {
      const Index& ix = o->index;
      const std::string& cp = f.channels_[o->channel].path;
      if (ix.values != values)
        Fail(name, s.pos,
             s.seg + ": DAQmx channel " + cp + " has " + std::to_string(ix.values) +
                 " values per chunk, others " + std::to_string(values));
      if (ix.scalers.size() != 1)
        Fail(name, s.pos,
             s.seg + ": DAQmx channel " + cp + " has " + std::to_string(ix.scalers.size()) +
                 " scalers; only one scaler per channel is supported");
      const Scaler& sc = ix.scalers[0];
      if (sc.buffer >= widths.size() || ix.widths != widths)
        Fail(name, s.pos,
             s.seg + ": DAQmx channel " + cp + " raw buffer index " + std::to_string(sc.buffer) +
                 " does not match the raw data widths");
      std::uint32_t w = widths[sc.buffer];
      if (sc.byte_offset + TypeSize(sc.type) > w)
        Fail(name, s.pos,
             s.seg + ": DAQmx channel " + cp + " byte offset " + std::to_string(sc.byte_offset) +
                 " + " + DataTypeName(sc.type) + " exceeds the raw width " + std::to_string(w));
      places.push_back({o, buffer_start[sc.buffer] + sc.byte_offset, w, sc.type, sc.bit});
    }
    return chunk;
  }

  // Interleaved data: one value of each channel after the other, row by row; every channel
  // has the same count of fixed-size values. Returns the chunk size.
  std::uint64_t InterleavedPlaces(const std::vector<const SegObject*>& data, const SegmentLayout& s,
                                  std::vector<Place>& places) const {
    std::uint32_t stride = 0;
    for (auto* o : data) {
      std::uint32_t ts = TypeSize(o->index.type);
      if (o->index.type == static_cast<std::uint32_t>(DataType::kString) || ts == 0)
        Fail(name, s.pos,
             s.seg + ": interleaved channel " + f.channels_[o->channel].path + " has type " +
                 DataTypeName(o->index.type) + ", which cannot be interleaved");
      if (o->index.values != data.front()->index.values)
        Fail(name, s.pos,
             s.seg + ": interleaved channels have different value counts (" +
                 f.channels_[o->channel].path + ": " + std::to_string(o->index.values) + ", " +
                 f.channels_[data.front()->channel].path + ": " +
                 std::to_string(data.front()->index.values) + ")");
      places.push_back({o, stride, 0, o->index.type, -1});
      stride += ts;
    }
    for (auto& p : places) p.stride = stride;
    if (!data.empty() && stride && data.front()->index.values > kMaxBytes / stride)
      TooBig(name, s.pos, s.seg);
    return data.empty() ? 0 : stride * data.front()->index.values;
  }

  // Contiguous data: each channel's values as one block, in list order. Returns the chunk size.
  std::uint64_t ContiguousPlaces(const std::vector<const SegObject*>& data, const SegmentLayout& s,
                                 std::vector<Place>& places) const {
    std::uint64_t chunk = 0;
    for (auto* o : data) {
      places.push_back({o, chunk, TypeSize(o->index.type), o->index.type, -1});
      if (o->index.bytes > kMaxBytes - chunk) TooBig(name, s.pos, s.seg);
      chunk += o->index.bytes;
    }
    return chunk;
  }

  // Adds the runs of place `p` over `n_chunks` whole chunks from `raw_start` (merged with the
  // channel's previous run when it continues it) and the complete values in a partial chunk of
  // `rest` bytes. Throws when the channel's stored type changes.
  void AddRuns(const Place& p, const SegmentLayout& s, std::uint64_t raw_start, std::uint64_t chunk,
               std::uint64_t n_chunks, std::uint64_t rest) {
    const Index& ix = p.obj->index;
    ChannelInfo& ci = f.channels_[p.obj->channel];
    std::uint32_t vsize = TypeSize(p.type);
    // Channel type: keep the first seen; a change is an error (npTDMS does the same).
    if (ci.values == 0 && f.runs_[p.obj->channel].empty()) {
      ci.data_type = p.type;
      ci.daqmx = ix.daqmx;
      ci.numeric = IsNumeric(p.type);
      ci.timestamp = p.type == static_cast<std::uint32_t>(DataType::kTimeStamp);
    } else if (ci.data_type != p.type) {
      Fail(name, s.pos,
           s.seg + ": channel " + ci.path + " changes data type from " +
               DataTypeName(ci.data_type) + " to " + DataTypeName(p.type));
    }
    if (ix.values == 0) return;
    std::uint64_t per_chunk = ix.values;
    if (p.type == static_cast<std::uint32_t>(DataType::kString)) {
      // Strings are not read as samples; only count them.
      ci.values += per_chunk * n_chunks;
      return;
    }
    Run r{raw_start + p.start, n_chunks, chunk, per_chunk, p.stride, p.type, s.be, p.bit};
    if (n_chunks > 0) {
      auto& runs = f.runs_[p.obj->channel];
      bool merged = false;
      // Merge with the previous run when this one continues it seamlessly.
      if (!runs.empty()) {
        Run& q = runs.back();
        if (q.chunks == 1 && r.chunks == 1 && q.stride == r.stride && q.type == r.type &&
            q.big_endian == r.big_endian && q.bit == r.bit &&
            q.offset + q.per_chunk * q.stride == r.offset) {
          q.per_chunk += r.per_chunk;
          q.chunk_step = q.per_chunk * q.stride;
          merged = true;
        }
      }
      if (!merged) {
        if (r.chunks > 1 && r.chunk_step == r.per_chunk * r.stride) {
          r.per_chunk *= r.chunks;  // contiguous chunks of a single channel: one run
          r.chunks = 1;
          r.chunk_step = r.per_chunk * r.stride;
        }
        runs.push_back(r);
      }
      ci.values += per_chunk * n_chunks;
    }
    if (rest > 0) {
      // Values of this object that are complete within the partial chunk.
      std::uint64_t have = 0;
      if (rest > p.start && rest - p.start >= vsize)
        have = std::min<std::uint64_t>(per_chunk, (rest - p.start - vsize) / p.stride + 1);
      if (have > 0) {
        f.runs_[p.obj->channel].push_back(Run{raw_start + n_chunks * chunk + p.start, 1, chunk,
                                              have, p.stride, p.type, s.be, p.bit});
        ci.values += have;
      }
    }
  }
};

void File::Parse() {
  Parser p(*this);
  std::uint64_t pos = 0;
  while (pos < p.size) {
    const std::optional<SegmentLayout> s = p.LeadIn(pos);
    if (!s) break;
    if (s->toc & kTocMetaData) p.Metadata(*s);
    if ((s->toc & kTocRawData) && !p.list.empty() && !index_file_) p.RawData(*s);
    ++segments_;
    pos = s->end;
  }
}

namespace {

// A scale stage from NI_Scale[n]_* properties.
struct Scale {
  enum Kind { kLinear, kPolynomial, kNone } kind = kNone;
  double slope = 1, intercept = 0;
  std::vector<double> coeffs;
  std::int64_t input = -1;  // -1: raw data
};

const nlohmann::json* Prop(const nlohmann::json& p, const std::string& key) {
  auto it = p.find(key);
  return it == p.end() ? nullptr : &*it;
}

double NumProp(const nlohmann::json& p, const std::string& key, const ChannelInfo& ci) {
  const auto* v = Prop(p, key);
  if (!v || !v->is_number())
    throw Error("channel " + ci.path + ": scaling property " + key + " is missing or not a number");
  return v->get<double>();
}

// Chain of scales ending at scale count-1, innermost first.
std::vector<Scale> ScaleChain(const ChannelInfo& ci) {
  const auto& p = ci.properties;
  const auto* n = Prop(p, "NI_Number_Of_Scales");
  if (!n || !n->is_number_integer()) return {};
  const auto* status = Prop(p, "NI_Scaling_Status");
  if (status && status->is_string() && status->get<std::string>() == "scaled") return {};
  std::int64_t count = n->get<std::int64_t>();
  if (count <= 0) return {};
  std::vector<Scale> chain;
  std::int64_t k = count - 1;
  std::set<std::int64_t> seen;
  while (k >= 0) {
    if (!seen.insert(k).second || k >= count)
      throw Error("channel " + ci.path +
                  ": NI_Scale input sources form a loop or point outside the " +
                  std::to_string(count) + " scales (scale " + std::to_string(k) + ")");
    std::string pre = "NI_Scale[" + std::to_string(k) + "]_";
    const auto* type = Prop(p, pre + "Scale_Type");
    std::string t = type && type->is_string() ? type->get<std::string>() : "";
    Scale s;
    std::string input_key;
    if (t == "Linear") {
      s.kind = Scale::kLinear;
      s.slope = NumProp(p, pre + "Linear_Slope", ci);
      s.intercept = NumProp(p, pre + "Linear_Y_Intercept", ci);
      input_key = pre + "Linear_Input_Source";
    } else if (t == "Polynomial") {
      s.kind = Scale::kPolynomial;
      auto nc = static_cast<std::int64_t>(NumProp(p, pre + "Polynomial_Coefficients_Size", ci));
      if (nc < 0 || nc > 64)
        throw Error("channel " + ci.path + ": " + pre +
                    "Polynomial_Coefficients_Size = " + std::to_string(nc) + " outside 0..64");
      for (std::int64_t i = 0; i < nc; ++i)
        s.coeffs.push_back(
            NumProp(p, pre + "Polynomial_Coefficients[" + std::to_string(i) + "]", ci));
      input_key = pre + "Polynomial_Input_Source";
    } else if (t == "RawData" || t == "Raw Data" || t.empty()) {
      // Identity stage: the raw values (NI writes scale 0 as the raw-data description).
      break;
    } else {
      throw Error(
          "channel " + ci.path + ": NI_Scale[" + std::to_string(k) + "]_Scale_Type \"" + t +
          "\" is not supported (supported: Linear, Polynomial); read the raw values instead");
    }
    const auto* in = Prop(p, input_key);
    std::int64_t next = -1;
    if (in && in->is_number_integer()) {
      auto v = in->get<std::int64_t>();
      next = (v == 0xFFFFFFFFll || v < 0) ? -1 : v;
    }
    chain.push_back(s);
    k = next;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

template <typename T>
void Convert(const std::uint8_t* src, std::size_t n, std::uint32_t stride, bool be, std::int8_t bit,
             double* dst) {
  for (std::size_t i = 0; i < n; ++i) {
    T v = binary::Load<T>(src + i * stride, be);
    if (bit >= 0)
      dst[i] = static_cast<double>((static_cast<std::uint64_t>(v) >> bit) & 1u);
    else
      dst[i] = static_cast<double>(v);
  }
}

void ConvertValues(std::uint32_t type, const std::uint8_t* src, std::size_t n, std::uint32_t stride,
                   bool be, std::int8_t bit, double* dst) {
  switch (static_cast<DataType>(type)) {
    case DataType::kI8:
      return Convert<std::int8_t>(src, n, stride, be, bit, dst);
    case DataType::kU8:
    case DataType::kBoolean:
      return Convert<std::uint8_t>(src, n, stride, be, bit, dst);
    case DataType::kI16:
      return Convert<std::int16_t>(src, n, stride, be, bit, dst);
    case DataType::kU16:
      return Convert<std::uint16_t>(src, n, stride, be, bit, dst);
    case DataType::kI32:
      return Convert<std::int32_t>(src, n, stride, be, bit, dst);
    case DataType::kU32:
      return Convert<std::uint32_t>(src, n, stride, be, bit, dst);
    case DataType::kI64:
      return Convert<std::int64_t>(src, n, stride, be, bit, dst);
    case DataType::kU64:
      return Convert<std::uint64_t>(src, n, stride, be, bit, dst);
    case DataType::kSingle:
    case DataType::kSingleWithUnit:
      for (std::size_t i = 0; i < n; ++i) dst[i] = binary::Load<float>(src + i * stride, be);
      return;
    case DataType::kDouble:
    case DataType::kDoubleWithUnit:
      for (std::size_t i = 0; i < n; ++i) dst[i] = binary::Load<double>(src + i * stride, be);
      return;
    default:
      return;  // callers check IsNumeric first
  }
}

}  // namespace

void File::ReadChannel(std::size_t index, std::size_t block_values,
                       const std::function<void(std::span<const double>)>& sink,
                       bool scaled) const {
  if (index >= channels_.size())
    throw Error(src_->name() + ": channel index " + std::to_string(index) + " out of range (" +
                std::to_string(channels_.size()) + " channels)");
  const ChannelInfo& ci = channels_[index];
  if (!ci.numeric)
    throw Error(src_->name() + ": channel " + ci.path + " holds " + DataTypeName(ci.data_type) +
                " values, which are not numeric samples");
  block_values = std::max<std::size_t>(block_values, 1);
  const std::vector<Scale> chain = scaled ? ScaleChain(ci) : std::vector<Scale>{};
  auto apply = [&](double* v, std::size_t n) {
    for (const Scale& s : chain) {
      if (s.kind == Scale::kLinear) {
        for (std::size_t i = 0; i < n; ++i) v[i] = s.slope * v[i] + s.intercept;
      } else if (s.kind == Scale::kPolynomial) {
        for (std::size_t i = 0; i < n; ++i) {
          double acc = 0;
          for (std::size_t j = s.coeffs.size(); j-- > 0;) acc = acc * v[i] + s.coeffs[j];
          v[i] = acc;
        }
      }
    }
  };
  std::vector<double> out(block_values);
  std::size_t filled = 0;
  std::vector<std::uint8_t> buf;
  constexpr std::uint64_t kMaxBuffer = 4u << 20;  // bytes read per pread
  for (const Run& r : runs_[index]) {
    const std::uint32_t vsize = TypeSize(r.type);
    for (std::uint64_t c = 0; c < r.chunks; ++c) {
      std::uint64_t off = r.offset + c * r.chunk_step;
      std::uint64_t left = r.per_chunk;
      while (left > 0) {
        std::uint64_t n = std::min<std::uint64_t>(left, block_values - filled);
        n = std::min<std::uint64_t>(n, std::max<std::uint64_t>(1, kMaxBuffer / r.stride));
        std::uint64_t bytes = (n - 1) * r.stride + vsize;
        buf.resize(bytes);
        src_->read(off, bytes, buf.data(), "raw data of channel " + ci.path);
        ConvertValues(r.type, buf.data(), n, r.stride, r.big_endian, r.bit, out.data() + filled);
        apply(out.data() + filled, n);
        filled += n;
        off += n * r.stride;
        left -= n;
        if (filled == block_values) {
          sink(std::span<const double>(out.data(), filled));
          filled = 0;
        }
      }
    }
  }
  if (filled > 0) sink(std::span<const double>(out.data(), filled));
}

std::vector<double> File::ReadTimeStamps(std::size_t index, std::string* start) const {
  if (index >= channels_.size() || !channels_[index].timestamp)
    throw Error(src_->name() + ": channel index " + std::to_string(index) +
                " is not a timestamp channel");
  const ChannelInfo& ci = channels_[index];
  // tdsTypeTimeStamp: i64 seconds since 1904-01-01 00:00 UTC and u64 fractions of 2^-64 s;
  // little-endian files store the fraction first, big-endian ones the seconds first.
  std::vector<double> out;
  out.reserve(ci.values);
  bool first = true;
  std::int64_t s0 = 0;
  std::uint64_t f0 = 0;
  std::vector<std::uint8_t> buf;
  for (const Run& r : runs_[index]) {
    for (std::uint64_t c = 0; c < r.chunks; ++c) {
      const std::uint64_t off = r.offset + c * r.chunk_step;
      if (r.per_chunk == 0) continue;
      const std::uint64_t bytes = (r.per_chunk - 1) * r.stride + 16;
      buf.resize(bytes);
      src_->read(off, bytes, buf.data(), "timestamps of channel " + ci.path);
      for (std::uint64_t i = 0; i < r.per_chunk; ++i) {
        const std::uint8_t* v = buf.data() + i * r.stride;
        const auto sec = binary::Load<std::int64_t>(v + (r.big_endian ? 0 : 8), r.big_endian);
        const auto frac = binary::Load<std::uint64_t>(v + (r.big_endian ? 8 : 0), r.big_endian);
        if (first) {
          s0 = sec, f0 = frac, first = false;
          if (start) {
            // 1904-01-01 is 2082844800 s before the Unix epoch.
            const std::int64_t unix_s = sec - 2082844800;
            const std::time_t tt = static_cast<std::time_t>(unix_s);
            std::tm tm{};
            gmtime_r(&tt, &tm);
            char text[64];
            std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
            char micro[16];
            std::snprintf(micro, sizeof micro, ".%06lldZ",
                          static_cast<long long>(static_cast<double>(frac) * 0x1p-64 * 1e6));
            *start = std::string(text) + micro;
          }
        }
        // Each fraction in [0, 1) s to double precision (2^-53 s); their difference in (-1, 1) s.
        const double dfrac =
            static_cast<double>(frac) * 0x1p-64 - static_cast<double>(f0) * 0x1p-64;
        out.push_back(static_cast<double>(sec - s0) + dfrac);
      }
    }
  }
  return out;
}

std::vector<double> File::ReadChannel(std::size_t index, bool scaled) const {
  std::vector<double> v;
  if (index < channels_.size()) v.reserve(channels_[index].values);
  ReadChannel(
      index, 1 << 16, [&](std::span<const double> b) { v.insert(v.end(), b.begin(), b.end()); },
      scaled);
  return v;
}

namespace {
// The timestamp channel a channel without wf_increment is sampled against: the one timestamp
// channel of its group with as many values (a DAQ writes the clock beside the data). nullopt
// when there is none or several.
std::optional<std::size_t> TimeStampChannelFor(const File& file, const ChannelInfo& ci) {
  std::optional<std::size_t> found;
  const auto& chans = file.channels();
  for (std::size_t j = 0; j < chans.size(); ++j) {
    if (!chans[j].timestamp || chans[j].group != ci.group || chans[j].values != ci.values) continue;
    if (found) return std::nullopt;
    found = j;
  }
  return found;
}

// A rate property named plainly ("Sample Rate", as npTDMS-written files carry; any name of
// io/internal/time_names.h) on the channel, else on its group; {name, rate_Hz} or {"", 0}.
std::pair<std::string, double> SampleRateProperty(const ChannelInfo& ci,
                                                  const nlohmann::json& groups) {
  for (const nlohmann::json* p :
       {&ci.properties, groups.contains(ci.group) ? &groups[ci.group] : nullptr}) {
    if (!p) continue;
    for (const auto& [key, v] : p->items())
      if (internal::IsSampleRateName(key) && v.is_number() && v.get<double>() > 0)
        return {key, v.get<double>()};
  }
  return {"", 0};
}

// The record without samples: channel k of `header` comes from file channel source_index[k] and
// has samples[k] values.
struct RecordPlan {
  Record header;
  std::vector<std::size_t> source_index;
  std::vector<std::uint64_t> samples;
  // Channel k is resampled onto its uniform grid from these times (s after the first stamp)
  // when resample_times[k] is not empty (--resample with an irregular timestamp channel).
  std::vector<std::vector<double>> resample_times;
};

RecordPlan PlanRecord(const File& file, const ImportOptions& options) {
  const std::optional<double> given = GivenRate(options, kRateUse);
  const auto& chans = file.channels();
  RecordPlan plan;
  Record& rec = plan.header;
  rec.source_format = "tdms";
  rec.source_file = file.name();
  for (const auto& w : file.warnings()) rec.warnings.push_back(w);
  rec.attributes["tdms_version"] = file.version();
  rec.attributes["tdms_segments"] = file.segments();
  rec.attributes["file_properties"] = file.file_properties();
  rec.attributes["group_properties"] = file.group_properties();
  binary::ApplyRecordMetadata(file.file_properties(), "file properties", rec);
  for (const auto& [g, props] : file.group_properties().items())
    binary::ApplyRecordMetadata(props, "group '" + g + "' properties", rec);

  std::map<std::string, int> name_count;
  for (const auto& c : chans) ++name_count[c.name];
  // Timestamp channels used as a time base: their grid, read once each.
  struct StampGrid {
    internal::TimeBase tb;
    std::vector<double> t;  // kept only when the channels are resampled onto the grid
    std::string start;
  };
  std::map<std::size_t, StampGrid> grids;
  for (std::size_t i = 0; i < chans.size(); ++i) {
    const ChannelInfo& ci = chans[i];
    if (!ci.numeric || ci.values < 2 || given || ci.properties.contains("wf_increment")) continue;
    const auto ts = TimeStampChannelFor(file, ci);
    if (!ts || grids.contains(*ts)) continue;
    StampGrid g;
    std::vector<double> t = file.ReadTimeStamps(*ts, &g.start);
    g.tb = internal::CheckTimeBase(t, options.max_time_jitter);
    if (g.tb.bad != 0 && (g.tb.non_increasing || !options.resample))
      throw Error(file.name() + ": timestamp channel " + chans[*ts].path + ", value " +
                  std::to_string(g.tb.bad) + ": " + g.tb.why +
                  (g.tb.non_increasing
                       ? ""
                       : "; pass --resample (campaign key \"resample\") to interpolate onto a "
                         "uniform grid, or give the sample rate (--rate-Hz)"));
    if (g.tb.bad != 0) g.t = std::move(t);
    grids.emplace(*ts, std::move(g));
  }
  for (std::size_t i = 0; i < chans.size(); ++i) {
    const ChannelInfo& ci = chans[i];
    if (!ci.numeric) {
      if (grids.contains(i)) continue;  // a time base, noted on the channels it times
      if (ci.values > 0)
        rec.warnings.push_back(file.name() + ": channel " + ci.path + " (" +
                               DataTypeName(ci.data_type) + ", " + std::to_string(ci.values) +
                               " values) is not numeric: not imported");
      continue;
    }
    if (ci.values == 0) {
      rec.warnings.push_back(file.name() + ": channel " + ci.path +
                             " has no samples: not imported");
      continue;
    }
    Channel ch;
    ch.name = name_count[ci.name] > 1 ? ci.group + "/" + ci.name : ci.name;
    ch.attributes = ci.properties;
    ch.attributes["tdms_group"] = ci.group;
    ch.attributes["tdms_path"] = ci.path;
    ch.attributes["tdms_data_type"] = DataTypeName(ci.data_type);
    const auto& p = ci.properties;
    if (given) {
      ch.dt_s = 1.0 / *given;
      ch.attributes["sample_rate_override_Hz"] = *given;
    } else if (auto it = p.find("wf_increment");
               it != p.end() && it->is_number() && it->get<double>() > 0) {
      ch.dt_s = it->get<double>();
      ch.attributes["time_base_from"] = "property 'wf_increment' [s]";
    } else if (auto rate = SampleRateProperty(ci, file.group_properties()); rate.second > 0) {
      ch.dt_s = 1.0 / rate.second;
      ch.attributes["time_base_from"] = "property '" + rate.first + "' [Hz]";
    } else if (const auto ts = TimeStampChannelFor(file, ci); ts && grids.contains(*ts)) {
      const StampGrid& g = grids.at(*ts);
      internal::ApplyTimeBase(g.tb, ch);
      ch.attributes["time_base_from"] = "timestamp channel " + chans[*ts].path;
      ch.attributes["start_time"] = g.start;  // the first stamp; t0_s counts from it
      if (!g.t.empty()) {
        ch.attributes["resampled"] = {{"method", "linear interpolation onto t0_s + k*dt_s"},
                                      {"reason", g.tb.why}};
        rec.attributes["resampled"] = true;
      }
      plan.resample_times.resize(rec.channels.size() + 1);
      plan.resample_times.back() = g.t;
    } else {
      throw Error(
          file.name() + ": channel " + ci.path +
          " has no positive wf_increment property and no timestamp channel beside it, so its "
          "sample "
          "interval is unknown; give the sample rate (--rate-Hz, campaign key \"rate_Hz\")");
    }
    if (auto it = p.find("wf_start_offset"); it != p.end() && it->is_number())
      ch.t0_s = it->get<double>();
    // The unit: NI's `unit_string` (DAQmx, LabVIEW), else `NI_UnitDescription` (NI's custom
    // scales, DIAdem); both stay in the channel's attributes with the other properties.
    std::string unit, unit_from;
    for (const char* key : {"unit_string", "NI_UnitDescription"})
      if (auto it = p.find(key); unit.empty() && it != p.end() && it->is_string() &&
                                 !internal::Trim(it->get<std::string>()).empty()) {
        unit = it->get<std::string>();
        unit_from = key;
      }
    if (!internal::SetChannelUnit(ch, unit, internal::UnknownUnit::kLeaveEmpty) && !unit.empty())
      rec.warnings.push_back(file.name() + ": channel " + ci.path + ": unit \"" + unit + "\"" +
                             (unit_from == "unit_string" ? "" : " (property " + unit_from + ")") +
                             " not recognised; samples kept as stored, unit left empty");
    rec.channels.push_back(std::move(ch));
    plan.source_index.push_back(i);
    plan.samples.push_back(ci.values);
  }
  if (rec.channels.empty())
    throw Error(file.name() + ": no numeric channel with samples in this TDMS file");
  return plan;
}

// Streams channel k of `plan` in SI (scaled and unit-converted) in blocks of at most
// `block_values`.
void StreamChannel(const File& file, const RecordPlan& plan, std::size_t k,
                   std::size_t block_values,
                   const std::function<void(std::span<const double>)>& sink) {
  const Channel& ch = plan.header.channels.at(k);
  if (k < plan.resample_times.size() && !plan.resample_times[k].empty()) {
    // Irregular stamps, --resample: the whole channel, interpolated onto its grid.
    std::vector<double> y = file.ReadChannel(plan.source_index.at(k));
    for (double& v : y) v = ch.si_scale * v + ch.si_offset;
    y = internal::ResampleLinear(plan.resample_times[k], y, ch.t0_s, ch.dt_s,
                                 internal::GridEnd::kUniform);
    sink(y);
    return;
  }
  if (ch.si_scale == 1.0 && ch.si_offset == 0.0) {
    file.ReadChannel(plan.source_index.at(k), block_values, sink);
    return;
  }
  std::vector<double> si;
  file.ReadChannel(plan.source_index.at(k), block_values, [&](std::span<const double> b) {
    si.assign(b.begin(), b.end());
    for (double& v : si) v = ch.si_scale * v + ch.si_offset;
    sink(si);
  });
}

class TdmsSource final : public RecordSource {
 public:
  // Values per piece at most: 64 Ki (512 KiB) stay in the cache as they are scaled and handed on;
  // pieces of 1 Mi read a file 3x slower (bench/io_tdms_bench.cpp, a 64 MiB file).
  static constexpr std::size_t kMaxBlock = std::size_t{1} << 16;
  TdmsSource(File file, const ImportOptions& options)
      : RecordSource("tdms"),
        file_(std::move(file)),
        plan_(PlanRecord(file_, options)),
        block_(std::clamp<std::size_t>(options.piece_bytes / sizeof(double), 1, kMaxBlock)) {}
  const Record& header() const override { return plan_.header; }
  bool header_final() const override { return true; }
  std::optional<std::uint64_t> sample_count(std::size_t k) const override {
    return plan_.samples.at(k);
  }
  bool streams() const override { return true; }
  void Read(const SampleSink& sink) override {
    for (std::size_t k = 0; k < plan_.header.channels.size(); ++k)
      StreamChannel(file_, plan_, k, block_, [&](std::span<const double> b) { sink(k, b); });
  }

 private:
  File file_;
  RecordPlan plan_;
  std::size_t block_;
};

int SniffTdms(std::span<const std::uint8_t> head, std::string_view ext) {
  if (head.size() >= 4 && std::equal(head.begin(), head.begin() + 4, "TDSm")) return 100;
  if (head.size() >= 4 && std::equal(head.begin(), head.begin() + 4, "TDSh")) return 60;
  return ext == ".tdms" ? 5 : 0;
}

std::unique_ptr<RecordSource> OpenTdms(const std::string& path, const ImportOptions& options) {
  File f = File::Open(path);
  if (f.is_index_file())
    throw Error(path +
                ": this is a TDMS index file (tag \"TDSh\", metadata only); read the .tdms data "
                "file next to it instead");
  return OpenSource(std::move(f), options);
}

std::unique_ptr<RecordSource> OpenTdmsBytes(std::string_view data, const std::string& name,
                                            const ImportOptions& options) {
  return OpenSource(
      File::FromBytes({reinterpret_cast<const std::uint8_t*>(data.data()), data.size()}, name),
      options);
}

}  // namespace

std::unique_ptr<RecordSource> OpenSource(File file, const ImportOptions& options) {
  return std::make_unique<TdmsSource>(std::move(file), options);
}

}  // namespace roughvib::io::tdms

namespace roughvib::io {

FormatReader TdmsFormat() {
  return FormatReader{"tdms",           {".tdms"},       tdms::kRateUse,
                      &tdms::SniffTdms, &tdms::OpenTdms, &tdms::OpenTdmsBytes};
}

}  // namespace roughvib::io

namespace roughvib::io::tdms {
const std::string& File::name() const { return src_->name(); }
}  // namespace roughvib::io::tdms
