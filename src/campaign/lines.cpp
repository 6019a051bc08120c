#include "campaign/lines.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"
#include "common/statistics.h"

#include "signal/orders.h"

namespace roughvib::campaign {
namespace {

constexpr const char* kStructural = "structural";

// The record rule on the campaign's peaks (one rule: signal::MainRoughnessPeak).
std::optional<std::size_t> MainPeakOf(const RecordResult& r, const signal::Band& band) {
  std::vector<signal::SpectralPeak> sp(r.peaks.size());
  for (std::size_t i = 0; i < r.peaks.size(); ++i) {
    sp[i].frequency_Hz = r.peaks[i].frequency_Hz;
    sp[i].amplitude = r.peaks[i].amplitude;
    sp[i].label = r.peaks[i].label;
  }
  return signal::MainRoughnessPeak(sp, band);
}

}  // namespace

std::vector<StructuralLine> LabelStructuralLines(const Campaign& c,
                                                 std::vector<RecordResult>& records,
                                                 std::vector<std::string>& warnings) {
  std::vector<StructuralLine> lines;
  // Seeds in order of amplitude, largest first, over every steady recording's unknown peaks.
  struct Ref {
    std::size_t r, p;
  };
  std::vector<Ref> seeds;
  std::size_t steady = 0;
  for (std::size_t r = 0; r < records.size(); ++r) {
    if (records[r].mode != signal::kModeSteady) continue;
    ++steady;
    for (std::size_t p = 0; p < records[r].peaks.size(); ++p)
      if (records[r].peaks[p].label == "unknown") seeds.push_back({r, p});
  }
  std::stable_sort(seeds.begin(), seeds.end(), [&](const Ref& a, const Ref& b) {
    return records[a.r].peaks[a.p].amplitude > records[b.r].peaks[b.p].amplitude;
  });
  for (const Ref& s : seeds) {
    const auto& seed = records[s.r].peaks[s.p];
    if (seed.label != "unknown") continue;  // taken by an earlier line
    const double f0 = seed.frequency_Hz, tol = kStructuralTolerance * f0;
    std::vector<Ref> match{s};
    for (std::size_t r = 0; r < records.size(); ++r) {
      if (r == s.r || records[r].mode != signal::kModeSteady) continue;
      std::optional<std::size_t> best;
      for (std::size_t p = 0; p < records[r].peaks.size(); ++p) {
        const auto& q = records[r].peaks[p];
        if (q.label != "unknown" || std::abs(q.frequency_Hz - f0) > tol) continue;
        if (!best ||
            std::abs(q.frequency_Hz - f0) < std::abs(records[r].peaks[*best].frequency_Hz - f0))
          best = p;
      }
      if (best) match.push_back({r, *best});
    }
    if (match.size() < kStructuralMinRecords || 2 * match.size() < steady) continue;
    double lo = INFINITY, hi = 0;
    for (const Ref& m : match) {
      const double ratio = records[m.r].load_N / records[m.r].speed_m_s;
      lo = std::min(lo, ratio), hi = std::max(hi, ratio);
    }
    if (!(hi >= kStructuralMinSpan * lo)) continue;
    StructuralLine line;
    double sum = 0, s2 = 0, max_sigma = 0;
    for (const Ref& m : match) sum += records[m.r].peaks[m.p].frequency_Hz;
    line.frequency_Hz = sum / static_cast<double>(match.size());
    for (const Ref& m : match) {
      const auto& q = records[m.r].peaks[m.p];
      s2 += (q.frequency_Hz - line.frequency_Hz) * (q.frequency_Hz - line.frequency_Hz);
      max_sigma = std::max(max_sigma, q.frequency_sigma_Hz);
      records[m.r].peaks[m.p].label = kStructural;
      line.files.push_back(records[m.r].file);
    }
    const double n = static_cast<double>(match.size());
    line.sigma_Hz = std::max(std::sqrt(s2 / (n - 1.0) / n), max_sigma);
    lines.push_back(line);
  }
  std::sort(lines.begin(), lines.end(),
            [](const auto& a, const auto& b) { return a.frequency_Hz < b.frequency_Hz; });
  // Main peaks that turned out structural: the next by the record rule.
  const signal::Band band{c.analysis.band_lo_Hz, c.analysis.band_hi_Hz};
  for (RecordResult& r : records) {
    if (!r.main_peak || !r.main_peak->peak || r.mode != signal::kModeSteady) continue;
    if (r.peaks[*r.main_peak->peak].label != kStructural) continue;
    const std::string old = FormatNumber(r.main_peak->frequency_Hz, 6);
    if (const auto m = MainPeakOf(r, band)) {
      // The next peak by the record rule: its own sigma (no scatter stage at campaign level).
      r.main_peak =
          MainPeak{*m, std::nullopt, r.peaks[*m].frequency_Hz, r.peaks[*m].frequency_sigma_Hz, 0.0};
      warnings.push_back(r.file + ": the strongest line, " + old +
                         " Hz, is structural (constant across the "
                         "campaign's loads and speeds); the main peak is the next, " +
                         FormatNumber(r.main_peak->frequency_Hz, 6) + " Hz");
    } else {
      r.main_peak.reset();
      r.message = "every peak in the band is a spindle order or structural (" + old +
                  " Hz is constant across the campaign): no roughness-induced peak";
    }
  }
  return lines;
}

std::vector<LawCheck> CheckRoughnessLaw(const std::vector<fit::Series>& series) {
  std::vector<LawCheck> out;
  for (const auto& s : series) {
    LawCheck lc;
    lc.series = s.name;
    // A series at one speed varies the load, else the speed (campaign/series.h).
    bool one_speed = true;
    for (const auto& p : s.points)
      one_speed = one_speed && p.speed_m_s == s.points.front().speed_m_s;
    lc.variable = one_speed ? "load" : "speed";
    std::vector<double> x, y;
    for (const auto& p : s.points) {
      x.push_back(std::log(one_speed ? p.load_N : p.speed_m_s));
      y.push_back(std::log(p.frequency_Hz));
    }
    if (const LineFit f = FitLine(x, y); f.ok) {
      lc.judged = true;
      lc.slope = f.slope;
      lc.follows = one_speed ? lc.slope > 0 : lc.slope < 0;
    }
    out.push_back(lc);
  }
  return out;
}

}  // namespace roughvib::campaign
