// CSV/TSV: header detection, units in headings, `# key: value` metadata, decimal comma on
// request, explicit time column checked for uniformity. Layout: data_schema/record.md#csv.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/csv_parser.h"
#include "io/internal/text.h"
#include "io/internal/timebase.h"
#include "io/metadata.h"
#include "io/units.h"
#include "common/errors.h"

namespace roughvib::io {

namespace internal {

namespace {

bool IsComment(std::string_view line) {
  line = Trim(line);
  return !line.empty() && (line.front() == '#' || line.front() == '%' ||
                           (line.size() >= 2 && line[0] == '/' && line[1] == '/'));
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool IsTimeName(const std::string& name) {
  const std::string n = Lower(name);
  return n == "time" || n == "t" || n == "x_value" || n == "zeit" || n == "timestamp" ||
         n == "time_s" || n == "seconds";
}

}  // namespace

CsvParser::CsvParser(std::string source, ImportOptions options)
    : source_(std::move(source)), options_(std::move(options)) {
  record_.source_file = source_;
  record_.source_format = "csv";
}

void CsvParser::Fail(const std::string& what) const {
  throw Error(source_ + ":" + std::to_string(line_) + ": " + what);
}

void CsvParser::Feed(std::string_view text) {
  if (line_ == 0 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM (Excel)
  LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    ++line_;
    const char first = line.empty() ? '\0' : line.front();
    if (columns_known_ && !pending_units_row_ && ((first >= '0' && first <= '9') || first == '-')) {
      Fields(line);  // the common case: a data row
      DataLine(line, fields_);
      continue;
    }
    if (Trim(line).empty()) continue;
    if (IsComment(line)) {
      Comment(line);
      continue;
    }
    if (!columns_known_ || pending_units_row_) {
      HeaderLine(line);
      continue;
    }
    Fields(line);
    DataLine(line, fields_);
  }
}

void CsvParser::Fields(std::string_view line) {
  if (blank_sep_) {
    SplitBlanks(line, &fields_);
  } else {
    Split(line, sep_, &fields_);
    // One trailing separator ("1,2,") is common; it is not a column.
    if (fields_.size() == ncols_ + 1 && Trim(fields_.back()).empty()) fields_.pop_back();
  }
}

void CsvParser::Comment(std::string_view line) {
  line = Trim(line);
  line.remove_prefix(line.front() == '/' ? 2 : 1);
  line = Trim(line);
  const std::size_t colon = line.find_first_of(":=");
  if (colon == std::string_view::npos || colon == 0) return;  // prose
  const std::string_view key = Trim(line.substr(0, colon));
  const std::string_view value = Trim(line.substr(colon + 1));
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return;
  const std::string where = source_ + ":" + std::to_string(line_);
  if (key == "rate_Hz" || key == "sample_rate_Hz" || key == "dt_s" || key == "t0_s") {
    double v = 0;
    if (!ParseDouble(value, false, &v) || !std::isfinite(v) || (key != "t0_s" && !(v > 0)))
      throw Error(where + ": " + std::string(key) + " = \"" + std::string(value) +
                  "\": expected a finite number" + (key == "t0_s" ? "" : " > 0"));
    std::string k(key == "sample_rate_Hz" ? "rate_Hz" : std::string(key));
    if (record_.attributes.contains(k) && record_.attributes[k].get<double>() != v)
      throw Error(where + ": contradicting metadata: " + k + " = " + Exact(v) +
                  ", but an earlier line gave " + Exact(record_.attributes[k].get<double>()));
    record_.attributes[k] = v;
    return;
  }
  SetMetadata(record_, key, value, where);
}

void CsvParser::HeaderLine(std::string_view line) {
  if (pending_units_row_) {
    // A second heading row holding only units ("s,um,V")? Otherwise it is the first data row.
    pending_units_row_ = false;
    Fields(line);
    bool all_units = fields_.size() == ncols_;
    for (auto f : fields_) {
      const std::string_view u = Trim(f);
      double v;
      if (ParseDouble(u, options_.decimal_comma, &v) || (!u.empty() && !ToSi(u))) all_units = false;
    }
    if (all_units) {
      for (std::size_t c = 0; c < ncols_; ++c) {
        const int ch = channel_of_col_[c];
        const std::string u(Trim(fields_[c]));
        if (u.empty()) continue;
        if (static_cast<int>(c) == time_col_) {
          const auto si = ToSi(u);
          if (si->quantity != Quantity::kTime) Fail("time column unit \"" + u + "\" is not a unit of time");
          time_scale_ = si->scale;
        } else if (ch >= 0) {
          SetChannelUnit(record_.channels[ch], u, UnknownUnit::kKeepAsWritten);  // known: all_units
        }
      }
      return;
    }
    DataLine(line, fields_);
    return;
  }
  // First non-comment line: choose the separator, then decide heading or data.
  if (line.find('\t') != std::string_view::npos) {
    sep_ = '\t';
  } else if (line.find(';') != std::string_view::npos) {
    sep_ = ';';
  } else if (line.find(',') != std::string_view::npos && !options_.decimal_comma) {
    sep_ = ',';
  } else {
    blank_sep_ = true;
  }
  std::vector<std::string_view> names;
  if (blank_sep_) SplitBlanks(line, &names); else Split(line, sep_, &names);
  if (!blank_sep_ && names.size() > 1 && Trim(names.back()).empty()) names.pop_back();
  bool numeric = true;
  for (auto f : names) {
    double v;
    if (!ParseDouble(f, options_.decimal_comma, &v)) numeric = false;
  }
  ncols_ = names.size();
  SetupColumns(names, !numeric);
  columns_known_ = true;
  if (numeric) {
    fields_ = names;
    DataLine(line, fields_);
  } else {
    pending_units_row_ = true;
  }
}

void CsvParser::SetupColumns(const std::vector<std::string_view>& names, bool have_names) {
  channel_of_col_.assign(ncols_, -1);
  for (std::size_t c = 0; c < ncols_; ++c) {
    std::string name, unit;
    if (have_names) {
      std::string_view h = Trim(names[c]);
      if (h.size() >= 2 && h.front() == '"' && h.back() == '"') h = h.substr(1, h.size() - 2);
      SplitNameUnit(ToUtf8(h), &name, &unit);
    }
    if (name.empty()) name = "column " + std::to_string(c + 1);
    if (have_names && time_col_ < 0 && IsTimeName(name)) {
      const auto si = unit.empty() ? ToSi("s") : ToSi(unit);
      if (si && si->quantity == Quantity::kTime) {
        time_col_ = static_cast<int>(c);
        time_scale_ = si->scale;
        record_.attributes["time_column"] = {{"name", name}, {"unit", unit.empty() ? "s (assumed)" : unit}};
        continue;
      }
    }
    Channel ch;
    ch.name = name;
    SetChannelUnit(ch, unit, UnknownUnit::kKeepAsWritten);  // unknown: values unscaled
    for (const auto& other : record_.channels)
      if (other.name == ch.name) Fail("two columns are named \"" + ch.name + "\"");
    channel_of_col_[c] = static_cast<int>(record_.channels.size());
    record_.channels.push_back(std::move(ch));
  }
}

void CsvParser::DataLine(std::string_view line, const std::vector<std::string_view>& fields) {
  (void)line;
  if (!started_) {
    for (const Channel& ch : record_.channels) scalers_.emplace_back(ch.si_scale, ch.si_offset);
    time_scaler_ = SiScaler(time_scale_, 0.0);
  }
  if (fields.size() != ncols_)
    Fail("expected " + std::to_string(ncols_) + " fields, found " + std::to_string(fields.size()));
  started_ = true;
  for (std::size_t c = 0; c < ncols_; ++c) {
    double v;
    if (!ParseDouble(fields[c], options_.decimal_comma, &v)) {
      const std::string name = static_cast<int>(c) == time_col_ ? "time" : record_.channels[channel_of_col_[c]].name;
      const std::string text(Trim(fields[c]));
      if (text.empty()) Fail("column " + std::to_string(c + 1) + " (\"" + name + "\") is empty");
      std::string hint;
      if (!options_.decimal_comma && text.find(',') != std::string::npos)
        hint = " (decimal comma? pass --decimal-comma)";
      else if (options_.decimal_comma && text.find('.') != std::string::npos)
        hint = " (a point is not a decimal mark with --decimal-comma)";
      Fail("column " + std::to_string(c + 1) + " (\"" + name + "\"): \"" + text +
           "\" is not a number" + hint);
    }
    if (!std::isfinite(v)) {
      const std::string name = static_cast<int>(c) == time_col_ ? "time" : record_.channels[channel_of_col_[c]].name;
      Fail("column " + std::to_string(c + 1) + " (\"" + name + "\"): value \"" +
           std::string(Trim(fields[c])) + "\" is not finite (NaN/Inf samples are rejected)");
    }
    if (static_cast<int>(c) == time_col_) {
      const double t = time_scaler_(v);
      // The printed resolution only changes with the field's layout: recompute on change.
      const std::string_view tf = fields[c];
      const std::size_t dot = tf.find('.');
      if (tf.size() != ulp_size_ || dot != ulp_dot_ || tf.find_first_of("eE") != std::string_view::npos) {
        half_ulp_ = std::max(half_ulp_, PrintedHalfUlp(tf) * time_scale_);
        ulp_size_ = tf.size();
        ulp_dot_ = dot;
      }
      if (rows_ == 0) {
        t_first_ = t;
      } else if (!(t > t_prev_)) {
        Fail("time column is not increasing: t = " + Exact(t) + " s follows t = " + Exact(t_prev_) +
             " s on the line before");
      }
      t_prev_ = t;
      times_.push_back(t);  // uniformity is judged on the whole column in Finish (CheckTimeBase)
      continue;
    }
    const int k = channel_of_col_[c];
    Channel& ch = record_.channels[k];
    ch.samples.push_back(scalers_[k].identity() ? v : scalers_[k](v));
  }
  ++rows_;
}

void CsvParser::TakeSamples(std::vector<std::vector<double>>* out) {
  out->resize(record_.channels.size());
  for (std::size_t k = 0; k < record_.channels.size(); ++k) {
    (*out)[k].clear();
    std::swap((*out)[k], record_.channels[k].samples);
  }
}

void CsvParser::Finish() {
  if (rows_ == 0) throw Error(source_ + ": no data rows (" + std::to_string(line_) + " lines read)");
  double t0 = 0, dt = 0;
  if (time_col_ >= 0) {
    if (rows_ < 2) throw Error(source_ + ": one data row: a time column needs two rows to give dt");
    const TimeBase tb = CheckTimeBase(times_, options_.max_time_jitter, half_ulp_);
    if (tb.bad != 0 && !options_.resample)
      throw Error(source_ + ": time column, data row " + std::to_string(tb.bad + 1) + ": " + tb.why +
                  "; pass --resample (campaign key \"resample\") to interpolate onto a uniform grid");
    t0 = tb.t0;
    dt = tb.dt;
    for (Channel& ch : record_.channels) ch.attributes["time_jitter_max_s"] = tb.jitter_max_s;
    if (record_.attributes.contains("rate_Hz") || record_.attributes.contains("dt_s")) {
      const double declared = record_.attributes.contains("dt_s")
                                  ? record_.attributes["dt_s"].get<double>()
                                  : 1.0 / record_.attributes["rate_Hz"].get<double>();
      if (std::fabs(declared - dt) > 1e-3 * dt)
        throw Error(source_ + ": contradicting metadata: the time column gives dt = " + Exact(dt) +
                    " s but the header declares dt = " + Exact(declared) + " s");
    }
    if (tb.bad != 0) {
      // options_.resample: linear interpolation onto t0 + k dt, same number of samples.
      for (Channel& ch : record_.channels) ch.samples = ResampleLinear(times_, ch.samples, t0, dt);
      record_.attributes["resampled"] = {
          {"method", "linear interpolation onto t0_s + k*dt_s"},
          {"reason", "non-uniform time column: data row " + std::to_string(tb.bad + 1) + ": " + tb.why},
          {"t0_s", t0}, {"dt_s", dt}, {"samples", rows_}};
    }
  } else {
    if (record_.attributes.contains("dt_s")) {
      dt = record_.attributes["dt_s"].get<double>();
    } else if (record_.attributes.contains("rate_Hz")) {
      dt = 1.0 / record_.attributes["rate_Hz"].get<double>();
    } else if (options_.rate_Hz) {
      dt = 1.0 / *options_.rate_Hz;
    } else {
      throw Error(source_ + ": no time column (named time, t or time_s) and no sample rate: add a "
                  "'# rate_Hz: N' line or pass the rate");
    }
    if (record_.attributes.contains("t0_s")) t0 = record_.attributes["t0_s"].get<double>();
  }
  if (time_col_ >= 0 && record_.attributes.contains("t0_s") &&
      std::fabs(record_.attributes["t0_s"].get<double>() - t_first_) > half_ulp_ + 1e-12)
    throw Error(source_ + ": contradicting metadata: the time column starts at " + Exact(t_first_) +
                " s but the header declares t0_s = " + Exact(record_.attributes["t0_s"].get<double>()));
  for (Channel& ch : record_.channels) {
    ch.t0_s = t0;
    ch.dt_s = dt;
  }
}

}  // namespace internal

Record ParseCsv(std::string_view text, const std::string& source, const ImportOptions& options) {
  internal::CsvParser p(source, options);
  p.Feed(text);
  p.Finish();
  return std::move(p.record());
}

namespace {

int SniffCsv(std::span<const std::uint8_t> head, std::string_view ext) {
  // Text (no NUL, mostly printable) whose first non-comment lines split into the same number
  // of numeric fields. Low confidence: every more specific text format outranks it.
  std::string_view s(reinterpret_cast<const char*>(head.data()), head.size());
  if (s.find('\0') != std::string_view::npos) return 0;
  internal::LineReader lines(s);
  std::string_view line;
  std::vector<std::string_view> f;
  int numeric_rows = 0;
  std::size_t n = 0;
  while (lines.Next(&line) && numeric_rows < 3) {
    if (lines.offset() >= s.size() && s.size() == head.size() && head.size() >= 4096) break;  // cut line
    line = internal::Trim(line);
    if (line.empty() || line.front() == '#' || line.front() == '%') continue;
    const char sep = line.find('\t') != std::string_view::npos ? '\t'
                     : line.find(';') != std::string_view::npos ? ';' : ',';
    internal::Split(line, sep, &f);
    if (f.size() == 1) internal::SplitBlanks(line, &f);
    bool numeric = true;
    for (auto x : f) {
      double v;
      if (!internal::ParseDouble(x, false, &v) && !internal::ParseDouble(x, true, &v)) numeric = false;
    }
    if (!numeric) continue;  // a heading
    if (n && f.size() != n) return 5;
    n = f.size();
    ++numeric_rows;
  }
  if (numeric_rows == 0) return ext == ".csv" || ext == ".tsv" || ext == ".txt" ? 5 : 0;
  return 30;
}

Record ReadCsv(const std::string& path, const ImportOptions& options) {
  return ParseCsv(internal::ReadFile(path), path, options);
}

}  // namespace

FormatReader CsvFormat() { return {"csv", {".csv", ".tsv", ".txt", ".dat"}, SniffCsv, ReadCsv, ParseCsv}; }

}  // namespace roughvib::io
