// CSV/TSV: header detection, units in headings, `# key: value` metadata, decimal comma on
// request, explicit time column checked for uniformity. Layout: data_schema/record.md#csv.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>

#include "common/errors.h"
#include "common/format.h"
#include "io/formats/readers.h"
#include "io/internal/channel_unit.h"
#include "io/internal/csv_parser.h"
#include "io/internal/text.h"
#include "io/internal/time_names.h"
#include "io/internal/timebase.h"
#include "io/metadata.h"
#include "io/units.h"

namespace roughvib::io {

namespace {
// A table may hold no time base: then --rate-Hz gives it.
constexpr RateUse kCsvRateUse = RateUse::kWhenAbsent;
}  // namespace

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

bool IsKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
}

}  // namespace

// "load_N" / "Load [N]" / "rpm": one word (letters, digits, _ . -), optionally a bracketed unit.
// "Test date" / "Recorded by" (a few words): metadata-shaped but not a key. Anything else
// ("see http", "12:06:24" read as "12") is prose.
CsvParser::KeyShape CsvParser::ShapeOfKey(std::string_view key) {
  std::string name, unit;
  SplitNameUnit(key, &name, &unit);
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name.front())))
    return KeyShape::kProse;
  int words = 1;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == ' ') {
      if (name[i - 1] != ' ') ++words;
    } else if (!IsKeyChar(name[i])) {
      return KeyShape::kProse;
    }
  }
  return words == 1 ? KeyShape::kWord : words <= 4 ? KeyShape::kWords : KeyShape::kProse;
}

namespace {

std::string KeyForm(std::string_view s) {  // lower case, blanks as '_'
  std::string out = Lower(Trim(s));
  for (char& c : out)
    if (c == ' ') c = '_';
  return out;
}

// The header keys: every record metadata key whose value has a quantity in the unit table, or is
// text (MetadataKeys; gauge_sensitivity_V_per_m's V/m is neither: it goes to SetMetadata as
// written), then the time-base keys, spelled as io/internal/time_names.h lists (FindHeaderKey).
const std::vector<CsvParser::HeaderKey>& HeaderKeys() {
  static const std::vector<CsvParser::HeaderKey> keys = [] {
    std::vector<CsvParser::HeaderKey> v;
    for (const MetadataKey& m : MetadataKeys()) {
      CsvParser::HeaderKey k;
      k.key = m.key;
      k.unit = m.unit;
      if (m.number) {
        const auto q = QuantityOf(m.unit);
        if (!q) continue;
        k.quantities = {*q};
      }
      if (m.aliases_imply_unit) k.default_unit = m.unit;
      k.flag = m.flag.empty() ? "--set " + std::string(m.key) + "=" : std::string(m.flag);
      for (std::string_view alias : m.aliases) k.aliases.emplace_back(alias);
      v.push_back(std::move(k));
    }
    const std::string rate_flag = "--rate-Hz (campaign key \"rate_Hz\")";
    v.push_back({"rate_Hz", "Hz", {Quantity::kRotationSpeed}, "Hz", rate_flag, {}, true});
    v.push_back({"dt_s", "s", {Quantity::kTime}, "s", rate_flag, {}, true});
    v.push_back({"t0_s", "s", {Quantity::kTime}, "s", rate_flag, {"t0", "start_time"}, true});
    // A speed in a per-time unit (rpm, Hz) is the spindle's.
    for (auto& k : v)
      if (k.key == "speed_m_s") {
        k.quantities.push_back(Quantity::kRotationSpeed);
        for (const auto& o : v)
          if (o.key == "spindle_rpm") k.other = &o;
      }
    return v;
  }();
  return keys;
}

}  // namespace

