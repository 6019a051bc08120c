#include "fit/series.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/binding.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/text.h"

namespace roughvib::fit {

namespace {

const config::Binding<SeriesPoint>& PointBinding() {
  using config::Doc;
  static const auto b =
      config::Binding<SeriesPoint>("operating point", "")
          .Add("load_N", &SeriesPoint::load_N,
               Doc("Load F on the slider.").Unit("N").Above(0).Required())
          .Add("speed_m_s", &SeriesPoint::speed_m_s,
               Doc("Sliding speed v_s.").Unit("m/s").Above(0).Required())
          .Add("frequency_Hz", &SeriesPoint::frequency_Hz,
               Doc("Measured roughness-induced frequency.").Unit("Hz").Above(0).Required())
          .Add("frequency_sigma_Hz", &SeriesPoint::frequency_sigma_Hz,
               Doc("Standard uncertainty of the frequency.").Unit("Hz").Above(0).Required())
          .Add("load_sigma_N", &SeriesPoint::load_sigma_N,
               Doc("Standard uncertainty of the load; when given, the true load is fitted too "
                   "(errors in variables).")
                   .Unit("N")
                   .Above(0))
          .Add("speed_sigma_m_s", &SeriesPoint::speed_sigma_m_s,
               Doc("Standard uncertainty of the speed; when given, the true speed is fitted too.")
                   .Unit("m/s")
                   .Above(0))
          .Add("record", &SeriesPoint::record,
               Doc("Record id or file the point was measured in.").OmitEmpty());
  return b;
}

void CheckPositive(const std::string& where, const char* field, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0))
    throw Error(where + ": " + field + " = " + FormatNumber(v, 12) +
                (unit[0] ? std::string(" ") + unit : "") + " must be finite and > 0");
}

// A sigma below kMinRelativeSigma of its value states the value more precisely than a double
// holds it (a double resolves 2.2e-16 of itself): the residual (value - model) / sigma then
// measures round-off, and as sigma -> 0 its square overflows (sigma = 1e-300: the cost is inf
// and every solver step fails). At 1e-15 or more, |residual| <= 1e15 |value - model| / value:
// no overflow for any model value a double can hold.
constexpr double kMinRelativeSigma = 1e-15;

