// ASAM MDF 3.x / 4.x importer. Block layouts: ASAM MDF 4.1 specification (block header
// "##XX" + reserved + length + link count, links, data) and the MDF 3.3 format description
// (two-character ids, u16 block size, u32 links).
#include "io/formats/mdf.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "common/format.h"
#include "io/formats/binary_common.h"
#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/timebase.h"
#include "io/units.h"

namespace roughvib::io::mdf {
namespace {

using binary::Fail;

constexpr int kIdentity = 0, kLinear = 1, kRational = 2, kPoly3 = 3, kTableInterp = 4,
              kTableNearest = 5, kValueToText = 7, kRangeToText = 8, kUnsupported = -1;

std::string Hex(std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%llX", static_cast<unsigned long long>(v));
  return b;
}

std::string CString(const std::uint8_t* p, std::size_t max) {
  std::size_t n = 0;
  while (n < max && p[n]) ++n;
  std::string s(reinterpret_cast<const char*>(p), n);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.pop_back();
  return binary::SanitizeUtf8(s);
}

// Follows a linked list of blocks from `first` to link 0: `step` reads the block at an offset
// and returns the next link. Throws "<what> loops" at the offset of a block met twice.
template <typename Offset, typename Step>
void WalkList(const std::string& name, Offset first, const char* what, Step step) {
  std::set<Offset> seen;
  for (Offset off = first; off != 0;) {
    if (!seen.insert(off).second) Fail(name, off, std::string(what) + " loops");
    off = step(off);
  }
}

struct Block4 {
  std::string id;
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::vector<std::uint64_t> links;
  std::span<const std::uint8_t> data;  // after the links
};

}  // namespace

File File::Open(const std::string& path) { return FromBytes(binary::ReadWholeFile(path), path); }

File File::FromBytes(std::vector<std::uint8_t> bytes, const std::string& name) {
  File f;
  f.name_ = name;
  f.bytes_ = std::move(bytes);
  f.Parse();
  return f;
}

// ---- MDF 4 -----------------------------------------------------------------------------------

namespace {

struct Reader4 {
  const std::vector<std::uint8_t>& b;
  const std::string& name;

  Block4 Get(std::uint64_t off, const std::string& what) const {
    if (off < 64 || off > b.size() || b.size() - off < 24)
      Fail(name, off,
           what + ": link " + Hex(off) + " points outside the file (" + std::to_string(b.size()) +
               " bytes)");
    Block4 k;
    k.offset = off;
    k.id = std::string(reinterpret_cast<const char*>(b.data() + off), 4);
    if (k.id.substr(0, 2) != "##")
      Fail(name, off,
           what + ": block id \"" + binary::SanitizeUtf8(k.id) + "\", expected \"##..\"");
    k.length = binary::Load<std::uint64_t>(b.data() + off + 8, false);
    const std::uint64_t nlinks = binary::Load<std::uint64_t>(b.data() + off + 16, false);
    if (k.length < 24 || k.length > b.size() - off)
      Fail(name, off,
           what + ": " + k.id + " block length " + std::to_string(k.length) + " exceeds the file");
    if (nlinks > (k.length - 24) / 8)
      Fail(name, off + 16,
           what + ": " + k.id + " block declares " + std::to_string(nlinks) + " links in " +
               std::to_string(k.length) + " bytes");
    for (std::uint64_t i = 0; i < nlinks; ++i)
      k.links.push_back(binary::Load<std::uint64_t>(b.data() + off + 24 + 8 * i, false));
    std::uint64_t d = 24 + 8 * nlinks;
    k.data = std::span<const std::uint8_t>(b.data() + off + d, k.length - d);
    return k;
  }
  Block4 Expect(std::uint64_t off, const char* id, const std::string& what, std::size_t min_links,
                std::size_t min_data) const {
    Block4 k = Get(off, what);
    if (k.id != id) Fail(name, off, what + ": block is " + k.id + ", expected " + id);
    if (k.links.size() < min_links || k.data.size() < min_data)
      Fail(name, off,
           what + ": " + k.id + " block too small (" + std::to_string(k.links.size()) + " links, " +
               std::to_string(k.data.size()) + " data bytes; needs " + std::to_string(min_links) +
               " and " + std::to_string(min_data) + ")");
    return k;
  }
  std::uint64_t Link(const Block4& k, std::size_t i) const {
    return i < k.links.size() ? k.links[i] : 0;
  }
  // Text of a ##TX or ##MD block ("" for link 0).
  std::string Text(std::uint64_t off, const std::string& what) const {
    if (off == 0) return "";
    Block4 k = Get(off, what);
    if (k.id != "##TX" && k.id != "##MD")
      Fail(name, off, what + ": block is " + k.id + ", expected ##TX or ##MD");
    return CString(k.data.data(), k.data.size());
  }
  template <typename T>
  T At(const Block4& k, std::size_t pos) const {
    if (pos + sizeof(T) > k.data.size())
      Fail(name, k.offset,
           k.id + " block field at data offset " + std::to_string(pos) + " beyond its " +
               std::to_string(k.data.size()) + " data bytes");
    return binary::Load<T>(k.data.data() + pos, false);
  }
};

std::vector<std::uint8_t> InflateTo(std::span<const std::uint8_t> in, std::uint64_t expect,
                                    const std::string& name, std::uint64_t off) {
  if (expect > (std::uint64_t{4} << 30))
    Fail(name, off,
         "##DZ block claims " + std::to_string(expect) + " bytes uncompressed (> 4 GiB)");
  // Deflate cannot expand more than 1032:1; a larger claim is corrupt (and would allocate for
  // nothing).
  if (expect > 1032 * static_cast<std::uint64_t>(in.size()) + 1024)
    Fail(name, off,
         "##DZ block claims " + std::to_string(expect) + " bytes from " +
             std::to_string(in.size()) + " compressed bytes, beyond deflate's 1032:1 limit");
  std::vector<std::uint8_t> out(expect);
  uLongf n = static_cast<uLongf>(expect);
  int rc = uncompress(out.data(), &n, in.data(), static_cast<uLong>(in.size()));
  if (rc != Z_OK)
    Fail(name, off,
         std::string("##DZ block: zlib error ") + (rc == Z_DATA_ERROR ? "(corrupt data)"
                                                   : rc == Z_BUF_ERROR
                                                       ? "(data longer than declared)"
                                                       : std::to_string(rc)));
  if (n != expect)
    Fail(name, off,
         "##DZ block inflates to " + std::to_string(n) + " bytes, declared " +
             std::to_string(expect));
  return out;
}

// Appends the payload of a data block (DT, SD, DZ, DL chain, HL) to `out`.
void AppendData(const Reader4& r, std::uint64_t off, std::vector<std::uint8_t>& out, int depth,
                std::set<std::uint64_t>& seen) {
  if (off == 0) return;
  if (depth > 16 || !seen.insert(off).second)
    Fail(r.name, off, "data block list loops or nests too deeply");
  Block4 k = r.Get(off, "data block");
  if (k.id == "##DT" || k.id == "##SD" || k.id == "##RD") {
    out.insert(out.end(), k.data.begin(), k.data.end());
  } else if (k.id == "##DZ") {
    if (k.data.size() < 24) Fail(r.name, off, "##DZ block too small");
    std::string org(reinterpret_cast<const char*>(k.data.data()), 2);
    const std::uint8_t zip = k.data[2];
    const auto param = binary::Load<std::uint32_t>(k.data.data() + 4, false);
    const auto org_len = binary::Load<std::uint64_t>(k.data.data() + 8, false);
    const auto zlen = binary::Load<std::uint64_t>(k.data.data() + 16, false);
    if (zlen > k.data.size() - 24)
      Fail(r.name, off,
           "##DZ block: compressed size " + std::to_string(zlen) + " exceeds the block");
    if (org != "DT" && org != "SD" && org != "RD")
      Fail(
          r.name, off,
          "##DZ block wraps a \"" + binary::SanitizeUtf8(org) + "\" block (supported: DT, SD, RD)");
    auto raw = InflateTo(k.data.subspan(24, zlen), org_len, r.name, off);
    if (zip == 0) {
      out.insert(out.end(), raw.begin(), raw.end());
    } else if (zip == 1) {
      // Transposition: the first rows*param bytes were stored column by column. A parameter
      // wider than the data leaves no whole row, so nothing was transposed (rows = 0); the
      // loop is skipped then, not run 2^32 times for nothing (a fuzzed 3.5 KB file took 2 s).
      if (param == 0) Fail(r.name, off + 24 + 4, "##DZ transposition parameter 0");
      const std::uint64_t rows = org_len / param;
      const std::size_t base = out.size();
      out.resize(base + org_len);
      for (std::uint64_t j = 0; rows > 0 && j < param; ++j)
        for (std::uint64_t i = 0; i < rows; ++i) out[base + i * param + j] = raw[j * rows + i];
      std::copy(raw.begin() + static_cast<std::ptrdiff_t>(rows * param), raw.end(),
                out.begin() + static_cast<std::ptrdiff_t>(base + rows * param));
    } else {
      Fail(r.name, off + 24 + 2,
           "##DZ zip type " + std::to_string(zip) +
               " unsupported (0 deflate, 1 transposition + deflate)");
    }
  } else if (k.id == "##DL") {
    for (std::uint64_t dl = off; dl != 0;) {
      Block4 l = dl == off ? k : r.Expect(dl, "##DL", "data list", 1, 8);
      if (dl != off && !seen.insert(dl).second) Fail(r.name, dl, "##DL chain loops");
      for (std::size_t i = 1; i < l.links.size(); ++i)
        AppendData(r, l.links[i], out, depth + 1, seen);
      dl = l.links.empty() ? 0 : l.links[0];
    }
  } else if (k.id == "##HL") {
    AppendData(r, r.Link(k, 0), out, depth + 1, seen);
  } else {
    Fail(r.name, off,
         "data block " + k.id +
             " unsupported (expected ##DT, ##DL, ##DZ or ##HL; column storage ##DV/##DI is MDF "
             "4.2)");
  }
}

}  // namespace

void File::AddChannel(ChannelInfo ci, const Layout& layout, Conversion conv, GroupInfo& group) {
  channels_.push_back(std::move(ci));
  layouts_.push_back(layout);
  conversions_.push_back(std::move(conv));
  if (channels_.back().master && group.master == static_cast<std::size_t>(-1) &&
      channels_.back().numeric)
    group.master = channels_.size() - 1;
}

// The block-by-block reading of an MDF 4 file behind File::Parse: the header, then per data
// group its channel groups, their channels with conversions, and the records. Errors are
// roughvib::Error naming the file, the block's byte offset, the field and the value.
struct File::Parser4 {
  File& f;
  Reader4 r;
  const std::string& name;

