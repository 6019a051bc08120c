// Universal File Format dataset 58 (function at nodal DOF): ASCII "58" and binary "58b" (both
// byte orders, single and double precision, real and complex, even and uneven abscissa).
// Other datasets (1858, 151, ...) are skipped. Quirks: ../shared/data/peers/MANIFEST.md ("UFF").
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>

#include "common/errors.h"
#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/text.h"
#include "io/internal/text_reader.h"
#include "io/internal/timebase.h"
#include "io/units.h"

namespace roughvib::io {

namespace {

using internal::Trim;

bool IsDelimiter(std::string_view line) { return Trim(line) == "-1"; }

std::string Field(std::string_view line, std::size_t a, std::size_t n) {
  if (a >= line.size()) return {};
  return std::string(Trim(line.substr(a, n)));
}

struct Axis {
  int spec = 0;
  std::string label, units;
};

struct Header58 {
  std::string id[5];
  int func_type = 0, func_id = 0, rsp_node = 0, rsp_dir = 0, ref_node = 0, ref_dir = 0;
  std::string rsp_entity, ref_entity;
  int ord_type = 0, spacing = 1;
  long long num_pts = 0;
  double xmin = 0, dx = 0, zaxis = 0;
  Axis axis[4];  // abscissa, ordinate numerator, ordinate denominator, z
};

class UffParser : internal::TextReader {
 public:
  UffParser(std::string_view data, std::string source, const ImportOptions& options)
      : TextReader(data, std::move(source), options, "uff58") {}

  Record Parse() {
    std::string_view line;
    int datasets = 0, skipped = 0;
    while (lines_.Next(&line)) {
      if (Trim(line).empty()) continue;
      if (!IsDelimiter(line))
        Fail("expected a dataset delimiter \"    -1\", found \"" + Clip(line) + "\"");
      if (!lines_.Next(&line)) break;  // a final lone delimiter
      std::vector<std::string_view> id;
      internal::SplitBlanks(line, &id);
      if (id.empty()) Fail("empty dataset id line");
      if (id[0] == "58" || id[0] == "58b") {
        ++datasets;
        Dataset(id, datasets);
      } else {
        ++skipped;
        SkipDataset(std::string(id[0]));
      }
    }
    if (datasets == 0)
      throw Error(
          source_ + ": no dataset 58/58b found" +
          (skipped ? " (" + std::to_string(skipped) + " other datasets skipped)" : std::string()));
    if (skipped) record_.attributes["uff_skipped_datasets"] = skipped;
    return std::move(record_);
  }

 private:
  static std::string Clip(std::string_view s) { return internal::ToUtf8(Trim(s.substr(0, 40))); }

  void SkipDataset(const std::string& id) {
    std::string_view line;
    while (lines_.Next(&line))
      if (IsDelimiter(line)) return;
    Fail("dataset " + id + " is not closed by \"    -1\" (truncated file?)");
  }

  std::string_view HeaderLine() {
    std::string_view line;
    if (!lines_.Next(&line)) Fail("truncated dataset 58 header (11 records expected)");
    if (IsDelimiter(line)) Fail("dataset 58 header ends early (11 records expected)");
    return line;
  }

  int Int(std::string_view line, std::size_t a, std::size_t n, const char* what) {
    const std::string f = Field(line, a, n);
    if (f.empty()) return 0;
    double v;
    if (!internal::ParseDouble(f, false, &v) || v != std::floor(v) || std::fabs(v) > 2e9)
      Fail(std::string(what) + ": \"" + f + "\" is not an integer in range");
    return static_cast<int>(v);
  }

