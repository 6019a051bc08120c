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

// The steady recordings' "unknown" peaks sorted by frequency, with a segment tree over them
// holding, per range, how many are still unknown and the smallest and largest F / v_s of their
// recordings. A seed's window |f - f0| <= tol is a contiguous range of the sorted peaks (|f - f0|
// is monotone on each side of f0, rounded or not), so the two conditions a structural line needs
// beyond its peaks, enough recordings and a wide enough F / v_s span, are bounded in O(log n):
// the recordings with an unknown peak in the window are exactly the line's recordings (each
// contributes its nearest peak), their F / v_s span is the tree's, and their number is at most
// the tree's count. Only a window that passes both is walked peak by peak.
class UnknownPeaks {
 public:
  struct Entry {
    double f_Hz;
    std::size_t r, p;
  };
  struct Summary {
    std::size_t count = 0;                 // unknown peaks in the range
    double lo = INFINITY, hi = -INFINITY;  // their recordings' F / v_s (NaN left out)
  };

  explicit UnknownPeaks(const std::vector<RecordResult>& records) {
    offset_.assign(records.size() + 1, 0);
    for (std::size_t r = 0; r < records.size(); ++r)
      offset_[r + 1] = offset_[r] + records[r].peaks.size();
    for (std::size_t r = 0; r < records.size(); ++r) {
      if (records[r].mode != signal::kModeSteady) continue;
      for (std::size_t p = 0; p < records[r].peaks.size(); ++p)
        if (records[r].peaks[p].label == "unknown" &&
            std::isfinite(records[r].peaks[p].frequency_Hz))
          entries_.push_back({records[r].peaks[p].frequency_Hz, r, p});
    }
    std::sort(entries_.begin(), entries_.end(),
              [](const Entry& a, const Entry& b) { return a.f_Hz < b.f_Hz; });
    at_.assign(offset_.back(), kNone);
    n_ = entries_.size();
    tree_.assign(2 * n_, Summary{});
    for (std::size_t i = 0; i < n_; ++i) {
      const Entry& e = entries_[i];
      at_[offset_[e.r] + e.p] = i;
      const double ratio = records[e.r].load_N / records[e.r].speed_m_s;
      tree_[n_ + i] = std::isnan(ratio) ? Summary{1} : Summary{1, ratio, ratio};
    }
    for (std::size_t i = n_; i-- > 1;) tree_[i] = Join(tree_[2 * i], tree_[2 * i + 1]);
  }
  // The window [first, last) of the peaks with |f - f0| <= tol (the test the labels use).
  std::pair<std::size_t, std::size_t> Window(double f0, double tol) const {
    const auto b = entries_.begin(), e = entries_.end();
    const auto lo = std::partition_point(
        b, e, [&](const Entry& x) { return x.f_Hz < f0 && std::abs(x.f_Hz - f0) > tol; });
    const auto hi = std::partition_point(
        lo, e, [&](const Entry& x) { return x.f_Hz <= f0 || std::abs(x.f_Hz - f0) <= tol; });
    return {static_cast<std::size_t>(lo - b), static_cast<std::size_t>(hi - b)};
  }
  Summary Query(std::size_t first, std::size_t last) const {
    Summary s;
    for (first += n_, last += n_; first < last; first /= 2, last /= 2) {
      if (first & 1) s = Join(s, tree_[first++]);
      if (last & 1) s = Join(s, tree_[--last]);
    }
    return s;
  }
  const Entry& operator[](std::size_t i) const { return entries_[i]; }
  // Peak p of record r is no longer unknown.
  void Remove(std::size_t r, std::size_t p) {
    std::size_t i = at_[offset_[r] + p];
    if (i == kNone) return;
    for (tree_[i += n_] = Summary{}; i > 1; i /= 2) tree_[i / 2] = Join(tree_[i], tree_[i ^ 1]);
  }

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

