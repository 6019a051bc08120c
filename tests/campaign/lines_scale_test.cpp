// The campaign-level steps made near-linear in the number of recordings (issue 34) give the labels
// the rules state, checked against direct transcriptions of the rules (every seed against every
// recording; every warning against every recording's names) on random campaigns built to hit the
// edges: equal frequencies and amplitudes (ties), several peaks of one recording in one window,
// recordings at one operating point, NaN and infinite F / v_s, run-up recordings, peaks that are
// not "unknown".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "campaign/lines.h"
#include "campaign/warnings.h"

namespace roughvib::campaign {
namespace {

// lines.h's structural rule, as stated: seeds by amplitude (largest first, ties in recording and
// peak order); a seed still unknown takes, in every other steady recording, its unknown peak
// nearest the seed within kStructuralTolerance (the first when equally near); a line needs
// kStructuralMinRecords recordings and half the steady ones, and F / v_s spanning
// kStructuralMinSpan. Returns the labels it gives and the lines' mean frequencies and files.
struct Reference {
  std::vector<std::vector<std::string>> labels;
  std::vector<std::pair<double, std::vector<std::string>>> lines;
};
Reference ReferenceStructural(std::vector<RecordResult> records) {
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
  Reference out;
  for (const Ref& s : seeds) {
    if (records[s.r].peaks[s.p].label != "unknown") continue;
    const double f0 = records[s.r].peaks[s.p].frequency_Hz, tol = kStructuralTolerance * f0;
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
    double sum = 0;
    std::vector<std::string> files;
    for (const Ref& m : match) {
      sum += records[m.r].peaks[m.p].frequency_Hz;
      records[m.r].peaks[m.p].label = "structural";
      files.push_back(records[m.r].file);
    }
    out.lines.push_back({sum / static_cast<double>(match.size()), files});
  }
  std::sort(out.lines.begin(), out.lines.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& r : records) {
    out.labels.emplace_back();
    for (const auto& p : r.peaks) out.labels.back().push_back(p.label);
  }
  return out;
}

// A random campaign: `n` recordings with peaks drawn from a few shared frequencies (so that lines
// form and windows hold several peaks of one recording) and a continuum, amplitudes from a small
// set (ties), operating points from a few (or one) F / v_s.
std::vector<RecordResult> RandomCampaign(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 1 + rng() % 30;
  const int points = 1 + static_cast<int>(rng() % 4);
  const double lines_Hz[] = {100.0, 100.3, 100.6, 250.0, 400.0, 401.0};
  std::vector<RecordResult> records(n);
  for (std::size_t i = 0; i < n; ++i) {
    RecordResult& r = records[i];
    r.file = "rec-" + std::to_string(i) + ".csv";
    r.mode = u(rng) < 0.1 ? "run-up" : signal::kModeSteady;
    const int k = static_cast<int>(rng() % points);
    r.load_N = 0.3 + 0.1 * k;
    r.speed_m_s = u(rng) < 0.03 ? 0.0 : 16.0;  // F / v_s infinite
    if (u(rng) < 0.03) r.load_N = NAN;         // F / v_s NaN
    const std::size_t peaks = rng() % 9;
    for (std::size_t p = 0; p < peaks; ++p) {
      RecordPeak q;
      const double x = u(rng);
      q.frequency_Hz = x < 0.7
                           ? lines_Hz[rng() % 6] * (1 + (u(rng) < 0.5 ? 0 : 0.006 * (u(rng) - 0.5)))
                           : 50 + 900 * u(rng);
      q.amplitude = static_cast<double>(rng() % 4);
      q.frequency_sigma_Hz = 0.01;
      q.label = u(rng) < 0.85 ? "unknown" : "order-1";
      r.peaks.push_back(q);
    }
  }
  return records;
}

TEST(StructuralLines, SameLabelsAsTheRuleOnRandomCampaigns) {
  std::mt19937_64 rng(34);
  Campaign c;
  c.analysis.band_lo_Hz = 20, c.analysis.band_hi_Hz = 2000;
  std::size_t with_lines = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<RecordResult> records = RandomCampaign(rng);
    const Reference want = ReferenceStructural(records);
    std::vector<std::string> warnings;
    const std::vector<StructuralLine> got = LabelStructuralLines(c, records, warnings);
    ASSERT_EQ(got.size(), want.lines.size()) << "trial " << trial;
    with_lines += !got.empty();
    for (std::size_t k = 0; k < got.size(); ++k) {
      // The same peaks summed in the same order: equal to the last bit.
      EXPECT_EQ(got[k].frequency_Hz, want.lines[k].first) << "trial " << trial;
      EXPECT_EQ(got[k].files, want.lines[k].second) << "trial " << trial;
    }
    for (std::size_t r = 0; r < records.size(); ++r)
      for (std::size_t p = 0; p < records[r].peaks.size(); ++p)
        ASSERT_EQ(records[r].peaks[p].label, want.labels[r][p])
            << "trial " << trial << " record " << r << " peak " << p;
  }
  // The random campaigns must exercise both outcomes, or the comparison says little.
  EXPECT_GT(with_lines, 200u);
  EXPECT_LT(with_lines, 1800u);
}

// warnings.h's naming rule, as stated: a campaign warning names a recording when one of its names
// (file, path, the path's file name) occurs at a word boundary: not preceded by a letter, digit,
// '_', '-', '/' or '.', not followed by a letter, digit, '_', '-', nor by '.' and one of those.
bool NamesByRule(const std::string& w, const RecordWarnings& r) {
  auto word = [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  };
  for (const std::string& name :
       {r.file, r.path, std::filesystem::path(r.path).filename().string()}) {
    if (name.empty()) continue;
    for (std::size_t at = w.find(name); at != std::string::npos; at = w.find(name, at + 1)) {
      const std::size_t end = at + name.size();
      const bool before_ok = at == 0 || (!word(w[at - 1]) && w[at - 1] != '/' && w[at - 1] != '.');
      const bool after_ok =
          end == w.size() ||
          (!word(w[end]) && !(w[end] == '.' && end + 1 < w.size() && word(w[end + 1])));
      if (before_ok && after_ok) return true;
    }
  }
  return false;
}

TEST(GroupWarnings, CampaignWarningsGoToTheOneRecordingTheyNameOnRandomCampaigns) {
  std::mt19937_64 rng(3434);
  const std::vector<std::string> stems = {"rec-1", "rec-12", "rec-1.csv", "a/rec-1", "b/rec-1"};
  const std::vector<std::string> around = {" ", ": ", "/", ".", ".csv", "x", "-", "_", "(", ")"};
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<RecordWarnings> records;
    const std::size_t n = 1 + rng() % 6;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string file = stems[rng() % stems.size()] + (rng() % 2 ? ".csv" : ".h5");
      if (std::any_of(records.begin(), records.end(),
                      [&](const RecordWarnings& r) { return r.file == file; }))
        continue;
      records.push_back({file, (rng() % 2 ? "/data/" : "data/") + file, {}});
    }
    std::vector<std::string> warnings;
    for (int k = 0; k < 8; ++k) {
      std::string w = "line " + std::string(1, static_cast<char>('a' + k));  // no number
      for (int piece = 0; piece < 3; ++piece) {
        const auto& r = records[rng() % records.size()];
        const std::string name = rng() % 3 == 0 ? r.path : r.file;
        w += around[rng() % around.size()] + name + around[rng() % around.size()];
      }
      warnings.push_back(w);
    }
    const std::vector<WarningGroup> groups = GroupWarnings(warnings, records);
    // Each warning, grouped alone (its words differ: "line a", "line b"), lands on the recording
    // the rule finds when it finds exactly one, else on none.
    ASSERT_EQ(groups.size(), warnings.size()) << "trial " << trial;
    for (std::size_t k = 0; k < warnings.size(); ++k) {
      std::vector<std::string> named;
      for (const auto& r : records)
        if (NamesByRule(warnings[k], r)) named.push_back(r.file);
      const std::vector<std::string> want = named.size() == 1 ? named : std::vector<std::string>{};
      EXPECT_EQ(groups[k].records, want) << "trial " << trial << ": " << warnings[k];
    }
  }
}

}  // namespace
}  // namespace roughvib::campaign