void CheckSigma(const std::string& where, const char* field, double sigma, const char* of,
                double value, const char* unit) {
  CheckPositive(where, field, sigma, unit);
  const double floor = kMinRelativeSigma * std::abs(value);
  if (sigma < floor)
    throw Error(where + ": " + field + " = " + FormatNumber(sigma, 12) + " " + unit +
                " is below 1e-15 x " + of + " (" + FormatNumber(floor, 3) + " " + unit +
                "): a double holds " + of +
                " only to 2.2e-16 of itself, so a smaller sigma measures round-off and "
                "overflows the fit's cost; give the measurement's uncertainty (>= 1e-15 x " +
                of + ")");
}

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// Cells split at commas; a cell in double quotes may hold commas and "" for a quote (as
// `roughvib analyze` writes series names, common/text.h CsvTextCell).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"' && Trim(cell).empty()) {
      quoted = true;
      cell.clear();
    } else if (c == ',') {
      out.push_back(Trim(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  out.push_back(Trim(cell));
  return out;
}

// Strict number parse: the whole cell must be a number ("nan" and "inf" parse and are rejected by
// ValidatePoints with the field named).
double ParseNumber(const std::string& cell, const std::string& where, const std::string& column) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (cell.empty() || used != cell.size())
    throw Error(where + ": column " + column + ": \"" + cell + "\" is not a number");
  return v;
}

std::string BaseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

const config::Binding<Slider>& SliderBinding(bool required) {
  using config::Doc;
  auto make = [](bool req) {
    auto need = [req](Doc d) { return req ? d.Required() : d; };
    return config::Binding<Slider>("slider", "The slider (paper Sections 3 and 6).")
        .Add("mass_kg", &Slider::mass_kg,
             need(Doc("Slider mass m (Eq. (40)).").Unit("kg").Above(0)))
        .Add("width_m", &Slider::width_m,
             Doc("Slider width w (does not enter the frequencies, Eq. (28)).").Unit("m").Above(0))
        .Add("kl", &Slider::kl, need(Doc("Height over width k_l = l/w, Eq. (22).").Min(0)))
        .Add("kr", &Slider::kr,
             need(Doc("Contact offset over width k_r = r/w, Eq. (22).").Min(0).Max(0.5)));
  };
  static const auto optional = make(false), required_ = make(true);
  return required ? required_ : optional;
}

const config::Binding<Series>& SeriesBinding() {
  using config::Doc;
  static const auto b =
      config::Binding<Series>(
          "roughvib frequency series",
          "Operating points (load, speed) with the measured roughness-induced frequency, for "
          "`roughvib fit`. SI units.")
          .Ignore(config::PlainField("$schema", config::Type::kString,
                                     "Optional schema reference; ignored."))
          .Add("comment", &Series::comment,
               Doc("Free text, e.g. how the data were made.").OmitEmpty())
          .Add("name", &Series::name,
               Doc("Label of the series in reports (default: the file name).").NoDefault())
          .Add("surface", &Series::surface, Doc("Counter surface, e.g. SP400.").OmitEmpty())
          .Add("slider", &Series::slider, SliderBinding(false),
               Doc("Slider mass and geometry; may instead be given by the fit spec or flags."))
          .Add("points", &Series::points, PointBinding(),
               Doc("One object per operating point.").Required());
  return b;
}

void CompleteSlider(Series& s, const Slider& d) {
  if (!s.slider.mass_kg) s.slider.mass_kg = d.mass_kg;
  if (!s.slider.width_m) s.slider.width_m = d.width_m;
  if (!s.slider.kl) s.slider.kl = d.kl;
  if (!s.slider.kr) s.slider.kr = d.kr;
  std::string missing;
  if (!s.slider.mass_kg) missing += " mass_kg (--mass-kg)";
  if (!s.slider.kl) missing += " kl (--kl)";
  if (!s.slider.kr) missing += " kr (--kr)";
  if (!missing.empty())
    throw Error(s.source + ": the slider is incomplete; missing:" + missing +
                " (give them in the series, the fit spec's \"slider\", or as flags)");
  const std::string where = s.source + ": slider";
  CheckPositive(where, "mass_kg", *s.slider.mass_kg, "kg");
  if (s.slider.width_m) CheckPositive(where, "width_m", *s.slider.width_m, "m");
  if (!std::isfinite(*s.slider.kl) || *s.slider.kl < 0)
    throw Error(where + ": kl = " + FormatNumber(*s.slider.kl, 12) +
                " is outside the allowed range 0 <= kl");
  if (!std::isfinite(*s.slider.kr) || *s.slider.kr < 0 || *s.slider.kr > 0.5)
    throw Error(where + ": kr = " + FormatNumber(*s.slider.kr, 12) +
                " is outside the allowed range 0 <= kr <= 0.5");
}

void ValidatePoints(const Series& s) {
  if (s.points.empty()) throw Error(s.source + ": the series has no points");
  for (const auto& p : s.points) {
    CheckPositive(p.location, "load_N", p.load_N, "N");
    CheckPositive(p.location, "speed_m_s", p.speed_m_s, "m/s");
    CheckPositive(p.location, "frequency_Hz", p.frequency_Hz, "Hz");
    CheckSigma(p.location, "frequency_sigma_Hz", p.frequency_sigma_Hz, "frequency_Hz",
               p.frequency_Hz, "Hz");
    if (p.load_sigma_N)
      CheckSigma(p.location, "load_sigma_N", *p.load_sigma_N, "load_N", p.load_N, "N");
    if (p.speed_sigma_m_s)
      CheckSigma(p.location, "speed_sigma_m_s", *p.speed_sigma_m_s, "speed_m_s", p.speed_m_s,
                 "m/s");
  }
}

Series SeriesFromJson(const nlohmann::json& j, const std::string& source) {
  Series s = SeriesBinding().Read(j, {source, ""});
  s.source = source;
  if (!j.contains("name")) s.name = BaseName(source);
  for (size_t i = 0; i < s.points.size(); ++i)
    s.points[i].location = source + ": points[" + std::to_string(i) + "]";
  ValidatePoints(s);
  return s;
}

nlohmann::json SeriesToJson(const Series& s) {
  nlohmann::json j = SeriesBinding().Write(s);
  j["$schema"] = "../../data_schema/series.schema.json";
  return j;
}

std::vector<Series> SeriesListFromCsv(const std::string& text, const std::string& source) {
  Series s;
  s.source = source;
  s.name = BaseName(source);
  std::vector<Series> list;  // with a "series" column: one per name, in order of appearance
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::map<std::string, size_t> col;
  bool have_header = false;
  size_t n_cols = 0;
  const char* kRequired[] = {"load_N", "speed_m_s", "frequency_Hz", "frequency_sigma_Hz"};
  const char* kKnown[] = {"load_N",       "speed_m_s",       "frequency_Hz", "frequency_sigma_Hz",
                          "load_sigma_N", "speed_sigma_m_s", "record",       "series",
                          "file",         "model_Hz",        "residual_Hz",  "normalized_residual"};
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    std::string t = Trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      if (have_header) continue;  // comments after the header row are just comments
      std::string body = Trim(t.substr(1));
      auto colon = body.find(':');
      if (colon == std::string::npos) continue;
      std::string key = Trim(body.substr(0, colon)), value = Trim(body.substr(colon + 1));
      auto number = [&] { return ParseNumber(value, where, "# " + key); };
      if (key == "mass_kg")
        s.slider.mass_kg = number();
      else if (key == "width_m")
        s.slider.width_m = number();
      else if (key == "kl")
        s.slider.kl = number();
      else if (key == "kr")
        s.slider.kr = number();
      else if (key == "name")
        s.name = value;
      else if (key == "surface")
        s.surface = value;
      else if (key == "comment")
        s.comment += (s.comment.empty() ? "" : " ") + value;
      continue;  // any other "# key: value" is a comment
    }
    auto cells = SplitCsv(t);
    if (!have_header) {
      for (size_t i = 0; i < cells.size(); ++i) {
        bool known = false;
        for (const char* k : kKnown) known = known || cells[i] == k;
        if (!known)
          throw Error(where + ": unknown column \"" + cells[i] +
                      "\" (known: load_N, speed_m_s, frequency_Hz, frequency_sigma_Hz, "
                      "load_sigma_N, speed_sigma_m_s, record; and as `roughvib analyze` writes "
                      "series.csv: series, file, model_Hz, residual_Hz, normalized_residual)");
        if (col.count(cells[i])) throw Error(where + ": column \"" + cells[i] + "\" given twice");
        col[cells[i]] = i;
      }
      for (const char* k : kRequired)
        if (!col.count(k)) throw Error(where + ": header row lacks the column " + k);
      if (col.count("record") && col.count("file"))
        throw Error(where + ": columns \"record\" and \"file\" both name the record; give one");
      have_header = true;
      n_cols = cells.size();
      continue;
    }
    if (cells.size() != n_cols)
      throw Error(where + ": " + std::to_string(cells.size()) + " cells, expected " +
                  std::to_string(n_cols) + " (as in the header row)");
    SeriesPoint p;
    p.location = where;
    auto get = [&](const char* k) { return ParseNumber(cells[col.at(k)], where, k); };
    p.load_N = get("load_N");
    p.speed_m_s = get("speed_m_s");
    p.frequency_Hz = get("frequency_Hz");
    p.frequency_sigma_Hz = get("frequency_sigma_Hz");
    if (col.count("load_sigma_N") && !cells[col["load_sigma_N"]].empty())
      p.load_sigma_N = get("load_sigma_N");
    if (col.count("speed_sigma_m_s") && !cells[col["speed_sigma_m_s"]].empty())
      p.speed_sigma_m_s = get("speed_sigma_m_s");
    // Text cells as CsvTextCell wrote them: a formula guard's leading quote taken off.
    if (col.count("record")) p.record = CsvTextValue(cells[col["record"]]);
    if (col.count("file")) p.record = CsvTextValue(cells[col["file"]]);
    // model_Hz, residual_Hz, normalized_residual: a previous fit's output, not data; not read.
    if (!col.count("series")) {
      s.points.push_back(p);
      continue;
    }
    const std::string name = CsvTextValue(cells[col["series"]]);
    if (name.empty()) throw Error(where + ": column series is empty (each row names its series)");
    auto it =
        std::find_if(list.begin(), list.end(), [&](const Series& x) { return x.name == name; });
    if (it == list.end()) {
      list.push_back(s);  // header lines (surface, slider) hold for every series of the file
      list.back().name = name;
      it = list.end() - 1;
    }
    it->points.push_back(p);
  }
  if (!have_header) throw Error(source + ": no header row (load_N,speed_m_s,frequency_Hz,...)");
  if (!col.count("series")) list.push_back(std::move(s));
  if (list.empty()) throw Error(source + ": the series has no points");
  for (const Series& x : list) ValidatePoints(x);
  return list;
}

