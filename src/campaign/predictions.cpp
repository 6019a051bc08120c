#include "campaign/predictions.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <unordered_map>

#include "common/errors.h"
#include "common/format.h"
#include "common/json_optional.h"
#include "common/parallel.h"
#include "fit/frequency_model.h"
#include "signal/record_peaks.h"
#include "sim/engine.h"
#include "sim/phases.h"
#include "sim/scene_values.h"
#include "study/rough_ensemble.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;

// Mean of the main x-peak frequency over sawtooth phases: the simulator's counterpart of a
// measured record (chaotic runs: averaged over phases, physics notes).
struct SimPrediction {
  std::optional<double> f_Hz, sigma_Hz;
  std::string message;
  int failed_phases = 0;
};

nlohmann::json SimToJson(const SimPrediction& p) {
  return {{"f_Hz", JsonOrNull(p.f_Hz)},
          {"sigma_Hz", JsonOrNull(p.sigma_Hz)},
          {"message", p.message},
          {"failed_phases", p.failed_phases}};
}
SimPrediction SimPredictionFromJson(const nlohmann::json& j) {
  return {OptionalNumber(j, "f_Hz"), OptionalNumber(j, "sigma_Hz"), j.at("message"),
          j.at("failed_phases")};
}

// Sec. 4.3's two-contact sawtooth at (F, v_s) with eps and xi: the campaign's slider and
// simulate settings (a width the manifest omits keeps the scene's: w does not enter the
// frequencies, Eq. (28)); only x is written.
sim::Scene SawtoothScene(const Campaign& c, double load_N, double speed_m_s, double eps,
                         double xi_deg, double kr) {
  const auto& S = c.simulate;
  const sim::SceneValues v{.body_kind = sim::BodyKind::kSlider,
                           .mass_kg = *c.slider.mass_kg,
                           .width_m = c.slider.width_m,
                           .kl = *c.slider.kl,
                           .contacts_kind = sim::ContactsKind::kPair,
                           .kr = kr,
                           .surface_kind = sim::SurfaceKind::kSawtooth,
                           .xi_rad = model::DegToRad(xi_deg),
                           .tooth_height_m = S.tooth_height_m,
                           .load_N = load_N,
                           .speed_m_s = speed_m_s,
                           .eps = eps,
                           .eps_T = S.restitution_tangential,
                           .friction = S.friction,
                           .duration_s = S.duration_s,
                           .sample_rate_Hz = S.sample_rate_Hz,
                           .channels = std::vector<std::string>{"x"},
                           .impacts = false};
  return sim::WithValues(sim::Scene{}, v, "the values of " + c.manifest);
}

// `clip_m`: the recording's gauge range; the simulated x is measured like the record (zero at
// its mean, clipped to +-clip_m), so that clipping shifts both spectra alike.
SimPrediction Simulate(const Campaign& c, double load_N, double speed_m_s, double eps,
                       double xi_deg, double kr, std::optional<double> clip_m) {
  SimPrediction out;
  const auto& S = c.simulate;
  const sim::Scene s = SawtoothScene(c, load_N, speed_m_s, eps, xi_deg, kr);
  // The record analysis with no spindle and no scatter stage: the main peak of each run.
  signal::RecordPeakOptions po;
  po.peaks = signal::SpectralPeakOptions{};
  po.peaks.band.lo_Hz = c.analysis.band_lo_Hz;
  po.peaks.band.hi_Hz = std::min(c.analysis.band_hi_Hz, 0.5 * S.sample_rate_Hz);
  po.label_spindle = false;
  po.peaks.scatter_segments = 0;  // the spread over runs is the sigma
  std::vector<double> f;
  // A chaotic run may leave the bouncing regime (tip over) at one phase: that phase is left out,
  // and said so; only when every phase fails is there no prediction.
  sim::PhaseOptions phases;
  phases.phases = S.phases;
  phases.failed = sim::FailedPhase::kSkip;
  const sim::PhasesSummary ran = sim::RunPhases(s, phases, [&](const sim::PhaseRun& run) {
    std::vector<double> x = run.result.series.channels.at("x");
    if (clip_m && !x.empty()) {
      double mean = 0;
      for (double v : x) mean += v;
      mean /= static_cast<double>(x.size());
      for (double& v : x) v = std::clamp(v - mean, -*clip_m, *clip_m);
    }
    const auto pk = signal::AnalysePeaks(x, S.sample_rate_Hz, 0.0, {}, po);
    if (pk.main_peak) f.push_back(pk.main_peak->frequency_Hz);
  });
  out.message = ran.skip_message;
  out.failed_phases = ran.skipped;
  if (f.empty()) {
    if (out.message.empty()) out.message = "no peak in the band in any simulated run";
    return out;
  }
  double mean = 0;
  for (double v : f) mean += v;
  mean /= static_cast<double>(f.size());
  double s2 = 0;
  for (double v : f) s2 += (v - mean) * (v - mean);
  out.f_Hz = mean;
  out.sigma_Hz =
      f.size() > 1 ? std::sqrt(s2 / (f.size() - 1.0) / static_cast<double>(f.size())) : 0.0;
  return out;
}

