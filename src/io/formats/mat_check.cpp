// MAT-file layouts: MathWorks, "MAT-File Format" (v4 matrix headers; v5 data elements, small
// data element format, miCOMPRESSED, array flags, dimensions, name, class-specific parts).
#include "io/formats/mat_check.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>

#include <vector>

#include "io/formats/binary_common.h"

namespace roughvib::io::mat {
namespace {

using binary::Fail;

constexpr std::uint32_t miINT8 = 1, miUINT8 = 2, miINT32 = 5, miUINT32 = 6, miMATRIX = 14,
                        miCOMPRESSED = 15, miUTF8 = 16;

int TypeSize(std::uint32_t t) {
  switch (t) {
    case 1:
    case 2:
    case 16:
      return 1;
    case 3:
    case 4:
    case 17:
      return 2;
    case 5:
    case 6:
    case 7:
    case 18:
      return 4;
    case 9:
    case 12:
    case 13:
      return 8;
    default:
      return 0;
  }
}

struct Tag {
  std::uint32_t type = 0;
  std::uint64_t bytes = 0;
  std::uint64_t data = 0;  // offset of the data in the buffer
  std::uint64_t next = 0;  // offset of the next element
};

struct Walker {
  std::span<const std::uint8_t> buf;
  bool be;
  std::string name;
  std::uint64_t base;  // file offset of buf[0] (compressed elements: the element's offset)
  bool inflated;       // offsets inside a decompressed stream are reported as such

  [[noreturn]] void Err(std::uint64_t at, const std::string& what) const {
    if (inflated)
      Fail(name, base, what + " (at byte " + std::to_string(at) + " of the decompressed element)");
    Fail(name, base + at, what);
  }

  Tag ReadTag(std::uint64_t pos, std::uint64_t end, const std::string& what) const {
    if (end - pos < 8)
      Err(pos, "truncated " + what + ": element tag needs 8 bytes, " + std::to_string(end - pos) +
                   " left");
    Tag t;
    std::uint32_t w = binary::Load<std::uint32_t>(buf.data() + pos, be);
    if (w >> 16) {  // small data element: size in the upper 16 bits, data in the next 4 bytes
      t.type = w & 0xFFFF;
      t.bytes = w >> 16;
      if (t.bytes > 4)
        Err(pos,
            what + ": small data element declares " + std::to_string(t.bytes) + " bytes (max 4)");
      t.data = pos + 4;
      t.next = pos + 8;
    } else {
      t.type = w;
      t.bytes = binary::Load<std::uint32_t>(buf.data() + pos + 4, be);
      t.data = pos + 8;
      if (t.bytes > end - t.data)
        Err(pos, what + ": element (type " + std::to_string(t.type) + ") declares " +
                     std::to_string(t.bytes) + " bytes but only " + std::to_string(end - t.data) +
                     " remain");
      std::uint64_t padded = t.type == miCOMPRESSED ? t.bytes : (t.bytes + 7) / 8 * 8;
      t.next = std::min(end, t.data + padded);
    }
    return t;
  }

  std::vector<std::string>* names = nullptr;