Series SeriesFromCsv(const std::string& text, const std::string& source) {
  std::vector<Series> list = SeriesListFromCsv(text, source);
  if (list.size() != 1)
    throw Error(source + ": the file holds " + std::to_string(list.size()) +
                " series (column series: \"" + list[0].name + "\", \"" + list[1].name +
                "\", ...); read it with ReadSeriesList");
  return std::move(list[0]);
}

std::string SeriesToCsv(const Series& s) {
  std::ostringstream o;
  const auto num = [](double v) { return FormatNumber(v, 10); };
  // Header lines and text cells through common/text.h: one line each (a newline in a name must
  // not start a row), names cut to kNameDisplayChars, record cells guarded against formulas.
  if (!s.comment.empty()) o << "# comment: " << PrintableText(s.comment) << "\n";
  o << "# name: " << PrintableName(s.name) << "\n";
  if (!s.surface.empty()) o << "# surface: " << PrintableName(s.surface) << "\n";
  if (s.slider.mass_kg) o << "# mass_kg: " << num(*s.slider.mass_kg) << "\n";
  if (s.slider.width_m) o << "# width_m: " << num(*s.slider.width_m) << "\n";
  if (s.slider.kl) o << "# kl: " << num(*s.slider.kl) << "\n";
  if (s.slider.kr) o << "# kr: " << num(*s.slider.kr) << "\n";
  bool load_sigma = false, speed_sigma = false, record = false;
  for (const auto& p : s.points) {
    load_sigma = load_sigma || p.load_sigma_N;
    speed_sigma = speed_sigma || p.speed_sigma_m_s;
    record = record || !p.record.empty();
  }
  o << "load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz" << (load_sigma ? ",load_sigma_N" : "")
    << (speed_sigma ? ",speed_sigma_m_s" : "") << (record ? ",record" : "") << "\n";
  for (const auto& p : s.points) {
    o << num(p.load_N) << "," << num(p.speed_m_s) << "," << num(p.frequency_Hz) << ","
      << num(p.frequency_sigma_Hz);
    if (load_sigma) o << "," << (p.load_sigma_N ? FormatNumber(*p.load_sigma_N, 12) : "");
    if (speed_sigma) o << "," << (p.speed_sigma_m_s ? FormatNumber(*p.speed_sigma_m_s, 12) : "");
    if (record) o << "," << CsvTextCell(p.record);
    o << "\n";
  }
  return o.str();
}