// Finds the header key `key` names: the record's own spelling in any case ("LOAD_N": *exact),
// else a name among a key's spellings, with a unit in brackets or as a suffix ("Load [N]",
// "sample_rate_kHz") returned in *unit.
bool CsvParser::FindHeaderKey(std::string_view key, const HeaderKey** found, std::string* unit) {
  *found = nullptr;
  unit->clear();
  const std::string form = KeyForm(key);
  for (const HeaderKey& k : HeaderKeys())
    if (form == KeyForm(k.key)) {
      *found = &k;
      *unit = k.unit;
      return true;
    }
  std::string name;
  SplitNameUnit(key, &name, unit);
  const std::string name_form = KeyForm(name);
  for (const HeaderKey& k : HeaderKeys()) {
    // The time-base keys go by the one list of sample-rate and interval names.
    const bool rate = k.key == "rate_Hz", interval = k.key == "dt_s";
    if (rate || interval) {
      auto named = [&](std::string_view n) {
        return rate ? IsSampleRateName(n) : IsSampleIntervalName(n);
      };
      if (named(name) || (unit->empty() && named(key))) {
        *found = &k;
        if (named(key)) unit->clear();
        return false;
      }
      continue;
    }
    for (const std::string& alias : k.aliases)
      if (name_form == alias || (unit->empty() && form == alias)) {
        *found = &k;
        if (form == alias) unit->clear();
        return false;
      }
  }
  unit->clear();
  return false;
}

namespace {}  // namespace

CsvParser::CsvParser(std::string source, ImportOptions options)
    : source_(std::move(source)), options_(std::move(options)) {
  record_.source_file = source_;
  record_.source_format = "csv";
}

void CsvParser::Fail(const std::string& what) const {
  throw Error(source_ + ":" + std::to_string(line_) + ": " + what);
}

void CsvParser::Feed(std::string_view text) {
  if (line_ == 0 && text.substr(0, 3) == "\xEF\xBB\xBF")
    text.remove_prefix(3);  // UTF-8 BOM (Excel)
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
  const std::string_view text = Trim(line);
  line = text;
  line.remove_prefix(line.front() == '/' ? 2 : 1);
  line = Trim(line);
  const std::size_t colon = line.find_first_of(":=");
  if (colon == std::string_view::npos || colon == 0) return;  // prose
  const std::string_view key = Trim(line.substr(0, colon));
  const std::string_view value = Trim(line.substr(colon + 1));
  const KeyShape shape = ShapeOfKey(key);
  if (shape == KeyShape::kProse) return;
  const std::string where = source_ + ":" + std::to_string(line_);
  const HeaderKey* hk = nullptr;
  std::string key_unit;
  const bool exact = FindHeaderKey(key, &hk, &key_unit);
  auto not_understood = [&](const std::string& why) {
    NoteMetadataNotUsed(record_, {hk && !hk->time_base ? hk->key : std::string(), where,
                                  "header line \"" + ToUtf8(text) + "\"", why});
  };
  if (!hk) {
    if (shape == KeyShape::kWords) {
      not_understood("\"" + ToUtf8(key) +
                     "\" is not a key: keys are one word (load_N, speed_m_s, spindle_rpm, " +
                     "surface, rate_Hz, ...; any other word is kept in attributes)");
      return;
    }
    SetMetadata(record_, key, value, where);  // a record key or a free-form attribute
    return;
  }
  if (hk->quantities.empty()) {  // a text key ("Surface: SP400")
    SetMetadata(record_, hk->key, value, where);
    return;
  }
  // A number, then optionally its unit: "0.5 N", "16 m/s", "20 kHz" ("0,5 N" with a decimal comma,
  // as the data rows are read).
  double v = 0;
  std::size_t end = 0;
  while (end < value.size() &&
         (std::isdigit(static_cast<unsigned char>(value[end])) ||
          std::string_view("+-.eE").find(value[end]) != std::string_view::npos ||
          (options_.decimal_comma && value[end] == ',')))
    ++end;
  const bool number = end > 0 && ParseDouble(value.substr(0, end), options_.decimal_comma, &v);
  const std::string unit_text(number ? Trim(value.substr(end)) : "");
  std::string why;
  if (!number || !std::isfinite(v)) {
    if (exact && !hk->time_base)
      SetMetadata(record_, hk->key, value, where);  // throws, naming the value
    why = "\"" + ToUtf8(value) + "\" is not a finite number";
  } else {
    const std::string unit = !unit_text.empty()  ? unit_text
                             : !key_unit.empty() ? key_unit
                                                 : hk->default_unit;
    const auto si = unit.empty() ? std::nullopt : ToSi(unit);
    const HeaderKey* target = nullptr;
    if (si)
      for (std::size_t q = 0; q < hk->quantities.size(); ++q)
        if (si->quantity == hk->quantities[q]) target = q == 0 ? hk : hk->other;
    if (unit.empty()) {
      why = "no unit: write it after the number, e.g. \"" + ToUtf8(value) + " " + hk->unit + "\"";
    } else if (!si) {
      why = "unit \"" + ToUtf8(unit) + "\" is not in the unit table";
    } else if (!target) {
      why = "\"" + ToUtf8(unit) + "\" is a unit of " + std::string(QuantityName(si->quantity)) +
            ", not of " + std::string(QuantityName(hk->quantities[0]));
    } else {
      // In the key's own unit (load_N in N, spindle_rpm in rpm): the value as written when the
      // units agree, else through SI (one rounding each way).
      SetHeaderValue(*target, InKeyUnit(v, *si, target->unit), where);
      return;
    }
  }
  // A key spelled as the record's (load_N, rate_Hz) with a bad value is an error, as it always
  // was; a looser spelling ("Load: heavy") may be prose and only warns.
  if (exact || hk->time_base)
    throw Error(where + ": " + std::string(key) + " = \"" + ToUtf8(value) + "\": " + why);
  not_understood(why + "; for the record write '# " + hk->key + ": VALUE' or pass " + hk->flag);
}

