// The one peak analysis of a recording: what `roughvib peaks`, `analyze` (every recording, and
// the simulator's runs it predicts with) and `simulate` (the peaks of the simulated velocities)
// all call, so that they give the same answer for the same samples and settings.
//
//  1. The spindle speed (RecordSpindleSpeed): a record whose tachometer (io::FindTachometer: an
//     rpm channel, or a pulse train through TachoRpm) varies by more than 5% is a run-up;
//     otherwise the speed given (a flag, the manifest, the record's metadata), else the
//     tachometer's mean, else none.
//  2. Spectrum and peaks (FindSpectralPeaks: ML frequencies with their Cramer-Rao sigma). At a
//     known constant speed the first kKeptOrders spindle orders that stand above the noise floor
//     are kept whatever their prominence: they are what tells a roughness line from a rotation
//     harmonic, and on a real machine they are often 100x weaker than lines kHz away.
//  3. Labels: at constant speed the spindle orders; without a speed, a harmonic comb's orders
//     (a simulated run has no spindle: no labels). Run-up: ridges over the spectrogram, classified
//     by d ln f / d ln rpm (+1 order, 0 structural, -1 roughness: Eq. (40)).
//  4. The main roughness-induced peak (MainRoughnessPeak; run-up: the first roughness ridge) with
//     its uncertainty, the peak's own (FindSpectralPeaks step 4): the bound, or for a line that
//     is not phase-coherent over the record (the chaotic bounce wanders: physics notes; a real
//     shaft's speed drifts) the larger of the bound and its scatter over segments. A ridge's
//     sigma is its scatter about its mean over the frames.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/record.h"
#include "signal/orders.h"
#include "signal/spectral_peaks.h"

namespace roughvib::signal {

struct RecordPeakOptions {
  // Window, band, thresholds. The record analysis keeps 24 peaks (alternately the most
  // prominent and the most significant) and refines records longer than 2^21 samples (21 s at
  // 100 kHz) by the windowed-DTFT Newton steps (a few passes per line) instead of RELAX's ~35
  // per coherent line: its variance is 2.34x the bound (Hann), immaterial beside a real line's
  // own wander.
  SpectralPeakOptions peaks = [] {
    SpectralPeakOptions o;
    o.max_peaks = 24;
    o.ml_max_samples = std::size_t{1} << 21;
    return o;
  }();
  // false: no spindle (a simulated run): peaks keep the label "unknown", no comb is searched.
  bool label_spindle = true;
  double runup_segment_s = 0.16;  // spectrogram frame of run-up records (6 Hz bins at 0.16 s)
  void Validate() const;          // throws roughvib::Error naming the field
};

// Orders 1..10: 1x-3x carry unbalance and misalignment; looseness shows harmonics up to ~10x.
inline constexpr int kKeptOrders = 10;
inline constexpr double kRunUpSpeedRatio = 1.05;  // max / min rpm above which a record is a run-up

// The spindle speed of a record (step 1).
struct RecordSpeed {
  std::optional<double> rpm;           // constant speed (run-up: as given, unused)
  std::optional<SpeedProfile> run_up;  // the tachometer's speed, when it varies
  // "spindle_rpm = 3594 rpm from channel \"tach\" (rpm column)" or "(pulse train, 1 pulse/rev,
  // 239 pulses)" when the tachometer's mean supplied the speed (a run-up fills none).
  std::string filled;
  // A given speed the tachometer contradicts by more than kTachAgreement, a pulse train that
  // gives no speed: each names the channel, the values and what to change.
  std::vector<std::string> warnings;
};
inline constexpr double kTachAgreement = 0.02;  // |tach / given - 1| above which it warns
// `given_rpm`: what the caller knows (a flag, the manifest, the record's spindle_rpm); it wins
// over a constant tachometer speed. The tachometer is io::FindTachometer's: a rotation speed is
// used directly (SI 1/s, Hz or rpm by its unit; no unit: rpm), a pulse train through TachoRpm
// with the record's pulses_per_rev (default 1). `where` starts the warnings (the file).
RecordSpeed RecordSpindleSpeed(const io::Record& record, std::optional<double> given_rpm,
                               const std::string& where = "");

struct MainPeak {
  double frequency_Hz = 0, frequency_sigma_Hz = 0;  // sigma: the bound combined with the scatter
  double jitter_sigma_Hz = 0;                       // the scatter, when it is the sigma (else 0)
  std::optional<std::size_t> peak;                  // index into RecordPeaks::peaks.peaks, or
  std::optional<std::size_t> ridge;                 // into RecordPeaks::ridges (run-up)
};

// The record's mode as every output names it: "steady" | "run-up".
inline constexpr const char* kModeSteady = "steady";
inline constexpr const char* kModeRunUp = "run-up";

struct RecordPeaks {
  bool run_up = false;                   // the mode: kModeRunUp, else kModeSteady
  std::optional<double> spindle_rpm;     // RecordSpeed::rpm: the order labels' speed (steady)
  SpectralPeaksResult peaks;             // spectrum and its peaks (labelled)
  std::optional<HarmonicComb> comb;      // searched when there is no speed (found or not)
  std::vector<Ridge> ridges;             // run-up
  SpectrogramOptions runup_spectrogram;  // the frames the ridges were tracked on
  std::optional<MainPeak> main_peak;
  std::string message;  // why there is no main peak ("" when there is one)
};

// Steps 2-4 on one channel. Throws roughvib::Error for a bad channel (see FindSpectralPeaks) or
// invalid options.
RecordPeaks AnalysePeaks(std::span<const double> samples, double sample_rate_Hz, double t0_s,
                         const RecordSpeed& speed, const RecordPeakOptions& options);

}  // namespace roughvib::signal
