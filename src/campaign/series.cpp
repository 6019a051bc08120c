#include "campaign/series.h"

#include <algorithm>
#include <map>

#include "common/format.h"

namespace roughvib::campaign {

namespace {

// The most common value of key(r) over the steady recordings with a main peak that pass `use`.
template <typename Key, typename Use>
double MostCommon(const std::vector<RecordResult>& records, Key key, Use use) {
  std::map<double, int> count;
  for (const auto& r : records)
    if (r.mode == signal::kModeSteady && r.main_peak && use(r)) count[key(r)]++;
  double value = 0;
  int best = 0;
  for (const auto& [v, n] : count)
    if (n > best) best = n, value = v;
  return value;
}

}  // namespace

std::size_t FreeParameters(const fit::FitOptions& fit) {
  return fit.free.size() + fit.priors.size();
}

CampaignSeries BuildSeries(const Campaign& c, const std::vector<RecordResult>& records) {
  CampaignSeries out;
  const double v_ref = MostCommon(
      records, [](const RecordResult& r) { return r.speed_m_s; },
      [](const RecordResult&) { return true; });
  const double F_ref = MostCommon(
      records, [](const RecordResult& r) { return r.load_N; },
      [&](const RecordResult& r) { return r.speed_m_s != v_ref; });
  fit::Series by_load, by_speed;
  by_load.name = "frequency vs load at " + FormatNumber(v_ref) + " m/s";
  by_speed.name = "frequency vs speed at " + FormatNumber(F_ref) + " N";
  for (fit::Series* s : {&by_load, &by_speed}) {
    s->surface = c.surface;
    s->source = c.manifest;
    s->slider = c.slider;
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    OperatingPointResult op;
    op.record = i, op.file = r.file, op.mode = r.mode;
    op.load_N = r.load_N, op.speed_m_s = r.speed_m_s;
    if (r.main_peak) {
      op.main_peak_Hz = r.main_peak->frequency_Hz;
      op.main_peak_sigma_Hz = r.main_peak->frequency_sigma_Hz;
    } else {
      out.no_peak.push_back(r.file + ": " + r.message);
    }
    if (r.mode == signal::kModeSteady && r.main_peak) {
      fit::SeriesPoint sp;
      sp.load_N = r.load_N;
      sp.speed_m_s = r.speed_m_s;
      sp.frequency_Hz = r.main_peak->frequency_Hz;
      sp.frequency_sigma_Hz = std::max(r.main_peak->frequency_sigma_Hz, 1e-9);
      sp.record = r.file;
      sp.location = c.manifest + ": " + r.file;
      fit::Series& s = r.speed_m_s == v_ref ? by_load : by_speed;
      op.series = s.name;
      s.points.push_back(sp);
    }
    out.points.push_back(op);
  }
  for (auto& s : {by_load, by_speed})
    if (!s.points.empty()) out.series.push_back(s);
  for (auto& s : out.series) fit::CompleteSlider(s, c.slider);
  return out;
}

std::optional<fit::FitResult> FitSeries(const Campaign& c, const std::vector<fit::Series>& series,
                                        FitStatus* status) {
  std::size_t n_points = 0;
  for (const auto& s : series) n_points += s.points.size();
  const std::size_t n_free = FreeParameters(c.fit);
  if (n_points == 0) {
    *status = FitStatus::NoPeaks();
    return std::nullopt;
  }
  if (n_points < std::max<std::size_t>(1, n_free)) {
    *status = FitStatus::TooFewPoints(n_points, n_free);
    return std::nullopt;
  }
  fit::FitResult r = fit::Fit(series, c.fit);
  *status = r.ok() ? FitStatus::Fitted() : FitStatus::Failed(r.message);
  return r;
}

}  // namespace roughvib::campaign
