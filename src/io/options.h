// What every reader may be told about a file (ImportOptions), with its defaults and its checks,
// and the one rule for a sample rate the user gives (RateUse). The edges (cli/read_flags.h,
// a campaign's `import` block) fill it through io::ImportSettingsFor (import.h); OpenRecord
// (format.h) validates it once, and no reader checks a field again.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace roughvib::io {

// How a format uses ImportOptions::rate_Hz, by format class (FormatReader::rate_use). GivenRate
// applies it.
enum class RateUse {
  // CSV and headerless tables, which may hold no time base: the rate of a file that states none
  // (no time column, no `# rate_Hz:` / `# dt_s:` line). A time base in the file wins.
  kWhenAbsent,
  // MAT, TDMS, MDF: replaces every time base the file states (rate and interval variables or
  // properties, timestamp and master channels; a MAT time vector still gives t0), and the record
  // says so (MAT: a warning naming the rates replaced; TDMS: channel attribute
  // sample_rate_override_Hz; MDF: group time_base_from "--rate-Hz").
  kOverrides,
  // LVM, UFF58, WAV and roughvib records: the format always holds its time base; not used.
  kUnused,
};

struct ImportOptions {
  // CSV/LVM text: decimal comma ("1,5") instead of point; only when the user says so.
  bool decimal_comma = false;
  // Resample a non-uniform explicit time column onto a uniform grid (linear interpolation)
  // instead of rejecting it; recorded in the record's attributes.
  bool resample = false;
  // An explicit time column (CSV/LVM/UFF abscissa, MDF master, MAT time vector, TDMS timestamp
  // channel) is a uniform time base when it increases and no time lies further than
  // max_time_jitter * dt (plus half its printed resolution) from the least-squares grid
  // t0 + i dt; the largest deviation is kept as `time_jitter_max_s`. 0.25: half the signature of
  // one missing sample (io/internal/timebase.h). Beyond it: an error, or --resample. > 0.
  double max_time_jitter = 0.25;
  // WAV and other audio containers: physical units per full scale (samples are [-1, 1)).
  // Finite and non-zero; unset: the samples stay in full-scale units.
  std::optional<double> calibration;  // e.g. 50e-6 m per full scale
  // The unit of `calibration` (read only when it is set): one the unit table knows (io/units.h),
  // without an offset; empty: no unit.
  std::string calibration_unit;  // e.g. "m", "um"
  // Sample rate [Hz] (--rate-Hz, campaign key "rate_Hz"), used as the format's RateUse says:
  // the rate of a table that states none (CSV), or the rate over the file's (MAT, TDMS, MDF).
  // Finite and > 0; unset: the file's time base, or an error naming --rate-Hz where it has none.
  std::optional<double> rate_Hz;
  // Force a format instead of detecting it ("csv", "tdms", ...); empty = detect.
  std::string format;
  // CSV without a heading row: the column names (--names, campaign key "names"), one per column,
  // read like headings ("gap [um]" gives the unit). Empty = col1..colN.
  std::vector<std::string> column_names;
  // Streaming sources (RecordSource::streams): about how many bytes a piece holds, of text
  // (CSV) or of samples (TDMS, 8 bytes each, at most 512 KiB); > 0. Results do not depend on
  // it, memory does.
  std::size_t piece_bytes = 8u << 20;

  // Throws roughvib::Error "<file>: <field> = <value>: <rule>" for the first field that breaks
  // its rule above, naming the flag or key that sets it where there is one.
  void Validate(const std::string& file) const;
};

// The sample rate [Hz] a reader of class `use` takes from `options`: rate_Hz for kOverrides, and
// for kWhenAbsent when the file states no time base (`file_states_one` false); else nullopt.
std::optional<double> GivenRate(const ImportOptions& options, RateUse use,
                                bool file_states_one = false);

}  // namespace roughvib::io
