#include "campaign/analysis.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "campaign/cache.h"
#include "campaign/checks.h"
#include "campaign/internal/steps.h"
#include "campaign/predictions.h"
#include "campaign/series.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/parallel.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Steps 1-2: every recording read and analysed (or taken from the cache), in parallel.
void AnalyseRecordings(CampaignResult& R, const ResultCache& cache, const CampaignImport& flags,
                       const ProgressReporter& progress) {
  const Campaign& c = R.campaign;
  const auto t0 = Clock::now();
  const nlohmann::json settings = {{"version", kCacheVersion},
                                   {"analysis", c.json.value("analysis", nlohmann::json::object())},
                                   {"surface", c.surface},
                                   {"slider", c.json["slider"]}};
  R.records.resize(c.recordings.size());
  ParallelFor(c.recordings.size(), ThreadCount(c.analysis.threads), [&](std::size_t i) {
    const auto& cr = c.recordings[i];
    nlohmann::json key = settings;
    key["entry"] = c.json["recordings"][i];
    // How the file is read is part of what its result depends on (absent when nothing is set,
    // so caches of manifests without `import` stay valid).
    if (const nlohmann::json im = ImportJson(EffectiveImport(c, cr, flags)); !im.empty())
      key["import"] = im;
    const std::string hash = ResultCache::RecordEntry(cr.path, key);
    bool reused = false;
    RecordResult r = cache.Get<RecordResult>(
        hash,
        [&] {
          RecordResult a = AnalyseRecording(c, cr, flags);
          a.hash = hash;
          return a;
        },
        [](const RecordResult& a) { return RecordFields().Write(a, output::kCache); },
        [&](const nlohmann::json& j) {
          return RecordFields().Read(j, output::kCache, "cache entry " + hash);
        },
        &reused);
    if (reused) {
      r.from_cache = true;
      r.path = cr.path;
      r.file = cr.file;
    } else {
      progress.Note(cr.file + ": " + std::to_string(r.samples) + " samples at " +
                    FormatNumber(r.sample_rate_Hz) + " Hz" +
                    (r.main_peak ? ", main peak " + FormatNumber(r.main_peak->frequency_Hz) + " Hz"
                                 : ", no main peak"));
    }
    R.records[i] = std::move(r);
  });
  for (const auto& r : R.records) (r.from_cache ? R.reused : R.analysed)++;
  R.stages.push_back({"import + spectra + peaks (" + std::to_string(R.analysed) + " analysed, " +
                          std::to_string(R.reused) + " from cache)",
                      Since(t0)});
  progress.Note(std::to_string(R.analysed) + " recording(s) analysed, " + std::to_string(R.reused) +
                " reused from the cache");
}

// Step 4: predictions from the closed form, the sawtooth simulator and the rough ensembles.
void Predict(CampaignResult& R, const ResultCache& cache, const ProgressReporter& progress) {
  const Campaign& c = R.campaign;
  auto t0 = Clock::now();
  const bool fitted = R.fit && R.fit->ok();
  FittedParameters p;
  p.kr = *c.slider.kr;
  if (fitted) {
    p = ReadFit(c, *R.fit);
    PredictClosedForm(c, *R.fit, p, R.points);
    WarnLinesOnOrders(R.points, R.records, R.warnings);
  }
  R.sim_eps = p.eps, R.sim_xi_deg = p.xi_deg;  // the simulators': the corrected fit's, once made
  R.stages.push_back({"closed-form predictions", Since(t0)});

  t0 = Clock::now();
  std::size_t sim_reused = 0;
  R.sim_status = !c.simulate.enabled           ? SimulatorStatus::kDisabled
                 : !fitted                     ? SimulatorStatus::kNoFit
                 : !p.eps_known || !p.xi_known ? SimulatorStatus::kNotIdentifiable
                                               : SimulatorStatus::kRan;
  if (R.sim_status == SimulatorStatus::kRan) PredictWithSimulator(R, p, cache, &sim_reused);
  if (!Message(R.sim_status).empty()) R.warnings.push_back(Message(R.sim_status));
  R.stages.push_back({"simulator predictions + simulator-corrected fit (" +
                          std::to_string(R.corrected_iterations + 1) + " rounds of " +
                          std::to_string(c.simulate.phases) + " phases x " +
                          FormatNumber(c.simulate.duration_s) + " s per point; " +
                          std::to_string(sim_reused) + " point runs from cache)",
                      Since(t0)});

  if (!c.simulate.rough) return;
  t0 = Clock::now();
  const auto& RE = *c.simulate.rough;
  R.rough_status = !fitted                       ? RoughStatus::kNoFit
                   : !p.eps_known || !p.xi_known ? RoughStatus::kNotIdentifiable
                                                 : RoughStatus::kRan;
  if (R.rough_status == RoughStatus::kRan) PredictWithRoughEnsembles(R, cache, progress);
  if (!Message(R.rough_status).empty()) R.warnings.push_back(Message(R.rough_status));
  R.stages.push_back({"rough-surface ensembles (" + std::to_string(RE.realisations) +
                          " realisations x (1 + " + std::to_string(RE.wear_cycles) +
                          " wear cycles) per point; " + std::to_string(R.rough_reused) +
                          " point(s) from cache)",
                      Since(t0)});
}

}  // namespace