// One round of simulator predictions at every point with (eps, xi), cached by everything the
// runs depend on (exact doubles); the rough-ensemble settings do not change the sawtooth runs.
std::vector<SimPrediction> SimulatorRound(const CampaignResult& R, double eps, double xi_deg,
                                          double kr, const ResultCache& cache,
                                          std::atomic<std::size_t>& reused) {
  const Campaign& c = R.campaign;
  nlohmann::json sim_settings = c.json.value("simulate", nlohmann::json::object());
  sim_settings.erase("rough");
  std::vector<SimPrediction> preds(R.points.size());
  ParallelFor(R.points.size(), ThreadCount(c.analysis.threads), [&](std::size_t i) {
    const auto& op = R.points[i];
    const auto clip = R.records[op.record].gauge_range_m;
    const nlohmann::json key = {{"version", kCacheVersion},
                                {"F", op.load_N},
                                {"v", op.speed_m_s},
                                {"eps", eps},
                                {"xi", xi_deg},
                                {"kr", kr},
                                {"slider", c.json["slider"]},
                                {"clip_m", JsonOrNull(clip)},
                                {"simulate", sim_settings},
                                {"analysis", c.json.value("analysis", nlohmann::json::object())}};
    bool hit = false;
    preds[i] = cache.Get<SimPrediction>(
        ResultCache::SettingsEntry("sim-", key),
        [&] {
          try {
            return Simulate(c, op.load_N, op.speed_m_s, eps, xi_deg, kr, clip);
          } catch (const Error& err) {
            SimPrediction failed;
            failed.message = err.what();
            return failed;
          }
        },
        SimToJson, SimPredictionFromJson, &hit);
    if (hit) ++reused;
  });
  return preds;
}

// The series divided by the simulator's departure from the closed form at the current fit
// (c_i = f_sim_i / f_closed_i; sigma_i / c_i plus the simulator's own phase scatter); points
// without a simulated peak are left out and counted in *dropped.
std::vector<fit::Series> CorrectedSeries(const CampaignResult& R,
                                         const std::vector<SimPrediction>& preds,
                                         const fit::FitResult& cur, const FittedParameters& p,
                                         std::size_t* dropped) {
  const Campaign& c = R.campaign;
  std::vector<fit::Series> cs = R.series;
  *dropped = 0;
  std::unordered_map<std::string, const OperatingPointResult*> by_file;  // the last of a name
  for (const auto& q : R.points) by_file[q.file] = &q;
  for (auto& se : cs) {
    std::vector<fit::SeriesPoint> kept;
    for (auto pt : se.points) {
      const SimPrediction& sp = preds[by_file.at(pt.record)->record];
      if (!sp.f_Hz) {  // no simulated peak here: the point is left out of the corrected fit
        ++*dropped;
        continue;
      }
      const double fc =
          fit::FrequencyFromKappa(cur.model, pt.load_N, pt.speed_m_s, *c.slider.mass_kg,
                                  *c.slider.kl, p.kr, cur.kappa.value, p.scale);
      const double ci = *sp.f_Hz / fc;
      const double rel_sim = sp.sigma_Hz.value_or(0) / *sp.f_Hz;
      pt.frequency_Hz /= ci;
      pt.frequency_sigma_Hz = std::hypot(pt.frequency_sigma_Hz / ci, rel_sim * pt.frequency_Hz);
      kept.push_back(pt);
    }
    se.points = kept;
  }
  std::erase_if(cs, [](const fit::Series& x) { return x.points.empty(); });
  return cs;
}