void CsvParser::SetHeaderValue(const HeaderKey& k, double v, const std::string& where) {
  if (!k.time_base) {
    SetMetadata(record_, k.key, FormatShortest(v), where);
    return;
  }
  const std::string& key = k.key;
  if (!(key == "t0_s" || v > 0))
    throw Error(where + ": " + key + " = " + FormatShortest(v) + ": expected a finite number > 0");
  if (record_.attributes.contains(key) && record_.attributes[key].get<double>() != v)
    throw Error(where + ": contradicting metadata: " + key + " = " + FormatShortest(v) +
                ", but an earlier line gave " +
                FormatShortest(record_.attributes[key].get<double>()));
  record_.attributes[key] = v;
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
          if (si->quantity != Quantity::kTime)
            Fail("time column unit \"" + u + "\" is not a unit of time");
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
  if (blank_sep_)
    SplitBlanks(line, &names);
  else
    Split(line, sep_, &names);
  if (!blank_sep_ && names.size() > 1 && Trim(names.back()).empty()) names.pop_back();
  bool numeric = true;
  for (auto f : names) {
    double v;
    if (!ParseDouble(f, options_.decimal_comma, &v)) numeric = false;
  }
  const std::vector<std::string>& given = options_.column_names;
  if (!numeric && !given.empty())
    Fail("the file has a heading row (\"" + ToUtf8(Trim(line)) +
         "\"); --names (campaign key \"names\") is "
         "for files without one");
  if (numeric && !given.empty() && given.size() != names.size())
    Fail(std::to_string(given.size()) +
         " column name(s) given (--names, campaign key \"names\"), but the "
         "first data row has " +
         std::to_string(names.size()) + " columns; give exactly " + std::to_string(names.size()));
  ncols_ = names.size();
  if (numeric) {
    fields_ = names;
    std::vector<std::string_view> heading(given.begin(), given.end());
    SetupColumns(heading, !given.empty());
  } else {
    heading_.assign(Trim(line));
    // Blank-separated headings hold blanks themselves ("gap (um)", "time [s] gap [um]"): a
    // bracketed unit belongs to the word before it.
    if (blank_sep_) {
      std::vector<std::string_view> merged;
      for (std::string_view w : names) {
        if (!merged.empty() && (w.front() == '(' || w.front() == '['))
          merged.back() =
              std::string_view(merged.back().data(), w.data() + w.size() - merged.back().data());
        else
          merged.push_back(w);
      }
      names = std::move(merged);
      ncols_ = names.size();
    }
    SetupColumns(names, true);
  }
  columns_known_ = true;
  if (numeric) {
    DataLine(line, fields_);
  } else {
    pending_units_row_ = true;
  }
}