  // A channel group as the records of its data group need it.
  struct Cg {
    std::size_t group;
    std::uint64_t record_id;
    std::uint32_t length;  // data + invalidation bytes
    bool vlsd;
  };

  // ##HD at byte 64 (start time, comment), then the data group list. Throws for a missing
  // header block and a looping list.
  void Read() {
    Block4 hd = r.Expect(64, "##HD", "header block", 6, 8);
    const auto start_ns = r.At<std::uint64_t>(hd, 0);
    f.header_["start_time"] =
        binary::UnixTimeToIso(static_cast<std::int64_t>(start_ns / 1000000000ull),
                              static_cast<double>(start_ns % 1000000000ull) * 1e-9);
    f.header_["start_time_ns"] = start_ns;
    if (auto c = r.Text(r.Link(hd, 5), "header comment"); !c.empty()) f.header_["comment"] = c;
    WalkList(name, r.Link(hd, 0), "data group list",
             [&](std::uint64_t dg_off) { return DataGroup(dg_off); });
  }

  // The ##DG at `dg_off`: its channel groups, then its records. Returns the next data group's
  // link. Throws for a record id size other than 0, 1, 2, 4, 8 and a looping group list.
  std::uint64_t DataGroup(std::uint64_t dg_off) {
    Block4 dg = r.Expect(dg_off, "##DG", "data group", 4, 1);
    const std::uint8_t rec_id = dg.data[0];
    if (rec_id != 0 && rec_id != 1 && rec_id != 2 && rec_id != 4 && rec_id != 8)
      Fail(name, dg_off,
           "##DG record id size " + std::to_string(rec_id) + " (must be 0, 1, 2, 4 or 8)");
    std::vector<Cg> cgs;
    WalkList(name, r.Link(dg, 1), "channel group list",
             [&](std::uint64_t cg_off) { return ChannelGroup(cg_off, rec_id, cgs); });
    Records(dg, dg_off, rec_id, cgs);
    return r.Link(dg, 0);
  }

