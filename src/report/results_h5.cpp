#include "report/results_h5.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "io/atomic_file.h"
#include "io/hdf5_tree.h"
#include "common/errors.h"
#include "common/provenance.h"
#include "campaign/analysis.h"
#include "report/internal/result_fields.h"

namespace roughvib::report {
namespace {

using campaign::CampaignResult;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Or(const std::optional<double>& v) { return v ? *v : kNaN; }

void Write(const CampaignResult& r, const std::string& path) {
  io::Hdf5Tree t(path);
  t.Attr("/", "schema", "roughvib.campaign-results");
  t.Attr("/", "schema_version", "1.1");
  t.Attr("/", "provenance", r.summary.at("provenance").dump());
  t.Attr("/", "campaign", r.campaign.manifest);
  t.Attr("/", "summary_json", r.summary.dump());

  {
    const std::string g = "/operating_points";
    t.Group(g);
    std::vector<std::string> file, series;
    std::vector<double> F, v, fm, sm, fc, fsim, res, fr, frs, fw, fws;
    for (const auto& p : r.points) {
      file.push_back(p.file);
      series.push_back(p.series);
      F.push_back(p.load_N);
      v.push_back(p.speed_m_s);
      fm.push_back(Or(p.main_peak_Hz));
      sm.push_back(Or(p.main_peak_sigma_Hz));
      fc.push_back(Or(p.predicted_closed_form_Hz));
      fsim.push_back(Or(p.predicted_sim_Hz));
      res.push_back(Or(p.residual_Hz));
      fr.push_back(Or(p.predicted_rough_Hz));
      frs.push_back(Or(p.predicted_rough_sigma_Hz));
      fw.push_back(Or(p.predicted_rough_worn_Hz));
      fws.push_back(Or(p.predicted_rough_worn_sigma_Hz));
    }
    t.Strings(g + "/file", file);
    t.Strings(g + "/series", series);
    t.Doubles(g + "/load_N", F, "N");
    t.Doubles(g + "/speed_m_s", v, "m/s");
    t.Doubles(g + "/main_peak_Hz", fm, "Hz");
    t.Doubles(g + "/main_peak_sigma_Hz", sm, "Hz");
    t.Doubles(g + "/predicted_closed_form_Hz", fc, "Hz");
    t.Doubles(g + "/predicted_sim_Hz", fsim, "Hz");
    t.Doubles(g + "/residual_Hz", res, "Hz");
    if (r.campaign.simulate.rough) {  // only when the manifest asked for rough-surface ensembles
      t.Doubles(g + "/predicted_rough_Hz", fr, "Hz");
      t.Doubles(g + "/predicted_rough_sigma_Hz", frs, "Hz");
      t.Doubles(g + "/predicted_rough_worn_Hz", fw, "Hz");
      t.Doubles(g + "/predicted_rough_worn_sigma_Hz", fws, "Hz");
      t.Attr(g, "rough_ensemble_json", r.summary.at("rough_ensemble").dump());
    }
  }
  {
    const std::string g = "/peaks";
    t.Group(g);
    std::vector<std::int64_t> rec, order, main;
    std::vector<double> fr, sg, amp, snr, w;
    std::vector<std::string> label;
    for (std::size_t i = 0; i < r.records.size(); ++i)
      for (const auto& p : r.records[i].peaks) {
        rec.push_back(static_cast<std::int64_t>(i));
        fr.push_back(p.frequency_Hz);
        sg.push_back(p.frequency_sigma_Hz);
        amp.push_back(p.amplitude);
        snr.push_back(p.snr_dB);
        w.push_back(p.width_Hz);
        label.push_back(p.label);
        order.push_back(p.order);
        main.push_back(internal::IsMainPeak(r.records[i], p));
      }
    t.Ints(g + "/record", rec);
    t.Doubles(g + "/frequency_Hz", fr, "Hz");
    t.Doubles(g + "/frequency_sigma_Hz", sg, "Hz");
    t.Doubles(g + "/amplitude", amp, "m");
    t.Doubles(g + "/snr_dB", snr, "dB");
    t.Doubles(g + "/width_Hz", w, "Hz");
    t.Strings(g + "/label", label);
    t.Ints(g + "/order", order);
    t.Ints(g + "/main", main);
  }
  {
    const std::string g = "/records";
    t.Group(g);
    std::vector<std::string> file, mode, hash;
    std::vector<double> fs, dur, rpm;
    std::vector<std::int64_t> n;
    for (const auto& x : r.records) {
      file.push_back(x.file);
      mode.push_back(x.mode);
      hash.push_back(x.hash);
      fs.push_back(x.sample_rate_Hz);
      dur.push_back(x.duration_s);
      rpm.push_back(Or(x.spindle_rpm));
      n.push_back(static_cast<std::int64_t>(x.samples));
    }
    t.Strings(g + "/file", file);
    t.Strings(g + "/mode", mode);
    t.Strings(g + "/hash", hash);
    t.Doubles(g + "/sample_rate_Hz", fs, "Hz");
    t.Doubles(g + "/duration_s", dur, "s");
    t.Doubles(g + "/spindle_rpm", rpm, "rpm");
    t.Ints(g + "/samples", n);
    // Per record: the reduced spectrum the report plots.
    for (std::size_t i = 0; i < r.records.size(); ++i) {
      std::string name = std::to_string(i);
      name.insert(0, 1, 'r');  // (not "r" + ...: GCC 12 -Wrestrict false positive)
      const std::string rg = g + "/" + name;
      t.Group(rg);
      t.Attr(rg, "file", r.records[i].file);
      t.Doubles(rg + "/spectrum_Hz", r.records[i].spectrum_Hz, "Hz");
      t.Doubles(rg + "/spectrum_amplitude", r.records[i].spectrum_amp, "m");
    }
  }
  if (r.fit) {
    const auto& ft = *r.fit;
    const std::string g = "/fit";
    t.Group(g);
    t.Attr(g, "report_json", ft.ToJson().dump());
    t.Attr(g, "identifiability", ft.identifiability);
    t.Attr(g, "chi2", static_cast<double>(ft.chi2));
    t.Attr(g, "dof", static_cast<double>(ft.dof));
    std::vector<std::string> name, role;
    std::vector<double> val, lo, hi, se;
    for (const auto& p : ft.parameters) {
      name.push_back(p.name);
      role.push_back(internal::RoleName(p.role));
      val.push_back(p.value);
      lo.push_back(p.ci95.valid ? p.ci95.lo : kNaN);
      hi.push_back(p.ci95.valid ? p.ci95.hi : kNaN);
      se.push_back(p.stderr_ ? *p.stderr_ : kNaN);
    }
    t.Strings(g + "/parameter", name);
    t.Strings(g + "/role", role);
    t.Doubles(g + "/value", val, "parameter unit (xi_deg: deg)");
    t.Doubles(g + "/ci95_lo", lo, "parameter unit");
    t.Doubles(g + "/ci95_hi", hi, "parameter unit");
    t.Doubles(g + "/stderr", se, "parameter unit");
    t.Doubles(g + "/kappa", {ft.kappa.available ? ft.kappa.value : kNaN,
                         ft.kappa.ci95.valid ? ft.kappa.ci95.lo : kNaN,
                         ft.kappa.ci95.valid ? ft.kappa.ci95.hi : kNaN}, "1 (value, ci95_lo, ci95_hi)");
    if (r.fit_corrected && r.fit_corrected->ok()) {
      const auto& k = r.fit_corrected->kappa;
      t.Doubles(g + "/kappa_sim_corrected", {k.available ? k.value : kNaN, k.ci95.valid ? k.ci95.lo : kNaN,
                                         k.ci95.valid ? k.ci95.hi : kNaN}, "1 (value, ci95_lo, ci95_hi)");
      t.Attr(g, "sim_corrected_report_json", r.fit_corrected->ToJson().dump());
      t.Attr(g, "sim_corrected_iterations", static_cast<double>(r.corrected_iterations));
    }
    std::vector<double> e, x, xl, xh;
    for (const auto& p : ft.eps_xi_curve) {
      e.push_back(p.eps);
      x.push_back(p.xi_deg);
      xl.push_back(p.xi_lo_deg);
      xh.push_back(p.xi_hi_deg);
    }
    const std::string cg = g + "/eps_xi_curve";
    t.Group(cg);
    t.Doubles(cg + "/eps", e, "1");
    t.Doubles(cg + "/xi_deg", x, "deg");
    t.Doubles(cg + "/xi_lo_deg", xl, "deg");
    t.Doubles(cg + "/xi_hi_deg", xh, "deg");
  }
  t.Close();
}

}  // namespace

void WriteResultsH5(const CampaignResult& r, const std::string& path) {
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) { Write(r, tmp); });
}

}  // namespace roughvib::report
