#include "io/format.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>

#include "common/errors.h"
#include "common/format.h"
#include "common/text.h"
#include "io/internal/checks.h"
#include "io/internal/text.h"
#include "io/units.h"

namespace roughvib::io {

namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string Supported() {
  std::string s;
  for (const auto& f : Formats()) s += (s.empty() ? "" : ", ") + f.name;
  return s;
}

// A format roughvib does not read, recognised so that the error can say how to convert it.
struct ForeignFormat {
  std::string_view name;  // "NumPy .npy array"
  std::string_view how;   // a way to write a readable file from it
};

bool StartsWith(std::span<const std::uint8_t> h, std::string_view magic) {
  return h.size() >= magic.size() &&
         std::equal(magic.begin(), magic.end(), h.begin(),
                    [](char m, std::uint8_t b) { return static_cast<std::uint8_t>(m) == b; });
}

bool Holds(std::span<const std::uint8_t> h, std::string_view text) {
  return std::search(h.begin(), h.end(), text.begin(), text.end(), [](std::uint8_t b, char t) {
           return b == static_cast<std::uint8_t>(t);
         }) != h.end();
}

constexpr std::string_view kFromNumpy =
    "in Python: a = numpy.load('FILE'); numpy.savetxt('FILE.csv', a, delimiter=',', "
    "header='time [s],accel [m/s^2]', comments='') with one column per channel (a time column, "
    "or a '# rate_Hz: ...' line), or scipy.io.savemat('FILE.mat', {'accel': a, 'fs': RATE})";
// Recognises, by magic bytes where the format has them (else by extension and shape), a format
// roughvib cannot read; nullopt for anything else (the readers' sniffers decide).
std::optional<ForeignFormat> ForeignFormatOf(std::span<const std::uint8_t> h,
                                             const std::string& ext) {
  if (StartsWith(h, "\x93NUMPY")) return ForeignFormat{"NumPy .npy array", kFromNumpy};
  if (StartsWith(h, "PK\x03\x04")) {  // a zip archive: .npz, .xlsx/.ods, or another zip
    if (ext == ".npz" || Holds(h, ".npy"))
      return ForeignFormat{"NumPy .npz archive (a zip of .npy arrays)",
                           "in Python: z = numpy.load('FILE'); scipy.io.savemat('FILE.mat', "
                           "dict(z, fs=RATE)) (the arrays as MATLAB variables beside their sample "
                           "rate), or numpy.savetxt('FILE.csv', z['NAME'], delimiter=',', "
                           "header='time [s],accel [m/s^2]', comments='') per array"};
    if (ext == ".xlsx" || ext == ".xlsm" || Holds(h, "xl/"))
      return ForeignFormat{"Excel workbook (.xlsx)",
                           "in Excel: File > Save As > CSV (comma delimited), headings with units "
                           "('time [s]', 'accel [m/s^2]'); or in Python pandas.read_excel('FILE')"
                           ".to_csv('FILE.csv', index=False)"};
    if (ext == ".ods")
      return ForeignFormat{"OpenDocument spreadsheet (.ods)",
                           "in LibreOffice: File > Save As > Text CSV, headings with units"};
    return ForeignFormat{"zip archive", "unpack it (unzip FILE) and import the files inside"};
  }
  if (StartsWith(h, "\xD0\xCF\x11\xE0\xA1\xB1\x1A\xE1"))
    return ForeignFormat{"Excel 97-2003 workbook (.xls, OLE2)",
                         "in Excel: File > Save As > CSV (comma delimited), headings with units "
                         "('time [s]', 'accel [m/s^2]'); or in Python pandas.read_excel('FILE')"
                         ".to_csv('FILE.csv', index=False)"};
  if (StartsWith(h, "PAR1"))
    return ForeignFormat{"Apache Parquet table",
                         "in Python: pandas.read_parquet('FILE').to_csv('FILE.csv', index=False), "
                         "headings with units ('time [s]', 'accel [m/s^2]')"};
  if (StartsWith(h, "ARROW1"))
    return ForeignFormat{"Apache Arrow / Feather table",
                         "in Python: pandas.read_feather('FILE').to_csv('FILE.csv', index=False), "
                         "headings with units ('time [s]', 'accel [m/s^2]')"};
  if (StartsWith(h, "\x89HDF\r\n\x1a\n")) return std::nullopt;  // HDF5: the record reader's
  // Pickle protocol 2-5 opens with 0x80 and the protocol byte; 0x80 is weak alone (MAT v4 has no
  // magic), so the extension must agree.
  if (h.size() >= 2 && h[0] == 0x80 && h[1] >= 2 && h[1] <= 5 &&
      (ext == ".pkl" || ext == ".pickle" || ext == ".p"))
    return ForeignFormat{
        "Python pickle",
        "in Python: unpickle it and write the arrays with numpy.savetxt('FILE.csv',"
        " a, delimiter=',', header='time [s],accel [m/s^2]', comments='') or "
        "scipy.io.savemat"};
  if (ext == ".json" || ext == ".geojson") {
    std::size_t k = 0;
    while (k < h.size() && std::isspace(h[k])) ++k;
    if (k < h.size() && (h[k] == '{' || h[k] == '['))
      return ForeignFormat{
          "JSON document",
          "write the samples as a CSV table with a time column (or a '# rate_Hz: "
          "...' line) and headings with units, e.g. in Python pandas.json_normalize"
          " or numpy.savetxt"};
  }
  return std::nullopt;
}

std::string ReadableFormats() {
  return "CSV/TSV text tables, LabVIEW .lvm, UFF 58 .uff, NI TDMS .tdms, MATLAB .mat (v4, v5, "
         "v7.3), WAV .wav, ASAM MDF .mf4/.mdf, roughvib records .h5 (" +
         Supported() + ")";
}

}  // namespace