  // The ##CG at `cg_off` and its channels, appended to the file (and to `cgs`). Returns the
  // next channel group's link. Throws for a looping channel list.
  std::uint64_t ChannelGroup(std::uint64_t cg_off, std::uint8_t rec_id, std::vector<Cg>& cgs) {
    Block4 cg = r.Expect(cg_off, "##CG", "channel group", 6, 32);
    GroupInfo g;
    const auto record_id = r.At<std::uint64_t>(cg, 0);
    g.records = r.At<std::uint64_t>(cg, 8);
    const auto flags = r.At<std::uint16_t>(cg, 16);
    g.record_bytes = r.At<std::uint32_t>(cg, 24);
    const auto inval = r.At<std::uint32_t>(cg, 28);
    g.record_id_bytes = rec_id;
    g.acquisition_name = r.Text(r.Link(cg, 2), "channel group acquisition name");
    const std::size_t gi = f.groups_.size();
    cgs.push_back({gi, record_id, g.record_bytes + inval, (flags & 1) != 0});
    WalkList(name, r.Link(cg, 1), "channel list",
             [&](std::uint64_t cn_off) { return Channel(cn_off, gi, g); });
    f.groups_.push_back(g);
    f.data_.emplace_back();
    return r.Link(cg, 0);
  }

  // The ##CN at `cn_off` of group `gi`: name, type, bit layout, unit, comment and conversion,
  // appended to the file. Returns the next channel's link. Throws for bits outside the record.
  std::uint64_t Channel(std::uint64_t cn_off, std::size_t gi, GroupInfo& g) {
    Block4 cn = r.Expect(cn_off, "##CN", "channel", 8, 24);
    ChannelInfo ci;
    ci.group = gi;
    ci.name = r.Text(r.Link(cn, 2), "channel name");
    const std::uint8_t cn_type = cn.data[0];
    ci.sync_type = cn.data[1];
    const std::uint8_t dtype = cn.data[2];
    Layout L;
    L.bit_offset = cn.data[3];
    L.byte_offset = r.At<std::uint32_t>(cn, 4);
    L.bits = r.At<std::uint32_t>(cn, 8);
    ci.master = cn_type == 2 || cn_type == 3;
    ci.attributes["mdf_channel_type"] = cn_type;
    ci.attributes["mdf_data_type"] = dtype;
    ci.attributes["block_offset"] = cn_off;
    if (dtype <= 5) {
      L.type = dtype / 2;  // 0 uint, 1 int, 2 float
      L.big_endian = dtype % 2 == 1;
      // Not VLSD (1), a virtual master (3: the record index) or a virtual channel (6).
      ci.numeric = L.numeric() && cn_type != 1 && cn_type != 3 && cn_type != 6;
      if (ci.numeric && !L.fits(g.record_bytes))
        Fail(name, cn_off,
             "channel \"" + ci.name + "\": bits " +
                 std::to_string(L.byte_offset * 8 + L.bit_offset) + ".." +
                 std::to_string(L.byte_offset * 8 + L.bit_offset + L.bits) +
                 " lie outside the record of " + std::to_string(g.record_bytes) + " bytes");
    } else {
      L.type = 3;
    }
    ci.unit = r.Text(r.Link(cn, 6), "channel unit");
    ci.comment = r.Text(r.Link(cn, 7), "channel comment");
    Conversion conv = ReadConversion(r.Link(cn, 4), ci);
    f.AddChannel(std::move(ci), L, std::move(conv), g);
    return r.Link(cn, 0);
  }

  // The ##CC at `cc_off` of channel `ci` (identity for link 0): its values, text tables (into
  // ci.attributes), the unit when the channel has none, and ci.conversion. Unsupported types
  // are marked, not thrown; throws for values beyond the block and too few values for the type.
  Conversion ReadConversion(std::uint64_t cc_off, ChannelInfo& ci) {
    Conversion conv;  // identity
    if (cc_off == 0) return conv;
    Block4 cc = r.Expect(cc_off, "##CC", "conversion of channel \"" + ci.name + "\"", 4, 24);
    const std::uint8_t type = cc.data[0];
    const auto nref = r.At<std::uint16_t>(cc, 4);
    const auto nval = r.At<std::uint16_t>(cc, 6);
    if (std::size_t{24} + 8u * nval > cc.data.size())
      Fail(name, cc_off,
           "##CC of channel \"" + ci.name + "\" declares " + std::to_string(nval) + " values in " +
               std::to_string(cc.data.size()) + " data bytes");
    for (std::uint16_t i = 0; i < nval; ++i) conv.p.push_back(r.At<double>(cc, 24 + 8u * i));
    if (ci.unit.empty()) ci.unit = r.Text(r.Link(cc, 1), "conversion unit");
    auto need = [&](std::size_t n) {
      if (conv.p.size() < n)
        Fail(name, cc_off,
             "##CC type " + std::to_string(type) + " of channel \"" + ci.name + "\" has " +
                 std::to_string(conv.p.size()) + " values, needs " + std::to_string(n));
    };
    switch (type) {
      case 0:
        break;
      case 1:
        need(2);
        conv.kind = kLinear;
        ci.conversion = "linear";
        break;
      case 2:
        need(6);
        conv.kind = kRational;
        ci.conversion = "rational";
        break;
      case 4:
      case 5:
        if (conv.p.size() < 2 || conv.p.size() % 2) need(conv.p.size() + 1);
        conv.kind = type == 4 ? kTableInterp : kTableNearest;
        ci.conversion = type == 4 ? "table (interpolated)" : "table (no interpolation)";
        break;
      case 7:
      case 8:
        conv.kind = type == 7 ? kValueToText : kRangeToText;
        ci.conversion = type == 7 ? "value to text" : "value range to text";
        TextTable(cc, type, conv, ci);
        (void)nref;
        break;
      default: {
        static const char* names[] = {"identity",
                                      "linear",
                                      "rational",
                                      "algebraic (text formula)",
                                      "value to value with interpolation",
                                      "value to value without interpolation",
                                      "value range to value",
                                      "value to text",
                                      "value range to text",
                                      "text to value",
                                      "text to text",
                                      "bitfield text"};
        conv.kind = kUnsupported;
        conv.why = std::string("MDF4 conversion type ") + std::to_string(type) + " (" +
                   (type < 12 ? names[type] : "unknown") + ")";
        ci.conversion = "unsupported: " + conv.why;
      }
    }
    return conv;
  }

