// A frequency series: operating points (load, speed) with the measured roughness-induced
// frequency and its uncertainty, plus the slider they were measured on
// (data_schema/series.schema.json). Read from JSON, from CSV, or from the `peaks` command's output.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/config_fwd.h"

namespace roughvib::fit {

// The slider's geometry and mass. Width does not enter the frequencies (Eq. (28)) and is optional.
struct Slider {
  std::optional<double> mass_kg;  // m > 0
  std::optional<double> width_m;  // w > 0
  std::optional<double> kl;       // k_l = l/w >= 0
  std::optional<double> kr;       // 0 <= k_r = r/w <= 0.5
};

struct SeriesPoint {
  double load_N = 0;                      // F > 0
  double speed_m_s = 0;                   // v_s > 0
  double frequency_Hz = 0;                // measured f > 0
  double frequency_sigma_Hz = 0;          // standard uncertainty of f, > 0
  std::optional<double> load_sigma_N;     // > 0: the load is uncertain (errors in variables)
  std::optional<double> speed_sigma_m_s;  // > 0: the speed is uncertain
  std::string record;                     // record id or file, may be empty
  std::string location;                   // where it was read ("file:line" / "file: points[3]")
};

struct Series {
  std::string name;     // label in reports; defaults to the file name
  std::string surface;  // e.g. "SP400"; may be empty
  std::string source;   // file it came from
  std::string comment;
  Slider slider;
  std::vector<SeriesPoint> points;
};

// Fills any slider field of `s` that is empty from `defaults` (flags or a fit spec), then checks
// that mass_kg, kl and kr are present and in range. Throws roughvib::Error naming the series.
void CompleteSlider(Series& s, const Slider& defaults);

// Checks every point: finite values, load/speed/frequency > 0, sigmas > 0. Throws
// roughvib::Error naming the point's location, the field, the value and the rule.
void ValidatePoints(const Series& s);

// JSON layout: {"name", "surface", "comment", "slider": {mass_kg, width_m, kl, kr},
// "points": [{load_N, speed_m_s, frequency_Hz, frequency_sigma_Hz, load_sigma_N?,
// speed_sigma_m_s?, record?}]}. Strict: unknown keys and bad values throw ConfigError.
Series SeriesFromJson(const nlohmann::json& j, const std::string& source);
nlohmann::json SeriesToJson(const Series& s);
// The series file's layout (data_schema/series.schema.json): parses, writes and documents.
const config::Binding<Series>& SeriesBinding();
// The slider object of series, fit specs (required = false) and campaign manifests (required =
// true: mass_kg, kl, kr must be given).
const config::Binding<Slider>& SliderBinding(bool required);

// CSV: optional "# key: value" header lines (name, surface, mass_kg, width_m, kl, kr; other
// '#' lines are comments), then a header row naming the columns (load_N, speed_m_s, frequency_Hz,
// frequency_sigma_Hz required; load_sigma_N, speed_sigma_m_s, record optional, any order),
// then one row per point. Throws roughvib::Error with file:line for every malformed line.
// The series.csv that `roughvib analyze` writes is read too: its column "series" splits the rows
// into one series per name (in order of appearance, each with the header lines' slider and
// surface), "file" is the record, and model_Hz, residual_Hz, normalized_residual (a previous
// fit's output) are accepted and not read. Any other column is an error.
std::vector<Series> SeriesListFromCsv(const std::string& text, const std::string& source);
// The same for a file holding one series; several are an error naming them.
Series SeriesFromCsv(const std::string& text, const std::string& source);
std::string SeriesToCsv(const Series& s);

// The `peaks` command's JSON output: an array of per-record objects (or {"records": [...]}), each
// with "file", "load_N", "speed_m_s" and "main_peak" {frequency_Hz, frequency_sigma_Hz, ...}.
// Other keys are ignored (the peaks layout belongs to the spectral module). A record without a
// main peak, or without its operating point, is an error naming the record.
Series SeriesFromPeaksJson(const nlohmann::json& j, const std::string& source);

enum class SeriesFormat { kAuto, kJson, kCsv, kPeaks };
// Reads a series file: kAuto picks CSV for *.csv, else JSON, and peaks output when the JSON is an
// array or has "records". Validates the points (not the slider: call CompleteSlider).
Series ReadSeries(const std::string& path, SeriesFormat format = SeriesFormat::kAuto);
// Every series of the file: one for JSON and peaks output, one per name of a CSV "series" column.
std::vector<Series> ReadSeriesList(const std::string& path,
                                   SeriesFormat format = SeriesFormat::kAuto);
// "auto" | "json" | "csv" | "peaks"; throws on anything else.
SeriesFormat ParseSeriesFormat(const std::string& name);
const config::EnumNames<SeriesFormat>& SeriesFormatNames();

}  // namespace roughvib::fit
