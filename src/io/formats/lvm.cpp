// LabVIEW measurement files (.lvm, text): file header, one or more segments each with a channel
// header, X_Columns No/One/Multi, declared separator and decimal mark. Notes on the quirks the
// peer files exercise: ../shared/data/peers/MANIFEST.md ("LabVIEW LVM").
#include <algorithm>
#include <cmath>
#include <map>

#include "common/errors.h"
#include "common/format.h"
#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/text.h"
#include "io/internal/text_reader.h"
#include "io/internal/timebase.h"
#include "io/units.h"

namespace roughvib::io {

namespace {

using internal::Trim;

constexpr std::string_view kEndOfHeader = "***End_of_Header***";

bool Blank(std::string_view line) {
  for (char c : line)
    if (c != '\t' && c != ' ' && c != ',' && c != ';' && c != '\r') return false;
  return true;
}

struct SegChannel {
  std::string name, unit_label;
  int col = 0, x_col = -1;
  double x0 = 0, delta_x = 0;
  std::vector<double> values, x;
  double x_half_ulp = 0;
  std::size_t empty = 0;  // rows where the cell is empty
  std::size_t first_empty_line = 0;
};

class LvmParser : internal::TextReader {
 public:
  LvmParser(std::string_view text, std::string source, const ImportOptions& options)
      : TextReader(text, std::move(source), options, "lvm") {}

  Record Parse() {
    std::string_view line;
    if (!Next(&line) || line.substr(0, 19) != "LabVIEW Measurement")
      Fail("not a LabVIEW measurement file (first line must start with \"LabVIEW Measurement\")");
    FileHeader();
    int segment = 0;
    while (SkipBlank(&line)) {
      ++segment;
      Segment(line, segment);
    }
    if (record_.channels.empty()) throw Error(source_ + ": no channel with data in any segment");
    return std::move(record_);
  }

 private:
  bool Next(std::string_view* line) { return lines_.Next(line); }
  // Skips blank lines; returns the first non-blank one.
  bool SkipBlank(std::string_view* line) {
    while (Next(line))
      if (!Blank(*line)) return true;
    return false;
  }
  void SplitLine(std::string_view line, std::vector<std::string_view>* out) const {
    internal::Split(line, sep_, out);
  }
  bool Number(std::string_view f, double* v) const { return internal::ParseDouble(f, comma_, v); }

  void FileHeader() {
    std::string_view line;
    std::vector<std::string_view> f;
    while (true) {
      if (!Next(&line)) Fail("file header not closed by " + std::string(kEndOfHeader));
      if (line.substr(0, kEndOfHeader.size()) == kEndOfHeader) break;
      // The separator is declared in the header itself: "Separator<sep>Tab" / "Comma".
      if (line.substr(0, 9) == "Separator" && line.size() > 10) {
        const std::string_view v = Trim(line.substr(10));
        if (v.substr(0, 3) == "Tab")
          sep_ = '\t';
        else if (v.substr(0, 5) == "Comma")
          sep_ = ',';
        else
          Fail("Separator \"" + std::string(v) + "\": expected Tab or Comma");
        header_["Separator"] = std::string(v);
        continue;
      }
      internal::Split(line, sep_, &f);
      if (f.size() < 2) continue;
      const std::string key(Trim(f[0]));
      const std::string value = internal::ToUtf8(Trim(f[1]));
      header_[key] = value;
    }
    if (header_.count("Decimal_Separator")) {
      const std::string& d = header_["Decimal_Separator"];
      if (d == ",")
        comma_ = true;
      else if (d == ".")
        comma_ = false;
      else
        Fail("Decimal_Separator \"" + d + "\": expected \".\" or \",\"");
      if (options_.decimal_comma && !comma_)
        Fail("--decimal-comma contradicts the file's Decimal_Separator \".\"");
    } else {
      comma_ = options_.decimal_comma;  // Writer_Version < 2: '.' unless the user says so
    }
    x_columns_ = header_.count("X_Columns") ? header_["X_Columns"] : "One";
    if (x_columns_ != "No" && x_columns_ != "One" && x_columns_ != "Multi")
      Fail("X_Columns \"" + x_columns_ + "\": expected No, One or Multi");
    for (const auto& [k, v] : header_)
      record_.attributes["lvm"][internal::ToUtf8(k)] = internal::ToUtf8(v);
  }

  // Channel header: key -> cells; cell j lines up with data column j.
  using ChannelHeader = std::map<std::string, std::vector<std::string>>;