namespace internal {

// Step 3: campaign-level labels, the series and their closed-form fit.
void FitFrequencySeries(CampaignResult& R) {
  const auto t0 = Clock::now();
  CheckRecordLengths(R.campaign, R.records, R.warnings);
  // Mains first: its lines are constant too and would otherwise be taken as structural.
  R.mains = LabelMains(R.campaign, R.records, R.warnings);
  R.structural_lines = LabelStructuralLines(R.campaign, R.records, R.warnings);
  CampaignSeries s = BuildSeries(R.campaign, R.records);
  R.points = std::move(s.points);
  R.series = std::move(s.series);
  R.no_peak = std::move(s.no_peak);
  R.law_checks = CheckRoughnessLaw(R.series);
  std::size_t judged = 0, follow = 0;
  for (const LawCheck& lc : R.law_checks) {
    if (!lc.judged) continue;
    ++judged;
    if (lc.follows) {
      ++follow;
    } else {
      R.warnings.push_back(lc.series + ": the main peaks " +
                           (lc.variable == "load" ? "fall with load" : "rise with speed") +
                           " (d ln f / d ln " + (lc.variable == "load" ? "F" : "v_s") + " = " +
                           FormatNumber(lc.slope, 3) +
                           "; Eq. (40): " + (lc.variable == "load" ? "+1" : "-1") +
                           "): they do not follow the roughness law");
    }
  }
  // Eq. (40) orders of magnitude from every line: a unit mistake, not fitted (checks.h).
  if (const PlausibilityResult pl = CheckPlausibility(R.campaign, R.records); pl.implausible) {
    R.fit_status = FitStatus::Implausible(pl.message);
    R.warnings.push_back(R.fit_status.message);
    R.stages.push_back({"series + fit", Since(t0)});
    return;
  }
  if (judged > 0 && follow == 0) {
    R.fit_status = FitStatus::NoLawFollowed();
    R.warnings.push_back(R.fit_status.message);
    R.stages.push_back({"series + fit", Since(t0)});
    return;
  }
  R.fit = FitSeries(R.campaign, R.series, &R.fit_status);
  if (!R.fit_status.message.empty()) R.warnings.push_back(R.fit_status.message);
  if (R.fit && R.fit->ok()) WarnFitAtBound(*R.fit, R.warnings);
  R.stages.push_back({"series + fit", Since(t0)});
}

// Warnings from the records and the fit, after the predictions' own.
void WarnAboutRecordsAndFit(CampaignResult& R) {
  for (const auto& r : R.records) {
    if (r.clipped)
      R.warnings.push_back(
          r.file +
          ": the gauge clipped (samples at the range limit); frequencies are still "
          "read from the spectrum, amplitudes are not reliable");
  }
  // A band reaching past a recording's Nyquist frequency was searched up to it only (record.cpp).
  const double band_hi = R.campaign.analysis.band_hi_Hz;
  std::string short_of;
  int n_short = 0;
  for (const auto& r : R.records)
    if (r.sample_rate_Hz > 0 && band_hi > 0.5 * r.sample_rate_Hz && n_short++ < 10)
      short_of += (short_of.empty() ? "" : ", ") + r.file + " " +
                  FormatNumber(0.5 * r.sample_rate_Hz) + " Hz";
  if (n_short > 0)
    R.warnings.push_back("analysis.band_hi_Hz = " + FormatNumber(band_hi) +
                         " Hz is above the Nyquist frequency of " + std::to_string(n_short) +
                         " recording(s) (" + short_of + (n_short > 10 ? ", ..." : "") +
                         "): each was searched up to its Nyquist frequency only");
  for (const auto& s : R.no_peak) R.warnings.push_back("no clear roughness-induced peak: " + s);
  if (R.fit) {
    if (!R.fit->identifiable) R.warnings.push_back("not identifiable: " + R.fit->identifiability);
    for (const auto& w : R.fit->warnings)
      R.warnings.push_back("closed-form fit (" + std::string(fit::ModelEquation(R.fit->model)) +
                           "): " + w);
  }
  if (R.fit_corrected)
    for (const auto& w : R.fit_corrected->warnings)
      R.warnings.push_back("simulator-corrected fit: " + w);
  const LeadingFit L = ChooseLeadingFit(R);
  if (L.fit && !L.passes)
    R.warnings.push_back("no fit passes its goodness-of-fit test: the " + FitTitle(L.which) +
                         " is shown first as the closest (" + L.why + ")");
  if (L.fit && L.other && L.passes && !L.other_passes)
    R.warnings.push_back("the " + FitTitle(L.other_which) + " is not used: " + L.why_not);
}

}  // namespace internal

