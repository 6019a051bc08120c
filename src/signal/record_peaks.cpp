#include "signal/record_peaks.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "signal/tacho.h"

namespace roughvib::signal {

namespace {

void SteadyMainPeak(const RecordPeakOptions& o, RecordPeaks& out) {
  auto& peaks = out.peaks.peaks;
  if (o.label_spindle) {
    if (out.spindle_rpm) {
      LabelSpindleOrders(peaks, *out.spindle_rpm);
    } else {
      out.comb = DetectHarmonicComb(peaks);
      if (out.comb->found) LabelComb(peaks, *out.comb);
    }
  }
  const auto m = MainRoughnessPeak(peaks, o.peaks.band);
  if (!m) {
    out.message =
        out.peaks.message.empty()
            ? "every peak in the band is a spindle order or structural: no roughness-induced peak"
            : out.peaks.message;
    return;
  }
  MainPeak mp;
  mp.peak = *m;
  mp.frequency_Hz = peaks[*m].frequency_Hz;
  mp.frequency_sigma_Hz = peaks[*m].frequency_sigma_Hz;
  // The scatter part, when it is what the sigma is (the line is not phase-coherent).
  if (peaks[*m].frequency_sigma_Hz > peaks[*m].bound_sigma_Hz)
    mp.jitter_sigma_Hz = *peaks[*m].scatter_sigma_Hz;
  out.main_peak = mp;
}

void RunUpMainPeak(std::span<const double> x, double fs, double t0_s, const SpeedProfile& profile,
                   const RecordPeakOptions& o, RecordPeaks& out) {
  RidgeOptions ro;
  ro.band = o.peaks.band;
  ro.spectrogram.window = o.peaks.spectrum.window;
  ro.spectrogram.quantity = o.peaks.spectrum.quantity;
  ro.spectrogram.segment_length = std::max<std::size_t>(
      64, std::min<std::size_t>(x.size() / 8, static_cast<std::size_t>(o.runup_segment_s * fs)));
  ro.min_peak_to_noise_dB = o.peaks.min_peak_to_noise_dB;
  out.runup_spectrogram = ro.spectrogram;
  out.ridges = TrackRunUpRidges(x, fs, t0_s, profile, ro).ridges;
  for (std::size_t i = 0; i < out.ridges.size(); ++i) {
    const Ridge& r = out.ridges[i];
    if (r.label != "roughness") continue;
    MainPeak mp;
    mp.ridge = i;
    mp.frequency_Hz = r.mean_frequency_Hz;
    // Scatter of the ridge about its mean, over the frames (a run-up has no single frequency).
    double s2 = 0;
    for (double f : r.frequency_Hz) s2 += (f - r.mean_frequency_Hz) * (f - r.mean_frequency_Hz);
    mp.frequency_sigma_Hz = std::sqrt(s2 / std::max<double>(1.0, r.frequency_Hz.size() - 1.0));
    out.main_peak = mp;
    return;
  }
  out.message = "run-up: no ridge with slope near -1 (roughness) in the band";
}

}  // namespace

void RecordPeakOptions::Validate() const {
  peaks.Validate();
  if (!(runup_segment_s > 0) || !std::isfinite(runup_segment_s))
    throw Error("runup_segment_s = " + FormatNumber(runup_segment_s) + " s must be > 0");
}

namespace {
// "file: " to start a warning, "" without a file.
std::string Prefix(const std::string& where) { return where.empty() ? "" : where + ": "; }

// The tachometer's speed: its samples [rpm] (rotation speed) or TachoRpm's profile (pulses),
// with how it was found for the statement. nullopt with a warning when pulses give no speed.
struct TachSpeed {
  SpeedProfile profile;
  double mean_rpm = 0;
  std::string how;  // "rpm column", "pulse train, 1 pulse/rev, 239 pulses"
};
std::optional<TachSpeed> SpeedOfTachometer(const io::Record& rec, const io::Tachometer& tach,
                                           const std::string& where, RecordSpeed& out) {
  const io::Channel& ch = *tach.channel;
  TachSpeed s;
  if (tach.kind == io::TachometerKind::kRotationSpeed) {
    // A rotation speed by the unit table (SI 1/s, or Hz, rpm as a record written elsewhere
    // keeps them) to rpm: its SI value [1/s] x 60. A unit the table does not know (or none): rpm.
    const auto si = io::ToSi(ch.unit);
    const bool known = si && si->quantity == io::Quantity::kRotationSpeed;
    const double to_rpm = known ? 60.0 * si->scale : 1.0;
    s.profile.t0_s = ch.t0_s;
    s.profile.dt_s = ch.dt_s;
    double sum = 0;
    for (double v : ch.samples) s.profile.rpm.push_back(v * to_rpm), sum += v * to_rpm;
    s.mean_rpm = sum / static_cast<double>(ch.samples.size());
    const std::string u = ch.original_unit.empty() ? ch.unit : ch.original_unit;
    s.how = u.empty() ? "speed without a unit, read as rpm" : u + " column";
    return s;
  }
  TachoOptions o;
  o.pulses_per_rev = rec.operating_point.pulses_per_rev.value_or(1.0);
  const TachoResult t = TachoRpm(ch.samples, ch.rate_Hz(), ch.t0_s, o);
  if (!t.profile) {
    out.warnings.push_back(Prefix(where) + "tachometer channel \"" + ch.name + "\" (" +
                           tach.reason + ") gives no speed: " + t.message +
                           "; give the speed (spindle_rpm) or name an rpm channel (rpm_channel)");
    return std::nullopt;
  }
  s.profile = *t.profile;
  s.mean_rpm = *t.mean_rpm;
  s.how = "pulse train, " + FormatNumber(o.pulses_per_rev) + " pulse" +
          (o.pulses_per_rev == 1 ? "" : "s") + "/rev, " + std::to_string(t.pulses()) + " pulses";
  return s;
}
}  // namespace

RecordSpeed RecordSpindleSpeed(const io::Record& rec, std::optional<double> given_rpm,
                               const std::string& where) {
  RecordSpeed out;
  out.rpm = given_rpm;
  const std::optional<io::Tachometer> tach = io::FindTachometer(rec);
  if (!tach || tach->channel->samples.empty()) return out;
  const io::Channel& ch = *tach->channel;
  const std::optional<TachSpeed> s = SpeedOfTachometer(rec, *tach, where, out);
  if (!s) return out;
  if (!(s->mean_rpm > 0) || !std::isfinite(s->mean_rpm)) {  // a stopped spindle, or NaN samples
    out.warnings.push_back(Prefix(where) + "tachometer channel \"" + ch.name + "\" (" +
                           tach->reason + ") has mean speed " + FormatNumber(s->mean_rpm) +
                           " rpm: not used; give spindle_rpm or check the channel");
    return out;
  }
  const auto [lo, hi] = std::minmax_element(s->profile.rpm.begin(), s->profile.rpm.end());
  const std::string from = " from channel \"" + ch.name + "\" (" + s->how + ")";
  if (*lo > 0 && *hi / *lo > kRunUpSpeedRatio) {
    out.run_up = s->profile;  // no statement: a run-up fills no spindle_rpm
  } else if (!out.rpm) {
    out.rpm = s->mean_rpm;
    out.filled = "spindle_rpm = " + FormatNumber(*out.rpm) + " rpm" + from;
  } else if (std::abs(s->mean_rpm / *out.rpm - 1.0) > kTachAgreement) {
    out.warnings.push_back(
        Prefix(where) + "spindle_rpm = " + FormatNumber(*out.rpm) +
        " rpm as given, but the tachometer gives " + FormatNumber(s->mean_rpm) + " rpm" + from +
        ", " + FormatNumber(100.0 * (s->mean_rpm / *out.rpm - 1.0)) +
        " %: the given value is used; correct it or leave it out to use the tachometer" +
        (tach->kind == io::TachometerKind::kPulseTrain ? " (check pulses_per_rev)" : ""));
  }
  return out;
}

RecordPeaks AnalysePeaks(std::span<const double> x, double fs, double t0_s,
                         const RecordSpeed& speed, const RecordPeakOptions& o) {
  o.Validate();
  RecordPeaks out;
  out.run_up = speed.run_up.has_value();
  out.spindle_rpm = speed.rpm;
  SpectralPeakOptions po = o.peaks;
  if (o.label_spindle && speed.rpm && !out.run_up) {
    // Step 2's kept orders: orders 1..kKeptOrders within the order tolerance.
    const double f_rot = *speed.rpm / 60.0;
    for (int k = 1; k <= kKeptOrders; ++k) po.keep_near_Hz.push_back(k * f_rot);
    po.keep_tolerance_Hz = OrderOptions{}.tolerance_orders * f_rot;
  }
  out.peaks = FindSpectralPeaks(x, fs, po);
  if (out.run_up) {
    RunUpMainPeak(x, fs, t0_s, *speed.run_up, o, out);
  } else {
    SteadyMainPeak(o, out);
  }
  return out;
}

}  // namespace roughvib::signal