// Rough-surface ensemble at one operating point (Campaign::simulate.rough, manifest.h): the
// scene's profiles and numerics with the campaign's slider, operating point and fitted eps, xi.
struct RoughPrediction {
  std::optional<double> f_Hz, sigma_Hz, worn_Hz, worn_sigma_Hz;
  std::string message;  // why there is no prediction
  long impacts = 0;
  double wall_s = 0;
};

nlohmann::json RoughToJson(const RoughPrediction& rp) {
  return {{"f_Hz", JsonOrNull(rp.f_Hz)},
          {"sigma_Hz", JsonOrNull(rp.sigma_Hz)},
          {"worn_Hz", JsonOrNull(rp.worn_Hz)},
          {"worn_sigma_Hz", JsonOrNull(rp.worn_sigma_Hz)},
          {"message", rp.message},
          {"impacts", rp.impacts},
          {"wall_s", rp.wall_s}};
}
RoughPrediction RoughPredictionFromJson(const nlohmann::json& j) {
  return {OptionalNumber(j, "f_Hz"),
          OptionalNumber(j, "sigma_Hz"),
          OptionalNumber(j, "worn_Hz"),
          OptionalNumber(j, "worn_sigma_Hz"),
          j.at("message"),
          j.at("impacts"),
          j.at("wall_s")};
}

// The values the campaign sets on the rough scene at (F, v_s) with eps, xi (manifest.h,
// CampaignRoughEnsemble): its slider, the operating point, simulate's friction, restitution,
// duration and output rate.
sim::SceneValues RoughValues(const Campaign& c, const sim::Scene& base, double load_N,
                             double speed_m_s, double eps, double xi_deg) {
  const auto& S = c.simulate;
  sim::SceneValues v{.body_kind = sim::BodyKind::kSlider,
                     .mass_kg = *c.slider.mass_kg,
                     .width_m = c.slider.width_m,
                     .kl = *c.slider.kl,
                     .kr = *c.slider.kr,
                     .xi_rad = model::DegToRad(xi_deg),
                     .load_N = load_N,
                     .speed_m_s = speed_m_s,
                     .eps = eps,
                     .eps_T = S.restitution_tangential,
                     .friction = S.friction,
                     .duration_s = S.rough->duration_s.value_or(S.duration_s),
                     .sample_rate_Hz = S.sample_rate_Hz,
                     .channels = std::vector<std::string>{"xdot", "phidot"},
                     .impacts = false};
  // The contact face spans the slider's width: a generated profile is laid over it.
  const auto& cp = base.contacts.profile;
  if (c.slider.width_m && cp.generator != sim::ProfileSource::kFile && cp.points > 1)
    v.slider_profile_spacing_m = *c.slider.width_m / (cp.points - 1);
  return v;
}

RoughPrediction SimulateRough(const Campaign& c, const sim::Scene& scene) {
  const auto& R = *c.simulate.rough;
  RoughPrediction out;
  study::RoughEnsembleOptions eo;
  eo.realisations = R.realisations;
  eo.wear_cycles = R.wear_cycles;
  eo.threads = c.analysis.threads;
  eo.band_lo_Hz = c.analysis.band_lo_Hz;
  eo.band_hi_Hz = std::min(c.analysis.band_hi_Hz, 0.5 * c.simulate.sample_rate_Hz);
  eo.smooth_Hz = R.smooth_Hz;
  eo.history = false;
  const study::RoughEnsembleResult r = study::RunRoughEnsemble(scene, eo);
  out.impacts = r.impacts;
  out.wall_s = r.wall_s;
  // sigma: the bootstrap standard error of the mean spectrum's maximum (RoughEnsembleOptions::
  // bootstrap); with one realisation there is no spread to read (0, said in the schema).
  auto take = [&](const study::ShapeSpectra& sp, std::optional<double>& f,
                  std::optional<double>& sg) {
    if (!sp.xdot_peak) return;
    f = sp.xdot_peak->frequency_Hz;
    sg = sp.xdot_peak_sigma_Hz;
  };
  take(r.initial, out.f_Hz, out.sigma_Hz);
  if (R.wear_cycles > 0) take(r.worn, out.worn_Hz, out.worn_sigma_Hz);
  if (!out.f_Hz) out.message = "no |Xdot| maximum in the analysis band";
  return out;
}

