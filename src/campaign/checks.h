// Campaign-level checks that catch nonsense before it is fitted, each message naming the file,
// the field and its value, and saying what to change.
//  - A record too short for the band (CheckRecordLengths): its frequency resolution df = 1/T
//    (the record analysis takes one spectrum of the whole record, signal/record_peaks.h) against
//    the band's lowest frequency.
//  - Eq. (40) plausibility (CheckPlausibility): the measured main peaks against the closed form
//    over the whole admissible parameter range; when every one is orders of magnitude away, the
//    input most likely in the wrong unit (load in mN written as N, mass in g written as kg,
//    speed in cm/s or mm/s written as m/s), with the fix.
//  - A fit that ends at a parameter bound (WarnFitAtBound): said, with what to check.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "campaign/manifest.h"
#include "campaign/results.h"
#include "fit/fit.h"

namespace roughvib::campaign {

// A record must hold at least kMinCyclesOfLowest periods of the band's lowest frequency f_lo:
// T >= kMinCyclesOfLowest / f_lo, i.e. bins df = 1/T of at most 5% of f_lo. A series' load or
// speed steps move the roughness line by ~10% (Eq. (40): f proportional to F / v_s); a Hann
// window's main lobe is 4 bins wide (2 bins half width), so two lines 10% apart at f_lo are told
// apart only with bins <= 5% of it, and a line's frequency is read to a fraction of a bin only
// when its lobe is well inside the band.
inline constexpr double kMinCyclesOfLowest = 20.0;

// One warning per record shorter than kMinCyclesOfLowest / band_lo_Hz (its resolution, the
// length it needs, and the band it could use instead), in `warnings`.
void CheckRecordLengths(const Campaign& campaign, const std::vector<RecordResult>& records,
                        std::vector<std::string>& warnings);

// Eq. (40)'s f_m = K_lr F K_eps / (4 m v_s tan(xi)) over the admissible range: eps the fit's fixed
// value, else its bounds (default [0, 1)); xi in [kPlausibleXiMin_deg, kPlausibleXiMax_deg]
// (the fit's bounds when narrower); k_r the slider's, or [0, 0.5] when the fit frees it.
inline constexpr double kPlausibleXiMin_deg = 0.05;
inline constexpr double kPlausibleXiMax_deg = 45.0;
// A measured line more than this factor outside [f_min, f_max] of its operating point is not the
// line Eq. (40) describes at any admissible parameter. The range itself spans tan(45 deg) /
// tan(0.05 deg) = 1146 in xi alone; beyond it, a factor 30 leaves room for what the closed form
// leaves out (the line read as a harmonic or f_c instead of f_m = f_c / 2: factors 2-10, the
// simulated bounce's departure from Eq. (40): < 2) while staying below the factors 100 and 1000
// of the unit mistakes looked for.
inline constexpr double kImplausibleFactor = 30.0;

struct PlausibilityResult {
  bool implausible = false;  // every main peak beyond kImplausibleFactor: do not fit
  std::string message;       // why, and the input most likely in the wrong unit, with the fix
};
// Judges the records' main peaks (records without one are skipped; no mass: not judged).
PlausibilityResult CheckPlausibility(const Campaign& campaign,
                                     const std::vector<RecordResult>& records);

// A warning for every free parameter the fit left at a bound of its range, naming the bound and
// what to check (units of load, mass, speed; the band; the fit's bounds).
void WarnFitAtBound(const fit::FitResult& fit, std::vector<std::string>& warnings);

// A roughness line on a spindle order cannot be told from it: a steady point without a main peak
// whose fitted closed-form prediction lies on one of its order-labelled peaks gets a warning
// naming the order, its frequency and the prediction, and what to change (a load or speed that
// moves the line off the order). "On" means within the larger of kOnOrderSigmas x the fit's RMS
// residual over the fitted points (how well the law places a line in this campaign), the same
// times the peak's own sigma, and kOnOrderMinFraction of the prediction.
inline constexpr double kOnOrderSigmas = 3.0;
inline constexpr double kOnOrderMinFraction = 0.005;
void WarnLinesOnOrders(const std::vector<OperatingPointResult>& points,
                       const std::vector<RecordResult>& records,
                       std::vector<std::string>& warnings);

}  // namespace roughvib::campaign