  // The texts of a value-to-text (type 7) or range-to-text (8) ##CC into ci.attributes
  // ("text_table", "text_default"); the raw values stay the samples.
  void TextTable(const Block4& cc, std::uint8_t type, const Conversion& conv, ChannelInfo& ci) {
    nlohmann::json table = nlohmann::json::array();
    const std::size_t n = type == 7 ? conv.p.size() : conv.p.size() / 2;
    for (std::size_t i = 0; i < n && 4 + i < cc.links.size(); ++i) {
      std::uint64_t ref = cc.links[4 + i];
      std::string text;
      if (ref) {
        Block4 t = r.Get(ref, "conversion text");
        text = t.id == "##TX" || t.id == "##MD" ? CString(t.data.data(), t.data.size())
                                                : "(" + t.id + ")";
      }
      if (type == 7)
        table.push_back({{"value", conv.p[i]}, {"text", text}});
      else
        table.push_back({{"min", conv.p[2 * i]}, {"max", conv.p[2 * i + 1]}, {"text", text}});
    }
    if (4 + n < cc.links.size() && cc.links[4 + n]) {
      Block4 t = r.Get(cc.links[4 + n], "default conversion text");
      if (t.id == "##TX") ci.attributes["text_default"] = CString(t.data.data(), t.data.size());
    }
    ci.attributes["text_table"] = table;
  }

  // The records of data group `dg` (DT, DL, DZ, HL blocks) into each channel group's data:
  // kept whole for one group without record ids, else split by record id (VLSD records
  // skipped). A group holding fewer records than it declares is read as far as it goes, with a
  // warning. Throws for several groups without record ids and for an unknown record id.
  void Records(const Block4& dg, std::uint64_t dg_off, std::uint8_t rec_id,
               const std::vector<Cg>& cgs) {
    std::vector<std::uint8_t> raw;
    std::set<std::uint64_t> seen;
    AppendData(r, r.Link(dg, 2), raw, 0, seen);
    if (cgs.size() == 1 && rec_id == 0) {
      f.data_[cgs[0].group] = std::move(raw);
    } else {
      if (rec_id == 0)
        Fail(name, dg_off,
             "##DG holds " + std::to_string(cgs.size()) + " channel groups but no record ids");
      std::map<std::uint64_t, const Cg*> by_id;
      for (const auto& c : cgs) by_id[c.record_id] = &c;
      std::uint64_t pos = 0;
      while (pos < raw.size()) {
        if (raw.size() - pos < rec_id) break;
        std::uint64_t id = 0;
        for (int i = rec_id - 1; i >= 0; --i)
          id = (id << 8) | raw[pos + static_cast<std::size_t>(i)];
        auto it = by_id.find(id);
        if (it == by_id.end())
          Fail(name, dg_off,
               "unsorted data group: record id " + std::to_string(id) + " at data byte " +
                   std::to_string(pos) + " matches no channel group");
        pos += rec_id;
        std::uint64_t len = it->second->length;
        if (it->second->vlsd) {
          if (raw.size() - pos < 4) break;
          len = binary::Load<std::uint32_t>(raw.data() + pos, false);
          pos += 4;
        }
        if (raw.size() - pos < len) break;
        if (!it->second->vlsd) {
          auto& d = f.data_[it->second->group];
          d.insert(d.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
                   raw.begin() + static_cast<std::ptrdiff_t>(pos + len));
        }
        pos += len;
      }
      for (const auto& c : cgs) f.groups_[c.group].record_id_bytes = 0;  // ids stripped
    }
    for (const auto& c : cgs) {
      GroupInfo& g = f.groups_[c.group];
      const std::uint64_t stride = std::uint64_t{g.record_id_bytes} + c.length;
      const std::uint64_t have = stride ? f.data_[c.group].size() / stride : 0;
      if (c.vlsd) {  // variable-length signal data of another group's channel, not records
        g.records = 0;
        continue;
      }
      if (have < g.records) {
        f.warnings_.push_back(name + ": channel group " + std::to_string(c.group) + " declares " +
                              std::to_string(g.records) + " records but the data blocks hold " +
                              std::to_string(have) + "; reading " + std::to_string(have));
        g.records = have;
      }
      g.record_bytes = c.length;  // stride includes invalidation bytes
    }
  }
};

// ---- MDF 3 -----------------------------------------------------------------------------------

namespace {

// Bounds-checked access to the blocks of an MDF 3 file (16-bit sizes, 32-bit links, the byte
// order of the ID block).
struct Reader3 {
  const std::vector<std::uint8_t>& b;
  const std::string& name;
  bool be;

  // The block at `off`: id `id` (two characters), at least `min` bytes. Throws naming `what`,
  // the offset and the size for a link outside the file, a wrong id and a bad size.
  std::span<const std::uint8_t> Block(std::uint32_t off, const char* id, std::size_t min,
                                      const std::string& what) const {
    if (off < 64 || off > b.size() || b.size() - off < 4)
      Fail(name, off, what + ": link " + Hex(off) + " points outside the file");
    if (std::memcmp(b.data() + off, id, 2) != 0)
      Fail(name, off,
           what + ": block id \"" + CString(b.data() + off, 2) + "\", expected \"" + id + "\"");
    const std::uint16_t size = binary::Load<std::uint16_t>(b.data() + off + 2, be);
    if (size < min || size > b.size() - off)
      Fail(name, off,
           what + ": " + id + " block size " + std::to_string(size) + " (needs " +
               std::to_string(min) + ", file has " + std::to_string(b.size() - off) +
               " bytes from here)");
    return std::span<const std::uint8_t>(b.data() + off, size);
  }
  // Fields at byte `p` of a block (callers stay within the block's minimum size).
  std::uint16_t U16(std::span<const std::uint8_t> k, std::size_t p) const {
    return binary::Load<std::uint16_t>(k.data() + p, be);
  }
  std::uint32_t U32(std::span<const std::uint8_t> k, std::size_t p) const {
    return binary::Load<std::uint32_t>(k.data() + p, be);
  }
  double F64(std::span<const std::uint8_t> k, std::size_t p) const {
    return binary::Load<double>(k.data() + p, be);
  }
  // Text of the TX block at `off` ("" for link 0).
  std::string Text(std::uint32_t off, const std::string& what) const {
    if (off == 0) return "";
    auto k = Block(off, "TX", 4, what);
    return CString(k.data() + 4, k.size() - 4);
  }
};

}  // namespace

// The block-by-block reading of an MDF 3 file behind File::Parse: the header, then per data
// group its channel groups, their channels with conversions, and the records. Errors are
// roughvib::Error naming the file, the block's byte offset, the field and the value.
struct File::Parser3 {
  File& f;
  Reader3 r;
  const std::string& name;

  // A channel group as the records of its data group need it.
  struct Cg {
    std::size_t group;
    std::uint16_t id;
    std::uint16_t size;
  };

