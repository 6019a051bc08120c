// `roughvib spectrum RECORD [--channel NAME] [--window hann] [--welch SEG,OVERLAP] [--velocity]
//  [--detrend constant] [--confidence P] -o SPECTRUM.h5|.csv`: single-sided amplitude spectrum (a
// sinusoid of amplitude A reads A) or, with --welch, the Welch PSD (density) with optional
// chi-square bounds. CSV: '#' provenance line, then a header row and one row per bin; HDF5:
// data_schema/spectrum.md. Welch of an HDF5 record streams it by hyperslabs (bounded memory).

#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "cli/read_flags.h"
#include "common/errors.h"
#include "common/text.h"
#include "io/hdf5_tree.h"
#include "io/import.h"
#include "io/io.h"
#include "signal/signal.h"
#include "signal/welch_hdf5.h"

namespace roughvib::cli {
namespace {

struct SpectrumOptions {
  std::string file, output, channel, window = "hann", welch, detrend = "constant";
  bool velocity = false;
  double confidence = 0.0;
  ReadFlags read;
  std::size_t chunk_samples = std::size_t{1} << 20;  // hyperslab length when streaming
};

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

bool IsHdf5File(const std::string& path) {
  static const unsigned char magic[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  unsigned char head[8] = {0};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  const std::size_t got = std::fread(head, 1, 8, f);
  std::fclose(f);
  return got == 8 && std::memcmp(head, magic, 8) == 0;
}

bool EndsWith(const std::string& s, const char* ext) {
  const std::size_t n = std::strlen(ext);
  return s.size() >= n && s.compare(s.size() - n, n, ext) == 0;
}

// Writes SPECTRUM.h5 (layout: data_schema/spectrum.md).
void WriteSpectrumHdf5(const std::string& path, const nlohmann::json& prov, const std::string& unit,
                       const signal::AmplitudeSpectrum* a, const signal::WelchResult* w,
                       const std::string& detrend, const nlohmann::json& streaming) {
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) {
    io::Hdf5Tree h(tmp);
    h.Attr("/", "schema", "roughvib.spectrum");
    h.Attr("/", "schema_version", "1.0");
    h.Attr("/", "provenance", prov.dump());
    h.Attr("/", "input", prov.value("input", std::string()));
    h.Attr("/", "channel", prov.value("channel", std::string()));
    h.Attr("/", "unit", unit);
    h.Attr("/", "detrend", detrend);
    if (a) {
      h.Attr("/", "kind", "amplitude");
      h.Attr("/", "window", signal::WindowName(a->window.type));
      h.AttrInt("/", "samples", static_cast<std::int64_t>(a->samples));
      h.Attr("/", "sample_rate_Hz", a->sample_rate_Hz);
      h.Attr("/", "df_Hz", a->df_Hz);
      h.Attr("/", "enbw_Hz", a->enbw_Hz);
      h.Attr("/", "quantity",
             a->quantity == signal::SpectrumQuantity::kAsRecorded ? "as-recorded"
                                                                  : "velocity-from-displacement");
      h.Doubles("/frequency_Hz", a->frequency_Hz, "Hz");
      h.Doubles("/amplitude", a->amplitude, unit);
    } else {
      const std::string pu = unit.empty() ? "1/Hz" : "(" + unit + ")^2/Hz";
      h.Attr("/", "kind", "welch-psd");
      h.Attr("/", "scaling", signal::ScalingName(w->scaling));
      h.Attr("/", "window", signal::WindowName(w->window.type));
      h.AttrInt("/", "samples", static_cast<std::int64_t>(w->samples));
      h.AttrInt("/", "samples_used", static_cast<std::int64_t>(w->samples_used));
      h.AttrInt("/", "segment_length", static_cast<std::int64_t>(w->segment_length));
      h.AttrInt("/", "overlap", static_cast<std::int64_t>(w->overlap));
      h.AttrInt("/", "nfft", static_cast<std::int64_t>(w->nfft));
      h.AttrInt("/", "segments", static_cast<std::int64_t>(w->segments));
      h.Attr("/", "sample_rate_Hz", w->sample_rate_Hz);
      h.Attr("/", "enbw_Hz", w->enbw_Hz);
      h.Attr("/", "quantity",
             w->quantity == signal::SpectrumQuantity::kAsRecorded ? "as-recorded"
                                                                  : "velocity-from-displacement");
      h.Attr("/", "streaming", streaming.dump());
      h.Doubles("/frequency_Hz", w->frequency_Hz, "Hz");
      h.Doubles("/psd", w->psd, pu);
      if (!w->lower.empty()) {
        h.Attr("/", "confidence_level", w->confidence_level);
        h.Attr("/", "dof", w->dof);
        h.Doubles("/lower", w->lower, pu);
        h.Doubles("/upper", w->upper, pu);
      }
    }
    h.Close();
  });
}

void RunSpectrum(const SpectrumOptions& o, const Streams& io) {
  const bool csv = EndsWith(o.output, ".csv");
  const bool h5 = EndsWith(o.output, ".h5") || EndsWith(o.output, ".hdf5");
  if (!csv && !h5)
    throw Error("-o " + o.output +
                ": unsupported output type (expected SPECTRUM.h5, .hdf5 or .csv)");
  // Welch of an HDF5 record streams hyperslabs (bounded memory); everything else reads the record.
  const bool stream = !o.welch.empty() && IsHdf5File(o.file);
  io::Record rec;
  if (stream) {
    // Only names and units: no samples are read here.
    for (const auto& name : io::Hdf5ChannelStream::ChannelNames(o.file)) {
      io::Channel c;
      c.name = name;
      c.unit = io::Hdf5ChannelStream(o.file, name).unit();
      c.original_unit = c.unit;
      rec.channels.push_back(std::move(c));
    }
  } else {
    io::ImportSettings settings = io::ImportSettingsFor(o.read);
    rec = io::ReadRecord(o.file, settings);
  }
  const io::ChannelChoice choice =
      io::ChooseAnalysisChannel(rec, o.channel, o.file, "pass --channel NAME");
  const io::Channel& ch = *choice.channel;
  std::string unit = ch.unit;
  if (o.velocity) unit = unit.empty() ? "1/s" : unit + "/s";
  std::ostringstream out;  // numbers as FormatExact (%.17g): they read back as the same doubles
  nlohmann::json prov = Provenance("spectrum");
  prov["input"] = o.file;
  prov["channel"] = ch.name;
  prov["channel_choice"] = choice.reason;  // why this channel (peaks --json says the same)
  out << "# " << prov.dump() << "\n";
  std::size_t bins = 0;
  std::string what;
  std::optional<signal::AmplitudeSpectrum> amp;
  std::optional<signal::WelchResult> welch;
  nlohmann::json streaming = nullptr;
  try {
    if (o.welch.empty()) {
      signal::AmplitudeSpectrumOptions so;
      so.window = signal::ParseWindow(o.window);
      so.detrend = signal::ParseDetrend(o.detrend);
      if (o.velocity) so.quantity = signal::SpectrumQuantity::kVelocityFromDisplacement;
      amp = signal::ComputeAmplitudeSpectrum(ch.samples, ch.rate_Hz(), so);
      const auto& s = *amp;
      out << "# amplitude spectrum: window " << signal::WindowName(so.window) << ", N " << s.samples
          << ", df_Hz " << FormatExact(s.df_Hz) << ", enbw_Hz " << FormatExact(s.enbw_Hz) << "\n";
      out << "frequency_Hz,amplitude" << UnitSuffix(unit) << "\n";
      for (std::size_t k = 0; k < s.amplitude.size(); ++k)
        out << FormatExact(s.frequency_Hz[k]) << "," << FormatExact(s.amplitude[k]) << "\n";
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
      if (stream) {
        signal::WelchStreamOptions st;
        st.chunk_samples = o.chunk_samples;
        const auto progress = ProgressFor(io);
        st.progress = progress.get();
        signal::WelchStreamSummary sum;
        welch = signal::StreamWelchHdf5(o.file, ch.name, wo, st, &sum);
        streaming = {{"reads", sum.reads},
                     {"buffer_samples", sum.buffer_samples},
                     {"read_s", sum.read_s},
                     {"compute_s", sum.compute_s}};
      } else {
        welch = signal::ComputeWelch(ch.samples, ch.rate_Hz(), wo);
      }
      const auto& w = *welch;
      out << "# Welch PSD (density): window " << signal::WindowName(wo.window) << ", segment "
          << w.segment_length << ", overlap " << w.overlap << ", segments " << w.segments
          << ", enbw_Hz " << FormatExact(w.enbw_Hz);
      if (!w.lower.empty())
        out << ", confidence " << FormatExact(w.confidence_level)
            << " (chi-square, nu = " << FormatExact(w.dof) << ")";
      out << "\n";
      const std::string u = unit.empty() ? "_1_Hz" : "_" + UnitSuffix(unit).substr(1) + "^2_Hz";
      out << "frequency_Hz,psd" << u << (w.lower.empty() ? "" : ",lower" + u + ",upper" + u)
          << "\n";
      if (csv) {
        for (std::size_t k = 0; k < w.psd.size(); ++k) {
          out << FormatExact(w.frequency_Hz[k]) << "," << FormatExact(w.psd[k]);
          if (!w.lower.empty())
            out << "," << FormatExact(w.lower[k]) << "," << FormatExact(w.upper[k]);
          out << "\n";
        }
      }
      bins = w.psd.size();
      what = "Welch PSD";
    }
  } catch (const Error& e) {
    const std::string msg = e.what();
    if (msg.rfind(o.file + ":", 0) == 0) throw;
    throw Error(o.file + ": channel \"" + ch.name + "\": " + msg);
  }
  if (csv) {
    io::WriteFileAtomic(o.output, out.str());
  } else {
    WriteSpectrumHdf5(o.output, prov, unit, amp ? &*amp : nullptr, welch ? &*welch : nullptr,
                      o.detrend, streaming);
  }
  *io.out << PrintableText(o.file) << ": channel \"" << PrintableName(ch.name) << "\": " << what
          << ", " << bins << " bins" << (stream ? " (streamed from HDF5)" : "") << " -> "
          << PrintableText(o.output) << "\n";
}

}  // namespace