std::string DetectFormat(const std::string& path) {
  internal::CheckRegularFile(path);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open for reading");
  std::vector<std::uint8_t> head(4096);
  f.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  if (head.empty()) throw Error(path + ": empty file (0 bytes); nothing to import");
  const std::string ext = Extension(path);
  if (const auto foreign = ForeignFormatOf(head, ext)) {
    // 'FILE.csv' -> the file's stem with the new extension, 'FILE' -> the file's name.
    const std::filesystem::path fp(path);
    std::string how(foreign->how);
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"FILE.", fp.stem().string() + "."},
          {"FILE", fp.filename().string()}})
      for (std::size_t p = how.find(from); p != std::string::npos;
           p = how.find(from, p + to.size()))
        how.replace(p, from.size(), to);
    throw Error(path + ": recognised as " + std::string(foreign->name) +
                ", a format roughvib cannot read; convert it to one it reads: " + how +
                ". roughvib reads " + ReadableFormats());
  }
  const FormatReader* best = nullptr;
  int best_score = 0;
  bool best_ext = false;
  for (const auto& r : Formats()) {
    const int score = r.sniff(head, ext);
    const bool ext_match =
        std::find(r.extensions.begin(), r.extensions.end(), ext) != r.extensions.end();
    if (score > best_score || (score == best_score && score > 0 && ext_match && !best_ext)) {
      best = &r;
      best_score = score;
      best_ext = ext_match;
    }
  }
  if (!best)
    throw Error(path + ": unsupported or unrecognised file format (content matches none of: " +
                Supported() + "); roughvib reads " + ReadableFormats() +
                ": convert the file to one of them, e.g. a CSV table with a time column and "
                "headings with units ('time [s],accel [m/s^2]')");
  return best->name;
}

std::unique_ptr<RecordSource> OpenRecord(const std::string& path, const ImportOptions& options) {
  internal::CheckRegularFile(path);
  options.Validate(path);
  const std::string name = options.format.empty() ? DetectFormat(path) : options.format;
  const auto& all = Formats();
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const FormatReader& r) { return r.name == name; });
  if (it == all.end())
    throw Error(path + ": format \"" + name + "\" is not supported (supported: " + Supported() +
                ")");
  return it->open(path, options);
}