  Header58 ReadHeader() {
    Header58 h;
    for (auto& id : h.id) {
      std::string_view l = HeaderLine();
      id = internal::ToUtf8(Trim(l));
    }
    std::string_view r6 = HeaderLine();  // (2(I5,I10),2(1X,10A1,I10,I4))
    h.func_type = Int(r6, 0, 5, "record 6 function type");
    h.func_id = Int(r6, 5, 10, "record 6 function id");
    h.rsp_entity = internal::ToUtf8(Field(r6, 31, 10));
    h.rsp_node = Int(r6, 41, 10, "record 6 response node");
    h.rsp_dir = Int(r6, 51, 4, "record 6 response direction");
    h.ref_entity = internal::ToUtf8(Field(r6, 56, 10));
    h.ref_node = Int(r6, 66, 10, "record 6 reference node");
    h.ref_dir = Int(r6, 76, 4, "record 6 reference direction");
    std::string r7(HeaderLine());  // (3I10,3E13.5); catman writes E12.5 with 3-digit exponents
    std::replace(r7.begin(), r7.end(), 'D', 'E');
    std::vector<std::string_view> f;
    internal::SplitBlanks(r7, &f);
    double v[6];
    if (f.size() < 5) Fail("record 7: expected ord_data_type num_pts spacing xmin dx [zaxis]");
    for (std::size_t k = 0; k < 6; ++k) {
      v[k] = 0;
      if (k < f.size() && !internal::ParseDouble(f[k], false, &v[k]))
        Fail("record 7 field " + std::to_string(k + 1) + ": \"" + std::string(f[k]) +
             "\" is not a number");
    }
    for (int k = 0; k < 3; ++k)
      if (!(std::fabs(v[k]) <= 1e15) || v[k] != std::floor(v[k]))
        Fail("record 7 field " + std::to_string(k + 1) + ": \"" + std::string(f[k]) +
             "\" is not an integer in range");
    h.ord_type = static_cast<int>(std::clamp(v[0], -1e9, 1e9));
    h.num_pts = static_cast<long long>(v[1]);
    h.spacing = static_cast<int>(std::clamp(v[2], -1e9, 1e9));
    h.xmin = v[3];
    h.dx = v[4];
    h.zaxis = v[5];
    if (h.ord_type != 2 && h.ord_type != 4 && h.ord_type != 5 && h.ord_type != 6)
      Fail("record 7: ordinate data type " + std::to_string(h.ord_type) +
           " is not supported (2 real single, 4 real double, 5 complex single, 6 complex double)");
    if (h.spacing != 0 && h.spacing != 1)
      Fail("record 7: abscissa spacing " + std::to_string(h.spacing) + ": expected 0 or 1");
    if (h.num_pts < 0) Fail("record 7: negative number of points");
    for (Axis& a : h.axis) {
      std::string_view l = HeaderLine();  // (I10,3I5,2(1X,20A1))
      a.spec = Int(l, 0, 10, "axis specific data type");
      a.label = internal::ToUtf8(Field(l, 26, 20));
      a.units = internal::ToUtf8(Field(l, 47, 20));
    }
    return h;
  }

  // ASCII values: fixed-width fields per the record 12 format, blank fields skipped; falls back
  // to blank-separated fields when a line does not follow the widths.
  void AsciiData(const Header58& h, std::vector<double>* values) {
    std::vector<int> widths;
    const bool dbl = h.ord_type == 4 || h.ord_type == 6;
    if (h.spacing == 1)
      widths = {dbl ? 20 : 13};
    else if (h.ord_type == 4)
      widths = {13, 20};
    else if (h.ord_type == 6)
      widths = {13, 20, 20};
    else
      widths = {13};
    std::string_view line;
    std::vector<std::string_view> f;
    while (true) {
      if (!lines_.Next(&line)) Fail("dataset 58 data not closed by \"    -1\" (truncated file?)");
      if (IsDelimiter(line)) return;
      const std::size_t before = values->size();
      bool ok = true;
      std::size_t pos = 0, w = 0;
      while (pos < line.size()) {
        const std::size_t width = static_cast<std::size_t>(widths[w++ % widths.size()]);
        const std::string_view cell = line.substr(pos, width);
        pos += width;
        if (Trim(cell).empty()) continue;
        double v;
        if (!Number(cell, &v)) {
          ok = false;
          break;
        }
        values->push_back(v);
      }
      if (!ok) {
        values->resize(before);
        internal::SplitBlanks(line, &f);
        for (std::size_t k = 0; k < f.size(); ++k) {
          double v;
          if (!Number(f[k], &v))
            Fail("data value " + std::to_string(k + 1) + ": \"" + Clip(f[k]) +
                 "\" is not a number");
          values->push_back(v);
        }
      }
    }
  }

