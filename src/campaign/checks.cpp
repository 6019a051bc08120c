#include "campaign/checks.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/format.h"
#include "model/laws.h"
#include "signal/record_peaks.h"

namespace roughvib::campaign {
namespace {

// Eq. (40): f_m = f_c / 2, f_c = K_lr F / (2 m xdot_E), xdot_E = v_s tan(xi) / K_eps [Hz].
double Eq40_Hz(double load_N, double speed_m_s, double mass_kg, double kl, double kr, double eps,
               double xi_deg) {
  const double xi = xi_deg * std::numbers::pi / 180.0;
  const double xdot_E = model::SteadyLaunchVelocity(model::VerticalVelocity(speed_m_s, xi), eps);
  return model::MeasuredFrequency(
      model::RockingFrequency(model::BounceFrequency(load_N, mass_kg, xdot_E), model::KLr(kl, kr)));
}

// A parameter's admissible range: fixed -> [v, v]; else the fit's bounds within [lo, hi].
std::pair<double, double> RangeOf(const fit::FitOptions& f, const std::string& name, double lo,
                                  double hi) {
  if (const auto it = f.fixed.find(name); it != f.fixed.end()) return {it->second, it->second};
  if (const auto it = f.bounds.find(name); it != f.bounds.end())
    return {std::max(lo, it->second.first), std::min(hi, it->second.second)};
  return {lo, hi};
}

struct PredictedRange {
  double lo_Hz = 0, hi_Hz = 0;
};

// Eq. (40) is monotone in each of eps (falls), xi (falls) and k_r (rises): the range's ends are
// at the corners.
PredictedRange RangeAt(const Campaign& c, double load_N, double speed_m_s, double mass_kg) {
  const auto [eps_lo, eps_hi] = RangeOf(c.fit, "eps", 0.0, 1.0);
  const auto [xi_lo, xi_hi] = RangeOf(c.fit, "xi_deg", kPlausibleXiMin_deg, kPlausibleXiMax_deg);
  const bool kr_free = std::find(c.fit.free.begin(), c.fit.free.end(), "kr") != c.fit.free.end();
  const double kr = c.slider.kr.value_or(0.0), kl = c.slider.kl.value_or(0.0);
  const auto [kr_lo, kr_hi] = kr_free ? RangeOf(c.fit, "kr", 0.0, 0.5) : std::pair{kr, kr};
  PredictedRange r;
  // eps -> 1 is elastic: K_eps -> 0 and f_m -> 0 (no lower end without a bound on eps).
  r.lo_Hz = eps_hi >= 1.0 ? 0.0 : Eq40_Hz(load_N, speed_m_s, mass_kg, kl, kr_lo, eps_hi, xi_hi);
  r.hi_Hz = Eq40_Hz(load_N, speed_m_s, mass_kg, kl, kr_hi, eps_lo, xi_lo);
  return r;
}

// A unit mistake: the input, the factor it puts on every prediction, and what was meant.
struct UnitMistake {
  enum class Field { kLoad, kMass, kSpeed } field;
  double prediction_factor;  // f_m with the value meant / f_m with the value written
  const char* meant_unit;    // "mN", "g", "cm/s", "mm/s"
  double value_factor;       // the value meant in SI = written x value_factor
  double suspicious_above;   // a written value above this is itself unlikely (SI)
};
// Eq. (40): f_m proportional to F / (m v_s). A slider's load is tenths of a newton, its mass grams,
// a disk's speed tens of m/s: a load above 10 N, a mass above 0.2 kg or a speed above 100 m/s is
// itself unlikely and makes that mistake the likelier one.
constexpr UnitMistake kMistakes[] = {
    {UnitMistake::Field::kLoad, 1e-3, "mN", 1e-3, 10.0},
    {UnitMistake::Field::kMass, 1e3, "g", 1e-3, 0.2},
    {UnitMistake::Field::kSpeed, 1e2, "cm/s", 1e-2, 100.0},
    {UnitMistake::Field::kSpeed, 1e3, "mm/s", 1e-3, 100.0},
};

bool FromFile(const RecordResult& r, const std::string& key) {
  return std::any_of(r.filled.begin(), r.filled.end(),
                     [&](const std::string& f) { return f.rfind(key + " = ", 0) == 0; });
}

// The fix for one mistake, naming where the value came from (the first judged record's).
std::string FixText(const UnitMistake& m, const Campaign& c, const RecordResult& r,
                    const CampaignRecording& cr, double mass_kg) {
  const std::string g = FormatNumber(mass_kg * 1e3, 6) + " g slider";
  switch (m.field) {
    case UnitMistake::Field::kLoad: {
      const std::string v = FormatNumber(r.load_N, 6);
      if (FromFile(r, "load_N"))
        return r.file + ": load_N = " + v + " N from the file's metadata (e.g. `# load_N: " + v +
               "`) on a " + g + ": did you mean " + v + " mN? write `# load: " + v +
               " mN` (a unit after the number)";
      return cr.location + ".load_N = " + v + " N on a " + g + ": did you mean " + v +
             " mN? write \"load_N\": " + FormatNumber(r.load_N * m.value_factor, 6);
    }
    case UnitMistake::Field::kMass: {
      const std::string v = FormatNumber(mass_kg, 6);
      return c.manifest + ": slider.mass_kg = " + v + " kg: did you mean " + v +
             " g? write \"mass_kg\": " + FormatNumber(mass_kg * m.value_factor, 6);
    }
    case UnitMistake::Field::kSpeed: {
      const std::string v = FormatNumber(r.speed_m_s, 6);
      if (FromFile(r, "speed_m_s"))
        return r.file + ": speed_m_s = " + v +
               " m/s from the file's metadata (e.g. `# speed_m_s: " + v + "`): did you mean " + v +
               " " + m.meant_unit + "? write `# speed: " + v + " " + m.meant_unit + "`";
      return cr.location + ".speed_m_s = " + v + " m/s: did you mean " + v + " " + m.meant_unit +
             "? write \"speed_m_s\": " + FormatNumber(r.speed_m_s * m.value_factor, 6);
    }
  }
  return {};
}

double WrittenValue(const UnitMistake& m, const RecordResult& r, double mass_kg) {
  return m.field == UnitMistake::Field::kLoad   ? r.load_N
         : m.field == UnitMistake::Field::kMass ? mass_kg
                                                : r.speed_m_s;
}

}  // namespace

void CheckRecordLengths(const Campaign& c, const std::vector<RecordResult>& records,
                        std::vector<std::string>& warnings) {
  const double lo = c.analysis.band_lo_Hz;
  if (!(lo > 0)) return;  // a band from 0 Hz: no lowest frequency to resolve
  const double need_s = kMinCyclesOfLowest / lo;
  std::vector<const RecordResult*> shortest;
  for (const auto& r : records)
    if (r.duration_s > 0 && r.duration_s < need_s) shortest.push_back(&r);
  if (shortest.empty()) return;
  std::sort(shortest.begin(), shortest.end(),
            [](const auto* a, const auto* b) { return a->duration_s < b->duration_s; });
  const RecordResult& r = *shortest.front();
  const double df = 1.0 / r.duration_s;
  std::string files;
  for (std::size_t i = 0; i < shortest.size() && i < 10; ++i)
    files +=
        (i ? ", " : "") + shortest[i]->file + " " + FormatNumber(shortest[i]->duration_s, 4) + " s";
  if (shortest.size() > 10) files += ", ...";
  std::string text = std::to_string(shortest.size()) + " record(s) too short for the band (" +
                     files + "): " + FormatNumber(r.duration_s, 4) + " s gives " +
                     FormatNumber(df, 4) + " Hz bins (df = 1 / T), so lines closer than ~" +
                     FormatNumber(2 * df, 4) + " Hz are one peak";
  if (r.main_peak)
    text += " and its main peak's frequency is read to a fraction of a bin only (" +
            FormatNumber(r.main_peak->frequency_Hz, 6) + " Hz, sigma " +
            FormatNumber(r.main_peak->frequency_sigma_Hz, 3) + " Hz; the line's true wander " +
            "within a bin is not seen)";
  if (c.analysis.band_hi_Hz - lo < 4 * df) text += "; the whole band is under 4 bins: hopeless";
  text += "; analysis.band_lo_Hz = " + FormatNumber(lo) + " Hz needs at least " +
          FormatNumber(kMinCyclesOfLowest) + " periods: record at least " +
          FormatNumber(need_s, 4) + " s (for " + FormatNumber(1.0 / need_s, 4) +
          " Hz bins), or raise analysis.band_lo_Hz to " +
          FormatNumber(std::ceil(kMinCyclesOfLowest * df)) + " Hz";
  warnings.push_back(text);
}

PlausibilityResult CheckPlausibility(const Campaign& c, const std::vector<RecordResult>& records) {
  PlausibilityResult out;
  if (!c.slider.mass_kg || !(*c.slider.mass_kg > 0)) return out;
  const double m = *c.slider.mass_kg;
  // Per judged record: the measured main peak and the admissible range.
  struct Judged {
    std::size_t i;
    double f_Hz;
    PredictedRange range;
  };
  std::vector<Judged> judged;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    if (!r.main_peak || !(r.load_N > 0) || !(r.speed_m_s > 0)) continue;
    judged.push_back({i, r.main_peak->frequency_Hz, RangeAt(c, r.load_N, r.speed_m_s, m)});
  }
  if (judged.empty()) return out;
  auto inside = [](const Judged& j, double factor, double slack) {
    return j.f_Hz >= j.range.lo_Hz * factor / slack && j.f_Hz <= j.range.hi_Hz * factor * slack;
  };
  for (const Judged& j : judged)
    if (inside(j, 1.0, kImplausibleFactor)) return out;  // one line within reach: plausible
  out.implausible = true;
  const Judged& j0 = judged.front();
  const RecordResult& r0 = records[j0.i];
  const auto [eps_lo, eps_hi] = RangeOf(c.fit, "eps", 0.0, 1.0);
  const auto [xi_lo, xi_hi] = RangeOf(c.fit, "xi_deg", kPlausibleXiMin_deg, kPlausibleXiMax_deg);
  out.message =
      "Eq. (40) cannot reach the measured lines: every main peak is more than " +
      FormatNumber(kImplausibleFactor) + "x outside the closed form's range over eps " +
      FormatNumber(eps_lo) + ".." + FormatNumber(eps_hi) + ", xi " + FormatNumber(xi_lo) + ".." +
      FormatNumber(xi_hi) + " deg (" + r0.file + ": " + FormatNumber(j0.f_Hz, 6) +
      " Hz measured, " + FormatNumber(j0.range.lo_Hz, 3) + ".." + FormatNumber(j0.range.hi_Hz, 3) +
      " Hz predicted at F = " + FormatNumber(r0.load_N, 6) +
      " N, v_s = " + FormatNumber(r0.speed_m_s, 6) + " m/s, m = " + FormatNumber(m, 6) + " kg)";
  // The mistakes that bring every line inside the range, the ones with an unlikely value first.
  std::vector<const UnitMistake*> fits;
  for (const UnitMistake& mk : kMistakes)
    if (std::all_of(judged.begin(), judged.end(),
                    [&](const Judged& j) { return inside(j, mk.prediction_factor, 1.0); }))
      fits.push_back(&mk);
  // Likelier: the value written is itself unlikely, and the value meant is not.
  auto score = [&](const UnitMistake* k) {
    const double v = WrittenValue(*k, r0, m);
    return int(v > k->suspicious_above) + int(v * k->value_factor <= k->suspicious_above);
  };
  std::stable_sort(fits.begin(), fits.end(),
                   [&](const auto* a, const auto* b) { return score(a) > score(b); });
  if (fits.empty()) {
    out.message +=
        "; no single unit mistake (load in mN, mass in g, speed in cm/s or mm/s) "
        "explains it: check the load, the mass and the speed, and that the band holds "
        "the roughness line";
    return out;
  }
  const CampaignRecording& cr = c.recordings[j0.i];
  out.message += "; most likely a unit: " + FixText(*fits.front(), c, r0, cr, m);
  for (std::size_t k = 1; k < fits.size(); ++k)
    out.message += "; or " + FixText(*fits[k], c, r0, cr, m);
  if (judged.size() > 1)
    out.message += " (the same for the other " + std::to_string(judged.size() - 1) + " record(s))";
  return out;
}