Record ReadRecord(const std::string& path, const ImportOptions& options) {
  Record record = OpenRecord(path, options)->ReadAll();
  CheckRecord(record, path);
  return record;
}

void CheckRecord(Record& record) { CheckRecord(record, record.source_file); }

void CheckRecord(Record& record, const std::string& shown_as) {
  const std::string& file = shown_as;
  std::vector<std::uint64_t> samples;
  for (const Channel& c : record.channels) samples.push_back(c.samples.size());
  internal::CheckChannels(record, samples, file);
  // A non-finite sample: the record's only channels with them are an error; beside good
  // channels they are left out with a warning (asammdf's ASAP2 demo: one -Inf in a channel
  // nobody analyses blocked the file), and recorded so that asking for one says why.
  std::vector<std::string> bad;
  for (std::size_t i = 0; i < record.channels.size(); ++i) {
    const Channel& c = record.channels[i];
    for (std::size_t k = 0; k < c.samples.size(); ++k)
      if (!std::isfinite(c.samples[k])) {
        bad.push_back(file + ": channel \"" + c.name + "\": sample " + std::to_string(k) + " is " +
                      (std::isnan(c.samples[k]) ? "NaN"
                       : c.samples[k] > 0       ? "+Inf"
                                                : "-Inf") +
                      " (t = " + FormatShortest(c.t0_s + static_cast<double>(k) * c.dt_s) +
                      " s); expected finite samples");
        record.attributes["dropped_channels"][c.name] = bad.back();
        break;
      }
  }
  if (!bad.empty() && bad.size() == record.channels.size()) throw Error(bad.front());
  if (!bad.empty()) {
    std::vector<Channel> kept;
    for (Channel& c : record.channels)
      if (!record.attributes["dropped_channels"].contains(c.name)) kept.push_back(std::move(c));
    record.channels = std::move(kept);
    for (const std::string& b : bad)
      record.warnings.push_back(b + "; that channel is left out, the others are read");
  }
  // A unit roughvib does not know stays as written, its samples unconverted: say so once.
  for (const Channel& c : record.channels)
    if (auto w = internal::UnknownUnitWarning(file, c);
        w && std::find(record.warnings.begin(), record.warnings.end(), *w) == record.warnings.end())
      record.warnings.push_back(std::move(*w));
  if (record.gauge.range_m && *record.gauge.range_m > 0) {
    for (const Channel& c : record.channels) {
      if (c.unit != "m") continue;
      internal::ClipScanner scan(file, c.name, *record.gauge.range_m, kClipRun);
      scan.Feed(c.samples.data(), c.samples.size());
      // Checking again (after flags added a gauge range) must not repeat what was already said.
      for (auto& w : scan.Finish())
        if (std::find(record.warnings.begin(), record.warnings.end(), w) == record.warnings.end())
          record.warnings.push_back(std::move(w));
    }
  }
}