void CsvParser::OneColumnHeading() {
  // The heading split at blanks into more names than the data have fields, and the data have one:
  // the whole heading names the one column ("displacement of slider (um)").
  record_.channels.clear();
  record_.attributes.erase("time_column");
  time_col_ = -1;
  time_scale_ = 1.0;
  ncols_ = 1;
  const std::vector<std::string_view> one{heading_};
  SetupColumns(one, true);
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
    if (name.empty()) name = "col" + std::to_string(c + 1);
    if (have_names && time_col_ < 0 && IsTimeName(name)) {
      const auto si = unit.empty() ? ToSi("s") : ToSi(unit);
      if (si && si->quantity == Quantity::kTime) {
        time_col_ = static_cast<int>(c);
        time_scale_ = si->scale;
        record_.attributes["time_column"] = {{"name", name},
                                             {"unit", unit.empty() ? "s (assumed)" : unit}};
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
    if (blank_sep_ && !heading_.empty() && fields.size() == 1 && ncols_ > 1) OneColumnHeading();
    for (const Channel& ch : record_.channels) scalers_.emplace_back(ch.si_scale, ch.si_offset);
    time_scaler_ = SiScaler(time_scale_, 0.0);
  }
  if (fields.size() != ncols_)
    Fail("expected " + std::to_string(ncols_) + " fields, found " + std::to_string(fields.size()));
  started_ = true;
  for (std::size_t c = 0; c < ncols_; ++c) {
    double v;
    if (!ParseDouble(fields[c], options_.decimal_comma, &v)) {
      const std::string name =
          static_cast<int>(c) == time_col_ ? "time" : record_.channels[channel_of_col_[c]].name;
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
      const std::string name =
          static_cast<int>(c) == time_col_ ? "time" : record_.channels[channel_of_col_[c]].name;
      Fail("column " + std::to_string(c + 1) + " (\"" + name + "\"): value \"" +
           std::string(Trim(fields[c])) + "\" is not finite (NaN/Inf samples are rejected)");
    }
    if (static_cast<int>(c) == time_col_) {
      const double t = time_scaler_(v);
      // The printed resolution only changes with the field's layout: recompute on change.
      const std::string_view tf = fields[c];
      const std::size_t dot = tf.find('.');
      if (tf.size() != ulp_size_ || dot != ulp_dot_ ||
          tf.find_first_of("eE") != std::string_view::npos) {
        half_ulp_ = std::max(half_ulp_, PrintedHalfUlp(tf) * time_scale_);
        ulp_size_ = tf.size();
        ulp_dot_ = dot;
      }
      if (rows_ == 0) {
        t_first_ = t;
      } else if (!(t > t_prev_)) {
        Fail("time column is not increasing: t = " + FormatShortest(t) +
             " s follows t = " + FormatShortest(t_prev_) + " s on the line before");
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

void CsvParser::ReturnSamples(std::vector<std::vector<double>>* taken) {
  for (std::size_t k = 0; k < taken->size() && k < record_.channels.size(); ++k) {
    std::vector<double>& c = record_.channels[k].samples;
    std::vector<double>& t = (*taken)[k];
    t.insert(t.end(), c.begin(), c.end());
    c.swap(t);
    t.clear();
  }
}

void CsvParser::Finish() {
  if (rows_ == 0)
    throw Error(source_ + ": no data rows (" + std::to_string(line_) + " lines read)");
  double t0 = 0, dt = 0;
  if (time_col_ >= 0) {
    if (rows_ < 2) throw Error(source_ + ": one data row: a time column needs two rows to give dt");
    const TimeBase tb = CheckTimeBase(times_, options_.max_time_jitter, half_ulp_);
    if (tb.bad != 0 && !options_.resample)
      throw Error(
          source_ + ": time column, data row " + std::to_string(tb.bad + 1) + ": " + tb.why +
          "; pass --resample (campaign key \"resample\") to interpolate onto a uniform grid");
    t0 = tb.t0;
    dt = tb.dt;
    for (Channel& ch : record_.channels) ch.attributes["time_jitter_max_s"] = tb.jitter_max_s;
    if (record_.attributes.contains("rate_Hz") || record_.attributes.contains("dt_s")) {
      const double declared = record_.attributes.contains("dt_s")
                                  ? record_.attributes["dt_s"].get<double>()
                                  : 1.0 / record_.attributes["rate_Hz"].get<double>();
      if (std::fabs(declared - dt) > 1e-3 * dt)
        throw Error(source_ +
                    ": contradicting metadata: the time column gives dt = " + FormatShortest(dt) +
                    " s but the header declares dt = " + FormatShortest(declared) + " s");
    }
    if (tb.bad != 0) {
      // options_.resample: linear interpolation onto t0 + k dt, same number of samples.
      for (Channel& ch : record_.channels) ch.samples = ResampleLinear(times_, ch.samples, t0, dt);
      record_.attributes["resampled"] = {{"method", "linear interpolation onto t0_s + k*dt_s"},
                                         {"reason", "non-uniform time column: data row " +
                                                        std::to_string(tb.bad + 1) + ": " + tb.why},
                                         {"t0_s", t0},
                                         {"dt_s", dt},
                                         {"samples", rows_}};
    }
  } else {
    const bool stated =
        record_.attributes.contains("dt_s") || record_.attributes.contains("rate_Hz");
    if (const auto given = GivenRate(options_, kCsvRateUse, stated)) {
      dt = 1.0 / *given;
    } else if (record_.attributes.contains("dt_s")) {
      dt = record_.attributes["dt_s"].get<double>();
    } else if (record_.attributes.contains("rate_Hz")) {
      dt = 1.0 / record_.attributes["rate_Hz"].get<double>();
    } else {
      throw Error(source_ +
                  ": no time column (named time, t or time_s) and no sample rate: add a "
                  "'# rate_Hz: N' line or pass --rate-Hz (campaign key \"rate_Hz\")");
    }
    if (record_.attributes.contains("t0_s")) t0 = record_.attributes["t0_s"].get<double>();
  }
  if (time_col_ >= 0 && record_.attributes.contains("t0_s") &&
      std::fabs(record_.attributes["t0_s"].get<double>() - t_first_) > half_ulp_ + 1e-12)
    throw Error(source_ + ": contradicting metadata: the time column starts at " +
                FormatShortest(t_first_) + " s but the header declares t0_s = " +
                FormatShortest(record_.attributes["t0_s"].get<double>()));
  for (Channel& ch : record_.channels) {
    ch.t0_s = t0;
    ch.dt_s = dt;
  }
}

}  // namespace internal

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
    if (lines.offset() >= s.size() && s.size() == head.size() && head.size() >= 4096)
      break;  // cut line
    line = internal::Trim(line);
    if (line.empty() || line.front() == '#' || line.front() == '%') continue;
    const char sep = line.find('\t') != std::string_view::npos  ? '\t'
                     : line.find(';') != std::string_view::npos ? ';'
                                                                : ',';
    internal::Split(line, sep, &f);
    if (f.size() == 1) internal::SplitBlanks(line, &f);
    bool numeric = true;
    for (auto x : f) {
      double v;
      if (!internal::ParseDouble(x, false, &v) && !internal::ParseDouble(x, true, &v))
        numeric = false;
    }
    if (!numeric) continue;  // a heading
    if (n && f.size() != n) return 5;
    n = f.size();
    ++numeric_rows;
  }
  if (numeric_rows == 0) return ext == ".csv" || ext == ".tsv" || ext == ".txt" ? 5 : 0;
  return 30;
}

// Line-aligned pieces of a text of about `piece_bytes` each: a file read that many bytes at a time
// (a line cut at the end of one read is carried into the next piece), or a buffer cut at the last
// line end within each `piece_bytes` (a longer line: at its end).
class TextPieces {
 public:
  static TextPieces OfFile(const std::string& path, std::size_t piece_bytes) {
    TextPieces p;
    p.in_ = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*p.in_) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
    p.buf_.assign(piece_bytes, '\0');
    return p;
  }
  // `text` must outlive the pieces.
  static TextPieces OfText(std::string_view text, std::size_t piece_bytes) {
    TextPieces p;
    p.text_ = text;
    p.piece_bytes_ = piece_bytes;
    return p;
  }

  // The next piece, ending at a line end or at the end of the text; false after the last.
  bool Next(std::string_view* piece) { return in_ ? NextOfFile(piece) : NextOfText(piece); }

 private:
  TextPieces() = default;
  bool NextOfText(std::string_view* piece) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = std::min(text_.size(), pos_ + piece_bytes_);
    if (end < text_.size()) {
      std::size_t nl = text_.rfind('\n', end - 1);
      if (nl == std::string_view::npos || nl < pos_) nl = text_.find('\n', end);
      end = nl == std::string_view::npos ? text_.size() : nl + 1;
    }
    *piece = text_.substr(pos_, end - pos_);
    pos_ = end;
    return true;
  }
  bool NextOfFile(std::string_view* piece) {
    while (!done_) {
      in_->read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
      const std::size_t got = static_cast<std::size_t>(in_->gcount());
      if (!*in_) done_ = true;
      const std::string_view read(buf_.data(), got);
      const std::size_t last_nl = read.rfind('\n');
      if (last_nl == std::string_view::npos) {
        carry_.append(read);
        continue;
      }
      if (carry_.empty()) {
        *piece = read.substr(0, last_nl + 1);
      } else {
        joined_.assign(carry_).append(read.substr(0, last_nl + 1));
        *piece = joined_;
      }
      carry_.assign(read.substr(last_nl + 1));
      return true;
    }
    if (carry_.empty()) return false;
    joined_ = std::move(carry_);
    carry_.clear();
    *piece = joined_;
    return true;
  }

  std::unique_ptr<std::ifstream> in_;
  std::string buf_, carry_, joined_;
  std::string_view text_;
  std::size_t piece_bytes_ = 0, pos_ = 0;
  bool done_ = false;
};

