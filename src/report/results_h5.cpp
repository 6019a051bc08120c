#include "report/results_h5.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "campaign/analysis.h"
#include "io/atomic_file.h"
#include "io/hdf5_tree.h"
#include "report/internal/h5_columns.h"
#include "report/internal/result_fields.h"

namespace roughvib::report {
namespace {

using campaign::CampaignResult;
using campaign::OperatingPointResult;
using campaign::RecordResult;
using internal::H5Columns;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Lo(const fit::Interval& i) { return i.valid ? i.lo : kNaN; }
double Hi(const fit::Interval& i) { return i.valid ? i.hi : kNaN; }

// A derived estimate as {value, ci95_lo, ci95_hi}, NaN where there is none.
std::vector<double> ValueAndInterval(const fit::DerivedEstimate& k) {
  return {k.available ? k.value : kNaN, Lo(k.ci95), Hi(k.ci95)};
}

void WriteRoot(io::Hdf5Tree& t, const CampaignResult& r) {
  t.Attr("/", "schema", "roughvib.campaign-results");
  t.Attr("/", "schema_version", "1.1");
  t.Attr("/", "provenance", r.summary.at("provenance").dump());
  t.Attr("/", "campaign", r.campaign.manifest);
  t.Attr("/", "summary_json", r.summary.dump());
}

void WriteOperatingPoints(io::Hdf5Tree& t, const CampaignResult& r) {
  using P = OperatingPointResult;
  H5Columns<P> c(t, "/operating_points", r.points);
  c.Strings("file", &P::file);
  c.Strings("series", &P::series);
  c.Doubles("load_N", &P::load_N, "N");
  c.Doubles("speed_m_s", &P::speed_m_s, "m/s");
  c.Doubles("main_peak_Hz", &P::main_peak_Hz, "Hz");
  c.Doubles("main_peak_sigma_Hz", &P::main_peak_sigma_Hz, "Hz");
  c.Doubles("predicted_closed_form_Hz", &P::predicted_closed_form_Hz, "Hz");
  c.Doubles("predicted_sim_Hz", &P::predicted_sim_Hz, "Hz");
  c.Doubles("residual_Hz", &P::residual_Hz, "Hz");
  if (r.campaign.simulate.rough) {  // only when the manifest asked for rough-surface ensembles
    c.Doubles("predicted_rough_Hz", &P::predicted_rough_Hz, "Hz");
    c.Doubles("predicted_rough_sigma_Hz", &P::predicted_rough_sigma_Hz, "Hz");
    c.Doubles("predicted_rough_worn_Hz", &P::predicted_rough_worn_Hz, "Hz");
    c.Doubles("predicted_rough_worn_sigma_Hz", &P::predicted_rough_worn_sigma_Hz, "Hz");
    t.Attr(c.group(), "rough_ensemble_json", r.summary.at("rough_ensemble").dump());
  }
}

// Every record's peaks in one table, each row naming its record.
void WritePeaks(io::Hdf5Tree& t, const CampaignResult& r) {
  struct PeakRow : RecordResult::Peak {
    std::size_t record = 0;
    bool main = false;
  };
  std::vector<PeakRow> rows;
  for (std::size_t i = 0; i < r.records.size(); ++i)
    for (const auto& p : r.records[i].peaks)
      rows.push_back({p, i, internal::IsMainPeak(r.records[i], p)});
  H5Columns<PeakRow> c(t, "/peaks", rows);
  c.Ints("record", &PeakRow::record);
  c.Doubles("frequency_Hz", &PeakRow::frequency_Hz, "Hz");
  c.Doubles("frequency_sigma_Hz", &PeakRow::frequency_sigma_Hz, "Hz");
  c.Doubles("amplitude", &PeakRow::amplitude, "m");
  c.Doubles("snr_dB", &PeakRow::snr_dB, "dB");
  c.Doubles("width_Hz", &PeakRow::width_Hz, "Hz");
  c.Strings("label", &PeakRow::label);
  c.Ints("order", &PeakRow::order);
  c.Ints("main", &PeakRow::main);
}

void WriteRecords(io::Hdf5Tree& t, const CampaignResult& r) {
  using R = RecordResult;
  H5Columns<R> c(t, "/records", r.records);
  c.Strings("file", &R::file);
  c.Strings("mode", &R::mode);
  c.Strings("hash", &R::hash);
  c.Doubles("sample_rate_Hz", &R::sample_rate_Hz, "Hz");
  c.Doubles("duration_s", &R::duration_s, "s");
  c.Doubles("spindle_rpm", &R::spindle_rpm, "rpm");
  c.Ints("samples", &R::samples);
  // Per record: the reduced spectrum the report plots.
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    std::string name = std::to_string(i);
    name.insert(0, 1, 'r');  // (not "r" + ...: GCC 12 -Wrestrict false positive)
    const std::string rg = c.group() + "/" + name;
    t.Group(rg);
    t.Attr(rg, "file", r.records[i].file);
    t.Doubles(rg + "/spectrum_Hz", r.records[i].spectrum_Hz, "Hz");
    t.Doubles(rg + "/spectrum_amplitude", r.records[i].spectrum_amp, "m");
  }
}

void WriteFit(io::Hdf5Tree& t, const CampaignResult& r) {
  const auto& ft = *r.fit;
  using E = fit::ParameterEstimate;
  H5Columns<E> c(t, "/fit", ft.parameters);
  const std::string& g = c.group();
  t.Attr(g, "report_json", ft.ToJson().dump());
  t.Attr(g, "identifiability", ft.identifiability);
  t.Attr(g, "chi2", static_cast<double>(ft.chi2));
  t.Attr(g, "dof", static_cast<double>(ft.dof));
  c.Strings("parameter", &E::name);
  c.Strings("role", [](const E& p) { return internal::RoleName(p.role); });
  c.Doubles("value", &E::value, "parameter unit (xi_deg: deg)");
  c.Doubles(
      "ci95_lo", [](const E& p) { return Lo(p.ci95); }, "parameter unit");
  c.Doubles(
      "ci95_hi", [](const E& p) { return Hi(p.ci95); }, "parameter unit");
  c.Doubles("stderr", &E::stderr_, "parameter unit");
  t.Doubles(g + "/kappa", ValueAndInterval(ft.kappa), "1 (value, ci95_lo, ci95_hi)");
  if (r.fit_corrected && r.fit_corrected->ok()) {
    t.Doubles(g + "/kappa_sim_corrected", ValueAndInterval(r.fit_corrected->kappa),
              "1 (value, ci95_lo, ci95_hi)");
    t.Attr(g, "sim_corrected_report_json", r.fit_corrected->ToJson().dump());
    t.Attr(g, "sim_corrected_iterations", static_cast<double>(r.corrected_iterations));
  }
  using X = fit::EpsXiPoint;
  H5Columns<X> curve(t, g + "/eps_xi_curve", ft.eps_xi_curve);
  curve.Doubles("eps", &X::eps, "1");
  curve.Doubles("xi_deg", &X::xi_deg, "deg");
  curve.Doubles("xi_lo_deg", &X::xi_lo_deg, "deg");
  curve.Doubles("xi_hi_deg", &X::xi_hi_deg, "deg");
}

void Write(const CampaignResult& r, const std::string& path) {
  io::Hdf5Tree t(path);
  WriteRoot(t, r);
  WriteOperatingPoints(t, r);
  WritePeaks(t, r);
  WriteRecords(t, r);
  if (r.fit) WriteFit(t, r);
  t.Close();
}

}  // namespace

void WriteResultsH5File(const CampaignResult& r, const std::string& path) { Write(r, path); }

void WriteResultsH5(const CampaignResult& r, const std::string& path) {
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) { Write(r, tmp); });
}

}  // namespace roughvib::report
