#include "report/run_file.h"

#include "study/run_summary.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>

#include "common/errors.h"
#include "common/provenance.h"
#include "io/atomic_file.h"
#include "io/hdf5_record.h"
#include "io/hdf5_tree.h"
#include "report/internal/h5_columns.h"
#include "signal/spectral_peaks.h"

namespace roughvib::report {

namespace {

void WriteSimulationGroup(io::Hdf5Tree& h, const sim::Scene& scene, const sim::SimulationResult& r,
                          const nlohmann::json& summary, const RunFileInfo& info) {
  const nlohmann::json scene_json = sim::SceneToJson(scene);
  nlohmann::json prov = Provenance(info.command);
  prov["scene_file"] = info.scene_file;
  prov["overrides"] = info.overrides;
  prov["seeds"] = study::SceneSeeds(scene_json);
  prov["wall_s"] = r.summary.wall_s;
  prov["simulated_s"] = r.summary.simulated_s;
  h.Group("/simulation");
  h.Attr("/simulation", "schema", "roughvib.run");
  h.Attr("/simulation", "schema_version", "1.0");
  h.Attr("/simulation", "provenance", prov.dump());
  h.Attr("/simulation", "scene", scene_json.dump());
  h.Attr("/simulation", "scene_file", info.scene_file);
  h.Attr("/simulation", "overrides", nlohmann::json(info.overrides).dump());
  h.Attr("/simulation", "wall_s", r.summary.wall_s);
  h.Attr("/simulation", "wall_s_units", "s");

  // Summary: the whole --json summary as one attribute, the main numbers as datasets with units.
  h.Group("/simulation/summary");
  h.Attr("/simulation/summary", "json", summary.dump());
  h.ScalarString("/simulation/summary/regime", summary.at("regime").get<std::string>());
  h.ScalarDouble("/simulation/summary/regime_time_s", r.summary.regime_time_s, "s");
  h.ScalarInt("/simulation/summary/impacts", r.summary.impacts);
  h.ScalarDouble("/simulation/summary/max_penetration_m", r.summary.max_penetration_m, "m");
  h.ScalarDouble("/simulation/summary/wall_s", r.summary.wall_s, "s");
  h.ScalarDouble("/simulation/summary/simulated_s", r.summary.simulated_s, "s");
  if (r.summary.impact_period_s)
    h.ScalarDouble("/simulation/summary/impact_period_s", *r.summary.impact_period_s, "s");
  if (r.summary.xdot_E_m_s)
    h.ScalarDouble("/simulation/summary/xdot_E_m_s", *r.summary.xdot_E_m_s, "m/s");
  h.Doubles("/simulation/summary/peaks_xdot_Hz",
            summary.at("peaks_xdot_Hz").get<std::vector<double>>(), "Hz");
  h.Doubles("/simulation/summary/peaks_phidot_Hz",
            summary.at("peaks_phidot_Hz").get<std::vector<double>>(), "Hz");
  h.Strings("/simulation/summary/built", r.summary.built);

  // Impact log: one row per impact; the per-contact values of impact i are rows
  // contact_offset[i] .. contact_offset[i+1]-1 of the contact arrays (CSR layout).
  using I = sim::ImpactRecord;
  internal::H5Columns<I> c(h, "/simulation/impacts", r.impacts);
  const std::string& g = c.group();
  h.AttrInt(g, "recorded", scene.output.impacts ? 1 : 0);
  h.AttrInt(g, "count", static_cast<std::int64_t>(r.impacts.size()));
  c.Doubles("t_s", &I::t_s, "s");
  c.Ints("lcp_size", &I::lcp_size);
  c.Ints("pivots", &I::pivots);
  c.Doubles("penetration_m", &I::penetration_m, "m");
  c.Doubles("x_m", &I::x_m, "m");
  c.Doubles("phi_rad", &I::phi_rad, "rad");
  c.Doubles("xdot_after_m_s", &I::xdot_after_m_s, "m/s");
  c.Doubles("phidot_after_rad_s", &I::phidot_after_rad_s, "rad/s");
  c.Ints("sticks", &I::sticks);
  std::vector<std::int64_t> off{0}, contact;
  std::vector<double> pn, pt, gap;
  for (const auto& im : r.impacts) {
    for (std::size_t k = 0; k < im.contacts.size(); ++k) {
      contact.push_back(im.contacts[k]);
      pn.push_back(k < im.normal_N_s.size() ? im.normal_N_s[k] : 0.0);
      pt.push_back(k < im.tangential_N_s.size() ? im.tangential_N_s[k] : 0.0);
      gap.push_back(k < im.gap_m.size() ? im.gap_m[k] : 0.0);
    }
    off.push_back(static_cast<std::int64_t>(contact.size()));
  }
  h.Ints(g + "/contact_offset", off);
  h.Ints(g + "/contact", contact);
  h.Doubles(g + "/normal_N_s", pn, "N s");
  h.Doubles(g + "/tangential_N_s", pt, "N s");
  h.Doubles(g + "/gap_m", gap, "m");
}

}  // namespace

void WriteRunHdf5(const std::string& path, const sim::Scene& scene, const sim::SimulationResult& r,
                  const nlohmann::json& summary, const RunFileInfo& info) {
  io::Record rec;
  rec.source_file = info.scene_file;
  rec.source_format = "simulation";
  rec.operating_point.load_N = scene.load_N;
  rec.operating_point.speed_m_s = scene.speed_m_s;
  rec.slider.mass_kg = scene.body.mass_kg;
  if (scene.body.kind == sim::BodyKind::kSlider) rec.slider.width_m = scene.body.width_m;
  rec.attributes["simulated"] = true;
  rec.attributes["scene_file"] = info.scene_file;
  for (const auto& w : r.summary.warnings) rec.warnings.push_back(w);
  // Channels in the scene's order (the series map is sorted by name).
  for (const auto& name : scene.output.channels) {
    auto it = r.series.channels.find(name);
    if (it == r.series.channels.end()) continue;
    io::Channel c;
    c.name = name;
    c.unit = sim::ChannelUnit(name);
    c.original_unit = c.unit;
    c.dt_s = r.series.dt_s;
    rec.channels.push_back(std::move(c));
  }
  io::Hdf5WriteOptions wo;
  wo.command = info.command;
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) {
    {
      io::Hdf5RecordWriter w(tmp, wo);
      for (const auto& c : rec.channels) {
        const std::size_t k = w.AddChannel(c);
        const auto& s = r.series.channels.at(c.name);
        w.Append(k, s.data(), s.size());
      }
      w.Finish(rec);
    }
    io::Hdf5Tree h(tmp, io::Hdf5Tree::Mode::kAppend);
    WriteSimulationGroup(h, scene, r, summary, info);
    h.Close();
  });
}

}  // namespace roughvib::report