// CSV streams: the header once the first data row is parsed, then the samples piece by piece.
// Everything the parser learns at the end (the time base fitted to the whole time column,
// metadata lines between rows, the row count) completes the header in Read.
class CsvSource final : public RecordSource {
 public:
  CsvSource(TextPieces pieces, const std::string& name, const ImportOptions& options)
      : RecordSource("csv"), pieces_(std::move(pieces)), parser_(name, options) {
    std::string_view piece;
    while (!parser_.started() && pieces_.Next(&piece)) parser_.Feed(piece);
    if (!parser_.started()) End();  // no data row: Finish says what the file lacks
    parser_.TakeSamples(&pending_);
  }
  const Record& header() const override { return parser_.record(); }
  bool header_final() const override { return ended_; }
  std::optional<std::uint64_t> sample_count(std::size_t) const override {
    return ended_ ? std::optional<std::uint64_t>(parser_.rows()) : std::nullopt;
  }
  bool streams() const override { return true; }
  void Read(const SampleSink& sink) override {
    auto deliver = [&] {
      for (std::size_t k = 0; k < pending_.size(); ++k) sink(k, pending_[k]);
    };
    deliver();
    std::string_view piece;
    while (pieces_.Next(&piece)) {
      parser_.Feed(piece);
      parser_.TakeSamples(&pending_);
      deliver();
    }
    End();
    parser_.TakeSamples(&pending_);
    deliver();
  }
  Record ReadAll() override {  // the parser keeps every sample: the one copy
    parser_.ReturnSamples(&pending_);
    std::string_view piece;
    while (pieces_.Next(&piece)) parser_.Feed(piece);
    End();
    return std::move(parser_.record());
  }

