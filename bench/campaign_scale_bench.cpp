// The campaign-level steps against the number of recordings (issue 34, item 5): N synthetic
// analysed recordings (no files imported) through the structural-line step alone and through the
// whole campaign-level chain (record lengths, mains, structural lines, series, the law's signs,
// plausibility, the closed-form fit, the last warnings and their grouping for the reader).
//   build/bin/campaign_scale_bench [N ...]     (default 1000 8000 20000)
// Prints one JSON object: per N the seconds of each step, the lines found and the warnings, and
// the growth exponent between successive N (d ln t / d ln N; 1 is linear, 2 quadratic).
//
// Each recording is what the record analysis leaves (campaign/record.h) for a bounce on a rig:
// ~20 peaks in 50-1000 Hz, "unknown" but the spindle orders, made of
//  - the roughness line at f = C F / v_s (Eq. (40)'s proportionality; C = 10 667 Hz m/(s N) puts
//    0.45 N at 16 m/s on 300 Hz, the shipped campaign's), the strongest peak but where a
//    structural mode beats it (1 recording in 10), which the structural step then reselects;
//  - three structural modes (212, 487, 731 Hz, +-0.05% scatter, in 90% of the recordings);
//  - mains at 50, 100 and 150 Hz (+-0.02%, in 80%);
//  - two spindle orders (labelled order-1, order-2, as the record analysis labels them);
//  - a forest of ~12 weak lines log-uniform in the band, as a bounce's spectrum has.
// Operating points: loads 0.25-0.7 N on 10 steps, speeds 10-20 m/s on 6 steps, a grid repeated
// (a long campaign revisits its points), so the series and the fit see real structure.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/internal/steps.h"
#include "campaign/lines.h"
#include "campaign/warnings.h"
#include "fit/spec.h"

using namespace roughvib;
using campaign::RecordPeak;
using campaign::RecordResult;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

campaign::Campaign BenchCampaign() {
  campaign::Campaign c;
  c.name = "scale bench";
  c.manifest = "bench/campaign.json";
  c.dir = "bench";
  c.slider.mass_kg = 2e-3, c.slider.width_m = 5e-3, c.slider.kl = 0.2, c.slider.kr = 0.25;
  c.analysis.band_lo_Hz = 40, c.analysis.band_hi_Hz = 1000;
  nlohmann::json fj = campaign::DefaultFitJson();
  fj["name"] = c.name;
  c.fit = fit::FitOptionsFromJson(fj, c.manifest + ": fit", c.dir);
  c.fit.slider = c.slider;
  return c;
}

std::vector<RecordResult> SyntheticRecords(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const double C = 300.0 * 16.0 / 0.45;  // Hz m/(s N)
  const double structural_Hz[] = {212.0, 487.0, 731.0}, mains_Hz[] = {50.0, 100.0, 150.0};
  std::vector<RecordResult> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    RecordResult& r = out[i];
    const double load = 0.25 + 0.05 * static_cast<double>(i % 10);
    const double speed = 10.0 + 2.0 * static_cast<double>((i / 10) % 6);
    char name[64];
    std::snprintf(name, sizeof name, "rec-%05zu-F%.2fN-v%.0fms.h5", i + 1, load, speed);
    r.file = name;
    r.path = "/data/rig/" + r.file;
    r.format = "hdf5", r.channel = "displacement", r.unit = "m", r.mode = signal::kModeSteady;
    r.samples = 50000, r.sample_rate_Hz = 5000, r.duration_s = 10;
    r.load_N = load, r.speed_m_s = speed, r.spindle_rpm = 1800;
    auto add = [&](double f, double amp, const std::string& label = "unknown", int order = 0) {
      RecordPeak p;
      p.frequency_Hz = f, p.frequency_sigma_Hz = 0.05, p.amplitude = amp, p.snr_dB = 20;
      p.width_Hz = 1.0, p.label = label, p.order = order;
      r.peaks.push_back(p);
    };
    const bool structural_wins = u(rng) < 0.1;
    for (double f : structural_Hz)
      if (u(rng) < 0.9) add(f * (1 + 5e-4 * g(rng)), structural_wins ? 20.0 : 3.0 + 3.0 * u(rng));
    for (double f : mains_Hz)
      if (u(rng) < 0.8) add(f * (1 + 2e-4 * g(rng)), 1.0 + u(rng));
    add(30.0, 2.0, "order-1", 1), add(60.0, 1.5, "order-2", 2);  // 1800 rpm
    add(C * load / speed * (1 + 2e-3 * g(rng)), 10.0);
    for (int k = 0; k < 12; ++k) add(50.0 * std::pow(20.0, u(rng)), 0.1 + 0.9 * u(rng));
    // The record rule's main peak: the strongest unknown peak in the band.
    std::size_t best = r.peaks.size();
    for (std::size_t p = 0; p < r.peaks.size(); ++p)
      if (r.peaks[p].label == "unknown" && r.peaks[p].frequency_Hz >= 40 &&
          (best == r.peaks.size() || r.peaks[p].amplitude > r.peaks[best].amplitude))
        best = p;
    r.main_peak = campaign::MainPeak{best, std::nullopt, r.peaks[best].frequency_Hz,
                                     r.peaks[best].frequency_sigma_Hz, 0.0};
  }
  return out;
}