  // HD at byte 64 (date, time, author, ..., comment), then the data group list. Throws for a
  // missing header block and a looping list.
  void Read() {
    auto hd = r.Block(64, "HD", 164, "header block");
    f.header_["date"] = CString(hd.data() + 18, 10);
    f.header_["time"] = CString(hd.data() + 28, 8);
    f.header_["author"] = CString(hd.data() + 36, 32);
    f.header_["organisation"] = CString(hd.data() + 68, 32);
    f.header_["project"] = CString(hd.data() + 100, 32);
    f.header_["subject"] = CString(hd.data() + 132, 32);
    if (auto c = r.Text(r.U32(hd, 8), "header comment"); !c.empty()) f.header_["comment"] = c;
    WalkList(name, r.U32(hd, 4), "data group list",
             [&](std::uint32_t dg_off) { return DataGroup(dg_off); });
  }

  // The DG at `dg_off`: its channel groups, then its records. Returns the next data group's
  // link. Throws for more than 2 record ids and a looping group list.
  std::uint32_t DataGroup(std::uint32_t dg_off) {
    auto dg = r.Block(dg_off, "DG", 24, "data group");
    const std::uint16_t n_ids = r.U16(dg, 22);
    if (n_ids > 2)
      Fail(name, dg_off + 22,
           "DG number of record ids " + std::to_string(n_ids) + " (must be 0, 1 or 2)");
    const std::uint32_t data_off = r.U32(dg, 16);
    std::vector<Cg> cgs;
    WalkList(name, r.U32(dg, 8), "channel group list",
             [&](std::uint32_t cg_off) { return ChannelGroup(cg_off, n_ids, cgs); });
    // Records: sorted (one CG) are copied straight; several CGs are split by record id.
    if (data_off != 0 && !cgs.empty()) {
      if (data_off > r.b.size())
        Fail(name, dg_off + 16, "DG data link " + Hex(data_off) + " points outside the file");
      if (cgs.size() == 1)
        SortedRecords(data_off, n_ids, cgs[0]);
      else
        UnsortedRecords(dg_off, data_off, n_ids, cgs);
    }
    return r.U32(dg, 4);
  }

  // The CG at `cg_off` and its channels, appended to the file (and to `cgs`). Returns the next
  // channel group's link. Throws for a looping channel list.
  std::uint32_t ChannelGroup(std::uint32_t cg_off, std::uint16_t n_ids, std::vector<Cg>& cgs) {
    auto cg = r.Block(cg_off, "CG", 26, "channel group");
    GroupInfo g;
    g.record_bytes = r.U16(cg, 20);
    g.records = r.U32(cg, 22);
    g.record_id_bytes = n_ids;  // 0, or 1 byte before (and 1 after when 2)
    g.acquisition_name = r.Text(r.U32(cg, 12), "channel group comment");
    const std::size_t gi = f.groups_.size();
    cgs.push_back({gi, r.U16(cg, 16), static_cast<std::uint16_t>(g.record_bytes)});
    WalkList(name, r.U32(cg, 8), "channel list",
             [&](std::uint32_t cn_off) { return Channel(cn_off, gi, g); });
    f.groups_.push_back(g);
    f.data_.emplace_back();
    return r.U32(cg, 4);
  }

  // The CN at `cn_off` of group `gi`: name (long name if any), comment, type, bit layout and
  // conversion, appended to the file. Returns the next channel's link. Throws for bits outside
  // the record.
  std::uint32_t Channel(std::uint32_t cn_off, std::size_t gi, GroupInfo& g) {
    auto cn = r.Block(cn_off, "CN", 218, "channel");
    ChannelInfo ci;
    ci.group = gi;
    ci.name = CString(cn.data() + 26, 32);
    if (cn.size() >= 222)
      if (auto ln = r.Text(r.U32(cn, 218), "channel long name"); !ln.empty()) ci.name = ln;
    ci.comment = CString(cn.data() + 58, 128);
    const std::uint16_t ctype = r.U16(cn, 24);
    ci.master = ctype == 1;
    ci.sync_type = ctype == 1 ? 1 : 0;
    Layout L;
    std::uint32_t bit = r.U16(cn, 186);
    if (cn.size() >= 228) bit += 8u * r.U16(cn, 226);
    L.byte_offset = bit / 8;
    L.bit_offset = bit % 8;
    L.bits = r.U16(cn, 188);
    const std::uint16_t dt = r.U16(cn, 190);
    ci.attributes["mdf_data_type"] = dt;
    ci.attributes["block_offset"] = cn_off;
    switch (dt) {
      case 0:
      case 9:
      case 13:
        L.type = 0;
        L.big_endian = dt == 9 || (dt == 0 && r.be);
        break;
      case 1:
      case 10:
      case 14:
        L.type = 1;
        L.big_endian = dt == 10 || (dt == 1 && r.be);
        break;
      case 2:
      case 3:
      case 11:
      case 12:
      case 15:
      case 16:
        L.type = 2;
        L.big_endian = dt == 11 || dt == 12 || ((dt == 2 || dt == 3) && r.be);
        break;
      default:
        L.type = 3;
    }
    ci.numeric = L.numeric();
    if (ci.numeric && !L.fits(g.record_bytes))
      Fail(name, cn_off,
           "channel \"" + ci.name + "\": bits lie outside the record of " +
               std::to_string(g.record_bytes) + " bytes");
    Conversion conv = ReadConversion(r.U32(cn, 8), ci);
    f.AddChannel(std::move(ci), L, std::move(conv), g);
    return r.U32(cn, 4);
  }