  void Matrix(std::uint64_t start, std::uint64_t end, const std::string& var, int depth) const {
    if (depth > 64) Err(start, "variable " + var + ": nesting deeper than 64 levels");
    if (start == end) return;  // empty miMATRIX (empty cell element)
    Tag flags = ReadTag(start, end, "array flags of " + var);
    if (flags.type != miUINT32 || flags.bytes != 8)
      Err(start, "variable " + var + ": array flags element has type " +
                     std::to_string(flags.type) + " and " + std::to_string(flags.bytes) +
                     " bytes, expected miUINT32 (6) with 8");
    std::uint32_t f = binary::Load<std::uint32_t>(buf.data() + flags.data, be);
    const std::uint32_t cls = f & 0xFF;
    const bool complex = f & 0x800;
    if (cls == 17) {  // opaque (MCOS): name, type system, class name, content; not walked further
      if (depth == 0 && names) {
        Tag nm = ReadTag(flags.next, end, "name of " + var);
        names->push_back(binary::SanitizeUtf8(
            std::string(reinterpret_cast<const char*>(buf.data() + nm.data), nm.bytes)));
      }
      return;
    }
    Tag dims = ReadTag(flags.next, end, "dimensions of " + var);
    if (dims.type != miINT32 && dims.type != miUINT32)
      Err(flags.next, "variable " + var + ": dimensions element has type " +
                          std::to_string(dims.type) + ", expected miINT32 (5)");
    if (dims.bytes < 8 || dims.bytes % 4)
      Err(flags.next, "variable " + var + ": dimensions element has " + std::to_string(dims.bytes) +
                          " bytes, expected a multiple of 4, at least 8");
    std::uint64_t numel = 1;
    bool overflow = false;
    std::string shape;
    for (std::uint64_t k = 0; k < dims.bytes / 4; ++k) {
      std::int32_t d = binary::Load<std::int32_t>(buf.data() + dims.data + 4 * k, be);
      if (k) shape.append(1, 'x');
      shape.append(std::to_string(d));
      if (d < 0)
        Err(flags.next,
            "variable " + var + ": dimension " + std::to_string(k + 1) + " is " +
                std::to_string(d) +
                (dims.type == miUINT32
                     ? " (stored as miUINT32 " + std::to_string(static_cast<std::uint32_t>(d)) + ")"
                     : "") +
                ", dimensions must be >= 0");
      if (d && numel > (std::uint64_t{1} << 40) / static_cast<std::uint64_t>(d)) overflow = true;
      numel *= static_cast<std::uint64_t>(d);
    }
    if (overflow)
      Err(flags.next, "variable " + var + ": dimensions " + shape + " are implausibly large");
    if (dims.type == miUINT32)
      Err(flags.next,
          "variable " + var +
              ": dimensions stored as miUINT32 (type 6) where the format requires miINT32; "
              "libmatio cannot read such variables (re-save the file)");
    Tag nm = ReadTag(dims.next, end, "name of " + var);
    if (nm.type != miINT8 && nm.type != miUTF8 && nm.type != miUINT8)
      Err(dims.next, "variable " + var + ": name element has type " + std::to_string(nm.type) +
                         ", expected miINT8 (1)");
    if (nm.type == miUTF8)
      Err(dims.next, "variable " + var +
                         ": name stored as miUTF8 (type 16) where the format requires miINT8; "
                         "libmatio misreads such variables (re-save the file)");
    std::string vname =
        depth == 0 ? std::string(reinterpret_cast<const char*>(buf.data() + nm.data), nm.bytes)
                   : var;
    if (depth == 0) {
      if (names) names->push_back(binary::SanitizeUtf8(vname));
      std::string quoted(1, '\'');
      quoted.append(binary::SanitizeUtf8(vname)).append(1, '\'');
      vname = quoted;
    }
    std::uint64_t pos = nm.next;
    auto sub = [&](const char* what) {
      Tag t = ReadTag(pos, end, std::string(what) + " of " + vname);
      pos = t.next;
      return t;
    };
    auto children = [&](std::uint64_t n, const std::string& kind) {
      for (std::uint64_t k = 0; k < n; ++k) {
        Tag t = ReadTag(pos, end, kind + " " + std::to_string(k + 1) + " of " + vname);
        if (t.type != miMATRIX)
          Err(pos, "variable " + vname + ": " + kind + " " + std::to_string(k + 1) +
                       " has element type " + std::to_string(t.type) + ", expected miMATRIX (14)");
        Matrix(t.data, t.data + t.bytes, vname + " " + kind + " " + std::to_string(k + 1),
               depth + 1);
        pos = t.next;
      }
    };
    switch (cls) {
      case 1:  // cell
        children(numel, "cell");
        return;
      case 3:  // object: class name, then as struct
        sub("class name");
        [[fallthrough]];
      case 2: {  // struct
        Tag len = sub("field name length");
        if (len.type != miINT32 || len.bytes != 4)
          Err(len.data - 4,
              "variable " + vname + ": field name length element is not a 4-byte miINT32");
        std::int32_t fl = binary::Load<std::int32_t>(buf.data() + len.data, be);
        Tag names = sub("field names");
        if (fl <= 0 && names.bytes > 0)
          Err(len.data,
              "variable " + vname + ": field name length " + std::to_string(fl) + " must be > 0");
        std::uint64_t nfields = fl > 0 ? names.bytes / static_cast<std::uint64_t>(fl) : 0;
        children(numel * nfields, "field value");
        return;
      }
      case 4:
      case 6:
      case 7:
      case 8:
      case 9:
      case 10:
      case 11:
      case 12:
      case 13:
      case 14:
      case 15: {
        for (int part = 0; part < (complex ? 2 : 1); ++part) {
          Tag d = sub(part ? "imaginary part" : "real part");
          int ts = TypeSize(d.type);
          if (ts == 0)
            Err(d.data - 8, "variable " + vname + ": data element type " + std::to_string(d.type) +
                                " is not a numeric type");
          if (d.type != 16 && d.bytes / static_cast<std::uint64_t>(ts) != numel)
            Err(d.data - 8, "variable " + vname + ": " + (part ? "imaginary" : "real") +
                                " part holds " + std::to_string(d.bytes / ts) +
                                " values but the dimensions " + shape + " need " +
                                std::to_string(numel));
        }
        return;
      }
      case 5:  // sparse: ir, jc, pr [, pi]
        sub("row indices");
        sub("column index");
        sub("real part");
        if (complex) sub("imaginary part");
        return;
      case 16:
      case 17:  // function handle, opaque: content not checked, bounded by the element
        return;
      default:
        Err(start, "variable " + vname + ": unknown array class " + std::to_string(cls));
    }
  }
};

std::vector<std::uint8_t> Inflate(std::span<const std::uint8_t> in, const std::string& name,
                                  std::uint64_t off) {
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) Fail(name, off, "zlib initialisation failed");
  std::vector<std::uint8_t> out;
  zs.next_in = const_cast<Bytef*>(in.data());
  zs.avail_in = static_cast<uInt>(in.size());
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (out.size() > (std::size_t{4} << 30)) {
      inflateEnd(&zs);
      Fail(name, off, "compressed variable inflates to more than 4 GiB");
    }
    std::size_t had = out.size();
    out.resize(had + (std::size_t{1} << 16) + had / 2);
    zs.next_out = out.data() + had;
    zs.avail_out = static_cast<uInt>(out.size() - had);
    rc = inflate(&zs, Z_NO_FLUSH);
    out.resize(out.size() - zs.avail_out);
    if (rc == Z_STREAM_END) break;
    if (rc != Z_OK || (zs.avail_in == 0 && zs.avail_out != 0)) {
      std::string msg = zs.msg                            ? zs.msg
                        : rc == Z_OK || rc == Z_BUF_ERROR ? "stream ends early"
                                                          : "error " + std::to_string(rc);
      inflateEnd(&zs);
      Fail(name, off, "corrupt compressed variable (miCOMPRESSED element): zlib: " + msg);
    }
  }
  inflateEnd(&zs);
  return out;
}