// One point's ensemble, cached by everything the runs depend on: the resolved scene, the bytes
// of any profile files it reads, the ensemble and band settings. *reused: from the cache.
RoughPrediction RoughAt(const Campaign& c, const sim::Scene& base, const OperatingPointResult& op,
                        double eps, double xi_deg, const ResultCache& cache, bool* reused) {
  const auto& RE = *c.simulate.rough;
  *reused = false;
  try {
    const sim::Scene scene =
        sim::WithValues(base, RoughValues(c, base, op.load_N, op.speed_m_s, eps, xi_deg),
                        "the values of " + c.manifest + " at " + op.file);
    nlohmann::json key = {{"version", kCacheVersion},
                          {"rough_version", 2},
                          {"scene", sim::SceneToJson(scene)},
                          {"realisations", RE.realisations},
                          {"wear_cycles", RE.wear_cycles},
                          {"smooth_Hz", RE.smooth_Hz},
                          {"band", {c.analysis.band_lo_Hz, c.analysis.band_hi_Hz}}};
    for (const auto* ps : {&scene.contacts.profile, &scene.surface.profile})
      if (ps->file && fs::is_regular_file(*ps->file))
        key["files"].push_back(Hex(HashFile(*ps->file)));
    return cache.Get<RoughPrediction>(
        ResultCache::SettingsEntry("rough-", key),
        [&] {
          try {
            return SimulateRough(c, scene);
          } catch (const RunFailed& err) {  // a regime other than bouncing: reported, cached
            RoughPrediction failed;
            failed.message = err.what();
            return failed;
          }
        },
        RoughToJson, RoughPredictionFromJson, reused);
  } catch (const ConfigError& err) {  // the campaign's values do not fit the scene
    RoughPrediction failed;
    failed.message = err.what();
    return failed;
  }
}

}  // namespace

FittedParameters ReadFit(const Campaign& c, const fit::FitResult& fit) {
  FittedParameters p;
  p.kr = *c.slider.kr;
  auto known = [](const fit::ParameterEstimate& q) {
    return q.role == fit::ParameterEstimate::Role::kFixed || q.identifiable;
  };
  if (const auto* q = fit.Estimate(fit::Parameter::kEps)) p.eps = q->value, p.eps_known = known(*q);
  if (const auto* q = fit.Estimate(fit::Parameter::kXiDeg))
    p.xi_deg = q->value, p.xi_known = known(*q);
  if (const auto* q = fit.Estimate(fit::Parameter::kKr)) p.kr = q->value;
  if (const auto* q = fit.Estimate(fit::Parameter::kScale)) p.scale = q->value;
  return p;
}

void PredictClosedForm(const Campaign& c, const fit::FitResult& fit, const FittedParameters& p,
                       std::vector<OperatingPointResult>& points) {
  for (auto& op : points) {
    if (fit.kappa.available)
      op.predicted_closed_form_Hz =
          fit::FrequencyFromKappa(fit.model, op.load_N, op.speed_m_s, *c.slider.mass_kg,
                                  *c.slider.kl, p.kr, fit.kappa.value, p.scale);
    if (op.main_peak_Hz && op.predicted_closed_form_Hz)
      op.residual_Hz = *op.main_peak_Hz - *op.predicted_closed_form_Hz;
  }
}

