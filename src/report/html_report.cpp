// report.html of `roughvib analyze`: one self-contained file (inline CSS and SVG, no scripts,
// no network), readable in print. Plain-language summary first, then the plots and tables.
#include "report/html_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "campaign/warnings.h"
#include "fit/frequency_model.h"
#include "report/internal/display_unit.h"
#include "report/internal/html_text.h"
#include "report/internal/result_fields.h"
#include "report/internal/svg_plot.h"

namespace roughvib::report {
namespace {

using campaign::Campaign;
using campaign::CampaignResult;
using campaign::OperatingPointResult;
using campaign::RecordResult;
using internal::Esc;
using internal::EscName;
using internal::Figure;
using internal::kColors;
using internal::kNa;
using internal::LegendEntry;
using internal::NumInterval;
using internal::Plot;
using internal::Range;
using internal::RoleName;

// The page, top to bottom (RenderHtmlReport below calls them in this order).
void HeadAndTitle(std::ostringstream& h, const CampaignResult& R, const nlohmann::json& prov);
void Summary(std::ostringstream& h, const CampaignResult& R);
void ParametersTable(std::ostringstream& h, const CampaignResult& R);
void FrequencyPlot(std::ostringstream& h, const CampaignResult& R, bool vs_load);
void ResidualPlots(std::ostringstream& h, const CampaignResult& R);
void EpsXiCurve(std::ostringstream& h, const CampaignResult& R);
void RunUpSpectrogram(std::ostringstream& h, const RecordResult& r);
void OperatingPointsTable(std::ostringstream& h, const CampaignResult& R);
void RecordingsTable(std::ostringstream& h, const CampaignResult& R);
std::string RecordsHeading(const CampaignResult& R);
void RecordPlots(std::ostringstream& h, const Campaign& c, const RecordResult& r);
void RunAndTimings(std::ostringstream& h, const CampaignResult& R,
                   const std::vector<campaign::StageTime>& timings);

}  // namespace

std::string RenderHtmlReport(const CampaignResult& R, const campaign::CampaignOutputs& o) {
  std::ostringstream h;
  HeadAndTitle(h, R, o.provenance);
  Summary(h, R);
  ParametersTable(h, R);
  FrequencyPlot(h, R, true);
  FrequencyPlot(h, R, false);
  ResidualPlots(h, R);
  EpsXiCurve(h, R);
  for (const auto& r : R.records) RunUpSpectrogram(h, r);
  OperatingPointsTable(h, R);
  RecordingsTable(h, R);
  h << RecordsHeading(R);
  for (const auto& r : R.records) RecordPlots(h, R.campaign, r);
  RunAndTimings(h, R, o.timings);
  h << "</body></html>\n";
  return h.str();
}

namespace {

// The fit when it converged (what the summary and the plots show), else nullptr.
const fit::FitResult* Converged(const std::optional<fit::FitResult>& f) {
  return f && f->ok() ? &*f : nullptr;
}

// A table cell's number, or a dash when there is none.
std::string OrDash(const std::optional<double>& v, int significant) {
  return v ? FormatNumber(*v, significant, kNa) : std::string("&mdash;");
}

// "value &plusmn; sigma" (sigma when known), or a dash when there is no value.
std::string WithSigma(const std::optional<double>& v, const std::optional<double>& sigma) {
  return v ? FormatNumber(*v, 5, kNa) + (sigma ? " &plusmn; " + FormatNumber(*sigma, 2, kNa) : "")
           : std::string("&mdash;");
}

// What record r's channel measures, as a word for an axis ("signal" when no quantity is stated)
// and in full for a caption (campaign::ChannelQuantity).
std::string QuantityWord(const RecordResult& r) {
  const std::string q = campaign::ChannelQuantity(r.unit);
  return q == campaign::kNoStatedQuantity ? "signal" : q;
}
std::string QuantityText(const RecordResult& r) { return campaign::ChannelQuantity(r.unit); }

// Peaks and ridges at a spindle order are labelled "order-K" (signal/orders.cpp).
bool IsOrderLabel(const std::string& label) { return label.rfind("order", 0) == 0; }

// ---- Head, style and title.

void HeadAndTitle(std::ostringstream& h, const CampaignResult& R, const nlohmann::json& prov) {
  const Campaign& c = R.campaign;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>roughvib campaign "
       "report: "
    << EscName(c.name)
    << "</title>\n<style>\nbody{font-family:sans-serif;max-width:1000px;margin:1em auto;padding:0 "
       "1em;color:#111;line-height:1.4}"
       "h1{font-size:1.6em;margin-bottom:0.2em}h2{border-bottom:1px solid #999;margin-top:1.6em}"
       ".summary{background:#f3f6fa;border:1px solid #bcd;padding:0.6em 1em;border-radius:4px}"
       ".warn{background:#fff5e6;border:1px solid #e0b070;padding:0.4em 1em;border-radius:4px}"
       "table{border-collapse:collapse;margin:0.5em 0;font-size:0.92em}td,th{border:1px solid "
       "#bbb;padding:2px 6px;text-align:left}"
       "th{background:#eee}figure{margin:1em "
       "0;page-break-inside:avoid}figcaption{font-size:0.9em;color:#333}"
       ".big{font-size:1.25em}.muted{color:#555;font-size:0.9em}"
       "@media print{body{max-width:none}}\n</style></head><body>\n";
  h << "<h1>Campaign report: " << EscName(c.name) << "</h1>\n<p class=\"muted\">"
    << EscName(c.manifest) << " &middot; surface "
    << EscName(c.surface.empty() ? "(not stated)" : c.surface) << " &middot; "
    << c.recordings.size() << " recordings &middot; " << Esc(prov.value("tool", "roughvib")) << " "
    << Esc(prov.value("version", "")) << " (" << Esc(prov.value("git", "")) << "), "
    << Esc(prov.value("date_utc", "")) << "</p>\n";
}

// ---- Plain-language summary.

// The fitted values in words: the free ones with their intervals, those held fixed, and kappa.
// `lead`: the campaign's leading fit, in large type and bold; else plain, after `title`.
void FittedValues(std::ostringstream& h, const fit::FitResult& F, bool lead = true,
                  const std::string& title = "Fitted") {
  h << (lead ? "<p class=\"big\">" : "<p>");
  std::vector<std::string> parts;
  for (const auto& p : F.parameters) {
    if (p.role == fit::ParameterEstimate::Role::kFixed) continue;
    const bool interval = p.identifiable && p.ci95.valid;
    const auto e = NumInterval(p.ci95.lo, p.ci95.hi, 4);  // the value with its interval's digits
    std::string s = std::string(lead ? "<b>" : "") +
                    Esc(p.parameter == fit::Parameter::kXiDeg ? "sawtooth angle xi"
                        : p.parameter == fit::Parameter::kEps ? "restitution eps"
                                                              : p.name) +
                    " = " + (interval ? e.Value(p.value) : FormatNumber(p.value, 4, kNa)) +
                    (p.unit.empty() ? "" : " " + Esc(p.unit)) + (lead ? "</b>" : "");
    if (!p.identifiable)
      s += " (not identifiable on its own)";
    else if (interval)
      s += " (95% interval " + e.lo + " to " + e.hi + ")";
    parts.push_back(s);
  }
  for (std::size_t i = 0; i < parts.size(); ++i) h << (i ? "; " : Esc(title) + ": ") << parts[i];
  std::vector<std::string> fixed;
  for (const auto& p : F.parameters)
    if (p.role == fit::ParameterEstimate::Role::kFixed &&
        (p.parameter == fit::Parameter::kEps || p.parameter == fit::Parameter::kXiDeg))
      fixed.push_back(p.name + " = " + FormatNumber(p.value, 4, kNa) +
                      (p.unit.empty() ? "" : " " + p.unit));
  if (!fixed.empty()) {
    h << ", with ";
    for (std::size_t i = 0; i < fixed.size(); ++i) h << (i ? ", " : "") << Esc(fixed[i]);
    h << " held fixed";
  }
  h << ".";
  if (F.kappa.available) {
    const auto e = NumInterval(F.kappa.ci95.lo, F.kappa.ci95.hi, 4);
    h << " The launch-velocity ratio " << (lead ? "<b>" : "") << "kappa = xdot_E / v_s = "
      << (F.kappa.ci95.valid ? e.Value(F.kappa.value) : FormatNumber(F.kappa.value, 4, kNa))
      << (lead ? "</b>" : "");
    if (F.kappa.ci95.valid) h << " (95% interval " << e.lo << " to " << e.hi << ")";
    h << ".";
  }
  h << "</p>\n";
}

// The leading fit's frequency law, f = C' F / v_s with C''s interval (campaign::LawOf).
void FrequencyLawText(std::ostringstream& h, const Campaign& c, const fit::FitResult& F,
                      bool corrected) {
  const std::optional<campaign::FrequencyLaw> law = campaign::LawOf(F, c.slider.mass_kg);
  if (!law) return;
  const auto e = NumInterval(law->c_prime_lo, law->c_prime_hi, 4),
             k = NumInterval(law->c_lo, law->c_hi, 4);
  h << "<p id=\"frequency-law\">Frequency law: <b>f = C' F / v_s with C' = "
    << e.Value(law->c_prime) << " Hz&middot;(m/s)/N</b> (95% interval " << e.lo << " to " << e.hi
    << "), i.e. f m v_s / F = " << k.Value(law->c) << " (" << k.lo << " to " << k.hi
    << ") for this slider (m = " << FormatNumber(*c.slider.mass_kg, 4, kNa)
    << " kg; Eq. (40): f m v_s / F = K_lr / (4 kappa))"
    << (corrected ? ". It holds for the measured frequencies divided by the simulator's departure "
                    "from Eq. (40) at each "
                    "operating point (table below: simulator against closed form)"
                  : "")
    << ".</p>\n";
}

// What kappa means, and how well the model explains the `in_fit` fitted points.
void MeaningAndGoodness(std::ostringstream& h, const fit::FitResult& F, std::size_t in_fit) {
  h << "<p>What it means: the slider leaves each impact at about kappa times the sliding speed "
       "(Eq. (4)), so its bounce frequency rises with load and falls with speed as "
    << fit::ModelEquation(F.model)
    << " says. The frequencies alone fix only kappa = tan(xi)/K_eps: eps and xi separately need "
       "one of them fixed "
       "or a prior (here: "
    << Esc(F.identifiability) << ").</p>\n";
  double rms = 0;
  int n = 0;
  for (const auto& p : F.residuals) rms += p.residual_Hz * p.residual_Hz, ++n;
  rms = n ? std::sqrt(rms / n) : 0;
  h << "<p>How well the model explains the data: " << in_fit
    << " operating points fitted, RMS residual " << FormatNumber(rms, 3, kNa) << " Hz, chi-square "
    << FormatNumber(F.chi2_data, 4, kNa) << " for " << F.dof << " degrees of freedom";
  if (F.p_value)
    h << " (p = " << FormatNumber(*F.p_value, 3, kNa)
      << (*F.p_value < 0.01 ? ": the scatter is larger than the peak uncertainties explain" : "")
      << ")";
  h << ".</p>\n";
}

// The simulator-corrected fit C against the closed-form fit F.
// How the simulator-corrected fit C (leading) was made, and how far the closed-form fit F is off.
void CorrectedFit(std::ostringstream& h, const CampaignResult& R, const fit::FitResult& F,
                  const fit::FitResult& C) {
  h << "<p>The simulator-corrected fit refits Eq. (40) to the frequencies divided by the "
       "simulator's departure from "
       "the closed form ("
    << R.corrected_iterations
    << " rounds of the two-contact sawtooth simulator at the fitted parameters). Eq. (40) alone is "
       "off by "
    << FormatNumber(100 * (F.kappa.value / C.kappa.value - 1), 3, kNa)
    << "% in kappa here: the simulated bounce departs from the closed form (paper Table 2: up to "
       "20%).</p>\n";
}

// A synthetic campaign's true kappa against the fits' intervals (C: the corrected fit, if any).
void TruthCheck(std::ostringstream& h, const Campaign& c, const fit::FitResult& F,
                const fit::FitResult* C) {
  const double tk = c.truth["kappa"].get<double>();
  auto verdict = [&](const fit::FitResult& f) {
    const bool inside = f.kappa.ci95.valid && tk >= f.kappa.ci95.lo && tk <= f.kappa.ci95.hi;
    return std::string(inside ? "inside" : "<b>outside</b>") +
           " its 95% interval (fitted/true = " + FormatNumber(f.kappa.value / tk, 5, kNa) + ")";
  };
  h << "<p>Synthetic campaign: the generator's true kappa is " << FormatNumber(tk, 5, kNa)
    << " (eps = " << FormatNumber(c.truth.value("eps", 0.0), 4, kNa)
    << ", xi = " << FormatNumber(c.truth.value("xi_deg", 0.0), 4, kNa) << " deg): closed-form fit "
    << verdict(F);
  if (C) h << "; simulator-corrected fit " << verdict(*C);
  h << ".</p>\n";
}

// How the random-surface prediction compares with the measured peaks.
void RoughSummary(std::ostringstream& h, const CampaignResult& R) {
  const auto& RE = *R.campaign.simulate.rough;
  double lo = 0, hi = 0, sum = 0;
  int n = 0;
  for (const auto& p : R.points) {
    if (!p.main_peak_Hz || !p.predicted_rough_Hz) continue;
    const double q = *p.predicted_rough_Hz / *p.main_peak_Hz;
    lo = n ? std::min(lo, q) : q, hi = n ? std::max(hi, q) : q, sum += q, ++n;
  }
  h << "<p>Rough-surface ensembles (scene " << EscName(RE.scene_file) << ", " << RE.realisations
    << " realisations"
    << (RE.wear_cycles > 0 ? " x (1 + " + std::to_string(RE.wear_cycles) + " wear cycles)"
                           : std::string())
    << " per point): ";
  if (!campaign::Message(R.rough_status).empty())
    h << Esc(campaign::Message(R.rough_status)) << ".</p>\n";
  else
    h << R.rough_run - R.rough_failed << " of " << R.rough_run << " points predicted"
      << (n ? "; the maximum of the mean |Xdot| spectrum is " + FormatNumber(sum / n, 3, kNa) +
                  " times the measured peak on average (" + FormatNumber(lo, 3, kNa) + " to " +
                  FormatNumber(hi, 3, kNa) + ")"
            : std::string())
      << (R.rough_failed ? "; the others ended outside the bouncing regime (see the warnings)" : "")
      << ".</p>\n";
}

// The campaign's and the records' warnings, each repeating one once (campaign::
// CampaignWarningLines, as the terminal gives them).
void Warnings(std::ostringstream& h, const std::vector<std::string>& lines) {
  h << "<div class=\"warn\"><b>Warnings</b><ul>\n";
  for (const auto& w : lines) h << "<li>" << Esc(w) << "</li>\n";
  h << "</ul></div>\n";
}

void Summary(std::ostringstream& h, const CampaignResult& R) {
  const Campaign& c = R.campaign;
  std::size_t with_peak = 0, in_fit = 0;
  for (const auto& p : R.points) {
    if (p.main_peak_Hz) ++with_peak;
    if (!p.series.empty()) ++in_fit;
  }
  h << "<section class=\"summary\" id=\"summary\"><h2 "
       "style=\"border:none;margin-top:0.2em\">Summary</h2>\n";
  const campaign::LeadingFit L = campaign::ChooseLeadingFit(R);
  if (L.fit) {
    // The leading fit first (campaign::ChooseLeadingFit: the one passing its own test), then the
    // other.
    const std::string title = campaign::FitTitle(L.which);
    FittedValues(h, *L.fit, true,
                 std::string(1, static_cast<char>(std::toupper(title[0]))) + title.substr(1));
    FrequencyLawText(h, c, *L.fit, L.which == campaign::FitKind::kSimCorrected);
    h << "<p id=\"leading-fit\">"
      << (L.passes ? "Shown first because " : "<b>No fit passes its test:</b> shown first because ")
      << Esc(L.why) << ". Rule: " << Esc(campaign::kLeadingFitRule) << ".</p>\n";
    MeaningAndGoodness(h, *L.fit, in_fit);
    if (L.which == campaign::FitKind::kSimCorrected && L.other)
      CorrectedFit(h, R, *L.other, *L.fit);
    if (L.other) {
      FittedValues(h, *L.other, false,
                   "The " + campaign::FitTitle(L.other_which) + ", not chosen (" + L.why_not + ")");
    }
    const fit::FitResult* F = Converged(R.fit);
    const fit::FitResult* C = Converged(R.fit_corrected);
    if (F && !c.truth.is_null() && c.truth.contains("kappa") && F->kappa.available)
      TruthCheck(h, c, *F, C);
  } else {
    h << "<p class=\"big\">No fit: "
      << Esc(R.fit_status.message.empty() ? (R.fit ? R.fit->message : "") : R.fit_status.message)
      << "</p>\n";
  }
  if (c.simulate.rough) RoughSummary(h, R);
  h << "<p>" << R.records.size() << " recordings read, " << with_peak
    << " with a clear roughness-induced peak"
    << (R.no_peak.empty() ? ""
                          : ", " + std::to_string(R.no_peak.size()) + " without (listed below)")
    << ".</p>\n";
  if (!R.structural_lines.empty()) {
    h << "<p id=\"structural\">Structural lines (the same frequency at every load and speed, so "
         "not "
         "roughness-induced; never taken as the main peak): ";
    for (std::size_t i = 0; i < R.structural_lines.size(); ++i) {
      const auto& l = R.structural_lines[i];
      h << (i ? ", " : "") << FormatNumber(l.frequency_Hz, 6, kNa) << " Hz (" << l.files.size()
        << " recordings)";
    }
    h << ".</p>\n";
  }
  if (R.mains) {  // issue 27: the mains family, once for the campaign (campaign/lines.h)
    h << "<p id=\"mains\">Mains " << FormatNumber(R.mains->base_Hz) << " Hz family (labelled "
      << "mains, never taken as the main peak): ";
    for (std::size_t i = 0; i < R.mains->harmonics_Hz.size(); ++i)
      h << (i ? ", " : "") << FormatNumber(R.mains->harmonics_Hz[i], 6) << " Hz";
    h << " in " << R.mains->records << "/" << R.mains->of_records << " recordings.</p>\n";
  }
  if (const auto lines = campaign::CampaignWarningLines(R); !lines.empty()) Warnings(h, lines);
  h << "</section>\n";
}

// ---- Fitted parameters table.

std::string ParamRow(const fit::ParameterEstimate& p) {
  // A fixed parameter has no interval and no standard error (it was not estimated): dashes, not
  // "0".
  const bool fixed = p.role == fit::ParameterEstimate::Role::kFixed;
  const bool interval = !fixed && p.identifiable && p.ci95.valid;
  const auto e = NumInterval(p.ci95.lo, p.ci95.hi, 5);
  const std::string ci = fixed             ? "&mdash;"
                         : !p.identifiable ? "not identifiable"
                         : interval ? (p.ci95.lo_open ? "&le; " : "") + e.lo + " &ndash; " + e.hi +
                                          (p.ci95.hi_open ? " (open)" : "")
                                    : "&mdash;";
  return "<tr><td>" + Esc(p.name) + "</td><td>" + RoleName(p.role) + "</td><td>" +
         (interval ? e.Value(p.value) : FormatNumber(p.value, 6, kNa)) + " " + Esc(p.unit) +
         "</td><td>" + ci + "</td><td>" + (fixed ? std::string("&mdash;") : OrDash(p.stderr_, 3)) +
         "</td><td>" + Esc(p.conditional_on) + "</td></tr>\n";
}

// kappa's row; its standard error only when `with_stderr` (the corrected fit's row leaves it out).
std::string KappaRow(const std::string& name, const fit::DerivedEstimate& k, bool with_stderr) {
  const auto e = NumInterval(k.ci95.lo, k.ci95.hi, 5);
  return "<tr><td>" + name + "</td><td>derived</td><td>" +
         (k.ci95.valid ? e.Value(k.value) : FormatNumber(k.value, 6, kNa)) + "</td><td>" +
         (k.ci95.valid ? e.lo + " &ndash; " + e.hi : "&mdash;") + "</td><td>" +
         (with_stderr ? OrDash(k.stderr_, 3) : "&mdash;") + "</td><td></td></tr>\n";
}

void ParametersTable(std::ostringstream& h, const CampaignResult& R) {
  if (!R.fit) return;
  h << "<h2>Fitted parameters</h2>\n<table "
       "id=\"parameters\"><tr><th>parameter</th><th>role</th><th>value</th><th>95% "
       "interval</th><th>std. error</th><th>conditional on</th></tr>\n";
  for (const auto& p : R.fit->parameters) h << ParamRow(p);
  if (R.fit->kappa.available) h << KappaRow("kappa (derived)", R.fit->kappa, true);
  if (R.fit_corrected)
    for (const auto& p : R.fit_corrected->parameters)
      if (p.role != fit::ParameterEstimate::Role::kFixed) {
        fit::ParameterEstimate q = p;
        q.name += " (simulator-corrected)";
        h << ParamRow(q);
      }
  if (R.fit_corrected && R.fit_corrected->kappa.available)
    h << KappaRow("kappa (simulator-corrected)", R.fit_corrected->kappa, false);
  h << "</table>\n<p class=\"muted\">Model " << fit::ModelName(R.fit->model) << "; "
    << Esc(R.fit->identifiability) << "; solver: " << Esc(R.fit->solver_termination) << ", "
    << R.fit->solver_iterations << " iterations.</p>\n";
}

// ---- Frequency versus load / speed with the fit and its band.

// The fit along a plot's x axis: f(x), and the band lo(x)..hi(x) of kappa's 95% interval.
struct FittedCurve {
  std::vector<double> x, f, lo, hi;
};

// F's closed form (the slider's values, F's kr and scale where fitted) at 81 points across
// [xr.lo, xr.hi], load if vs_load else speed, the other held at fixed_other; no band without
// kappa's interval.
FittedCurve SampleFit(const Campaign& c, const fit::FitResult& F, bool vs_load, double fixed_other,
                      const Range& xr) {
  const double m = *c.slider.mass_kg, kl = *c.slider.kl;
  double kr = *c.slider.kr, scale = 1;
  if (const auto* p = F.Estimate(fit::Parameter::kKr)) kr = p->value;
  if (const auto* p = F.Estimate(fit::Parameter::kScale)) scale = p->value;
  auto model_f = [&](double load, double speed, double kappa) {
    return fit::FrequencyFromKappa(F.model, load, speed, m, kl, kr, kappa, scale);
  };
  FittedCurve g;
  for (int k = 0; k <= 80; ++k) {
    const double x = xr.lo + (xr.hi - xr.lo) * k / 80.0;
    if (x <= 0) continue;
    const double load = vs_load ? x : fixed_other, speed = vs_load ? fixed_other : x;
    g.x.push_back(x);
    g.f.push_back(model_f(load, speed, F.kappa.value));
    if (F.kappa.ci95.valid) {  // the larger kappa gives the lower frequency
      g.lo.push_back(model_f(load, speed, F.kappa.ci95.hi));
      g.hi.push_back(model_f(load, speed, F.kappa.ci95.lo));
    }
  }
  return g;
}

// The "frequency vs load" (or "... vs speed") series, if the campaign has one.
const fit::Series* FindSeries(const CampaignResult& R, bool vs_load) {
  const fit::Series* s = nullptr;
  for (const auto& x : R.series)
    if (x.name.rfind(vs_load ? "frequency vs load" : "frequency vs speed", 0) == 0) s = &x;
  return s;
}

// The steady points with a peak at the series' speed (vs_load) or load: the series' own, plus the
// shared point (the reference load or speed) of the other series.
std::vector<const OperatingPointResult*> PointsAt(const CampaignResult& R, bool vs_load,
                                                  double fixed_other) {
  std::vector<const OperatingPointResult*> pts;
  for (const auto& p : R.points)
    if (p.main_peak_Hz && R.records[p.record].mode == signal::kModeSteady &&
        (vs_load ? p.speed_m_s == fixed_other : p.load_N == fixed_other))
      pts.push_back(&p);
  return pts;
}

void FrequencyPlot(std::ostringstream& h, const CampaignResult& R, bool vs_load) {
  const Campaign& c = R.campaign;
  const fit::FitResult* F = Converged(R.fit);
  const fit::Series* s = FindSeries(R, vs_load);
  if (!s) return;
  const double fixed_other = vs_load ? s->points.front().speed_m_s : s->points.front().load_N;
  const std::vector<const OperatingPointResult*> pts = PointsAt(R, vs_load, fixed_other);
  auto X = [&](const OperatingPointResult* p) { return vs_load ? p->load_N : p->speed_m_s; };
  Range xr, yr;
  for (auto* p : pts) {
    xr.Add(X(p)), yr.Add(*p->main_peak_Hz);
    if (p->predicted_rough_Hz) {  // with its 95% bar
      yr.Add(*p->predicted_rough_Hz + 1.96 * p->predicted_rough_sigma_Hz.value_or(0));
      yr.Add(*p->predicted_rough_Hz - 1.96 * p->predicted_rough_sigma_Hz.value_or(0));
    }
  }
  xr.Pad(0.08);
  FittedCurve g;
  if (F && F->kappa.available) g = SampleFit(c, *F, vs_load, fixed_other, xr);
  for (double f : g.f) yr.Add(f);
  yr.Pad(0.1);
  if (c.simulate.rough)
    yr.hi += 0.3 * (yr.hi - yr.lo);  // room above the data for the five-entry legend
  yr.lo = std::max(0.0, yr.lo);
  Plot pl(xr.lo, xr.hi, yr.lo, yr.hi, vs_load ? "load F [N]" : "sliding speed v_s [m/s]",
          "frequency f [Hz]");
  if (!g.lo.empty()) pl.Band(g.x, g.lo, g.hi, kColors[0]);
  if (!g.x.empty()) pl.Line(g.x, g.f, kColors[0], 2);
  for (auto* p : pts) pl.Point(X(p), *p->main_peak_Hz, p->main_peak_sigma_Hz.value_or(0), "#000");
  for (auto* p : pts)
    if (p->predicted_sim_Hz) pl.Point(X(p), *p->predicted_sim_Hz, 0, kColors[1], "square");
  for (auto* p : pts)
    if (p->predicted_rough_Hz)
      pl.Point(X(p), *p->predicted_rough_Hz, p->predicted_rough_sigma_Hz.value_or(0), kColors[2],
               "triangle");
  std::vector<LegendEntry> legend = {{"measured peak (95% bar)", "#000"},
                                     {"fit, Eq. (40)", kColors[0]},
                                     {"fit 95% band", "#a8c8e8"},
                                     {"simulator at fit", kColors[1]}};
  if (c.simulate.rough) legend.push_back({"rough-surface ensemble (95% bar)", kColors[2]});
  pl.Legend(legend);
  h << (vs_load ? "<h2>Frequency versus load</h2>\n" : "<h2>Frequency versus speed</h2>\n");
  h << Figure(
      vs_load ? "freq-vs-load" : "freq-vs-speed", pl.Svg(),
      std::string(vs_load ? "Main roughness-induced peak versus load at v_s = " +
                                FormatNumber(fixed_other, 4, kNa) + " m/s (cf. paper Fig. 14)"
                          : "Main roughness-induced peak versus sliding speed at F = " +
                                FormatNumber(fixed_other, 4, kNa) + " N (cf. paper Fig. 15)") +
          ", with the fitted closed form, its 95% band (from the kappa interval) and the "
          "two-contact sawtooth "
          "simulator at the fitted parameters" +
          (c.simulate.rough ? "; triangles: rough-surface ensembles (maximum of the mean "
                              "|Xdot| spectrum, 95% bar)."
                            : "."));
}

// ---- Residuals and measured versus predicted.

// Normalised residuals of fit F, one panel per series, against what the series varies (load or
// speed): a trend across a panel is a dependence the model misses, which an index axis hid.
void ResidualsPlot(std::ostringstream& h, const fit::FitResult& F, const std::string& title) {
  Range yr;
  for (const auto& p : F.residuals) yr.Add(p.normalized), yr.Add(0);
  yr.Add(-2.5), yr.Add(2.5);
  yr.Pad(0.05);
  std::string svgs;
  std::vector<std::string> names;
  std::size_t series = 0;
  for (const auto& p : F.residuals) series = std::max(series, p.series + 1);
  for (std::size_t si = 0; si < series; ++si) {
    Range loads, speeds;
    for (const auto& p : F.residuals)
      if (p.series == si) loads.Add(p.load_N), speeds.Add(p.speed_m_s);
    if (!std::isfinite(loads.lo)) continue;
    const bool by_load = loads.hi > loads.lo || !(speeds.hi > speeds.lo);
    Range xr = by_load ? loads : speeds;
    xr.Pad(0.1);
    Plot pl(xr.lo, xr.hi, yr.lo, yr.hi, by_load ? "load F [N]" : "sliding speed v_s [m/s]",
            "(f - model) / sigma", false, 420, 260);
    pl.Line({xr.lo, xr.hi}, {0, 0}, "#333", 1);
    pl.Line({xr.lo, xr.hi}, {2, 2}, "#999", 1, "4,3");
    pl.Line({xr.lo, xr.hi}, {-2, -2}, "#999", 1, "4,3");
    for (const auto& p : F.residuals)
      if (p.series == si)
        pl.Point(by_load ? p.load_N : p.speed_m_s, p.normalized, 0, kColors[si % 6]);
    svgs += pl.Svg();
    names.push_back(
        EscName(si < F.series_names.size() ? F.series_names[si] : "series " + std::to_string(si)));
  }
  std::string panels = names.size() > 1 ? "from the left: " : "";
  for (std::size_t i = 0; i < names.size(); ++i) panels += (i ? "; " : "") + names[i];
  h << "<h2>Residuals</h2>\n"
    << Figure("residuals", svgs,
              "Residuals of the " + Esc(title) +
                  " in units of each peak's standard uncertainty, against the load or "
                  "speed each series varies (" +
                  panels +
                  "); dashed: +-2. A trend across a panel is a dependence the model misses.");
}

void MeasuredVsPredicted(std::ostringstream& h, const CampaignResult& R) {
  const bool rough = R.campaign.simulate.rough.has_value();
  Range r;
  for (const auto& p : R.points) {
    if (!p.main_peak_Hz) continue;
    r.Add(*p.main_peak_Hz);
    if (p.predicted_closed_form_Hz) r.Add(*p.predicted_closed_form_Hz);
    if (p.predicted_sim_Hz) r.Add(*p.predicted_sim_Hz);
    if (p.predicted_rough_Hz)
      r.Add(*p.predicted_rough_Hz + 1.96 * p.predicted_rough_sigma_Hz.value_or(0));
  }
  r.Pad(0.08);
  Plot mp(r.lo, r.hi, r.lo, r.hi, "measured frequency [Hz]", "predicted frequency [Hz]");
  mp.Line({r.lo, r.hi}, {r.lo, r.hi}, "#333", 1, "4,3");
  for (const auto& p : R.points) {
    if (!p.main_peak_Hz) continue;
    if (p.predicted_closed_form_Hz)
      mp.Point(*p.main_peak_Hz, *p.predicted_closed_form_Hz, 0, kColors[0]);
    if (p.predicted_sim_Hz) mp.Point(*p.main_peak_Hz, *p.predicted_sim_Hz, 0, kColors[1], "square");
    if (p.predicted_rough_Hz)
      mp.Point(*p.main_peak_Hz, *p.predicted_rough_Hz, p.predicted_rough_sigma_Hz.value_or(0),
               kColors[2], "triangle");
  }
  std::vector<LegendEntry> legend = {{"closed form at fit", kColors[0]},
                                     {"simulator at fit", kColors[1]}};
  if (rough) legend.push_back({"rough-surface ensemble at fit", kColors[2]});
  mp.Legend(legend);
  h << "<h2>Measured versus predicted</h2>\n"
    << Figure("measured-vs-predicted", mp.Svg(),
              std::string("Every operating point with a peak (run-up: the ridge's mean): the "
                          "closed form and the simulator "
                          "at the fitted parameters against the measurement") +
                  (rough ? ", and the rough-surface ensembles (95% bars)" : "") +
                  "; dashed: equality.");
}

void ResidualPlots(std::ostringstream& h, const CampaignResult& R) {
  const campaign::LeadingFit L =
      campaign::ChooseLeadingFit(R);  // the residuals of the fit the page leads with
  if (!L.fit || L.fit->residuals.empty()) return;
  ResidualsPlot(h, *L.fit, campaign::FitTitle(L.which));
  MeasuredVsPredicted(h, R);
}

// ---- eps-xi curve of equal fit, with the leading fit's point.

void EpsXiCurve(std::ostringstream& h, const CampaignResult& R) {
  const campaign::LeadingFit L = campaign::ChooseLeadingFit(R);
  const fit::FitResult* F = L.fit && !L.fit->eps_xi_curve.empty() ? L.fit
                            : R.fit                               ? &*R.fit
                                                                  : nullptr;
  if (!F || F->eps_xi_curve.empty()) return;
  Range xr, yr;
  std::vector<double> e, x, lo, hi;
  for (const auto& p : F->eps_xi_curve) {
    if (!p.in_range) continue;
    e.push_back(p.eps), x.push_back(p.xi_deg), lo.push_back(p.xi_lo_deg), hi.push_back(p.xi_hi_deg);
    xr.Add(p.eps), yr.Add(p.xi_lo_deg), yr.Add(p.xi_hi_deg);
  }
  if (e.empty()) return;
  yr.Pad(0.05);
  Plot pl(xr.lo, xr.hi, std::max(0.0, yr.lo), yr.hi, "restitution eps", "sawtooth angle xi [deg]");
  pl.Band(e, lo, hi, kColors[2]);
  pl.Line(e, x, kColors[2], 2);
  const fit::ParameterEstimate* eps = F->Estimate(fit::Parameter::kEps);
  const fit::ParameterEstimate* xi = F->Estimate(fit::Parameter::kXiDeg);
  using Role = fit::ParameterEstimate::Role;
  const bool eps_fixed = eps && eps->role == Role::kFixed,
             xi_fixed = xi && xi->role == Role::kFixed;
  std::string held = eps_fixed  ? "eps held fixed at " + FormatNumber(eps->value, 4, kNa)
                     : xi_fixed ? "xi held fixed at " + FormatNumber(xi->value, 4, kNa) + " deg"
                                : "";
  if (eps && xi) {
    pl.Point(eps->value, xi->value, 0, kColors[1]);
    pl.Legend({{"curve of equal fit (band: kappa 95%)", kColors[2]},
               {held.empty() ? "the fit's end point" : "the fit (" + held + ")", kColors[1]}});
  }
  const std::string which =
      campaign::FitTitle(F == L.fit ? L.which : campaign::FitKind::kClosedForm);
  h << "<h2>eps-xi curve of equal fit</h2>\n"
    << Figure("eps-xi", pl.Svg(),
              "Every (eps, xi) on this curve fits the frequencies equally well: they fix only "
              "kappa = tan(xi)/K_eps (" +
                  Esc(which) + "; band: kappa's 95% interval). " +
                  (held.empty()
                       ? std::string(
                             "eps and xi were both free: the marked point is where the optimizer "
                             "stopped, "
                             "not a measurement of either (a prior or a fixed value is needed).")
                       : "The marked point is the fit, with " + Esc(held) +
                             ": a different fixed value moves it along the curve, and the "
                             "frequencies cannot tell which is right."));
}

// ---- Run-up spectrograms.

// A spectrogram cell's grey for amplitude a: 50 dB below amax (or less) is near white.
std::string SpectrogramGrey(double a, double amax) {
  const double db = amax > 0 && a > 0 ? std::clamp(20 * std::log10(a / amax), -50.0, 0.0) : -50.0;
  const int g = static_cast<int>(255 - (db + 50) / 50 * 235);
  std::ostringstream col;
  col << "rgb(" << g << "," << g << "," << std::min(255, g + 25) << ")";
  return col.str();
}

void RunUpSpectrogram(std::ostringstream& h, const RecordResult& r) {
  if (r.mode != signal::kModeRunUp || r.plot.sg_time_s.empty() || r.plot.sg_freq_Hz.empty()) return;
  const std::size_t nb = r.plot.sg_freq_Hz.size(), nf = r.plot.sg_time_s.size();
  double amax = 0;
  for (double v : r.plot.sg_amp) amax = std::max(amax, v);
  const double dt = nf > 1 ? r.plot.sg_time_s[1] - r.plot.sg_time_s[0] : 1,
               df = nb > 1 ? r.plot.sg_freq_Hz[1] - r.plot.sg_freq_Hz[0] : 1;
  Plot pl(r.plot.sg_time_s.front() - dt / 2, r.plot.sg_time_s.back() + dt / 2,
          r.plot.sg_freq_Hz.front() - df / 2, r.plot.sg_freq_Hz.back() + df / 2, "time [s]",
          "frequency [Hz]", false, 760, 360);
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t k = 0; k < nb; ++k)
      pl.Rect(r.plot.sg_time_s[i] - dt / 2, r.plot.sg_time_s[i] + dt / 2,
              r.plot.sg_freq_Hz[k] - df / 2, r.plot.sg_freq_Hz[k] + df / 2,
              SpectrogramGrey(r.plot.sg_amp[i * nb + k], amax));
  for (const auto& rd : r.ridges) {
    const char* col = rd.label == "roughness"  ? kColors[1]
                      : IsOrderLabel(rd.label) ? kColors[0]
                                               : kColors[4];
    pl.Line(rd.time_s, rd.frequency_Hz, col, 1.2);
  }
  pl.Legend({{"roughness ridge (slope ~ -1)", kColors[1]},
             {"spindle order (slope ~ +1)", kColors[0]},
             {"other ridge", kColors[4]}});
  h << "<h2>Run-up: " << EscName(r.file) << "</h2>\n"
    << Figure("spectrogram", pl.Svg(),
              "Spectrogram of the " + QuantityText(r) +
                  " (grey: amplitude, 50 dB range) with the tracked "
                  "ridges, classified by "
                  "d ln f / d ln(rpm): spindle orders rise with the speed, the roughness-induced "
                  "vibration falls (Eq. (40)).");
  h << "<table class=\"ridges\"><tr><th>ridge</th><th>label</th><th>mean f [Hz]</th><th>slope d ln "
       "f / d ln rpm</th></tr>\n";
  for (std::size_t i = 0; i < r.ridges.size(); ++i)
    h << "<tr><td>" << i << "</td><td>" << Esc(r.ridges[i].label) << "</td><td>"
      << FormatNumber(r.ridges[i].mean_frequency_Hz, 5, kNa) << "</td><td>"
      << FormatNumber(r.ridges[i].slope, 3, kNa) << " &plusmn; "
      << FormatNumber(r.ridges[i].slope_sigma, 2, kNa) << "</td></tr>\n";
  h << "</table>\n";
}

// ---- Operating points table.

void OperatingPointsTable(std::ostringstream& h, const CampaignResult& R) {
  const Campaign& c = R.campaign;
  const bool rough = c.simulate.rough.has_value(),
             worn = rough && c.simulate.rough->wear_cycles > 0;
  h << "<h2>Operating points</h2>\n<table "
       "id=\"operating-points\"><tr><th>#</th><th>file</th><th>load [N]</th><th>speed "
       "[m/s]</th><th>measured f [Hz]</th><th>sigma [Hz]</th><th>closed form "
       "[Hz]</th><th>simulator [Hz]</th>"
    << (rough ? "<th>rough ensemble [Hz]</th>" : "") << (worn ? "<th>rough, worn [Hz]</th>" : "")
    << "<th>residual [Hz]</th><th>series</th></tr>\n";
  for (std::size_t i = 0; i < R.points.size(); ++i) {
    const auto& p = R.points[i];
    h << "<tr><td>" << i << "</td><td>" << EscName(p.file) << "</td><td>"
      << FormatNumber(p.load_N, 4, kNa) << "</td><td>" << FormatNumber(p.speed_m_s, 4, kNa)
      << "</td><td>" << OrDash(p.main_peak_Hz, 6) << "</td><td>" << OrDash(p.main_peak_sigma_Hz, 3)
      << "</td><td>" << OrDash(p.predicted_closed_form_Hz, 6) << "</td><td>"
      << OrDash(p.predicted_sim_Hz, 6) << "</td><td>";
    if (rough) h << WithSigma(p.predicted_rough_Hz, p.predicted_rough_sigma_Hz) << "</td><td>";
    if (worn)
      h << WithSigma(p.predicted_rough_worn_Hz, p.predicted_rough_worn_sigma_Hz) << "</td><td>";
    h << OrDash(p.residual_Hz, 3) << "</td><td>"
      << EscName(p.series.empty()
                     ? (R.records[p.record].mode == signal::kModeRunUp ? "run-up (not fitted)"
                                                                       : "not fitted")
                     : p.series)
      << "</td></tr>\n";
  }
  h << "</table>\n";
  if (!R.no_peak.empty()) {
    h << "<h3>Recordings without a clear roughness-induced peak</h3>\n<ul id=\"no-peak\">\n";
    for (const auto& s : R.no_peak) h << "<li>" << Esc(s) << "</li>\n";
    h << "</ul>\n";
  }
}

// ---- Recordings read (the per-file import report).

void RecordingsTable(std::ostringstream& h, const CampaignResult& R) {
  h << "<h2>Recordings read</h2>\n<table "
       "id=\"recordings\"><tr><th>file</th><th>format</th><th>channel</th><th>samples</th>"
       "<th>rate [Hz]</th><th>duration [s]</th><th>spindle "
       "[rpm]</th><th>mode</th><th>peaks</th><th>from the file's "
       "metadata</th><th>cache</th></tr>\n";
  for (const auto& r : R.records) {
    std::string filled;
    for (const auto& f : r.filled) filled += (filled.empty() ? "" : "; ") + f;
    h << "<tr><td>" << EscName(r.file) << "</td><td>" << Esc(r.format) << "</td><td>"
      << EscName(r.channel) << "</td><td>" << r.samples << "</td><td>"
      << FormatNumber(r.sample_rate_Hz, 6, kNa) << "</td><td>" << FormatNumber(r.duration_s, 4, kNa)
      << "</td><td>"
      << (r.spindle_rpm ? FormatNumber(*r.spindle_rpm, 5, kNa)
                        : std::string(r.mode == signal::kModeRunUp ? "channel" : "&mdash;"))
      << "</td><td>" << r.mode << "</td><td>" << r.peaks.size() << "</td><td>" << Esc(filled)
      << "</td><td>" << (r.from_cache ? "reused" : "analysed") << "</td></tr>\n";
  }
  h << "</table>\n";
}

// ---- Per record: an excerpt of the channel and its spectrum, in its quantity's unit.

// "Records: displacement and amplitude spectrum": the records' quantity when they share one,
// else "signal".
std::string RecordsHeading(const CampaignResult& R) {
  std::string q = R.records.empty() ? "signal" : QuantityWord(R.records.front());
  for (const auto& r : R.records)
    if (QuantityWord(r) != q) q = "signal";
  return "<h2>Records: " + Esc(q) + " and amplitude spectrum</h2>\n";
}

// The first 50 ms of the channel, in the display unit that fits its values (the unit of
// r.plot.excerpt_m is r.unit, SI).
std::string ExcerptSvg(const RecordResult& r) {
  double vmax = 0;
  for (double v : r.plot.excerpt_m) vmax = std::max(vmax, std::abs(v));
  const internal::DisplayUnit u = internal::ChooseDisplayUnit(r.unit, vmax);
  Range yr;
  std::vector<double> t_ms, x;
  for (std::size_t i = 0; i < r.plot.excerpt_t_s.size(); ++i) {
    t_ms.push_back(1e3 * r.plot.excerpt_t_s[i]);
    x.push_back(u.scale * r.plot.excerpt_m[i]);
    yr.Add(x.back());
  }
  yr.Pad(0.05);
  Plot xp(t_ms.front(), t_ms.back(), yr.lo, yr.hi, "time [ms]",
          internal::AxisLabel(QuantityWord(r), u), false, 640, 220);
  xp.Line(t_ms, x, kColors[0], 1);
  return xp.Svg();
}

// The amplitude spectrum on a log axis up to 1.25 times the analysis band's top, with the band
// shaded, its peaks marked (the main one first, so that its label takes the top row), and the
// spindle orders (up to the 40th) that have no peak.
std::string SpectrumSvg(const Campaign& c, const RecordResult& r) {
  const double x1 = std::min(r.plot.spectrum_Hz.back(), 1.25 * c.analysis.band_hi_Hz);
  double amax = 0, amin = std::numeric_limits<double>::infinity();
  std::vector<double> f, amp;  // amp: in r.unit (SI) until scaled below
  for (std::size_t i = 0; i < r.plot.spectrum_Hz.size() && r.plot.spectrum_Hz[i] <= x1; ++i) {
    const double v = r.plot.spectrum_amp[i];
    if (v > 0) amax = std::max(amax, v), amin = std::min(amin, v);
    f.push_back(r.plot.spectrum_Hz[i]);
    amp.push_back(v);
  }
  const internal::DisplayUnit u = internal::ChooseDisplayUnit(r.unit, amax);
  for (double& v : amp) v *= u.scale;
  Plot sp(0, x1, std::max(u.scale * amin, u.scale * amax * 1e-5), 2 * u.scale * amax,
          "frequency [Hz]", internal::AxisLabel(QuantityWord(r) + " amplitude", u), true, 640, 260);
  sp.VBand(c.analysis.band_lo_Hz, c.analysis.band_hi_Hz, kColors[2], "analysis band");
  sp.Line(f, amp, "#444", 1);
  std::vector<std::size_t> order;  // the main peak first
  for (std::size_t i = 0; i < r.peaks.size(); ++i)
    if (r.IsMainPeak(i))
      order.insert(order.begin(), i);
    else
      order.push_back(i);
  for (std::size_t i : order) {
    const RecordResult::Peak* p = &r.peaks[i];
    const bool main = r.IsMainPeak(i);
    const char* col = main ? kColors[1] : IsOrderLabel(p->label) ? kColors[0] : kColors[4];
    sp.VMark(p->frequency_Hz, col,
             main                     ? "main " + FormatNumber(p->frequency_Hz, 4, kNa) + " Hz"
             : IsOrderLabel(p->label) ? "K=" + std::to_string(p->order)
                                      : "");
  }
  if (r.spindle_rpm)
    for (int k = 1; k * *r.spindle_rpm / 60 < x1 && k <= 40; ++k) {
      bool marked = false;
      for (const auto& p : r.peaks) marked |= p.order == k;
      if (!marked) sp.VMark(k * *r.spindle_rpm / 60, "#9cf", "");
    }
  sp.Legend({{"main roughness peak", kColors[1]},
             {"spindle order", kColors[0]},
             {"other peak", kColors[4]}});
  return sp.Svg();
}

void RecordPlots(std::ostringstream& h, const Campaign& c, const RecordResult& r) {
  if (r.plot.excerpt_t_s.empty() || r.plot.spectrum_Hz.empty()) return;
  const std::string cap =
      EscName(r.file) + ": F = " + FormatNumber(r.load_N, 4, kNa) +
      " N, v_s = " + FormatNumber(r.speed_m_s, 4, kNa) + " m/s" +
      (r.spindle_rpm ? ", spindle " + FormatNumber(*r.spindle_rpm, 5, kNa) + " rpm" : "") + ". " +
      (r.main_peak ? "Main peak " + FormatNumber(r.main_peak->frequency_Hz, 6, kNa) + " &plusmn; " +
                         FormatNumber(r.main_peak->frequency_sigma_Hz, 2, kNa) + " Hz."
                   : "No clear roughness-induced peak: " + Esc(r.message) + ".") +
      (r.clipped ? " The gauge clipped." : "");
  h << "<h3>" << EscName(r.file) << "</h3>\n"
    << Figure(Esc(QuantityWord(r)), ExcerptSvg(r),
              "First 50 ms of the " + Esc(QuantityText(r)) + ". " + cap)
    << Figure("spectrum", SpectrumSvg(c, r),
              "Amplitude spectrum (" + Esc(signal::WindowName(c.analysis.window)) +
                  " window) with the peaks found; shaded: the "
                  "analysis band " +
                  FormatNumber(c.analysis.band_lo_Hz, 4, kNa) + "-" +
                  FormatNumber(c.analysis.band_hi_Hz, 4, kNa) +
                  " Hz, where the roughness-induced peak is sought; faint blue: spindle orders "
                  "without a peak. " +
                  cap);
}

// ---- Run: stage timings and the cache.

void RunAndTimings(std::ostringstream& h, const CampaignResult& R,
                   const std::vector<campaign::StageTime>& timings) {
  h << "<h2>Run</h2>\n<table id=\"timings\"><tr><th>stage</th><th>wall time [s]</th></tr>\n";
  for (const auto& s : timings)
    h << "<tr><td>" << Esc(s.stage) << "</td><td>" << FormatNumber(s.seconds, 3, kNa)
      << "</td></tr>\n";
  h << "</table>\n<p class=\"muted\">Cache: " << R.reused << " record(s) reused, " << R.analysed
    << " analysed. Outputs: summary.json, series.csv, peaks.csv, results.h5 "
       "(data_schema/results.md), this page.</p>\n";
}

}  // namespace
}  // namespace roughvib::report