void SetupSpectrum(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<SpectrumOptions>();
  CLI::App* sub = app.add_subcommand(
      "spectrum",
      "Amplitude spectrum (a sinusoid of amplitude A reads A) or Welch PSD of a record's channel");
  sub->add_option("file", opt->file,
                  "Record (HDF5) or any file roughvib reads (CSV time_s,displacement_m, ...)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opt->output,
                  "Spectrum file to write (.h5: data_schema/spectrum.md; or .csv), atomically")
      ->required();
  sub->add_option(
      "--channel", opt->channel,
      "Channel to analyse (default: displacement, else the first vibration channel by quantity)");
  AddReadFlags(sub, opt->read);
  sub->add_option("--window", opt->window, "rectangular, hann, hamming, blackmanharris, flattop")
      ->capture_default_str();
  sub->add_option("--welch", opt->welch,
                  "Welch PSD with SEGMENT[,OVERLAP] samples (default overlap: half)");
  sub->add_option("--detrend", opt->detrend, "none, constant, linear (per segment for --welch)")
      ->capture_default_str();
  sub->add_option("--confidence", opt->confidence,
                  "With --welch: chi-square bounds at this level, e.g. 0.95")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--chunk-samples", opt->chunk_samples,
                  "With --welch on an HDF5 record: samples per hyperslab read (memory bound)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30));
  sub->add_flag(
      "--velocity", opt->velocity,
      "Spectrum of the velocity: multiply by 2 pi f (frequency domain; exact up to Nyquist)");
  sub->callback([opt, io] { RunSpectrum(*opt, io); });
}

}  // namespace roughvib::cli