  static bool Number(std::string_view s, double* v) {
    s = Trim(s);
    char buf[48];
    if (s.size() >= sizeof buf) return false;
    for (std::size_t i = 0; i < s.size(); ++i) buf[i] = s[i] == 'D' || s[i] == 'd' ? 'E' : s[i];
    return internal::ParseDouble(std::string_view(buf, s.size()), false, v);
  }

  void BinaryData(const Header58& h, int byte_order, std::size_t nbytes,
                  std::vector<double>* values) {
    const std::size_t start = lines_.offset();
    const bool dbl = h.ord_type == 4 || h.ord_type == 6;
    const std::size_t size = dbl ? 8 : 4;
    if (nbytes % size != 0)
      throw Error(source_ + ": byte offset " + std::to_string(start) + ": 58b data size " +
                  std::to_string(nbytes) + " is not a multiple of the value size " +
                  std::to_string(size));
    if (start + nbytes > text_.size())
      throw Error(source_ + ": byte offset " + std::to_string(start) +
                  ": truncated 58b data: header says " + std::to_string(nbytes) +
                  " bytes, file holds " + std::to_string(text_.size() - start));
    const bool swap = (byte_order == 2) != (std::endian::native == std::endian::big);
    values->resize(nbytes / size);
    const char* p = text_.data() + start;
    for (std::size_t k = 0; k < values->size(); ++k, p += size) {
      unsigned char b[8];
      std::memcpy(b, p, size);
      if (swap) std::reverse(b, b + size);
      if (dbl) {
        double d;
        std::memcpy(&d, b, 8);
        (*values)[k] = d;
      } else {
        float fl;
        std::memcpy(&fl, b, 4);
        (*values)[k] = fl;
      }
    }
    lines_.Seek(start + nbytes);
    // The closing delimiter follows directly; some exporters put a stray CR/LF first.
    std::string_view line;
    while (lines_.Next(&line)) {
      if (Trim(line).empty()) continue;
      if (IsDelimiter(line)) return;
      throw Error(source_ + ": byte offset " + std::to_string(start + nbytes) +
                  ": expected \"    -1\" after the 58b data, found \"" + Clip(line) + "\"");
    }
    throw Error(source_ + ": byte offset " + std::to_string(start + nbytes) +
                ": 58b dataset not closed by \"    -1\"");
  }