Series SeriesFromPeaksJson(const nlohmann::json& j, const std::string& source) {
  const nlohmann::json* records = &j;
  if (j.is_object() && j.contains("records")) records = &j["records"];
  if (!records->is_array())
    throw ConfigError(source, "", "expected the peaks output: an array of per-record objects");
  Series s;
  s.source = source;
  s.name = BaseName(source);
  for (size_t i = 0; i < records->size(); ++i) {
    const auto& r = (*records)[i];
    const std::string path = "[" + std::to_string(i) + "]";
    if (!r.is_object()) throw ConfigError(source, path, "expected an object per record");
    const std::string file =
        r.contains("file") && r["file"].is_string() ? r["file"].get<std::string>() : "";
    const std::string who = path + (file.empty() ? "" : " (" + file + ")");
    auto number = [&](const nlohmann::json& o, const std::string& key, const std::string& p) {
      if (!o.contains(key) || o[key].is_null())
        throw ConfigError(source, p + "." + key,
                          "missing" + std::string(file.empty() ? "" : " for " + file) +
                              ": the fit needs it (give the record's operating point to peaks)");
      if (!o[key].is_number()) throw ConfigError(source, p + "." + key, "expected a number");
      return o[key].get<double>();
    };
    if (!r.contains("main_peak") || !r["main_peak"].is_object())
      throw ConfigError(source, who + ".main_peak",
                        "record has no main peak (no roughness-induced frequency to fit)");
    SeriesPoint p;
    p.load_N = number(r, "load_N", path);
    p.speed_m_s = number(r, "speed_m_s", path);
    p.frequency_Hz = number(r["main_peak"], "frequency_Hz", path + ".main_peak");
    p.frequency_sigma_Hz = number(r["main_peak"], "frequency_sigma_Hz", path + ".main_peak");
    if (r.contains("load_sigma_N") && r["load_sigma_N"].is_number())
      p.load_sigma_N = r["load_sigma_N"].get<double>();
    if (r.contains("speed_sigma_m_s") && r["speed_sigma_m_s"].is_number())
      p.speed_sigma_m_s = r["speed_sigma_m_s"].get<double>();
    p.record = file;
    p.location = source + ": " + who;
    s.points.push_back(p);
  }
  ValidatePoints(s);
  return s;
}

