// Telling roughness-induced peaks from spindle harmonics and structural resonances.
//
// Constant speed: peaks within a tolerance of an integer multiple K of the spindle rotation
// frequency f_rot = rpm / 60 are labelled "order-K"; without a speed, a harmonic comb is searched
// among the peaks and its fundamental estimated. Caveat: one spectrum cannot tell a spindle comb
// from the harmonics of a periodic, non-sinusoidal roughness bounce; a run-up can.
// Run-up (speed changing): ridges are tracked over the spectrogram and classified by the slope
// s = d ln f / d ln(speed): s ~ +1 an order ("order-K"), s ~ 0 a fixed resonance
// ("structural"), s ~ -1 the roughness-induced vibration ("roughness": Eq. (40) has f
// proportional to F / (m v_s), and v_s is proportional to the spindle speed). Anything else, or
// a ridge over too small a speed range, stays "unknown".
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "signal/spectral_peaks.h"
#include "signal/spectrogram.h"

namespace roughvib::signal {

struct OrderOptions {
  // |f - K f_rot| <= max(tolerance_orders * f_rot, tolerance_sigmas * frequency_sigma_Hz)
  double tolerance_orders = 0.02;
  double tolerance_sigmas = 3.0;
  int max_order = 1000;
  void Validate() const;
};

// Labels peaks "order-K" (and sets order = K) for the spindle speed. Throws roughvib::Error for
// a non-positive or non-finite rpm (naming it).
void LabelSpindleOrders(std::vector<SpectralPeak>& peaks, double spindle_rpm,
                        const OrderOptions& options = {});

struct CombOptions {
  std::size_t min_harmonics = 3;   // peaks on the comb needed to call it one
  double tolerance_orders = 0.02;  // as OrderOptions
  double min_fundamental_Hz = 1.0;
  std::optional<double> max_fundamental_Hz;
  // A candidate fundamental must explain at least this fraction of the orders 1..K_max it spans
  // (rejects sub-multiples of the true fundamental, which explain every other order only).
  double min_fill = 0.6;
};

struct HarmonicComb {
  bool found = false;
  double fundamental_Hz = 0.0;
  double fundamental_sigma_Hz = 0.0;  // weighted least squares over the matched harmonics
  std::vector<int> orders;            // per peak: K, or 0 when off the comb
  std::size_t matched = 0;
  std::string message;
};

// Searches the peaks for a comb K f1 (candidates f_i / K and differences f_i - f_j), scores by
// matched harmonics (then summed amplitude), refines f1 = sum K f_i / s_i^2 / sum K^2 / s_i^2.
HarmonicComb DetectHarmonicComb(const std::vector<SpectralPeak>& peaks,
                                const CombOptions& options = {});
// Labels the comb's peaks "order-K" relative to its fundamental.
void LabelComb(std::vector<SpectralPeak>& peaks, const HarmonicComb& comb);

// The main roughness-induced peak: among peaks inside `band` labelled "roughness" the one of
// largest amplitude; if there is none, among the "unknown" ones (neither order, structural nor
// mains: campaign/lines.h) the one of largest amplitude; nullopt when no peak qualifies.
std::optional<std::size_t> MainRoughnessPeak(const std::vector<SpectralPeak>& peaks,
                                             const Band& band = {});

// Spindle speed over time (rpm): a tachometer channel or a prescribed profile.
struct SpeedProfile {
  std::vector<double> rpm;  // samples, > 0
  double t0_s = 0.0;
  double dt_s = 0.0;  // > 0
  // Mean speed over [t_a, t_b] (linear interpolation of the samples, clamped at the ends).
  double MeanOver(double t_a, double t_b) const;
  void Validate() const;  // throws roughvib::Error naming the bad sample
};

struct RidgeOptions {
  SpectrogramOptions spectrogram;  // frame length, overlap, window
  Band band;
  double min_peak_to_noise_dB = 12.0;  // per frame, as SpectralPeakOptions
  bool reject_leakage = true;          // per frame, as SpectralPeakOptions
  double max_step_relative = 0.03;     // largest |ln f_i - ln f_(i-1)| when linking frames
  std::size_t max_gap_frames = 2;      // frames a ridge may miss and still continue
  std::size_t min_frames = 8;          // shorter ridges are dropped
  double slope_tolerance = 0.3;        // |s - {+1, 0, -1}| within this to classify
  double min_log_speed_span = 0.05;    // ln(max speed / min speed) over the ridge, else unknown
  OrderOptions orders;                 // for K of an order ridge
  void Validate() const;
};

struct Ridge {
  std::vector<double> time_s, frequency_Hz, amplitude, rpm;
  double slope = 0.0;        // d ln f / d ln(speed), least squares
  double slope_sigma = 0.0;  // its standard error
  double mean_frequency_Hz = 0.0;
  double mean_amplitude = 0.0;
  std::string label = "unknown";
  int order = 0;
};

struct RunUpResult {
  std::vector<Ridge> ridges;  // by descending mean amplitude
  std::size_t frames = 0;
  double frame_length_s = 0.0;
  std::string message;
};

// Tracks ridges over the spectrogram of x and classifies them. Throws roughvib::Error for bad
// records (see ComputeSpectrogram), a band outside Nyquist or a speed profile that does not
// cover the record.
RunUpResult TrackRunUpRidges(std::span<const double> x, double sample_rate_Hz, double t0_s,
                             const SpeedProfile& speed, const RidgeOptions& options = {});

}  // namespace roughvib::signal
