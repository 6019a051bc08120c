#include "report/results_h5.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/hdf5_tree.h"
#include "report/internal/h5_table.h"
#include "report/internal/result_fields.h"

namespace roughvib::report {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
double Lo(const fit::Interval& i) { return i.valid ? i.lo : kNaN; }
double Hi(const fit::Interval& i) { return i.valid ? i.hi : kNaN; }
}  // namespace

namespace internal {

const output::Description<fit::ParameterEstimate>& FitParameterColumns() {
  static const auto d =
      output::Description<fit::ParameterEstimate>(
          "fit parameter", "A parameter of the closed-form fit.", output::kTable)
          .Add("parameter", &fit::ParameterEstimate::name, output::Doc("eps, xi_deg, kr, scale."))
          .Computed(
              "role", [](const fit::ParameterEstimate& p) { return std::string(RoleName(p.role)); },
              output::Doc("free | prior | fixed."))
          .Add("value", &fit::ParameterEstimate::value,
               output::Doc("Its value (xi_deg in deg).").Unit("parameter unit (xi_deg: deg)"))
          .Computed(
              "ci95_lo", [](const fit::ParameterEstimate& p) { return Lo(p.ci95); },
              output::Doc("Its 95% interval's lower end (NaN: none).").Unit("parameter unit"))
          .Computed(
              "ci95_hi", [](const fit::ParameterEstimate& p) { return Hi(p.ci95); },
              output::Doc("Its upper end.").Unit("parameter unit"))
          .Add("stderr", &fit::ParameterEstimate::stderr_,
               output::Doc("Its standard error (NaN: not identifiable).").Unit("parameter unit"));
  return d;
}

const output::Description<fit::EpsXiPoint>& EpsXiColumns() {
  static const auto d =
      output::Description<fit::EpsXiPoint>(
          "eps-xi point", "A point of the eps-xi curve of equal fit.", output::kTable)
          .Add("eps", &fit::EpsXiPoint::eps, output::Doc("Restitution.").Unit("1"))
          .Add("xi_deg", &fit::EpsXiPoint::xi_deg,
               output::Doc("The sawtooth angle that fits with it.").Unit("deg"))
          .Add("xi_lo_deg", &fit::EpsXiPoint::xi_lo_deg,
               output::Doc("Its 95% band's lower end.").Unit("deg"))
          .Add("xi_hi_deg", &fit::EpsXiPoint::xi_hi_deg, output::Doc("Its upper end.").Unit("deg"));
  return d;
}

}  // namespace internal

namespace {

using campaign::CampaignOutputs;
using internal::TableRows;
using internal::WriteColumns;

// A derived estimate as {value, ci95_lo, ci95_hi}, NaN where there is none.
std::vector<double> ValueAndInterval(const fit::DerivedEstimate& k) {
  return {k.available ? k.value : kNaN, Lo(k.ci95), Hi(k.ci95)};
}

void WriteRoot(io::Hdf5Tree& t, const CampaignOutputs& o) {
  t.Attr("/", "schema", "roughvib.campaign-results");
  t.Attr("/", "schema_version", "1.1");
  t.Attr("/", "provenance", o.provenance.dump());
  t.Attr("/", "campaign", o.campaign.manifest);
  t.Attr("/", "summary_json", campaign::SummaryJson(o).dump());
}

void WriteOperatingPoints(io::Hdf5Tree& t, const CampaignOutputs& o) {
  const bool rough = o.rough_ensemble.has_value();  // the manifest asked for rough ensembles
  internal::TableOptions opt;
  opt.holds = [rough](const std::string& condition) {
    return condition == campaign::kWhenRough && rough;
  };
  const auto& d = campaign::OperatingPointFields();
  WriteColumns(t, "/operating_points", *d.schema(), TableRows(d, o.operating_points), opt);
  if (rough)
    t.Attr("/operating_points", "rough_ensemble_json",
           campaign::RoughEnsembleFields().Write(*o.rough_ensemble, output::kSummary).dump());
}

// The records' common channel unit ("" when they differ or there are none).
std::string CommonUnit(const CampaignOutputs& o) {
  std::string u = o.records.empty() ? "" : o.records.front().unit;
  for (const auto& r : o.records)
    if (r.unit != u) return "";
  return u;
}

// Every record's peaks in one table, each row naming its record; amplitudes in its unit.
void WritePeaks(io::Hdf5Tree& t, const CampaignOutputs& o) {
  internal::TableOptions opt;
  for (const auto& p : o.peaks) opt.row_units.push_back(o.records.at(p.record).unit);
  opt.unit_without_rows = CommonUnit(o);
  const auto& d = campaign::PeakRowFields();
  WriteColumns(t, "/peaks", *d.schema(), TableRows(d, o.peaks), opt);
}

// One row per record, and per record a group with the reduced spectrum the report plots.
void WriteRecords(io::Hdf5Tree& t, const CampaignOutputs& o) {
  const auto& d = campaign::RecordFields();
  const std::vector<nlohmann::json> rows = TableRows(d, o.records);
  WriteColumns(t, "/records", *d.schema(), rows);
  for (std::size_t i = 0; i < o.records.size(); ++i) {
    std::string name = std::to_string(i);
    name.insert(0, 1, 'r');  // (not "r" + ...: GCC 12 -Wrestrict false positive)
    const std::string rg = "/records/" + name;
    t.Group(rg);
    t.Attr(rg, "file", o.records[i].file);
    internal::WriteArrays(t, rg, *d.schema(), rows[i], o.records[i].unit);
  }
}

void WriteFit(io::Hdf5Tree& t, const CampaignOutputs& o) {
  const fit::FitResult& ft = *o.fit;
  const std::string g = "/fit";
  const auto& p = internal::FitParameterColumns();
  WriteColumns(t, g, *p.schema(), TableRows(p, ft.parameters));
  t.Attr(g, "report_json", ft.ToJson().dump());
  t.Attr(g, "identifiability", ft.identifiability);
  t.Attr(g, "chi2", static_cast<double>(ft.chi2));
  t.Attr(g, "dof", static_cast<double>(ft.dof));
  t.Doubles(g + "/kappa", ValueAndInterval(ft.kappa), "1 (value, ci95_lo, ci95_hi)");
  if (o.fit_sim_corrected && o.fit_sim_corrected->ok()) {
    t.Doubles(g + "/kappa_sim_corrected", ValueAndInterval(o.fit_sim_corrected->kappa),
              "1 (value, ci95_lo, ci95_hi)");
    t.Attr(g, "sim_corrected_report_json", o.fit_sim_corrected->ToJson().dump());
    t.Attr(g, "sim_corrected_iterations", static_cast<double>(o.fit_sim_corrected_iterations));
  }
  const auto& x = internal::EpsXiColumns();
  WriteColumns(t, g + "/eps_xi_curve", *x.schema(), TableRows(x, ft.eps_xi_curve));
}

void Write(const CampaignOutputs& o, const std::string& path) {
  io::Hdf5Tree t(path);
  WriteRoot(t, o);
  WriteOperatingPoints(t, o);
  WritePeaks(t, o);
  WriteRecords(t, o);
  if (o.fit) WriteFit(t, o);
  t.Close();
}

}  // namespace

void WriteResultsH5File(const CampaignOutputs& o, const std::string& path) { Write(o, path); }

void WriteResultsH5(const CampaignOutputs& o, const std::string& path) {
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) { Write(o, tmp); });
}

}  // namespace roughvib::report