void CheckV4(std::span<const std::uint8_t> f, const std::string& name) {
  std::uint64_t pos = 0;
  int k = 0;
  while (pos < f.size()) {
    if (f.size() - pos < 20)
      Fail(name, pos,
           "truncated MAT v4 matrix header: needs 20 bytes, " + std::to_string(f.size() - pos) +
               " left");
    bool be = false;
    std::int32_t mopt = binary::Load<std::int32_t>(f.data() + pos, false);
    auto valid = [](std::int32_t m) {
      return m >= 0 && m < 5000 && (m / 100) % 10 == 0 && (m / 10) % 10 <= 5 && m % 10 <= 2;
    };
    if (!valid(mopt)) {
      be = true;
      mopt = binary::Load<std::int32_t>(f.data() + pos, true);
      if (!valid(mopt))
        Fail(name, pos,
             "not a MAT file: matrix " + std::to_string(k + 1) + " has type word " +
                 std::to_string(binary::Load<std::int32_t>(f.data() + pos, false)) +
                 " (v4 MOPT must be 0..4052 with O = 0) and no v5 header");
    }
    const std::int32_t rows = binary::Load<std::int32_t>(f.data() + pos + 4, be);
    const std::int32_t cols = binary::Load<std::int32_t>(f.data() + pos + 8, be);
    const std::int32_t imag = binary::Load<std::int32_t>(f.data() + pos + 12, be);
    const std::int32_t nlen = binary::Load<std::int32_t>(f.data() + pos + 16, be);
    if (rows < 0 || cols < 0 || (imag != 0 && imag != 1) || nlen <= 0 || nlen > 4096)
      Fail(name, pos,
           "MAT v4 matrix " + std::to_string(k + 1) + " header is invalid: rows " +
               std::to_string(rows) + ", cols " + std::to_string(cols) + ", imagf " +
               std::to_string(imag) + ", name length " + std::to_string(nlen));
    if (static_cast<std::uint64_t>(nlen) > f.size() - pos - 20)
      Fail(name, pos + 20, "truncated MAT v4 matrix name (" + std::to_string(nlen) + " bytes)");
    std::string mname(reinterpret_cast<const char*>(f.data() + pos + 20),
                      static_cast<std::size_t>(nlen));
    if (!mname.empty() && mname.back() == '\0') mname.pop_back();
    mname = binary::SanitizeUtf8(mname);
    static const int psize[] = {8, 4, 4, 2, 2, 1};
    static const char* pname[] = {"double", "single", "int32", "int16", "uint16", "uint8"};
    const int p = (mopt / 10) % 10;
    const std::uint64_t bytes = static_cast<std::uint64_t>(rows) *
                                static_cast<std::uint64_t>(cols) *
                                static_cast<std::uint64_t>(psize[p]) * (imag ? 2u : 1u);
    const std::uint64_t data = pos + 20 + static_cast<std::uint64_t>(nlen);
    if (bytes > f.size() - data)
      Fail(name, data,
           "not enough bytes to read matrix '" + mname + "': it declares " + std::to_string(rows) +
               " x " + std::to_string(cols) + (imag ? " complex " : " ") + pname[p] + " values (" +
               std::to_string(bytes) + " bytes), the file has " + std::to_string(f.size() - data) +
               " left");
    pos = data + bytes;
    ++k;
  }
  if (k == 0) Fail(name, 0, "empty MAT file");
}

}  // namespace

