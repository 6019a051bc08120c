#include "report/results_h5.h"

#include <hdf5.h>

#include <cmath>
#include <limits>
#include <vector>

#include "io/atomic_file.h"
#include "model/errors.h"
#include "model/provenance.h"
#include "report/campaign_analysis.h"

namespace roughvib::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct H {
  hid_t id;
  herr_t (*close)(hid_t);
  H(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), close(c) {
    if (id < 0) throw Error("results.h5: " + what);
  }
  ~H() {
    if (id >= 0) close(id);
  }
  H(const H&) = delete;
  H& operator=(const H&) = delete;
  operator hid_t() const { return id; }
};

void AttrStr(hid_t obj, const char* name, const std::string& v) {
  H type(H5Tcopy(H5T_C_S1), H5Tclose, "type");
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  H space(H5Screate(H5S_SCALAR), H5Sclose, "space");
  H a(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, std::string("attribute ") + name);
  const char* p = v.c_str();
  H5Awrite(a, type, &p);
}

void AttrNum(hid_t obj, const char* name, double v) {
  H space(H5Screate(H5S_SCALAR), H5Sclose, "space");
  H a(H5Acreate2(obj, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, std::string("attribute ") + name);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
}

void Doubles(hid_t g, const char* name, const std::vector<double>& v, const char* unit) {
  hsize_t dims[1] = {v.size()};
  H space(H5Screate_simple(1, dims, nullptr), H5Sclose, "space");
  H d(H5Dcreate2(g, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
      std::string("dataset ") + name);
  if (!v.empty()) H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  AttrStr(d, "units", unit);
}

void Strings(hid_t g, const char* name, const std::vector<std::string>& v) {
  H type(H5Tcopy(H5T_C_S1), H5Tclose, "type");
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hsize_t dims[1] = {v.size()};
  H space(H5Screate_simple(1, dims, nullptr), H5Sclose, "space");
  H d(H5Dcreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, std::string("dataset ") + name);
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  if (!p.empty()) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
}

void Ints(hid_t g, const char* name, const std::vector<long long>& v) {
  hsize_t dims[1] = {v.size()};
  H space(H5Screate_simple(1, dims, nullptr), H5Sclose, "space");
  H d(H5Dcreate2(g, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
      std::string("dataset ") + name);
  if (!v.empty()) H5Dwrite(d, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
}

double Or(const std::optional<double>& v) { return v ? *v : kNaN; }

void Write(const CampaignResult& r, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "cannot create " + path);
  AttrStr(f, "schema", "roughvib.campaign-results");
  AttrStr(f, "schema_version", "1.0");
  AttrStr(f, "provenance", r.summary.at("provenance").dump());
  AttrStr(f, "campaign", r.campaign.manifest);
  AttrStr(f, "summary_json", r.summary.dump());

  {
    H g(H5Gcreate2(f, "operating_points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
    std::vector<std::string> file, series;
    std::vector<double> F, v, fm, sm, fc, fsim, res;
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
    }
    Strings(g, "file", file);
    Strings(g, "series", series);
    Doubles(g, "load_N", F, "N");
    Doubles(g, "speed_m_s", v, "m/s");
    Doubles(g, "main_peak_Hz", fm, "Hz");
    Doubles(g, "main_peak_sigma_Hz", sm, "Hz");
    Doubles(g, "predicted_closed_form_Hz", fc, "Hz");
    Doubles(g, "predicted_sim_Hz", fsim, "Hz");
    Doubles(g, "residual_Hz", res, "Hz");
  }
  {
    H g(H5Gcreate2(f, "peaks", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
    std::vector<long long> rec, order, main;
    std::vector<double> fr, sg, amp, snr, w;
    std::vector<std::string> label;
    for (std::size_t i = 0; i < r.records.size(); ++i)
      for (const auto& p : r.records[i].peaks) {
        rec.push_back(static_cast<long long>(i));
        fr.push_back(p.frequency_Hz);
        sg.push_back(p.frequency_sigma_Hz);
        amp.push_back(p.amplitude);
        snr.push_back(p.snr_dB);
        w.push_back(p.width_Hz);
        label.push_back(p.label);
        order.push_back(p.order);
        main.push_back(r.records[i].main_peak && r.records[i].main_peak->frequency_Hz == p.frequency_Hz);
      }
    Ints(g, "record", rec);
    Doubles(g, "frequency_Hz", fr, "Hz");
    Doubles(g, "frequency_sigma_Hz", sg, "Hz");
    Doubles(g, "amplitude", amp, "m");
    Doubles(g, "snr_dB", snr, "dB");
    Doubles(g, "width_Hz", w, "Hz");
    Strings(g, "label", label);
    Ints(g, "order", order);
    Ints(g, "main", main);
  }
  {
    H g(H5Gcreate2(f, "records", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
    std::vector<std::string> file, mode, hash;
    std::vector<double> fs, dur, rpm;
    std::vector<long long> n;
    for (const auto& x : r.records) {
      file.push_back(x.file);
      mode.push_back(x.mode);
      hash.push_back(x.hash);
      fs.push_back(x.sample_rate_Hz);
      dur.push_back(x.duration_s);
      rpm.push_back(Or(x.spindle_rpm));
      n.push_back(static_cast<long long>(x.samples));
    }
    Strings(g, "file", file);
    Strings(g, "mode", mode);
    Strings(g, "hash", hash);
    Doubles(g, "sample_rate_Hz", fs, "Hz");
    Doubles(g, "duration_s", dur, "s");
    Doubles(g, "spindle_rpm", rpm, "rpm");
    Ints(g, "samples", n);
    // Per record: the reduced spectrum the report plots.
    for (std::size_t i = 0; i < r.records.size(); ++i) {
      std::string name = std::to_string(i);
      name.insert(0, 1, 'r');  // (not "r" + ...: GCC 12 -Wrestrict false positive)
      H rg(H5Gcreate2(g, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
      AttrStr(rg, "file", r.records[i].file);
      Doubles(rg, "spectrum_Hz", r.records[i].spectrum_Hz, "Hz");
      Doubles(rg, "spectrum_amplitude", r.records[i].spectrum_amp, "m");
    }
  }
  if (r.fit) {
    const auto& ft = *r.fit;
    H g(H5Gcreate2(f, "fit", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
    AttrStr(g, "report_json", ft.ToJson().dump());
    AttrStr(g, "identifiability", ft.identifiability);
    AttrNum(g, "chi2", ft.chi2);
    AttrNum(g, "dof", ft.dof);
    std::vector<std::string> name, role;
    std::vector<double> val, lo, hi, se;
    for (const auto& p : ft.parameters) {
      name.push_back(p.name);
      role.push_back(p.role == fit::ParameterEstimate::Role::kFree ? "free"
                     : p.role == fit::ParameterEstimate::Role::kPrior ? "prior" : "fixed");
      val.push_back(p.value);
      lo.push_back(p.ci95.valid ? p.ci95.lo : kNaN);
      hi.push_back(p.ci95.valid ? p.ci95.hi : kNaN);
      se.push_back(p.stderr_ ? *p.stderr_ : kNaN);
    }
    Strings(g, "parameter", name);
    Strings(g, "role", role);
    Doubles(g, "value", val, "parameter unit (xi_deg: deg)");
    Doubles(g, "ci95_lo", lo, "parameter unit");
    Doubles(g, "ci95_hi", hi, "parameter unit");
    Doubles(g, "stderr", se, "parameter unit");
    Doubles(g, "kappa", {ft.kappa.available ? ft.kappa.value : kNaN,
                         ft.kappa.ci95.valid ? ft.kappa.ci95.lo : kNaN,
                         ft.kappa.ci95.valid ? ft.kappa.ci95.hi : kNaN}, "1 (value, ci95_lo, ci95_hi)");
    if (r.fit_corrected && r.fit_corrected->ok()) {
      const auto& k = r.fit_corrected->kappa;
      Doubles(g, "kappa_sim_corrected", {k.available ? k.value : kNaN, k.ci95.valid ? k.ci95.lo : kNaN,
                                         k.ci95.valid ? k.ci95.hi : kNaN}, "1 (value, ci95_lo, ci95_hi)");
      AttrStr(g, "sim_corrected_report_json", r.fit_corrected->ToJson().dump());
      AttrNum(g, "sim_corrected_iterations", r.corrected_iterations);
    }
    std::vector<double> e, x, xl, xh;
    for (const auto& p : ft.eps_xi_curve) {
      e.push_back(p.eps);
      x.push_back(p.xi_deg);
      xl.push_back(p.xi_lo_deg);
      xh.push_back(p.xi_hi_deg);
    }
    H cg(H5Gcreate2(g, "eps_xi_curve", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
    Doubles(cg, "eps", e, "1");
    Doubles(cg, "xi_deg", x, "deg");
    Doubles(cg, "xi_lo_deg", xl, "deg");
    Doubles(cg, "xi_hi_deg", xh, "deg");
  }
}

}  // namespace

void WriteResultsH5(const CampaignResult& r, const std::string& path) {
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) { Write(r, tmp); });
}

}  // namespace roughvib::report