  // The CC at `cc_off` of channel `ci` (identity for link 0): unit, parameters, text table
  // (into ci.attributes) and ci.conversion. Unsupported types are marked, not thrown; throws for
  // parameters beyond the block.
  Conversion ReadConversion(std::uint32_t cc_off, ChannelInfo& ci) {
    Conversion conv;  // identity
    if (cc_off == 0) return conv;
    auto cc = r.Block(cc_off, "CC", 46, "conversion of channel \"" + ci.name + "\"");
    ci.unit = CString(cc.data() + 22, 20);
    const std::uint16_t type = r.U16(cc, 42);
    const std::uint16_t n = r.U16(cc, 44);
    auto params = [&](std::size_t count, std::size_t stride) {
      if (46 + count * stride > cc.size())
        Fail(name, cc_off,
             "CC type " + std::to_string(type) + " of channel \"" + ci.name + "\" declares " +
                 std::to_string(count) + " entries in a " + std::to_string(cc.size()) +
                 "-byte block");
    };
    switch (type) {
      case 65535:
        break;
      case 0:
        params(2, 8);
        conv.kind = kLinear;
        conv.p = {r.F64(cc, 46), r.F64(cc, 54)};
        ci.conversion = "linear";
        break;
      case 9:
      case 6:
        params(6, 8);
        for (int i = 0; i < 6; ++i) conv.p.push_back(r.F64(cc, 46 + 8 * i));
        conv.kind = type == 9 ? kRational : kPoly3;
        ci.conversion = type == 9 ? "rational" : "polynomial";
        break;
      case 1:
      case 2:
        params(2u * n, 8);
        for (std::uint16_t i = 0; i < 2 * n; ++i) conv.p.push_back(r.F64(cc, 46 + 8u * i));
        conv.kind = type == 1 ? kTableInterp : kTableNearest;
        ci.conversion = type == 1 ? "table (interpolated)" : "table (no interpolation)";
        break;
      case 11: {
        params(n, 40);
        nlohmann::json table = nlohmann::json::array();
        for (std::uint16_t i = 0; i < n; ++i)
          table.push_back({{"value", r.F64(cc, 46 + 40u * i)},
                           {"text", CString(cc.data() + 54 + 40u * i, 32)}});
        conv.kind = kValueToText;
        ci.conversion = "value to text";
        ci.attributes["text_table"] = table;
        break;
      }
      default: {
        conv.kind = kUnsupported;
        const char* nm = type == 7     ? "exponential"
                         : type == 8   ? "logarithmic"
                         : type == 10  ? "ASAM-MCD2 text formula"
                         : type == 12  ? "text range table"
                         : type == 132 ? "date"
                         : type == 133 ? "time"
                                       : "unknown";
        conv.why = "MDF3 conversion type " + std::to_string(type) + " (" + nm + ")";
        ci.conversion = "unsupported: " + conv.why;
      }
    }
    return conv;
  }

  // One channel group's records from `data_off`, record ids (one byte before, and one after
  // when n_ids = 2) dropped. Fewer records than declared are read with a warning.
  void SortedRecords(std::uint32_t data_off, std::uint16_t n_ids, const Cg& c) {
    const auto& b = r.b;
    const std::uint64_t avail = b.size() - data_off;
    GroupInfo& g = f.groups_[c.group];
    const std::uint64_t stride = std::uint64_t{g.record_bytes} + n_ids;
    std::uint64_t want = g.records * stride;
    if (stride == 0) want = 0;
    if (want > avail) {
      const std::uint64_t have = avail / stride;
      f.warnings_.push_back(name + ": channel group " + std::to_string(c.group) + " declares " +
                            std::to_string(g.records) + " records, the file holds " +
                            std::to_string(have));
      g.records = have;
      want = have * stride;
    }
    auto& d = f.data_[c.group];
    if (n_ids == 0) {
      d.assign(b.begin() + data_off, b.begin() + static_cast<std::ptrdiff_t>(data_off + want));
    } else {
      d.reserve(g.records * g.record_bytes);
      for (std::uint64_t k = 0; k < g.records; ++k) {
        const auto at = static_cast<std::ptrdiff_t>(data_off + k * stride + 1);
        d.insert(d.end(), b.begin() + at, b.begin() + at + g.record_bytes);
      }
      g.record_id_bytes = 0;
    }
  }

  // Records of several channel groups from `data_off`, told apart by their leading record id
  // (ids dropped). Groups holding fewer records than declared are read with a warning. Throws
  // without record ids and for an unknown id.
  void UnsortedRecords(std::uint32_t dg_off, std::uint32_t data_off, std::uint16_t n_ids,
                       const std::vector<Cg>& cgs) {
    const auto& b = r.b;
    if (n_ids == 0)
      Fail(name, dg_off,
           "DG holds " + std::to_string(cgs.size()) + " channel groups but no record ids");
    std::map<std::uint16_t, const Cg*> by_id;
    for (const auto& c : cgs) by_id[c.id] = &c;
    std::vector<std::uint64_t> count(f.groups_.size(), 0);
    std::uint64_t pos = data_off, total = 0, expect = 0;
    for (const auto& c : cgs) expect += f.groups_[c.group].records;
    while (total < expect && pos < b.size()) {
      auto it = by_id.find(b[pos]);
      if (it == by_id.end())
        Fail(
            name, pos,
            "record id " + std::to_string(b[pos]) + " matches no channel group of this data group");
      const std::uint64_t len = it->second->size + n_ids;
      if (b.size() - pos < len) break;
      auto& d = f.data_[it->second->group];
      d.insert(d.end(), b.begin() + static_cast<std::ptrdiff_t>(pos + 1),
               b.begin() + static_cast<std::ptrdiff_t>(pos + 1 + it->second->size));
      ++count[it->second->group];
      pos += len;
      ++total;
    }
    for (const auto& c : cgs) {
      f.groups_[c.group].record_id_bytes = 0;
      if (count[c.group] < f.groups_[c.group].records) {
        f.warnings_.push_back(name + ": channel group " + std::to_string(c.group) + " declares " +
                              std::to_string(f.groups_[c.group].records) +
                              " records, the file holds " + std::to_string(count[c.group]));
        f.groups_[c.group].records = count[c.group];
      }
    }
  }
};

// Checks the identification block, then reads the MDF 3 or 4 block tree.
void File::Parse() {
  const auto& b = bytes_;
  if (b.size() < 64)
    Fail(
        name_, 0,
        "too short for an MDF identification block (" + std::to_string(b.size()) + " of 64 bytes)");
  if (std::memcmp(b.data(), "MDF     ", 8) != 0 && std::memcmp(b.data(), "UnFinMF ", 8) != 0)
    Fail(name_, 0, "file identifier is \"" + CString(b.data(), 8) + "\", expected \"MDF     \"");
  if (std::memcmp(b.data(), "UnFinMF ", 8) == 0)
    Fail(name_, 0,
         "file identifier \"UnFinMF\": the writer did not finalise this MDF file (unsupported)");
  version_ = binary::Load<std::uint16_t>(b.data() + 28, false);
  header_["program"] = CString(b.data() + 16, 8);
  header_["version_string"] = CString(b.data() + 8, 8);
  if (version_ >= 400 && version_ < 500)
    Parser4{*this, Reader4{b, name_}, name_}.Read();
  else if (version_ >= 200 && version_ < 400)
    Parser3{*this, Reader3{b, name_, binary::Load<std::uint16_t>(b.data() + 24, false) != 0}, name_}
        .Read();
  else
    Fail(name_, 28, "MDF version number " + std::to_string(version_) + " is not 2xx, 3xx or 4xx");
}

// ---- samples ---------------------------------------------------------------------------------

std::vector<double> File::ReadRaw(std::size_t idx) const {
  if (idx >= channels_.size())
    throw Error(name_ + ": channel index " + std::to_string(idx) + " out of range");
  const ChannelInfo& ci = channels_[idx];
  if (!ci.numeric)
    throw Error(name_ + ": channel \"" + ci.name + "\" is not numeric (MDF data type " +
                ci.attributes["mdf_data_type"].dump() + ")");
  const GroupInfo& g = groups_[ci.group];
  const Layout& L = layouts_[idx];
  const auto& d = data_[ci.group];
  const std::uint64_t stride = std::uint64_t{g.record_id_bytes} + g.record_bytes;
  const std::uint64_t n = stride ? std::min<std::uint64_t>(g.records, d.size() / stride) : 0;
  std::vector<double> out(n);
  const std::uint32_t nbytes = (L.bit_offset + L.bits + 7) / 8;
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::uint8_t* p = d.data() + k * stride + g.record_id_bytes + L.byte_offset;
    if (L.type == 2) {
      out[k] = L.bits == 32 ? static_cast<double>(binary::Load<float>(p, L.big_endian))
                            : binary::Load<double>(p, L.big_endian);
      continue;
    }
    std::uint64_t v = 0;
    for (std::uint32_t i = 0; i < nbytes; ++i) {
      const std::uint8_t byte = L.big_endian ? p[i] : p[nbytes - 1 - i];
      v = (v << 8) | byte;
    }
    v >>= L.bit_offset;
    if (L.bits < 64) v &= (std::uint64_t{1} << L.bits) - 1;
    if (L.type == 1) {
      if (L.bits < 64 && (v >> (L.bits - 1)) & 1) v |= ~((std::uint64_t{1} << L.bits) - 1);
      out[k] = static_cast<double>(static_cast<std::int64_t>(v));
    } else {
      out[k] = static_cast<double>(v);
    }
  }
  return out;
}

