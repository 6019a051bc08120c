#include "campaign/lines.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"
#include "common/statistics.h"

#include "signal/orders.h"

namespace roughvib::campaign {
namespace {

constexpr const char* kStructural = "structural";
constexpr const char* kMains = "mains";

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

// A main peak that a campaign label took: the record's next by the record rule (its own sigma:
// no scatter stage at campaign level), or none. Returns the records changed with the old
// frequency.
struct Reselected {
  std::size_t record;
  double old_Hz;
  bool found;  // false: no peak is left, the main peak was dropped
};
std::vector<Reselected> ReselectMainPeaks(const Campaign& c, std::vector<RecordResult>& records,
                                          const std::string& label, const std::string& kinds,
                                          const std::string& why) {
  std::vector<Reselected> out;
  const signal::Band band{c.analysis.band_lo_Hz, c.analysis.band_hi_Hz};
  for (std::size_t i = 0; i < records.size(); ++i) {
    RecordResult& r = records[i];
    if (!r.main_peak || !r.main_peak->peak || r.mode != signal::kModeSteady) continue;
    if (r.peaks[*r.main_peak->peak].label != label) continue;
    const double old = r.main_peak->frequency_Hz;
    if (const auto m = MainPeakOf(r, band)) {
      r.main_peak =
          MainPeak{*m, std::nullopt, r.peaks[*m].frequency_Hz, r.peaks[*m].frequency_sigma_Hz, 0.0};
      out.push_back({i, old, true});
    } else {
      r.main_peak.reset();
      r.message = "every peak in the band is " + kinds + " (" + FormatNumber(old, 6) + " Hz " +
                  why + "): no roughness-induced peak";
      out.push_back({i, old, false});
    }
  }
  return out;
}

// The peak of record r nearest f within the mains tolerance, among "unknown" and order peaks.
std::optional<std::size_t> MainsPeakNear(const RecordResult& r, double f) {
  std::optional<std::size_t> best;
  for (std::size_t p = 0; p < r.peaks.size(); ++p) {
    const RecordPeak& q = r.peaks[p];
    if (q.label != "unknown" && q.label.rfind("order-", 0) != 0) continue;
    const double tol = std::max(kMainsTolerance * f, kMainsSigmas * q.frequency_sigma_Hz);
    if (std::abs(q.frequency_Hz - f) > tol) continue;
    if (!best || std::abs(q.frequency_Hz - f) < std::abs(r.peaks[*best].frequency_Hz - f)) best = p;
  }
  return best;
}

// One candidate family: per harmonic k, the (record, peak) pairs on k base.
struct MainsCandidate {
  double base_Hz = 0;
  std::vector<int> k;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> hits;
  std::size_t total = 0;
};

MainsCandidate FindMainsCandidate(const Campaign& c, const std::vector<RecordResult>& records,
                                  double base, std::size_t steady) {
  MainsCandidate m;
  m.base_Hz = base;
  const double hi = c.analysis.band_hi_Hz;
  for (int k = 1; k * base <= hi * (1 + kMainsTolerance); ++k) {
    std::vector<std::pair<std::size_t, std::size_t>> hits;
    double lo_ratio = INFINITY, hi_ratio = 0;
    bool all_main = true;
    for (std::size_t r = 0; r < records.size(); ++r) {
      if (records[r].mode != signal::kModeSteady) continue;
      if (const auto p = MainsPeakNear(records[r], k * base)) {
        hits.emplace_back(r, *p);
        const double ratio = records[r].load_N / records[r].speed_m_s;
        lo_ratio = std::min(lo_ratio, ratio), hi_ratio = std::max(hi_ratio, ratio);
        all_main = all_main && records[r].IsMainPeak(*p);
      }
    }
    if (hits.empty() || 2 * hits.size() < steady) continue;
    // At one operating point (F / v_s spanning less than kStructuralMinSpan) a line that is every
    // record's main peak may be the roughness line sitting on k x base: not taken as mains.
    if (all_main && !(hi_ratio >= kStructuralMinSpan * lo_ratio)) continue;
    m.k.push_back(k);
    m.total += hits.size();
    m.hits.push_back(std::move(hits));
  }
  return m;
}

std::string HzList(const std::vector<double>& f) {
  std::string s;
  for (double x : f) s += (s.empty() ? "" : ", ") + FormatNumber(x, 6);
  return s + " Hz";
}

}  // namespace

std::optional<MainsFamily> LabelMains(const Campaign& c, std::vector<RecordResult>& records,
                                      std::vector<std::string>& warnings) {
  std::size_t steady = 0;
  for (const auto& r : records) steady += r.mode == signal::kModeSteady;
  if (steady == 0) return std::nullopt;
  // The better of the 50 Hz and 60 Hz families (a grid has one): more lines, then more hits.
  std::optional<MainsCandidate> best;
  for (double base : kMainsBases_Hz) {
    MainsCandidate m = FindMainsCandidate(c, records, base, steady);
    const bool family = m.k.size() >= 2 || (!m.k.empty() && m.k.front() == 1);
    if (!family) continue;
    if (!best || m.k.size() > best->k.size() ||
        (m.k.size() == best->k.size() && m.total > best->total))
      best = std::move(m);
  }
  if (!best) return std::nullopt;
  MainsFamily fam;
  fam.base_Hz = best->base_Hz;
  fam.of_records = steady;
  std::vector<char> has(records.size(), 0);
  std::string orders;  // spindle orders relabelled mains
  std::size_t n_orders = 0;
  for (std::size_t j = 0; j < best->k.size(); ++j) {
    fam.harmonics_Hz.push_back(best->k[j] * best->base_Hz);
    fam.lines.push_back({best->k[j] * best->base_Hz, best->hits[j].size()});
    for (const auto& [r, p] : best->hits[j]) {
      RecordPeak& q = records[r].peaks[p];
      if (q.label != "unknown" && n_orders++ < 6)
        orders +=
            (orders.empty() ? "" : ", ") + records[r].file + " " + FormatNumber(q.frequency_Hz, 6) +
            " Hz (" + q.label +
            (records[r].spindle_rpm ? " of " + FormatNumber(*records[r].spindle_rpm, 6) + " rpm"
                                    : " of a comb guessed from the peaks") +
            ")";
      q.label = kMains;
      q.order = 0;
      has[r] = 1;
    }
  }
  for (std::size_t r = 0; r < records.size(); ++r)
    if (has[r]) fam.files.push_back(records[r].file), ++fam.records;
  const auto moved =
      ReselectMainPeaks(c, records, kMains, "a spindle order or mains", "is a mains line");
  std::string text = "mains " + FormatNumber(fam.base_Hz) +
                     " Hz family: " + HzList(fam.harmonics_Hz) + " in " +
                     std::to_string(fam.records) + "/" + std::to_string(steady) +
                     " records, excluded (labelled mains, never the main peak)";
  if (!moved.empty())
    text += "; it was the strongest line of " + std::to_string(moved.size()) +
            " record(s), whose main peak is now the next";
  // A line on the band's lower edge is not searched (the peak finder never reports the first
  // bin of the band, signal/spectral_peaks.cpp): a fundamental there is missing from every
  // record; say how to see it.
  const double lo = c.analysis.band_lo_Hz;
  for (int k = 1; k * fam.base_Hz < lo * 1.1; ++k)
    if (k * fam.base_Hz >= lo * (1 - kMainsTolerance) &&
        std::find(fam.harmonics_Hz.begin(), fam.harmonics_Hz.end(), k * fam.base_Hz) ==
            fam.harmonics_Hz.end())
      text += "; " + FormatNumber(k * fam.base_Hz) +
              " Hz sits at the band's lower edge (analysis.band_lo_Hz = " + FormatNumber(lo) +
              " Hz), where no peak is searched: lower band_lo_Hz to " +
              FormatNumber(std::floor(0.9 * k * fam.base_Hz)) + " Hz to see it";
  warnings.push_back(text);
  if (n_orders > 0)
    warnings.push_back("mains lines coincide with spindle orders in " + std::to_string(n_orders) +
                       " peak(s): " + orders + (n_orders > 6 ? ", ..." : "") +
                       "; labelled mains (k x " + FormatNumber(fam.base_Hz) +
                       " Hz within 0.2%): a spindle whose rotation frequency divides " +
                       FormatNumber(fam.base_Hz) +
                       " Hz has orders on the mains lines, which one spectrum cannot tell apart; "
                       "record at another spindle speed to see the orders");
  return fam;
}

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
  for (const Reselected& x :
       ReselectMainPeaks(c, records, kStructural, "a spindle order or structural",
                         "is constant across the campaign")) {
    const RecordResult& r = records[x.record];
    if (x.found)
      warnings.push_back(r.file + ": the strongest line, " + FormatNumber(x.old_Hz, 6) +
                         " Hz, is structural (constant across the "
                         "campaign's loads and speeds); the main peak is the next, " +
                         FormatNumber(r.main_peak->frequency_Hz, 6) + " Hz");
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