  // One segment from its first header line `line`: channel header, headings, data rows; its
  // channels join the record (Finish). Throws for a malformed header, headings that disagree
  // with the channel count, and data rows that do not parse.
  void Segment(std::string_view line, int segment) {
    const ChannelHeader hdr = ReadChannelHeader(line);
    const int nch = ChannelCount(hdr, segment);
    bool have_row = Next(&line);
    const std::vector<std::string> heading = Headings(nch, segment, &line, &have_row);
    std::vector<SegChannel> chans = Channels(heading, hdr, nch, segment);
    const std::size_t rows = DataRows(line, have_row, heading, chans, segment);
    Finish(chans, rows, segment, hdr);
  }

  // The channel header from `line` up to its ***End_of_Header***. Throws when the file ends
  // first.
  ChannelHeader ReadChannelHeader(std::string_view line) {
    ChannelHeader hdr;
    std::vector<std::string_view> f;
    const std::size_t header_line = lines_.line_number();
    while (line.substr(0, kEndOfHeader.size()) != kEndOfHeader) {
      SplitLine(line, &f);
      std::vector<std::string> cells;
      for (auto c : f) cells.push_back(internal::ToUtf8(Trim(c)));
      hdr[cells[0]] = cells;
      if (!Next(&line))
        Fail("channel header (line " + std::to_string(header_line) + ") not closed by " +
             std::string(kEndOfHeader));
    }
    return hdr;
  }

  // The header's Channels count. Throws when it is missing or not a whole number 1..100000.
  int ChannelCount(const ChannelHeader& hdr, int segment) const {
    const auto it = hdr.find("Channels");
    if (it == hdr.end())
      Fail("segment " + std::to_string(segment) + " header has no Channels line");
    const std::vector<std::string>& cells = it->second;
    double nch_d = 0;
    if (cells.size() < 2 || !internal::ParseDouble(cells[1], false, &nch_d) || !(nch_d >= 1) ||
        nch_d > 1e5 || nch_d != std::floor(nch_d))
      Fail("Channels \"" + (cells.size() < 2 ? std::string() : cells[1]) +
           "\": expected a channel count from 1 to 100000");
    return static_cast<int>(nch_d);
  }

  // The heading line (X_Value ... Comment) when `*line` is one (then the next line is read
  // into `*line`, `*have_row` saying whether there is one); otherwise the headings X_Columns
  // implies for `nch` channels. Throws when they name no channel column.
  std::vector<std::string> Headings(int nch, int segment, std::string_view* line, bool* have_row) {
    std::vector<std::string> heading;
    if (*have_row && line->substr(0, 7) == "X_Value") {
      std::vector<std::string_view> f;
      SplitLine(*line, &f);
      for (auto c : f) heading.push_back(internal::ToUtf8(Trim(c)));
      *have_row = Next(line);
    } else {
      if (x_columns_ != "Multi") heading.push_back("X_Value");
      for (int k = 0; k < nch; ++k) {
        if (x_columns_ == "Multi") heading.push_back("X_Value");
        heading.push_back("Untitled " + std::to_string(k));
      }
    }
    if (heading.size() < 2)
      Fail("segment " + std::to_string(segment) + ": the headings name no channel column");
    return heading;
  }

  // A channel per heading column that is not an X column, the first column or a final
  // Comment, with its X column, unit label, X0 and Delta_X. Throws for X0/Delta_X that are not
  // numbers and a channel count other than the header's.
  std::vector<SegChannel> Channels(const std::vector<std::string>& heading,
                                   const ChannelHeader& hdr, int nch, int segment) const {
    std::vector<SegChannel> chans;
    int last_x = -1;
    for (std::size_t j = 0; j < heading.size(); ++j) {
      if (heading[j] == "X_Value") {
        last_x = static_cast<int>(j);
        continue;
      }
      if (j + 1 == heading.size() && heading[j] == "Comment") continue;
      if (j == 0) continue;
      SegChannel c;
      c.name = heading[j];
      c.col = static_cast<int>(j);
      if (x_columns_ == "One") c.x_col = 0;
      if (x_columns_ == "Multi") c.x_col = last_x;
      auto cell = [&](const char* key) -> std::string {
        auto it = hdr.find(key);
        return it != hdr.end() && j < it->second.size() ? it->second[j] : std::string();
      };
      c.unit_label = cell("Y_Unit_Label");
      const std::string x0 = cell("X0"), dx = cell("Delta_X");
      if (!x0.empty() && !Number(x0, &c.x0))
        Fail("X0 of \"" + c.name + "\": \"" + x0 + "\" is not a number");
      if (!dx.empty() && !Number(dx, &c.delta_x))
        Fail("Delta_X of \"" + c.name + "\": \"" + dx + "\" is not a number");
      chans.push_back(std::move(c));
    }
    if (static_cast<int>(chans.size()) != nch)
      Fail("segment " + std::to_string(segment) + ": header says Channels " + std::to_string(nch) +
           " but the headings name " + std::to_string(chans.size()));
    return chans;
  }