std::vector<double> File::ReadPhysical(std::size_t idx) const {
  std::vector<double> v = ReadRaw(idx);
  const Conversion& c = conversions_[idx];
  const auto& p = c.p;
  // A damaged conversion block can hold fewer parameters than its kind uses (the MDF fuzzer:
  // a table with none, read at p[0]).
  const std::size_t needs = c.kind == kLinear                                   ? 2
                            : c.kind == kRational || c.kind == kPoly3           ? 6
                            : c.kind == kTableInterp || c.kind == kTableNearest ? 2
                                                                                : 0;
  if (p.size() < needs)
    throw Error(name_ + ": channel \"" + channels_[idx].name + "\": its conversion holds " +
                std::to_string(p.size()) + " parameter(s), needs " + std::to_string(needs) +
                " (damaged conversion block)");
  switch (c.kind) {
    case kIdentity:
    case kValueToText:
    case kRangeToText:
      break;
    case kLinear:
      for (double& x : v) x = p[1] * x + p[0];
      break;
    case kRational:
      for (double& x : v) x = (p[0] * x * x + p[1] * x + p[2]) / (p[3] * x * x + p[4] * x + p[5]);
      break;
    case kPoly3:
      for (double& x : v) {
        double y = x - p[4] - p[5];
        x = (p[1] - p[3] * y) / (p[2] * y - p[0]);
      }
      break;
    case kTableInterp:
    case kTableNearest: {
      const std::size_t n = p.size() / 2;
      for (double& x : v) {
        // NaN fails both end tests below and would index past a one-entry table (the MDF
        // fuzzer); it stays NaN, and a one-entry table is a constant.
        if (std::isnan(x)) continue;
        if (x <= p[0] || n == 1) {
          x = p[1];
          continue;
        }
        if (x >= p[2 * (n - 1)]) {
          x = p[2 * n - 1];
          continue;
        }
        std::size_t i = 0;
        while (i + 1 < n && p[2 * (i + 1)] < x) ++i;
        const double k0 = p[2 * i], k1 = p[2 * i + 2], v0 = p[2 * i + 1], v1 = p[2 * i + 3];
        if (c.kind == kTableInterp)
          x = k1 == k0 ? v0 : v0 + (x - k0) * (v1 - v0) / (k1 - k0);
        else
          x = (x - k0) <= (k1 - x) ? v0 : v1;
      }
      break;
    }
    default:
      throw Error(name_ + ": channel \"" + channels_[idx].name + "\" uses " + c.why +
                  ", which roughvib does not support (supported: identity, linear, rational, "
                  "polynomial, value-to-value "
                  "tables; value-to-text keeps raw values)");
  }
  return v;
}

// ---- record ----------------------------------------------------------------------------------