 private:
  static Summary Join(const Summary& a, const Summary& b) {
    return {a.count + b.count, std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
  }
  std::vector<Entry> entries_;
  std::vector<std::size_t> offset_, at_;  // record r's peak p is entries_[at_[offset_[r] + p]]
  std::size_t n_ = 0;
  std::vector<Summary> tree_;  // tree_[n_ + i]: entry i; tree_[k]: Join of 2k and 2k + 1
};

struct Ref {
  std::size_t r, p;
};

// The line seed s would make: s, then per other recording with an unknown peak in the window
// [first, last) its nearest to f0 (the lowest index when equally near), in recording order.
// `best` (one kNone per recording) is scratch, left as it was found.
std::vector<Ref> NearestPerRecord(const std::vector<RecordResult>& records,
                                  const UnknownPeaks& index, std::size_t first, std::size_t last,
                                  const Ref& s, std::vector<std::size_t>& best) {
  const double f0 = records[s.r].peaks[s.p].frequency_Hz;
  std::vector<std::size_t> touched;
  for (std::size_t i = first; i < last; ++i) {
    const auto& e = index[i];
    if (e.r == s.r || records[e.r].peaks[e.p].label != "unknown") continue;
    std::size_t& b = best[e.r];
    if (b == UnknownPeaks::kNone) {
      touched.push_back(e.r);
      b = e.p;
      continue;
    }
    const double d = std::abs(e.f_Hz - f0), db = std::abs(records[e.r].peaks[b].frequency_Hz - f0);
    if (d < db || (d == db && e.p < b)) b = e.p;
  }
  std::sort(touched.begin(), touched.end());
  std::vector<Ref> match{s};
  for (std::size_t r : touched) match.push_back({r, best[r]}), best[r] = UnknownPeaks::kNone;
  return match;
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
  std::vector<Ref> seeds;
  std::size_t steady = 0;
  for (std::size_t r = 0; r < records.size(); ++r) {
    if (records[r].mode != signal::kModeSteady) continue;
    ++steady;
    for (std::size_t p = 0; p < records[r].peaks.size(); ++p)
      if (records[r].peaks[p].label == "unknown" && std::isfinite(records[r].peaks[p].frequency_Hz))
        seeds.push_back({r, p});
  }
  std::stable_sort(seeds.begin(), seeds.end(), [&](const Ref& a, const Ref& b) {
    return records[a.r].peaks[a.p].amplitude > records[b.r].peaks[b.p].amplitude;
  });
  UnknownPeaks index(records);
  std::vector<std::size_t> best(records.size(), UnknownPeaks::kNone);
  auto enough = [&](std::size_t n) { return n >= kStructuralMinRecords && 2 * n >= steady; };
  for (const Ref& s : seeds) {
    const auto& seed = records[s.r].peaks[s.p];
    if (seed.label != "unknown") continue;  // taken by an earlier line
    const double f0 = seed.frequency_Hz, tol = kStructuralTolerance * f0;
    const auto [first, last] = index.Window(f0, tol);
    // The window's recordings are the line's: at most `count` of them, their F / v_s span exact.
    const UnknownPeaks::Summary in = index.Query(first, last);
    if (!enough(in.count)) continue;
    const double lo = in.lo, hi = std::max(0.0, in.hi);
    if (!(hi >= kStructuralMinSpan * lo)) continue;
    const std::vector<Ref> match = NearestPerRecord(records, index, first, last, s, best);
    if (!enough(match.size())) continue;
    StructuralLine line;
    double sum = 0, s2 = 0, max_sigma = 0;
    for (const Ref& m : match) sum += records[m.r].peaks[m.p].frequency_Hz;
    line.frequency_Hz = sum / static_cast<double>(match.size());
    for (const Ref& m : match) {
      const auto& q = records[m.r].peaks[m.p];
      s2 += (q.frequency_Hz - line.frequency_Hz) * (q.frequency_Hz - line.frequency_Hz);
      max_sigma = std::max(max_sigma, q.frequency_sigma_Hz);
      records[m.r].peaks[m.p].label = kStructural;
      index.Remove(m.r, m.p);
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