  // Data rows from `line` (when `have_row`) until a blank line followed by a new channel
  // header, or the end of the file: each channel's values and X values; changes of the Comment
  // column go to the record's attributes. Returns the number of rows. Throws for too many
  // fields, cells that are not finite numbers.
  std::size_t DataRows(std::string_view line, bool have_row,
                       const std::vector<std::string>& heading, std::vector<SegChannel>& chans,
                       int segment) {
    const std::size_t comment_col =
        heading.back() == "Comment" ? heading.size() - 1 : heading.size() + 1;
    std::vector<std::string_view> f;
    std::size_t rows = 0;
    std::string last_comment;
    nlohmann::json comments = nlohmann::json::array();
    while (have_row) {
      if (Blank(line)) {
        std::size_t mark = lines_.offset();
        std::size_t mark_line = lines_.line_number();
        std::string_view next;
        if (!SkipBlank(&next)) break;
        if (next.substr(0, 8) == "Channels" || next.find(kEndOfHeader) != std::string_view::npos ||
            next.substr(0, 5) == "Notes") {
          // Rewind so the caller's SkipBlank sees the new header.
          RewindTo(mark, mark_line);
          break;
        }
        line = next;  // blank line inside the data: same segment
      }
      SplitLine(line, &f);
      if (f.size() > heading.size() + 1 &&
          !(f.size() == heading.size() + 1 && Trim(f.back()).empty()))
        Fail("data row has " + std::to_string(f.size()) + " fields; the headings name " +
             std::to_string(heading.size()));
      for (SegChannel& c : chans) Cells(f, c);
      if (comment_col < f.size()) {
        const std::string cm = internal::ToUtf8(Trim(f[comment_col]));
        if (cm != last_comment) comments.push_back({{"row", rows}, {"comment", cm}});
        last_comment = cm;
      }
      ++rows;
      have_row = Next(&line);
    }
    if (!comments.empty())
      record_.attributes["lvm_comments_segment_" + std::to_string(segment)] = comments;
    return rows;
  }

  // Channel c's value (0 for an empty cell, counted) and X value in the row's fields `f`.
  // Throws for a value or X value that is not a finite number.
  void Cells(const std::vector<std::string_view>& f, SegChannel& c) {
    const std::string_view cell =
        c.col < static_cast<int>(f.size()) ? Trim(f[c.col]) : std::string_view();
    if (cell.empty()) {
      if (c.empty++ == 0) c.first_empty_line = lines_.line_number();
      c.values.push_back(0);
    } else {
      double v;
      if (!Number(cell, &v))
        Fail("channel \"" + c.name + "\" (column " + std::to_string(c.col + 1) + "): \"" +
             std::string(cell) + "\" is not a number (decimal separator \"" + (comma_ ? "," : ".") +
             "\")");
      if (!std::isfinite(v))
        Fail("channel \"" + c.name + "\": value \"" + std::string(cell) + "\" is not finite");
      c.values.push_back(v);
    }
    if (c.x_col >= 0) {
      const std::string_view xc =
          c.x_col < static_cast<int>(f.size()) ? Trim(f[c.x_col]) : std::string_view();
      double x;
      if (!Number(xc, &x) || !std::isfinite(x))
        Fail("X column " + std::to_string(c.x_col + 1) + " of \"" + c.name + "\": \"" +
             std::string(xc) + "\" is not a finite number");
      c.x.push_back(x);
      c.x_half_ulp = std::max(c.x_half_ulp, internal::PrintedHalfUlp(xc));
    }
  }

  void RewindTo(std::size_t offset, std::size_t line_no) {
    lines_ = internal::LineReader(text_);
    lines_.Seek(offset);
    lines_.SetLine(line_no);
  }

