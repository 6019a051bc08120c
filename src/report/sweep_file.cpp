#include "report/sweep_file.h"

#include "study/run_summary.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "common/config.h"
#include "common/errors.h"
#include "io/atomic_file.h"
#include "io/hdf5_tree.h"

namespace roughvib::report {

void WriteSweepHdf5(const std::string& path, const study::SweepSpec& spec,
                    const std::vector<study::SweepPoint>& points, const SweepFileInfo& info) {
  const std::size_t n = spec.points();
  if (points.size() != n)
    throw Error(path + ": internal: " + std::to_string(points.size()) + " results for " +
                std::to_string(n) + " grid points");
  for (std::size_t i = 0; i < n; ++i)
    if (points[i].index != i)
      throw Error(path + ": internal: results out of order at grid point " + std::to_string(i));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  io::WriteFileAtomicWith(path, [&](const std::string& tmp) {
    io::Hdf5Tree h(tmp);
    h.Attr("/", "schema", "roughvib.sweep");
    h.Attr("/", "schema_version", "1.0");
    h.Attr("/", "provenance", info.provenance.dump());
    h.Attr("/", "sweep_file", spec.file);
    h.Attr("/", "sweep", spec.source.dump());
    h.Attr("/", "scene_file", spec.scene_file);
    h.Attr("/", "scene", config::ReadJsonFile(spec.scene_file).dump());
    h.Strings("/set", spec.set);
    h.AttrInt("/", "points", static_cast<std::int64_t>(n));
    h.Group("/axes");
    std::vector<std::string> keys;
    std::vector<std::int64_t> sizes;
    for (std::size_t k = 0; k < spec.axes.size(); ++k) {
      const auto& a = spec.axes[k];
      keys.push_back(a.key);
      sizes.push_back(static_cast<std::int64_t>(a.values.size()));
      char name[32];
      std::snprintf(name, sizeof name, "/axes/axis%03zu", k);
      const bool numeric = std::all_of(a.values.begin(), a.values.end(),
                                       [](const auto& v) { return v.is_number(); });
      if (numeric) {
        std::vector<double> v;
        for (const auto& x : a.values) v.push_back(x.get<double>());
        h.Doubles(name, v);
      } else {
        std::vector<std::string> v;
        for (const auto& x : a.values) v.push_back(x.is_string() ? x.get<std::string>() : x.dump());
        h.Strings(name, v);
      }
      h.Attr(name, "key", a.key);
    }
    h.Strings("/axes/keys", keys);
    h.Ints("/axes/sizes", sizes);

    const std::uint64_t A = spec.axes.size();
    std::vector<std::int64_t> index, impacts, ranks, nx, np;
    std::vector<std::string> overrides, regime, summary;
    std::vector<double> pen, period, xdotE, wall, px(n * study::kRunSummaryPeaks, nan),
        pp(n * study::kRunSummaryPeaks, nan);
    for (std::size_t i = 0; i < n; ++i) {
      const study::SweepPoint& p = points[i];
      for (auto v : spec.Index(i)) index.push_back(static_cast<std::int64_t>(v));
      overrides.push_back(nlohmann::json(p.overrides).dump());
      regime.push_back(p.regime);
      impacts.push_back(p.impacts);
      pen.push_back(p.max_penetration_m);
      period.push_back(p.impact_period_s.value_or(nan));
      xdotE.push_back(p.xdot_E_m_s.value_or(nan));
      nx.push_back(
          static_cast<std::int64_t>(std::min(p.peaks_xdot_Hz.size(), study::kRunSummaryPeaks)));
      np.push_back(
          static_cast<std::int64_t>(std::min(p.peaks_phidot_Hz.size(), study::kRunSummaryPeaks)));
      for (std::size_t k = 0; k < static_cast<std::size_t>(nx.back()); ++k)
        px[i * study::kRunSummaryPeaks + k] = p.peaks_xdot_Hz[k];
      for (std::size_t k = 0; k < static_cast<std::size_t>(np.back()); ++k)
        pp[i * study::kRunSummaryPeaks + k] = p.peaks_phidot_Hz[k];
      wall.push_back(p.wall_s);
      ranks.push_back(p.rank);
      summary.push_back(p.summary.dump());
    }
    const std::string g = "/points";
    h.Group(g);
    h.AttrInt(g, "count", static_cast<std::int64_t>(n));
    h.Ints(g + "/index", index, "", {n, A});
    h.Strings(g + "/overrides", overrides);
    h.Strings(g + "/regime", regime);
    h.Ints(g + "/impacts", impacts);
    h.Doubles(g + "/max_penetration_m", pen, "m");
    h.Doubles(g + "/impact_period_s", period, "s");
    h.Attr(g + "/impact_period_s", "missing", "NaN: no impacts in the second half of the run");
    h.Doubles(g + "/xdot_E_m_s", xdotE, "m/s");
    h.Attr(g + "/xdot_E_m_s", "missing", "NaN: no impacts in the second half of the run");
    h.Doubles(g + "/peaks_xdot_Hz", px, "Hz", {n, study::kRunSummaryPeaks});
    h.Attr(g + "/peaks_xdot_Hz", "missing", "NaN pads each row after peaks_xdot_count entries");
    h.Ints(g + "/peaks_xdot_count", nx);
    h.Doubles(g + "/peaks_phidot_Hz", pp, "Hz", {n, study::kRunSummaryPeaks});
    h.Attr(g + "/peaks_phidot_Hz", "missing", "NaN pads each row after peaks_phidot_count entries");
    h.Ints(g + "/peaks_phidot_count", np);
    h.Strings(g + "/summary", summary);
    h.Group("/timing");
    h.Doubles("/timing/wall_s", wall, "s");
    h.Ints("/timing/rank", ranks);
    h.Close();
  });
}

}  // namespace roughvib::report
