// `roughvib spectrum RECORD [--channel NAME] [--window hann] [--welch SEG,OVERLAP] [--velocity]
//  [--detrend constant] [--confidence P] -o SPECTRUM.csv`: single-sided amplitude spectrum (a
// sinusoid of amplitude A reads A) or, with --welch, the Welch PSD (density) with optional
// chi-square bounds. CSV: '#' provenance line, then a header row and one row per bin.
#include <cstdio>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/output.h"
#include "io/io.h"
#include "model/errors.h"
#include "signal/signal.h"

namespace roughvib::cli {
namespace {

struct SpectrumOptions {
  std::string file, output, channel, window = "hann", welch, detrend = "constant";
  bool velocity = false;
  double confidence = 0.0;
};

// The channel to analyse: --channel, else "displacement", else the only non-tachometer channel.
const io::Channel& PickChannel(const io::Record& r, const std::string& wanted, const std::string& file) {
  if (!wanted.empty()) return r.channel(wanted);
  if (r.has_channel("displacement")) return r.channel("displacement");
  std::vector<const io::Channel*> candidates;
  for (const auto& c : r.channels) {
    if (c.name != r.operating_point.rpm_channel && c.unit != "1/s" && c.original_unit != "rpm") candidates.push_back(&c);
  }
  if (candidates.size() == 1) return *candidates.front();
  std::string names;
  for (const auto& c : r.channels) names += (names.empty() ? "\"" : ", \"") + c.name + "\"";
  throw Error(file + ": which channel? no \"displacement\" channel and " + std::to_string(candidates.size()) +
              " candidates (channels: " + names + "); pass --channel NAME");
}

std::pair<std::size_t, std::size_t> ParseWelch(const std::string& s) {
  const auto comma = s.find(',');
  try {
    if (comma == std::string::npos) {
      const std::size_t seg = std::stoul(s);
      return {seg, seg / 2};
    }
    return {std::stoul(s.substr(0, comma)), std::stoul(s.substr(comma + 1))};
  } catch (const std::exception&) {
    throw Error("--welch \"" + s + "\": expected SEGMENT[,OVERLAP] in samples, e.g. 4096,2048");
  }
}

std::string UnitSuffix(std::string unit) {
  for (char& c : unit) {
    if (c == '/') c = '_';
  }
  return unit.empty() ? "" : "_" + unit;
}

void RunSpectrum(const SpectrumOptions& o, const Streams& io) {
  const bool csv = o.output.size() >= 4 && o.output.compare(o.output.size() - 4, 4, ".csv") == 0;
  if (!csv) {
    throw Error("-o " + o.output + ": only .csv spectrum output is available (HDF5 spectrum files "
                "are not implemented yet); use SPECTRUM.csv");
  }
  const io::Record rec = io::ReadRecord(o.file);
  const io::Channel& ch = PickChannel(rec, o.channel, o.file);
  const double fs = ch.rate_Hz();
  std::string unit = ch.unit;
  if (o.velocity) unit = unit.empty() ? "1/s" : unit + "/s";
  std::ostringstream out;
  out.precision(17);
  nlohmann::json prov = Provenance("spectrum");
  prov["input"] = o.file;
  prov["channel"] = ch.name;
  out << "# " << prov.dump() << "\n";
  std::size_t bins = 0;
  std::string what;
  try {
    if (o.welch.empty()) {
      signal::AmplitudeSpectrumOptions so;
      so.window = signal::ParseWindow(o.window);
      so.detrend = signal::ParseDetrend(o.detrend);
      if (o.velocity) so.quantity = signal::SpectrumQuantity::kVelocityFromDisplacement;
      const auto s = signal::ComputeAmplitudeSpectrum(ch.samples, fs, so);
      out << "# amplitude spectrum: window " << signal::WindowName(so.window) << ", N " << s.samples
          << ", df_Hz " << s.df_Hz << ", enbw_Hz " << s.enbw_Hz << "\n";
      out << "frequency_Hz,amplitude" << UnitSuffix(unit) << "\n";
      for (std::size_t k = 0; k < s.amplitude.size(); ++k) out << s.frequency_Hz[k] << "," << s.amplitude[k] << "\n";
      bins = s.amplitude.size();
      what = "amplitude spectrum";
    } else {
      signal::WelchOptions wo;
      const auto [seg, ov] = ParseWelch(o.welch);
      wo.segment_length = seg;
      wo.overlap = ov;
      wo.window = signal::ParseWindow(o.window);
      wo.detrend = signal::ParseDetrend(o.detrend);
      if (o.velocity) wo.quantity = signal::SpectrumQuantity::kVelocityFromDisplacement;
      if (o.confidence > 0) wo.confidence_level = o.confidence;
      const auto w = signal::ComputeWelch(ch.samples, fs, wo);
      out << "# Welch PSD (density): window " << signal::WindowName(wo.window) << ", segment " << w.segment_length
          << ", overlap " << w.overlap << ", segments " << w.segments << ", enbw_Hz " << w.enbw_Hz;
      if (!w.lower.empty()) out << ", confidence " << w.confidence_level << " (chi-square, nu = " << w.dof << ")";
      out << "\n";
      const std::string u = unit.empty() ? "_1_Hz" : "_" + UnitSuffix(unit).substr(1) + "^2_Hz";
      out << "frequency_Hz,psd" << u << (w.lower.empty() ? "" : ",lower" + u + ",upper" + u) << "\n";
      for (std::size_t k = 0; k < w.psd.size(); ++k) {
        out << w.frequency_Hz[k] << "," << w.psd[k];
        if (!w.lower.empty()) out << "," << w.lower[k] << "," << w.upper[k];
        out << "\n";
      }
      bins = w.psd.size();
      what = "Welch PSD";
    }
  } catch (const Error& e) {
    throw Error(o.file + ": channel \"" + ch.name + "\": " + e.what());
  }
  io::WriteFileAtomic(o.output, out.str());
  *io.out << o.file << ": channel \"" << ch.name << "\": " << what << ", " << bins << " bins -> " << o.output << "\n";
}

}  // namespace

void SetupSpectrum(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<SpectrumOptions>();
  CLI::App* sub = app.add_subcommand(
      "spectrum", "Amplitude spectrum (a sinusoid of amplitude A reads A) or Welch PSD of a record's channel");
  sub->add_option("file", opt->file, "Record (HDF5) or any file roughvib reads (CSV time_s,displacement_m, ...)")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opt->output, "Spectrum file to write (.csv), atomically")->required();
  sub->add_option("--channel", opt->channel, "Channel to analyse (default: displacement)");
  sub->add_option("--window", opt->window, "rectangular, hann, hamming, blackmanharris, flattop")->capture_default_str();
  sub->add_option("--welch", opt->welch, "Welch PSD with SEGMENT[,OVERLAP] samples (default overlap: half)");
  sub->add_option("--detrend", opt->detrend, "none, constant, linear (per segment for --welch)")->capture_default_str();
  sub->add_option("--confidence", opt->confidence, "With --welch: chi-square bounds at this level, e.g. 0.95")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--velocity", opt->velocity,
                "Spectrum of the velocity: multiply by 2 pi f (frequency domain; exact up to Nyquist)");
  sub->callback([opt, io] { RunSpectrum(*opt, io); });
}

}  // namespace roughvib::cli
