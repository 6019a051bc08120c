#include "study/rough_ensemble.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/errors.h"
#include "common/parallel.h"
#include "signal/spectrum.h"
#include "sim/engine.h"
#include "sim/rough.h"
#include "sim/wear.h"

namespace roughvib::study {

namespace {

struct RunSpectra {
  std::vector<double> f, xdot, phidot;
};

struct RealisationOut {
  RealisationSummary summary;
  RunSpectra initial, worn;
  long impacts_initial = 0, impacts_worn = 0;
  long contacts_initial = 0, contacts_worn = 0;
  std::vector<WearCycle> history;
  nlohmann::json profiles;
};

// Full width at half maximum of the smoothed mean around frequency f0.
double HalfWidth(const signal::SpectrumAverageResult& a, double f0, double smooth_Hz) {
  const size_t n = a.frequency_Hz.size();
  if (n < 2) return 0;
  const double df = a.frequency_Hz[1] - a.frequency_Hz[0];
  const std::vector<double> sm = SmoothedMean(a, smooth_Hz);
  const size_t k0 = std::min(n - 1, static_cast<size_t>(std::lround(f0 / df)));
  const double h = 0.5 * sm[k0];
  size_t lo = k0, hi = k0;
  while (lo > 0 && sm[lo - 1] >= h) --lo;
  while (hi + 1 < n && sm[hi + 1] >= h) ++hi;
  return static_cast<double>(hi - lo + 1) * df;
}

ShapeSpectra Combine(const std::vector<RealisationOut>& outs, bool worn,
                     const RoughEnsembleOptions& o) {
  ShapeSpectra s;
  signal::SpectrumAverager ax, ap;
  std::vector<SpectrumMaximum> px, pp;
  for (const auto& r : outs) {
    const RunSpectra& sp = worn ? r.worn : r.initial;
    ax.Add(sp.f, sp.xdot);
    ap.Add(sp.f, sp.phidot);
    signal::SpectrumAverageResult one;
    one.frequency_Hz = sp.f;
    one.mean = sp.xdot;
    if (auto m = MaximumInBand(one, o.band_lo_Hz, o.band_hi_Hz, o.smooth_Hz)) px.push_back(*m);
    one.mean = sp.phidot;
    if (auto m = MaximumInBand(one, o.band_lo_Hz, o.band_hi_Hz, o.smooth_Hz)) pp.push_back(*m);
    s.impacts += worn ? r.impacts_worn : r.impacts_initial;
    s.max_concurrent_contacts =
        std::max(s.max_concurrent_contacts, worn ? r.contacts_worn : r.contacts_initial);
  }
  s.xdot = ax.Result();
  s.phidot = ap.Result();
  s.xdot_peak = MaximumInBand(s.xdot, o.band_lo_Hz, o.band_hi_Hz, o.smooth_Hz);
  s.phidot_peak = MaximumInBand(s.phidot, o.band_lo_Hz, o.band_hi_Hz, o.smooth_Hz);
  if (s.xdot_peak)
    s.phidot_local_peak_below_xdot = LargestLocalPeakInBand(
        s.phidot, o.band_lo_Hz, 0.9 * s.xdot_peak->frequency_Hz, o.smooth_Hz);
  if (s.xdot_peak) s.xdot_halfwidth_Hz = HalfWidth(s.xdot, s.xdot_peak->frequency_Hz, o.smooth_Hz);
  if (s.phidot_peak)
    s.phidot_halfwidth_Hz = HalfWidth(s.phidot, s.phidot_peak->frequency_Hz, o.smooth_Hz);
  auto stats = [](const std::vector<SpectrumMaximum>& v) {
    PeakStatistics p;
    if (v.empty()) return p;
    const double n = static_cast<double>(v.size());
    for (const auto& m : v) {
      p.mean_Hz += m.frequency_Hz;
      p.mean_amplitude += m.amplitude;
    }
    p.mean_Hz /= n;
    p.mean_amplitude /= n;
    if (v.size() > 1) {
      for (const auto& m : v) {
        p.std_Hz += (m.frequency_Hz - p.mean_Hz) * (m.frequency_Hz - p.mean_Hz);
        p.std_amplitude += (m.amplitude - p.mean_amplitude) * (m.amplitude - p.mean_amplitude);
      }
      p.std_Hz = std::sqrt(p.std_Hz / (n - 1));
      p.std_amplitude = std::sqrt(p.std_amplitude / (n - 1));
    }
    return p;
  };
  // Bootstrap: B resamples of the n realisations with replacement; each resample's mean spectrum
  // gives a maximum; their std is the standard error. A splitmix64 stream with a fixed seed keeps
  // it deterministic and independent of the standard library's distributions.
  if (outs.size() > 1 && o.bootstrap > 0) {
    std::uint64_t state = 0x243F6A8885A308D3ull;
    auto next = [&state] {
      std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      return z ^ (z >> 31);
    };
    const std::size_t n = outs.size();
    signal::SpectrumAverageResult mx, mp;
    mx.frequency_Hz = s.xdot.frequency_Hz;
    mp.frequency_Hz = s.phidot.frequency_Hz;
    std::vector<SpectrumMaximum> bx, bp;
    for (int b = 0; b < o.bootstrap; ++b) {
      // Sums, not means: the maximum's location does not depend on the factor 1/n.
      mx.mean.assign(mx.frequency_Hz.size(), 0.0);
      mp.mean.assign(mp.frequency_Hz.size(), 0.0);
      for (std::size_t k = 0; k < n; ++k) {
        const RunSpectra& r = worn ? outs[next() % n].worn : outs[next() % n].initial;  // one draw
        for (std::size_t i = 0; i < mx.mean.size() && i < r.xdot.size(); ++i)
          mx.mean[i] += r.xdot[i];
        for (std::size_t i = 0; i < mp.mean.size() && i < r.phidot.size(); ++i)
          mp.mean[i] += r.phidot[i];
      }
      if (auto m = MaximumInBand(mx, o.band_lo_Hz, o.band_hi_Hz, o.smooth_Hz)) bx.push_back(*m);
      if (auto m = MaximumInBand(mp, o.band_lo_Hz, o.band_hi_Hz, o.smooth_Hz)) bp.push_back(*m);
    }
    s.xdot_peak_sigma_Hz = stats(bx).std_Hz;
    s.phidot_peak_sigma_Hz = stats(bp).std_Hz;
  }
  s.xdot_stats = stats(px);
  s.phidot_stats = stats(pp);
  return s;
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

RealisationOut RunOne(const sim::Scene& base, int r, int cycles, bool history) {
  RealisationOut out;
  const double cpu0 = ThreadCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  sim::Scene s = base;
  s.output.impacts = false;
  s.output.channels = {"xdot", "phidot"};
  const std::uint64_t seed_s = sim::DeriveSeed(base.seed, static_cast<std::uint64_t>(r), 0);
  const std::uint64_t seed_c = sim::DeriveSeed(base.seed, static_cast<std::uint64_t>(r), 1);
  s.slider_profile = nullptr;
  s.counter_profile = nullptr;
  {
    // Realise this realisation's profiles (files are the same for every realisation).
    sim::Scene probe = s;
    probe.seed = base.seed;
    sim::ProfileSpec ps = s.contacts.profile, pc = s.surface.profile;
    s.slider_profile =
        ps.generator == sim::ProfileSource::kFile
            ? sim::RealiseProfiles(probe).slider
            : std::make_shared<const sim::Profile>(sim::GenerateFromSpec(ps, seed_s));
    s.counter_profile =
        pc.generator == sim::ProfileSource::kFile
            ? sim::RealiseProfiles(probe).counter
            : std::make_shared<const sim::Profile>(sim::GenerateFromSpec(pc, seed_c));
  }
  const double L =
      s.counter_profile->spacing_m * static_cast<double>(s.counter_profile->height_m.size());
  double phase = base.surface.phase_m;
  if (r > 0) {
    const std::uint64_t z = sim::DeriveSeed(base.seed, static_cast<std::uint64_t>(r), 2);
    phase += L * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }
  out.summary.index = r;
  out.summary.slider_seed = seed_s;
  out.summary.counter_seed = seed_c;
  out.summary.phase_m = phase;
  std::vector<double> h = s.slider_profile->height_m;
  const double d = s.slider_profile->spacing_m;
  const std::vector<double> h0 = h;
  out.summary.radius_initial_m = sim::FittedRadius(h, d);
  const double fs = s.output.sample_rate_Hz;
  bool steady_now = false;
  int steady_from = -1;
  for (int c = 0; c <= cycles; ++c) {
    if (c > 0) {
      auto p = std::make_shared<sim::Profile>(*s.slider_profile);
      p->height_m = h;
      p->origin = s.slider_profile->origin + " worn " + std::to_string(c);
      s.slider_profile = p;
    }
    s.surface.phase_m =
        std::fmod(phase + static_cast<double>(c) * base.speed_m_s * base.duration_s, L);
    const bool spectra = c == 0 || c == cycles;
    sim::SimulateOptions so;
    so.keep_series = spectra;
    so.point_energy = true;
    const sim::SimulationResult res = sim::Simulate(s, so);
    if (res.summary.regime != sim::Regime::kBouncing)
      throw RunFailed("realisation " + std::to_string(r) + ", cycle " + std::to_string(c) +
                      " (slider seed " + std::to_string(seed_s) + ", counter seed " +
                      std::to_string(seed_c) + "): regime " + sim::RegimeName(res.summary.regime) +
                      " (" + res.summary.message + ")");
    out.summary.impacts += res.summary.impacts;
    if (c == 0) out.profiles = res.summary.profiles;
    if (spectra) {
      RunSpectra& rs = c == 0 ? out.initial : out.worn;
      const auto sx = signal::ComputeAmplitudeSpectrum(res.series.channels.at("xdot"), fs);
      const auto sp = signal::ComputeAmplitudeSpectrum(res.series.channels.at("phidot"), fs);
      rs.f = sx.frequency_Hz;
      rs.xdot = sx.amplitude;
      rs.phidot = sp.amplitude;
      (c == 0 ? out.impacts_initial : out.impacts_worn) = res.summary.impacts;
      (c == 0 ? out.contacts_initial : out.contacts_worn) = res.summary.max_concurrent_contacts;
      if (c == 0 && cycles == 0) {
        out.worn = out.initial;
        out.impacts_worn = out.impacts_initial;
        out.contacts_worn = out.contacts_initial;
      }
    }
    WearCycle wc;
    wc.cycle = c;
    wc.impacts = res.summary.impacts;
    wc.energy_J = res.point_energy_J;
    if (c < cycles) {
      try {
        const sim::WearStep step =
            sim::ApplyRunInWear(h, res.point_energy_J, d, base.wear);  // Eq. (39)
        wc.detrended_rms_m = step.detrended_rms_m;
        steady_now = step.steady;
      } catch (const RunFailed& e) {
        throw RunFailed("realisation " + std::to_string(r) + ", cycle " + std::to_string(c) + ": " +
                        e.what());
      }
      if (steady_now && steady_from < 0) steady_from = c + 1;
      if (!steady_now) steady_from = -1;
    }
    wc.shape_m = h;
    wc.radius_m = sim::FittedRadius(h, d);
    if (history) out.history.push_back(std::move(wc));
  }
  if (cycles > 0 && steady_now) out.summary.steady_cycle = steady_from;
  out.summary.radius_worn_m = sim::FittedRadius(h, d);
  {
    const size_t n = h.size();
    double edge = 0, mid = 0;
    long ne = 0, nm = 0;
    for (size_t i = 0; i < n; ++i) {
      const double rec = h0[i] - h[i];
      if (i < n / 4 || i >= 3 * n / 4) {
        edge += rec;
        ++ne;
      } else {
        mid += rec;
        ++nm;
      }
    }
    out.summary.edge_to_middle_wear =
        (ne > 0 && nm > 0 && mid > 0)
            ? (edge / static_cast<double>(ne)) / (mid / static_cast<double>(nm))
            : 0.0;
  }
  out.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.summary.cpu_s = ThreadCpuSeconds() - cpu0;
  return out;
}

}  // namespace

RoughEnsembleResult RunRoughEnsemble(const sim::Scene& scene, const RoughEnsembleOptions& o) {
  if (!scene.rough())
    throw Error((scene.source.empty() ? std::string("scene") : scene.source) +
                ": ensemble needs a rough scene (contacts.kind \"profile\")");
  if (o.realisations < 1) throw Error("--realisations must be at least 1");
  scene.Validate();
  const auto t0 = std::chrono::steady_clock::now();
  const int cycles = o.wear_cycles.value_or(scene.wear.cycles);
  const int threads = std::min(ThreadCount(o.threads), o.realisations);
  std::vector<RealisationOut> outs(static_cast<size_t>(o.realisations));
  const ProgressReporter progress(o.progress, "ensemble");
  const std::string total = std::to_string(o.realisations);
  ParallelFor(
      outs.size(), threads,
      [&](std::size_t r) {
        outs[r] = RunOne(scene, static_cast<int>(r), cycles, o.history && r == 0);
      },
      [&](std::size_t k) {
        progress.Update(static_cast<double>(k), o.realisations,
                        std::to_string(k) + "/" + total + " realisations");
      });
  RoughEnsembleResult res;
  res.wear_cycles = cycles;
  res.threads = threads;
  res.initial = Combine(outs, false, o);
  res.worn = Combine(outs, true, o);
  for (auto& r : outs) {
    res.realisations.push_back(r.summary);
    res.impacts += r.summary.impacts;
    res.run_wall_s += r.summary.wall_s;
    res.cpu_s += r.summary.cpu_s;
    if (r.summary.steady_cycle) ++res.steady;
  }
  res.runs = static_cast<long>(o.realisations) * (cycles + 1);
  res.history = std::move(outs[0].history);
  res.profiles = outs[0].profiles;
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

nlohmann::json ToJson(const RoughEnsembleResult& r, bool full) {
  auto shape = [&](const ShapeSpectra& s) {
    nlohmann::json j;
    j["xdot_peak_Hz"] =
        s.xdot_peak ? nlohmann::json(s.xdot_peak->frequency_Hz) : nlohmann::json(nullptr);
    j["xdot_peak_m_s"] =
        s.xdot_peak ? nlohmann::json(s.xdot_peak->amplitude) : nlohmann::json(nullptr);
    j["phidot_peak_Hz"] =
        s.phidot_peak ? nlohmann::json(s.phidot_peak->frequency_Hz) : nlohmann::json(nullptr);
    j["phidot_peak_rad_s"] =
        s.phidot_peak ? nlohmann::json(s.phidot_peak->amplitude) : nlohmann::json(nullptr);
    // The two |Phidot| statistics (issue 15): phidot_peak_* is the global maximum of the smoothed
    // mean; phidot_local_peak_below_xdot_* the largest local peak below 0.9 x the |Xdot| peak.
    j["phidot_peak_statistic"] = "global maximum of the smoothed mean |Phidot| in the band";
    j["phidot_local_peak_below_xdot_Hz"] =
        s.phidot_local_peak_below_xdot
            ? nlohmann::json(s.phidot_local_peak_below_xdot->frequency_Hz)
            : nlohmann::json(nullptr);
    j["phidot_local_peak_below_xdot_rad_s"] =
        s.phidot_local_peak_below_xdot ? nlohmann::json(s.phidot_local_peak_below_xdot->amplitude)
                                       : nlohmann::json(nullptr);
    j["xdot_peak_sigma_Hz"] = s.xdot_peak_sigma_Hz;
    j["phidot_peak_sigma_Hz"] = s.phidot_peak_sigma_Hz;
    j["xdot_halfwidth_Hz"] = s.xdot_halfwidth_Hz;
    j["phidot_halfwidth_Hz"] = s.phidot_halfwidth_Hz;
    auto st = [](const PeakStatistics& p) {
      return nlohmann::json{{"mean_Hz", p.mean_Hz},
                            {"std_Hz", p.std_Hz},
                            {"mean_amplitude", p.mean_amplitude},
                            {"std_amplitude", p.std_amplitude}};
    };
    j["xdot_realisation_peaks"] = st(s.xdot_stats);
    j["phidot_realisation_peaks"] = st(s.phidot_stats);
    j["impacts"] = s.impacts;
    j["max_concurrent_contacts"] = s.max_concurrent_contacts;
    if (full) {
      j["frequency_Hz"] = s.xdot.frequency_Hz;
      j["xdot_mean_m_s"] = s.xdot.mean;
      j["xdot_std_m_s"] = s.xdot.std_dev;
      j["phidot_mean_rad_s"] = s.phidot.mean;
      j["phidot_std_rad_s"] = s.phidot.std_dev;
    }
    return j;
  };
  nlohmann::json j;
  j["initial"] = shape(r.initial);
  j["worn"] = shape(r.worn);
  j["wall_s"] = r.wall_s;
  j["run_wall_s"] = r.run_wall_s;
  j["cpu_s"] = r.cpu_s;
  j["realisations"] = static_cast<long>(r.realisations.size());
  j["wear_cycles"] = r.wear_cycles;
  j["threads"] = r.threads;
  j["runs"] = r.runs;
  j["impacts"] = r.impacts;
  j["impacts_per_s"] = r.wall_s > 0 ? static_cast<double>(r.impacts) / r.wall_s : 0.0;
  j["steady_realisations"] = r.steady;
  j["profiles"] = r.profiles;
  nlohmann::json rs = nlohmann::json::array();
  for (const auto& x : r.realisations)
    rs.push_back({{"index", x.index},
                  {"slider_seed", x.slider_seed},
                  {"counter_seed", x.counter_seed},
                  {"phase_m", x.phase_m},
                  {"impacts", x.impacts},
                  {"steady_cycle",
                   x.steady_cycle ? nlohmann::json(*x.steady_cycle) : nlohmann::json("not steady")},
                  {"radius_initial_m", x.radius_initial_m},
                  {"radius_worn_m", x.radius_worn_m},
                  {"edge_to_middle_wear", x.edge_to_middle_wear},
                  {"wall_s", x.wall_s}});
  j["realisation"] = rs;
  if (full) {
    nlohmann::json h = nlohmann::json::array();
    for (const auto& c : r.history)
      h.push_back({{"cycle", c.cycle},
                   {"impacts", c.impacts},
                   {"energy_J", c.energy_J},
                   {"shape_m", c.shape_m},
                   {"detrended_rms_m", c.detrended_rms_m},
                   {"radius_m", c.radius_m}});
    j["history"] = h;
  }
  return j;
}

}  // namespace roughvib::study