void PredictWithSimulator(CampaignResult& R, const FittedParameters& p, const ResultCache& cache,
                          std::size_t* reused) {
  const Campaign& c = R.campaign;
  std::atomic<std::size_t> hits{0};
  std::vector<SimPrediction> preds = SimulatorRound(R, p.eps, p.xi_deg, p.kr, cache, hits);
  const std::size_t n_free = FreeParameters(c.fit);
  const fit::FitResult* cur = &*R.fit;
  for (int it = 0; it < c.simulate.corrected_iterations; ++it) {
    std::size_t dropped = 0;
    const std::vector<fit::Series> cs = CorrectedSeries(R, preds, *cur, p, &dropped);
    R.corrected_dropped = dropped;
    std::size_t left = 0;
    for (const auto& se : cs) left += se.points.size();
    if (left < std::max<std::size_t>(2, n_free + 1)) {
      R.warnings.push_back("simulator-corrected fit not made: the simulator gave a peak at only " +
                           std::to_string(left) + " fitted point(s)");
      break;
    }
    fit::FitResult fr = fit::Fit(cs, c.fit);
    if (!fr.ok()) {
      R.warnings.push_back("simulator-corrected fit failed: " + fr.message);
      break;
    }
    const double k_old = cur->kappa.value;
    R.fit_corrected = std::move(fr);
    R.corrected_iterations = it + 1;
    cur = &*R.fit_corrected;
    double e = R.sim_eps, x = R.sim_xi_deg;
    if (const auto* q = cur->Estimate(fit::Parameter::kEps)) e = q->value;
    if (const auto* q = cur->Estimate(fit::Parameter::kXiDeg)) x = q->value;
    preds = SimulatorRound(R, e, x, p.kr, cache, hits);
    R.sim_eps = e, R.sim_xi_deg = x;
    if (std::abs(cur->kappa.value / k_old - 1) < 1e-3) break;
  }
  for (std::size_t i = 0; i < preds.size(); ++i) {
    R.points[i].predicted_sim_Hz = preds[i].f_Hz;
    if (!preds[i].f_Hz)
      R.warnings.push_back(
          "simulator at " + R.points[i].file + " (F = " + FormatNumber(R.points[i].load_N) +
          " N, v_s = " + FormatNumber(R.points[i].speed_m_s) + " m/s): " + preds[i].message);
  }
  if (R.corrected_dropped > 0)
    R.warnings.push_back("simulator-corrected fit: " + std::to_string(R.corrected_dropped) +
                         " point(s) left out (no simulated peak there)");
  *reused = hits.load();
}

void PredictWithRoughEnsembles(CampaignResult& R, const ResultCache& cache,
                               const ProgressReporter& progress) {
  const Campaign& c = R.campaign;
  const auto& RE = *c.simulate.rough;
  // Points one after the other: each ensemble runs its realisations on the analysis threads.
  const sim::Scene base = sim::SceneFromJson(RE.scene_json, RE.scene);
  for (std::size_t i = 0; i < R.points.size(); ++i) {
    auto& op = R.points[i];
    bool reused = false;
    const RoughPrediction rp = RoughAt(c, base, op, R.sim_eps, R.sim_xi_deg, cache, &reused);
    ++R.rough_run;
    if (reused) ++R.rough_reused;
    R.rough_impacts += rp.impacts;
    op.predicted_rough_Hz = rp.f_Hz;
    op.predicted_rough_sigma_Hz = rp.sigma_Hz;
    op.predicted_rough_worn_Hz = rp.worn_Hz;
    op.predicted_rough_worn_sigma_Hz = rp.worn_sigma_Hz;
    if (!rp.f_Hz) {
      ++R.rough_failed;
      R.warnings.push_back("rough-surface ensemble at " + op.file +
                           " (F = " + FormatNumber(op.load_N) +
                           " N, v_s = " + FormatNumber(op.speed_m_s) + " m/s): " + rp.message);
    }
    progress.Note("rough-surface ensemble " + std::to_string(i + 1) + "/" +
                  std::to_string(R.points.size()) + " (" + op.file + "): " +
                  (rp.f_Hz ? FormatNumber(*rp.f_Hz, 5) + " Hz" : std::string("no prediction")) +
                  (reused ? " (cache)" : ""));
  }
}

}  // namespace roughvib::campaign
