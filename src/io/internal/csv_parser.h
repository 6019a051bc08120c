// Incremental CSV/TSV parser: fed whole lines in pieces of any size, so the same code reads a
// small file into a Record and streams a 1 GiB file into HDF5 chunk by chunk.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "io/options.h"
#include "io/record.h"
#include "io/units.h"

namespace roughvib::io::internal {

class CsvParser {
 public:
  CsvParser(std::string source, ImportOptions options);

  // Feeds text that ends at a line boundary (or is the last piece of the file). Throws
  // roughvib::Error naming source:line, column and value on malformed input.
  void Feed(std::string_view text);
  // Ends the input: fixes the time base (t0_s, dt_s of every channel), resamples when asked
  // and needed. Throws when there are no data rows or no way to know the sample rate.
  void Finish();

  // Known once the first data row has been parsed.
  bool started() const { return started_; }
  // Channels (time column excluded) with name/unit/scale set; `samples` hold what was parsed
  // since the last TakeSamples (all of it if never called).
  Record& record() { return record_; }
  const Record& record() const { return record_; }
  // Moves the parsed samples out (streaming); channel k's samples go to out[k].
  void TakeSamples(std::vector<std::vector<double>>* out);
  // Puts samples taken out back in front of the channels' (a whole read after a piece was taken).
  void ReturnSamples(std::vector<std::vector<double>>* taken);
  std::size_t rows() const { return rows_; }

  // A `# key: value` header key: a record metadata key (io/metadata.h: its unit, its looser
  // spellings) or a time-base key (rate_Hz, dt_s, t0_s). `quantities`: what a value's unit may
  // measure (the second, when given, redirects to `other`: a speed in rpm is the spindle's);
  // none for a text key. `default_unit`: the unit of a bare number under a looser spelling ("" =
  // ambiguous). `flag`: how the user gives it instead.
  struct HeaderKey {
    std::string key, unit;
    std::vector<Quantity> quantities;
    std::string default_unit, flag;
    std::vector<std::string> aliases;  // compared in KeyForm
    bool time_base = false;            // rate_Hz, dt_s, t0_s: kept in record.attributes for Finish
    const HeaderKey* other = nullptr;
  };

 private:
  enum class KeyShape { kWord, kWords, kProse };
  static KeyShape ShapeOfKey(std::string_view key);
  static bool FindHeaderKey(std::string_view key, const HeaderKey** found, std::string* unit);
  void SetHeaderValue(const HeaderKey& k, double v, const std::string& where);
  void HeaderLine(std::string_view line);
  void Comment(std::string_view line);
  void DataLine(std::string_view line, const std::vector<std::string_view>& fields);
  void SetupColumns(const std::vector<std::string_view>& names, bool have_names);
  void Fields(std::string_view line);
  void OneColumnHeading();
  [[noreturn]] void Fail(const std::string& what) const;

  std::string source_;
  ImportOptions options_;
  Record record_;
  std::size_t line_ = 0;
  bool started_ = false;
  bool columns_known_ = false;
  bool pending_units_row_ = false;
  char sep_ = ',';
  bool blank_sep_ = false;
  std::vector<std::string_view> fields_;
  std::string heading_;  // the heading row as written, trimmed ("" when the file has none)
  std::size_t ncols_ = 0;
  int time_col_ = -1;
  std::vector<int> channel_of_col_;  // data column -> channel index, -1 for time/ignored
  double time_scale_ = 1.0;
  SiScaler time_scaler_{1.0, 0.0};
  std::vector<SiScaler> scalers_;  // per channel, fixed when the first data row arrives
  // time checks
  std::size_t rows_ = 0;
  double t_first_ = 0, t_prev_ = 0, half_ulp_ = 0;
  std::size_t ulp_size_ = 0, ulp_dot_ = 0;  // layout of the last time field measured
  // The time column, kept whole (8 bytes per row, also when the samples are streamed out) to fit
  // its grid at the end.
  std::vector<double> times_;
};

}  // namespace roughvib::io::internal