void WarnFitAtBound(const fit::FitResult& f, std::vector<std::string>& warnings) {
  for (const auto& p : f.parameters) {
    if (p.role == fit::ParameterEstimate::Role::kFixed || !p.at_bound) continue;
    const bool upper = std::abs(p.value - p.upper) <= std::abs(p.value - p.lower);
    const std::string u = p.unit.empty() ? "" : " " + p.unit;
    warnings.push_back(
        "the fit ends at a bound: " + p.name + " = " + FormatNumber(p.value, 6) + u + " at its " +
        (upper ? "upper" : "lower") + " bound " + FormatNumber(upper ? p.upper : p.lower, 6) + u +
        ": the data ask for a value outside the model's range; check the units of the load, the "
        "slider's mass and the speed (Eq. (40): f proportional to F / (m v_s)), that the main "
        "peaks are the roughness line, and the fit's bounds");
  }
}

void WarnLinesOnOrders(const std::vector<OperatingPointResult>& points,
                       const std::vector<RecordResult>& records,
                       std::vector<std::string>& warnings) {
  double s2 = 0;
  std::size_t n = 0;
  for (const auto& op : points)
    if (op.residual_Hz) s2 += *op.residual_Hz * *op.residual_Hz, ++n;
  if (n == 0) return;
  const double rms = std::sqrt(s2 / static_cast<double>(n));
  for (const auto& op : points) {
    if (op.main_peak_Hz || !op.predicted_closed_form_Hz || op.mode != signal::kModeSteady) continue;
    const double f = *op.predicted_closed_form_Hz;
    const RecordPeak* on = nullptr;
    for (const RecordPeak& q : records.at(op.record).peaks) {
      if (q.label.rfind("order", 0) != 0) continue;
      const double tol = std::max(
          {kOnOrderSigmas * rms, kOnOrderSigmas * q.frequency_sigma_Hz, kOnOrderMinFraction * f});
      if (std::abs(q.frequency_Hz - f) <= tol &&
          (!on || std::abs(q.frequency_Hz - f) < std::abs(on->frequency_Hz - f)))
        on = &q;
    }
    if (!on) continue;
    warnings.push_back(op.file + ": the fitted law puts its roughness line at " +
                       FormatNumber(f, 5) + " Hz, on spindle " + on->label + " (" +
                       FormatNumber(on->frequency_Hz, 6) +
                       " Hz): a line on a spindle order cannot be told from it, so this point is "
                       "not fitted; record it at a load or speed that moves the line off the "
                       "orders (a few percent is enough)");
  }
}

}  // namespace roughvib::campaign