nlohmann::json Run(std::size_t n) {
  const campaign::Campaign c = BenchCampaign();
  const std::vector<RecordResult> records = SyntheticRecords(n, 34);
  nlohmann::json j = {{"recordings", n}};
  {  // The structural-line step alone, on the records as the mains step leaves them.
    std::vector<RecordResult> rs = records;
    std::vector<std::string> w;
    campaign::LabelMains(c, rs, w);
    const double t0 = Now();
    const auto lines = campaign::LabelStructuralLines(c, rs, w);
    j["structural_s"] = Now() - t0;
    std::vector<double> f;
    for (const auto& l : lines) f.push_back(l.frequency_Hz);
    j["structural_lines_Hz"] = f;
  }
  campaign::CampaignResult R;
  R.campaign = c;
  R.records = records;
  double t0 = Now();
  campaign::internal::FitFrequencySeries(R);
  j["labels_series_fit_s"] = Now() - t0;
  for (const auto& s : R.stages) j["stages"][s.stage] = s.seconds;
  t0 = Now();
  campaign::internal::WarnAboutRecordsAndFit(R);
  j["last_warnings_s"] = Now() - t0;
  t0 = Now();
  const std::vector<std::string> lines = campaign::CampaignWarningLines(R);
  j["grouped_warnings_s"] = Now() - t0;
  j["chain_s"] = j["labels_series_fit_s"].get<double>() + j["last_warnings_s"].get<double>() +
                 j["grouped_warnings_s"].get<double>();
  j["warnings"] = R.warnings.size();
  j["warning_lines"] = lines.size();
  j["fit_status"] = R.fit_status.message.empty() ? "fitted" : R.fit_status.message;
  j["mains_Hz"] = R.mains ? R.mains->base_Hz : 0.0;
  j["peak_rss_MiB"] = PeakRssMiB();
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::strtoul(argv[i], nullptr, 10));
  if (sizes.empty()) sizes = {1000, 8000, 20000};
  nlohmann::json out = {{"runs", nlohmann::json::array()}};
  for (std::size_t n : sizes) {
    out["runs"].push_back(Run(n));
    std::cerr << out["runs"].back().dump() << "\n";
  }
  // Growth between successive sizes: d ln t / d ln N.
  for (std::size_t k = 1; k < out["runs"].size(); ++k)
    for (const char* key : {"structural_s", "chain_s"}) {
      const auto& a = out["runs"][k - 1];
      const auto& b = out["runs"][k];
      const double ta = a[key], tb = b[key];
      const double na = a["recordings"], nb = b["recordings"];
      out["growth"][std::string(key)].push_back(
          {{"from", na}, {"to", nb}, {"exponent", std::log(tb / ta) / std::log(nb / na)}});
    }
  std::cout << out.dump(2) << "\n";
  return 0;
}