namespace internal {

void CheckChannels(const Record& r, std::span<const std::uint64_t> samples,
                   const std::string& file) {
  if (r.channels.empty()) throw Error(file + ": no channels with data");
  for (std::size_t k = 0; k < r.channels.size(); ++k) {
    const Channel& c = r.channels[k];
    const std::string where = file + ": channel \"" + c.name + "\"";
    if (samples[k] == 0) throw Error(where + ": no samples");
    CheckTimeBase(file, c);
    if (!std::isfinite(c.t0_s))
      throw Error(where + ": start time t0_s = " + FormatShortest(c.t0_s) + " is not finite");
  }
}

void CheckRegularFile(const std::string& path) {
  if (const auto why = NotARegularFile(path))
    throw Error(PrintableText(path) + ": " + *why +
                "; roughvib reads recordings from regular files");
}

std::optional<std::string> UnknownUnitWarning(const std::string& file, const Channel& c) {
  if (c.unit.empty() || ToSi(c.unit)) return std::nullopt;
  return file + ": channel \"" + c.name + "\": unit \"" + c.unit +
         "\" is not one roughvib knows; its samples are kept as written (not SI)";
}

void CheckTimeBase(const std::string& file, const Channel& c) {
  const std::string where = file + ": channel \"" + c.name + "\"";
  // The rate a record can hold: 1e-6 Hz (one sample in 11 days) to 1e12 Hz. Outside it the
  // interval is a damaged or misread field (a denormal increment gives an infinite rate).
  constexpr double kMinRate_Hz = 1e-6, kMaxRate_Hz = 1e12;
  const double rate = 1.0 / c.dt_s;
  if (!(c.dt_s > 0) || !std::isfinite(c.dt_s) || !std::isfinite(rate) || rate < kMinRate_Hz ||
      rate > kMaxRate_Hz) {
    std::string from;
    if (auto it = c.attributes.find("time_base_from"); it != c.attributes.end() && it->is_string())
      from = " (from the file's " + it->get<std::string>() + ")";
    throw Error(where + ": sample interval dt_s = " + FormatShortest(c.dt_s) + " s" + from +
                ", a rate of " + FormatShortest(rate) +
                " Hz; expected a rate between 1e-06 and 1e+12 Hz (give the rate with --rate-Hz)");
  }
}

ClipScanner::ClipScanner(std::string file, std::string channel, double range_m, std::size_t min_run)
    : file_(std::move(file)),
      channel_(std::move(channel)),
      limit_(range_m * (1 - 1e-9)),
      range_(range_m),
      min_run_(min_run) {}

void ClipScanner::Feed(const double* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i, ++index_) {
    const double v = x[i];
    const bool pinned = std::fabs(v) >= limit_;
    if (pinned && run_ > 0 && (v > 0) == (run_value_ > 0)) {
      ++run_;
      continue;
    }
    Close();
    if (pinned) {
      run_ = 1;
      run_start_ = index_;
      run_value_ = v;
    }
  }
}

void ClipScanner::Close() {
  if (run_ >= min_run_) {
    ++runs_;
    if (warnings_.size() < 10)
      warnings_.push_back(
          file_ + ": channel \"" + channel_ + "\": gauge clipping: " + std::to_string(run_) +
          " samples from sample " + std::to_string(run_start_) + " pinned at value " +
          FormatShortest(run_value_) + " m (gauge range +-" + FormatShortest(range_) + " m)");
  }
  run_ = 0;
}

std::vector<std::string> ClipScanner::Finish() {
  Close();
  if (runs_ > warnings_.size())
    warnings_.push_back(file_ + ": channel \"" + channel_ + "\": gauge clipping: " +
                        std::to_string(runs_ - warnings_.size()) + " more clipped runs");
  return std::move(warnings_);
}

}  // namespace internal

std::optional<std::string> NotARegularFile(const std::string& path) {
  // std::string keeps a NUL; the system call would see the name cut there, another file.
  if (const auto nul = path.find('\0'); nul != std::string::npos)
    return "holds a NUL byte (at character " + std::to_string(nul) +
           "), which no file name can: fix the name where it is written";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;  // missing: the caller says so
  if (S_ISREG(st.st_mode)) return std::nullopt;
  if (S_ISDIR(st.st_mode)) return std::string("is a folder, not a file");
  const char* what = S_ISFIFO(st.st_mode)   ? "is a FIFO (named pipe)"
                     : S_ISCHR(st.st_mode)  ? "is a character device"
                     : S_ISBLK(st.st_mode)  ? "is a block device"
                     : S_ISSOCK(st.st_mode) ? "is a socket"
                                            : "is not a regular file";
  return std::string(what) + ", not a regular file";
}

}  // namespace roughvib::io