  void Finish(std::vector<SegChannel>& chans, std::size_t rows, int segment,
              const ChannelHeader& hdr) {
    (void)hdr;
    for (SegChannel& c : chans) {
      if (c.empty == rows) {  // Samples 0: a declared channel without data
        record_.attributes["lvm_empty_channels"].push_back(c.name);
        continue;
      }
      if (c.empty > 0)
        throw Error(source_ + ":" + std::to_string(c.first_empty_line) + ": channel \"" + c.name +
                    "\" has an empty cell (" + std::to_string(c.empty) + " of " +
                    std::to_string(rows) + " rows)");
      Channel ch;
      ch.name = c.name;
      SetChannelUnit(ch, c.unit_label, internal::UnknownUnit::kKeepAsWritten);
      ch.samples = std::move(c.values);
      const SiScaler to_si(ch.si_scale, ch.si_offset);
      if (!to_si.identity())
        for (double& v : ch.samples) v = to_si(v);
      ch.attributes["lvm_segment"] = segment;
      ch.attributes["lvm_Delta_X"] = c.delta_x;
      ch.attributes["lvm_X0"] = c.x0;
      if (c.x_col >= 0 && rows >= 2) {
        const auto tb = internal::CheckTimeBase(c.x, options_.max_time_jitter, c.x_half_ulp);
        if (tb.bad != 0 && (tb.non_increasing || !options_.resample))
          throw Error(
              source_ + ": segment " + std::to_string(segment) + ", channel \"" + c.name +
              "\", data row " + std::to_string(tb.bad + 1) + ": X column " + tb.why +
              (tb.non_increasing ? "" : "; pass --resample to interpolate onto a uniform grid"));
        internal::ApplyTimeBase(tb, ch);
        if (tb.bad != 0) {
          ch.samples = internal::ResampleLinear(c.x, ch.samples, tb.t0, tb.dt);
          ch.attributes["resampled"] = {{"method", "linear interpolation onto t0_s + k*dt_s"},
                                        {"reason", tb.why}};
          record_.attributes["resampled"] = true;
        }
        if (c.delta_x > 0 && std::fabs(c.delta_x - tb.dt) > 0.01 * tb.dt && tb.bad == 0)
          record_.warnings.push_back(source_ + ": channel \"" + c.name + "\": header Delta_X " +
                                     FormatShortest(c.delta_x) +
                                     " s differs from the X column's step " +
                                     FormatShortest(tb.dt) + " s; the X column is used");
      } else {
        if (!(c.delta_x > 0))
          throw Error(source_ + ": segment " + std::to_string(segment) + ", channel \"" + c.name +
                      "\": no X column and Delta_X = " + FormatShortest(c.delta_x) +
                      "; expected > 0");
        ch.t0_s = c.x0;
        ch.dt_s = c.delta_x;
      }
      // Continuation of the same channel from an earlier segment?
      Channel* prev = nullptr;
      for (Channel& p : record_.channels)
        if (p.name == ch.name) prev = &p;
      if (prev && prev->dt_s == ch.dt_s && prev->unit == ch.unit &&
          std::fabs(prev->t0_s + static_cast<double>(prev->samples.size()) * prev->dt_s -
                    ch.t0_s) <= 0.5 * ch.dt_s) {
        prev->samples.insert(prev->samples.end(), ch.samples.begin(), ch.samples.end());
        continue;
      }
      if (prev) ch.name += " (segment " + std::to_string(segment) + ")";
      record_.channels.push_back(std::move(ch));
    }
  }

  std::map<std::string, std::string> header_;
  char sep_ = '\t';
  bool comma_ = false;
  std::string x_columns_;
};

int SniffLvm(std::span<const std::uint8_t> head, std::string_view ext) {
  const std::string_view s(reinterpret_cast<const char*>(head.data()), head.size());
  if (s.substr(0, 19) == "LabVIEW Measurement") return 90;
  return ext == ".lvm" && s.find(kEndOfHeader) != std::string_view::npos ? 40 : 0;
}

std::unique_ptr<RecordSource> OpenLvmBytes(std::string_view text, const std::string& name,
                                           const ImportOptions& options) {
  return WholeRecordSource(LvmParser(text, name, options).Parse(), "lvm");
}

std::unique_ptr<RecordSource> OpenLvm(const std::string& path, const ImportOptions& options) {
  return OpenLvmBytes(internal::ReadFile(path), path, options);  // the record keeps no view
}

}  // namespace

FormatReader LvmFormat() {
  return {"lvm", {".lvm"}, RateUse::kUnused, SniffLvm, OpenLvm, OpenLvmBytes};
}

}  // namespace roughvib::io