const config::EnumNames<SeriesFormat>& SeriesFormatNames() {
  static const config::EnumNames<SeriesFormat> n{{SeriesFormat::kAuto, "auto"},
                                                 {SeriesFormat::kJson, "json"},
                                                 {SeriesFormat::kCsv, "csv"},
                                                 {SeriesFormat::kPeaks, "peaks"}};
  return n;
}

SeriesFormat ParseSeriesFormat(const std::string& name) {
  return SeriesFormatNames().Parse(name, "series format");
}

std::vector<Series> ReadSeriesList(const std::string& path, SeriesFormat format) {
  if (format == SeriesFormat::kAuto) {
    format = std::filesystem::path(path).extension() == ".csv" ? SeriesFormat::kCsv
                                                               : SeriesFormat::kJson;
  }
  if (format == SeriesFormat::kCsv) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open file for reading");
    std::ostringstream ss;
    ss << in.rdbuf();
    return SeriesListFromCsv(ss.str(), path);
  }
  nlohmann::json j = config::ReadJsonFile(path);
  if (format == SeriesFormat::kPeaks || j.is_array() || (j.is_object() && j.contains("records")))
    return {SeriesFromPeaksJson(j, path)};
  return {SeriesFromJson(j, path)};
}

Series ReadSeries(const std::string& path, SeriesFormat format) {
  std::vector<Series> list = ReadSeriesList(path, format);
  if (list.size() != 1)
    throw Error(path + ": the file holds " + std::to_string(list.size()) +
                " series (column series: \"" + list[0].name + "\", \"" + list[1].name +
                "\", ...); read it with ReadSeriesList");
  return std::move(list[0]);
}

}  // namespace roughvib::fit