  void Dataset(const std::vector<std::string_view>& id, int index) {
    const std::size_t id_line = lines_.line_number();
    bool binary = id[0] == "58b";
    int byte_order = 1;
    std::size_t nbytes = 0;
    if (binary) {
      double bo = 0, fp = 0, nlines = 0, nb = 0;
      if (id.size() < 5 || !internal::ParseDouble(id[1], false, &bo) ||
          !internal::ParseDouble(id[2], false, &fp) ||
          !internal::ParseDouble(id[3], false, &nlines) ||
          !internal::ParseDouble(id[4], false, &nb))
        Fail("58b id line: expected byte order, floating-point format, header lines, data bytes");
      byte_order = bo == 1 ? 1 : bo == 2 ? 2 : 0;
      if (byte_order != 1 && byte_order != 2)
        Fail("58b byte order " + std::string(id[1]) + ": expected 1 (little) or 2 (big endian)");
      if (fp != 2)
        Fail("58b floating-point format " + std::string(id[2]) +
             " is not supported (only 2 = IEEE 754)");
      if (nlines != 11) Fail("58b header lines " + std::string(id[3]) + ": expected 11");
      if (!(nb >= 0 && nb <= 1e15) || nb != std::floor(nb))
        Fail("58b data bytes " + std::string(id[4]) + " out of range");
      nbytes = static_cast<std::size_t>(nb);
    }
    const Header58 h = ReadHeader();
    std::vector<double> values;
    if (binary)
      BinaryData(h, byte_order, nbytes, &values);
    else
      AsciiData(h, &values);
    const bool complex = h.ord_type == 5 || h.ord_type == 6;
    const std::size_t per_point = (complex ? 2 : 1) + (h.spacing == 0 ? 1 : 0);
    if (values.size() % per_point != 0)
      throw Error(source_ + ":" + std::to_string(id_line) + ": dataset 58 #" +
                  std::to_string(index) + ": " + std::to_string(values.size()) +
                  " values is not a whole number of points (" + std::to_string(per_point) +
                  " values per point): truncated?");
    const std::size_t n = values.size() / per_point;
    if (n == 0)
      throw Error(source_ + ":" + std::to_string(id_line) + ": dataset 58 #" +
                  std::to_string(index) + " holds no data");
    if (static_cast<long long>(n) != h.num_pts)
      record_.warnings.push_back(source_ + ":" + std::to_string(id_line) + ": dataset 58 #" +
                                 std::to_string(index) + ": header num_pts " +
                                 std::to_string(h.num_pts) + " but " + std::to_string(n) +
                                 " points present; using the points present");
    std::vector<double> x, re(n), im(complex ? n : 0);
    for (std::size_t k = 0; k < n; ++k) {
      const double* p = &values[k * per_point];
      if (h.spacing == 0) x.push_back(*p++);
      re[k] = p[0];
      if (complex) im[k] = p[1];
    }
    // Abscissa: time in a time unit (spec 17 or unit s/ms...) gives t0_s/dt_s; anything else
    // (frequency for FRFs and PSDs) is kept in its own unit and said so in the attributes.
    const Axis& ax = h.axis[0];
    const auto ax_si = ToSi(ax.units);
    const bool is_time = ax_si && ax_si->quantity == Quantity::kTime;
    const SiScaler ax_scale(is_time ? ax_si->scale : 1.0, 0.0);
    double t0 = h.xmin, dt = h.dx;
    std::optional<double> jitter;  // uneven abscissa: the largest deviation from its grid
    if (h.spacing == 0) {
      if (n < 2)
        throw Error(source_ + ": dataset 58 #" + std::to_string(index) +
                    ": uneven abscissa needs 2 points");
      const double rel = binary ? (h.ord_type == 4 || h.ord_type == 6 ? 1e-16 : 6e-8)
                                : (h.ord_type == 4 || h.ord_type == 6 ? 5e-13 : 5e-6);
      double xmax = 0;
      for (double v : x) xmax = std::max(xmax, std::fabs(v));
      const auto tb = internal::CheckTimeBase(x, options_.max_time_jitter, rel * xmax);
      if (tb.bad && (tb.non_increasing || !options_.resample))
        throw Error(
            source_ + ":" + std::to_string(id_line) + ": dataset 58 #" + std::to_string(index) +
            ", point " + std::to_string(tb.bad) + ": abscissa " + tb.why +
            (tb.non_increasing ? "" : "; pass --resample to interpolate onto a uniform grid"));
      if (tb.bad) {
        re = internal::ResampleLinear(x, re, tb.t0, tb.dt);
        if (complex) im = internal::ResampleLinear(x, im, tb.t0, tb.dt);
        record_.attributes["resampled"] = true;
      }
      t0 = tb.t0;
      dt = tb.dt;
      jitter = tb.jitter_max_s;
    }
    std::string name = h.id[0];
    if (name.empty() || name == "NONE")
      name = h.rsp_entity.empty() || h.rsp_entity == "NONE" ? "dataset " + std::to_string(index)
                                                            : h.rsp_entity;
    for (const Channel& c : record_.channels)
      if (c.name == name || c.name == name + " (re)") name += " #" + std::to_string(index);
    nlohmann::json attrs = {
        {"uff58",
         {{"id1", h.id[0]},
          {"id2", h.id[1]},
          {"id3", h.id[2]},
          {"id4", h.id[3]},
          {"id5", h.id[4]},
          {"func_type", h.func_type},
          {"func_id", h.func_id},
          {"rsp_entity", h.rsp_entity},
          {"rsp_node", h.rsp_node},
          {"rsp_dir", h.rsp_dir},
          {"ref_entity", h.ref_entity},
          {"ref_node", h.ref_node},
          {"ref_dir", h.ref_dir},
          {"ord_data_type", h.ord_type},
          {"num_pts", h.num_pts},
          {"abscissa_spacing", h.spacing},
          {"abscissa_min", h.xmin},
          {"abscissa_inc", h.dx},
          {"z_axis_value", h.zaxis},
          {"binary", binary},
          {"byte_order", binary ? (byte_order == 1 ? "little" : "big") : "ascii"}}}};
    const char* axis_names[4] = {"abscissa", "ordinate_numerator", "ordinate_denominator",
                                 "z_axis"};
    for (int a = 0; a < 4; ++a)
      attrs["uff58"][axis_names[a]] = {{"spec_data_type", h.axis[a].spec},
                                       {"label", h.axis[a].label},
                                       {"units", h.axis[a].units}};
    if (!is_time)
      attrs["abscissa"] = {
          {"quantity", ax.label},
          {"unit", ax.units},
          {"note", "not a time axis: t0_s and dt_s hold the abscissa start and step in this unit"}};
    auto make = [&](std::string cname, std::vector<double> s) {
      Channel c;
      c.name = std::move(cname);
      if (internal::SetChannelUnit(c, h.axis[1].units == "NONE" ? "" : h.axis[1].units,
                                   internal::UnknownUnit::kKeepAsWritten)) {
        const SiScaler to_si(c.si_scale, c.si_offset);
        if (!to_si.identity())
          for (double& v : s) v = to_si(v);
      }
      c.samples = std::move(s);
      c.t0_s = ax_scale(t0);
      c.dt_s = ax_scale(dt);
      c.attributes = attrs;
      if (jitter) c.attributes["time_jitter_max_s"] = ax_scale(*jitter);
      record_.channels.push_back(std::move(c));
    };
    if (complex) {
      make(name + " (re)", std::move(re));
      make(name + " (im)", std::move(im));
    } else {
      make(name, std::move(re));
    }
  }
};

int SniffUff(std::span<const std::uint8_t> head, std::string_view ext) {
  const std::string_view s(reinterpret_cast<const char*>(head.data()), head.size());
  internal::LineReader lines(s);
  std::string_view line;
  while (lines.Next(&line) && Trim(line).empty()) {
  }
  if (!IsDelimiter(line)) return 0;
  if (!lines.Next(&line)) return 0;
  std::vector<std::string_view> f;
  internal::SplitBlanks(line, &f);
  if (f.empty()) return 0;
  for (char c : f[0])
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != 'b') return 0;
  return ext == ".uff" || ext == ".unv" ? 85 : 70;
}

std::unique_ptr<RecordSource> OpenUffBytes(std::string_view data, const std::string& name,
                                           const ImportOptions& options) {
  return WholeRecordSource(UffParser(data, name, options).Parse(), "uff58");
}

std::unique_ptr<RecordSource> OpenUff(const std::string& path, const ImportOptions& options) {
  return OpenUffBytes(internal::ReadFile(path), path, options);  // the record keeps no view
}

}  // namespace

FormatReader Uff58Format() {
  return {"uff58", {".uff", ".unv", ".uf"}, RateUse::kUnused, SniffUff, OpenUff, OpenUffBytes};
}

}  // namespace roughvib::io