 private:
  void End() {
    parser_.Finish();
    ended_ = true;
  }
  TextPieces pieces_;
  internal::CsvParser parser_;
  std::vector<std::vector<double>> pending_;  // samples parsed, not yet delivered
  bool ended_ = false;
};

// The source as it reads: streamed, or with --resample read whole (resampling onto a uniform grid
// needs the whole time column and every sample).
std::unique_ptr<RecordSource> StreamedUnlessResampled(std::unique_ptr<CsvSource> source,
                                                      const ImportOptions& options) {
  if (!options.resample) return source;
  return WholeRecordSource(source->ReadAll(), "csv");
}

std::unique_ptr<RecordSource> OpenCsv(const std::string& path, const ImportOptions& options) {
  return StreamedUnlessResampled(
      std::make_unique<CsvSource>(TextPieces::OfFile(path, options.piece_bytes), path, options),
      options);
}

std::unique_ptr<RecordSource> OpenCsvBytes(std::string_view data, const std::string& name,
                                           const ImportOptions& options) {
  return StreamedUnlessResampled(
      std::make_unique<CsvSource>(TextPieces::OfText(data, options.piece_bytes), name, options),
      options);
}

}  // namespace

FormatReader CsvFormat() {
  return {"csv", {".csv", ".tsv", ".txt", ".dat"}, kCsvRateUse, SniffCsv, OpenCsv, OpenCsvBytes};
}

}  // namespace roughvib::io