MatKind CheckMatStructure(std::span<const std::uint8_t> f, const std::string& name,
                          std::vector<std::string>* names) {
  bool v5 = false, be = false;
  std::uint16_t version = 0;
  if (f.size() >= 128 &&
      (std::memcmp(f.data() + 126, "IM", 2) == 0 || std::memcmp(f.data() + 126, "MI", 2) == 0)) {
    be = f[126] == 'M';
    version = binary::Load<std::uint16_t>(f.data() + 124, be);
    v5 = version == 0x0100 || version == 0x0200;
  }
  if (!v5) {
    CheckV4(f, name);
    return MatKind::kV4;
  }
  if (version == 0x0200) return MatKind::kV73;
  std::uint64_t pos = 128;
  int k = 0;
  while (pos < f.size()) {
    Walker top{f, be, name, 0, false, names};
    if (f.size() - pos < 8)
      Fail(name, pos,
           "truncated data element header after variable " + std::to_string(k) + " (" +
               std::to_string(f.size() - pos) + " bytes left)");
    Tag t = top.ReadTag(pos, f.size(), "top-level element " + std::to_string(k + 1));
    std::string label(1, '#');
    label.append(std::to_string(k + 1));
    if (t.type == miCOMPRESSED) {
      auto out = Inflate(f.subspan(t.data, t.bytes), name, pos);
      Walker in{out, be, name, pos, true, names};
      Tag m = in.ReadTag(0, out.size(), "compressed element");
      if (m.type != miMATRIX)
        in.Err(0, "compressed element holds element type " + std::to_string(m.type) +
                      ", expected miMATRIX (14)");
      in.Matrix(m.data, m.data + m.bytes, label, 0);
    } else if (t.type == miMATRIX) {
      top.Matrix(t.data, t.data + t.bytes, label, 0);
    } else {
      Fail(name, pos,
           "top-level element " + std::to_string(k + 1) + " has type " + std::to_string(t.type) +
               ", expected miMATRIX (14) or miCOMPRESSED (15)");
    }
    pos = t.next;
    ++k;
  }
  return MatKind::kV5;
}

}  // namespace roughvib::io::mat