std::optional<FrequencyLaw> LawOf(const fit::FitResult& f, std::optional<double> mass_kg) {
  if (f.pinned.empty() || !mass_kg || !(*mass_kg > 0)) return std::nullopt;
  const fit::DerivedEstimate& C = f.pinned.front().value;
  if (!C.available || !C.ci95.valid || !std::isfinite(C.value)) return std::nullopt;
  FrequencyLaw law;
  law.c = C.value, law.c_lo = C.ci95.lo, law.c_hi = C.ci95.hi;
  law.c_prime = C.value / *mass_kg, law.c_prime_lo = C.ci95.lo / *mass_kg,
  law.c_prime_hi = C.ci95.hi / *mass_kg;
  return law;
}

LeadingFit ChooseLeadingFit(const CampaignResult& R) {
  const fit::FitResult* F = R.fit && R.fit->ok() ? &*R.fit : nullptr;
  const fit::FitResult* C = R.fit_corrected && R.fit_corrected->ok() ? &*R.fit_corrected : nullptr;
  auto p = [](const fit::FitResult* f) { return f && f->p_value ? *f->p_value : -1.0; };
  auto passes = [&](const fit::FitResult* f) { return f && p(f) >= kFitPassP; };
  auto p_text = [&](const fit::FitResult* f) {
    return f->p_value ? "p = " + FormatNumber(*f->p_value, 3)
                      : std::string("no p-value (no degrees of freedom)");
  };
  LeadingFit L;
  auto set = [&](const fit::FitResult* lead, FitKind which, const fit::FitResult* other,
                 FitKind other_which) {
    L.fit = lead, L.which = which, L.passes = passes(lead);
    L.other = other, L.other_which = other_which, L.other_passes = passes(other);
  };
  using enum FitKind;
  if (passes(C)) {
    set(C, kSimCorrected, F, kClosedForm);
    L.why = "it passes its goodness-of-fit test (" + p_text(C) +
            ") and removes the closed form's departure from the simulated bounce";
    if (F)
      L.why_not = passes(F) ? "it passes too (" + p_text(F) +
                                  "), but Eq. (40) alone is biased against the simulated bounce"
                            : "it fails its goodness-of-fit test (" + p_text(F) + ")";
  } else if (passes(F)) {
    set(F, kClosedForm, C, kSimCorrected);
    L.why = "it passes its goodness-of-fit test (" + p_text(F) + ")";
    if (C)
      L.why_not = "it fails its goodness-of-fit test (" + p_text(C) +
                  "): it does not fit, so it is no correction of the closed-form fit";
  } else if (F || C) {
    const bool c_first = p(C) > p(F);
    set(c_first ? C : F, c_first ? kSimCorrected : kClosedForm, c_first ? F : C,
        c_first ? kClosedForm : kSimCorrected);
    L.why =
        "no fit passes its goodness-of-fit test; this one comes closest (" + p_text(L.fit) + ")";
    if (L.other) L.why_not = "it fails its goodness-of-fit test too (" + p_text(L.other) + ")";
  }
  return L;
}

std::string OutputFolder(const Campaign& campaign, const AnalyzeOptions& options) {
  return options.out_dir.empty() ? (fs::path(campaign.dir) / "analysis").string() : options.out_dir;
}

CampaignResult AnalyzeCampaign(const Campaign& campaign, const AnalyzeOptions& options) {
  CampaignResult R;
  R.started = Clock::now();
  R.campaign = campaign;
  R.warnings = campaign.warnings;  // the manifest's (a name cut, ...) first
  R.command = options.command;
  R.out_dir = OutputFolder(campaign, options);
  const ResultCache cache((fs::path(R.out_dir) / "cache").string(), options.use_cache);
  const ProgressReporter progress(options.progress, "analyze");
  AnalyseRecordings(R, cache, options.read_flags, progress);
  internal::FitFrequencySeries(R);
  Predict(R, cache, progress);
  internal::WarnAboutRecordsAndFit(R);
  return R;
}

}  // namespace roughvib::campaign