namespace {

// The time base of one channel group (GroupTimeBase).
struct GroupTime {
  double t0 = 0, dt = 0;
  std::vector<double> t;  // master channel values [s]; empty when the sample rate is given
  bool resample = false;  // the master is not uniform: channels go onto t0 + k dt
  std::optional<double> jitter_max_s;  // from the master: its largest deviation from the grid [s]
};

// The time base of group `gi`: the given rate (--rate-Hz), else the group's time master channel
// in s, increasing and on a uniform grid within options.max_time_jitter (or marked for resampling
// when options.resample). Says where it came from in `gj`. Returns nullopt, with a warning in
// `rec`, when the master holds no complete record. Throws for a group without a time master,
// a master whose unit is not a time, a single record, and times that do not increase or
// (without resampling) are not uniform.
std::optional<GroupTime> GroupTimeBase(const File& f, std::size_t gi, const ImportOptions& options,
                                       nlohmann::json& gj, Record& rec) {
  const auto& chans = f.channels();
  const GroupInfo& g = f.groups()[gi];
  GroupTime tb;
  const bool time_master =
      g.master != static_cast<std::size_t>(-1) && chans[g.master].sync_type == 1;
  if (const auto given = GivenRate(options, kRateUse)) {
    tb.dt = 1.0 / *given;
    gj["time_base_from"] = "--rate-Hz (campaign key \"rate_Hz\")";
    return tb;
  }
  if (!time_master)
    throw Error(f.name() + ": channel group " + std::to_string(gi) +
                " has no time master channel; give the sample "
                "rate (--rate-Hz, campaign key \"rate_Hz\")");
  const ChannelInfo& master = chans[g.master];
  std::vector<double>& t = tb.t;
  t = f.ReadPhysical(g.master);
  if (t.empty()) {
    rec.warnings.push_back(f.name() + ": channel group " + std::to_string(gi) +
                           " holds no complete record: skipped");
    return std::nullopt;
  }
  const auto si = ToSi(master.unit.empty() ? "s" : master.unit);
  if (!si || si->quantity != Quantity::kTime)
    throw Error(f.name() + ": master channel \"" + master.name + "\" of group " +
                std::to_string(gi) + " has unit \"" + master.unit + "\", expected a time unit");
  for (double& x : t) x = si->scale * x + si->offset;
  tb.t0 = t[0];
  if (t.size() == 1) {
    throw Error(f.name() + ": group " + std::to_string(gi) +
                " has a single record: its sample interval is unknown; "
                "give the sample rate (--rate-Hz, campaign key \"rate_Hz\")");
  }
  const internal::TimeBase grid = internal::CheckTimeBase(t, options.max_time_jitter);
  if (grid.bad != 0 && (grid.non_increasing || !options.resample))
    throw Error(
        f.name() + ": master channel \"" + master.name + "\" of group " + std::to_string(gi) +
        ", sample " + std::to_string(grid.bad) + ": " + grid.why +
        (grid.non_increasing
             ? ""
             : "; pass --resample (campaign key \"resample\") to interpolate onto a uniform grid"));
  tb.t0 = grid.t0;
  tb.dt = grid.dt;
  tb.jitter_max_s = grid.jitter_max_s;
  tb.resample = grid.bad != 0;
  gj["time_base_from"] = "master channel " + master.name;
  gj["time_jitter_max_s"] = grid.jitter_max_s;
  if (tb.resample) {
    gj["resampled"] = {{"method", "linear"}, {"dt_s", tb.dt}};
    rec.warnings.push_back(f.name() + ": group " + std::to_string(gi) +
                           ": non-uniform master channel \"" + master.name +
                           "\" resampled linearly to dt = " + std::to_string(tb.dt) + " s");
  }
  return tb;
}

// File channel `i` of group `gi` as a record channel on the group's time base: physical values
// (resampled when tb.resample) converted to SI, named with its group when `count` says the name
// recurs. Returns nullopt, with a warning in `rec`, for non-numeric channels and unsupported
// conversions; an unknown unit is a warning too (values kept as stored).
std::optional<Channel> GroupChannel(const File& f, std::size_t i, std::size_t gi,
                                    const GroupTime& tb, const std::map<std::string, int>& count,
                                    Record& rec) {
  const ChannelInfo& ci = f.channels()[i];
  if (!ci.numeric) {
    rec.warnings.push_back(f.name() + ": channel \"" + ci.name + "\" (group " + std::to_string(gi) +
                           ") is not numeric: not imported");
    return std::nullopt;
  }
  if (ci.conversion.starts_with("unsupported")) {
    rec.warnings.push_back(f.name() + ": channel \"" + ci.name + "\" (group " + std::to_string(gi) +
                           ") uses " + ci.conversion.substr(13) + ": not imported");
    return std::nullopt;
  }
  Channel ch;
  ch.name = count.at(ci.name) > 1 ? ci.name + " [group " + std::to_string(gi) + "]" : ci.name;
  ch.samples = f.ReadPhysical(i);
  if (tb.resample)
    ch.samples =
        internal::ResampleLinear(tb.t, ch.samples, tb.t0, tb.dt, internal::GridEnd::kUniform);
  ch.t0_s = tb.t0;
  ch.dt_s = tb.dt;
  if (!internal::SetChannelUnit(ch, ci.unit, internal::UnknownUnit::kLeaveEmpty) &&
      !ci.unit.empty())
    rec.warnings.push_back(f.name() + ": channel \"" + ci.name + "\": unit \"" + ci.unit +
                           "\" not recognised; samples kept as stored, unit left empty");
  if (ch.si_scale != 1 || ch.si_offset != 0)
    for (double& x : ch.samples) x = ch.si_scale * x + ch.si_offset;
  ch.attributes = ci.attributes;
  ch.attributes["mdf_group"] = gi;
  ch.attributes["conversion"] = ci.conversion;
  if (!ci.comment.empty()) ch.attributes["comment"] = ci.comment;
  if (tb.jitter_max_s) ch.attributes["time_jitter_max_s"] = *tb.jitter_max_s;
  return ch;
}

}  // namespace

Record ReadRecordFromFile(const File& f, const ImportOptions& options) {
  Record rec;
  rec.source_file = f.name();
  rec.source_format = "mdf";
  rec.warnings = f.warnings();
  rec.attributes["mdf_version"] = f.version();
  rec.attributes["header"] = f.header();
  const auto& chans = f.channels();
  std::map<std::string, int> count;
  for (const auto& c : chans)
    if (!c.master) ++count[c.name];
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t gi = 0; gi < f.groups().size(); ++gi) {
    const GroupInfo& g = f.groups()[gi];
    nlohmann::json gj = {
        {"index", gi}, {"records", g.records}, {"acquisition_name", g.acquisition_name}};
    const std::optional<GroupTime> tb =
        g.records == 0 ? std::nullopt : GroupTimeBase(f, gi, options, gj, rec);
    if (tb)
      for (std::size_t i = 0; i < chans.size(); ++i)
        if (chans[i].group == gi && i != g.master && !chans[i].master)
          if (auto ch = GroupChannel(f, i, gi, *tb, count, rec))
            rec.channels.push_back(std::move(*ch));
    groups.push_back(gj);
  }
  rec.attributes["groups"] = groups;
  if (rec.channels.empty())
    throw Error(f.name() + ": no numeric channel with a supported conversion and samples");
  return rec;
}

namespace {

int SniffMdf(std::span<const std::uint8_t> h, std::string_view ext) {
  if (h.size() >= 8 &&
      (std::memcmp(h.data(), "MDF     ", 8) == 0 || std::memcmp(h.data(), "UnFinMF ", 8) == 0))
    return 100;
  return ext == ".mf4" || ext == ".mdf" ? 5 : 0;
}

std::unique_ptr<RecordSource> OpenMdf(const std::string& path, const ImportOptions& options) {
  return WholeRecordSource(ReadRecordFromFile(File::Open(path), options), "mdf");
}

std::unique_ptr<RecordSource> OpenMdfBytes(std::string_view data, const std::string& name,
                                           const ImportOptions& options) {
  const File f = File::FromBytes(std::vector<std::uint8_t>(data.begin(), data.end()), name);
  return WholeRecordSource(ReadRecordFromFile(f, options), "mdf");
}

}  // namespace
}  // namespace roughvib::io::mdf

namespace roughvib::io {
FormatReader MdfFormat() {
  return FormatReader{"mdf",         {".mf4", ".mdf", ".dat"}, mdf::kRateUse, &mdf::SniffMdf,
                      &mdf::OpenMdf, &mdf::OpenMdfBytes};
}
}  // namespace roughvib::io
