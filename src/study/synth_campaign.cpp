#include "study/synth_campaign.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/format.h"
#include "common/provenance.h"
#include "io/atomic_file.h"
#include "io/hdf5_record.h"
#include "sim/engine.h"
#include "sim/scene_values.h"

namespace roughvib::study {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// The rig's scene: Sec. 4.3's two-contact slider on the sawtooth with the true parameters, all
// four channels written.
sim::Scene RigScene(const SynthCampaignOptions& o, double load_N, double speed_m_s,
                    double duration_s) {
  const sim::SceneValues v{.body_kind = sim::BodyKind::kSlider,
                           .mass_kg = o.mass_kg,
                           .width_m = o.width_m,
                           .kl = o.kl,
                           .contacts_kind = sim::ContactsKind::kPair,
                           .kr = o.kr,
                           .surface_kind = sim::SurfaceKind::kSawtooth,
                           .xi_rad = model::DegToRad(o.xi_deg),
                           .tooth_height_m = o.tooth_height_m,
                           .load_N = load_N,
                           .speed_m_s = speed_m_s,
                           .eps = o.eps,
                           .eps_T = 0.0,
                           .friction = 0.0,  // Eq. (40) has no friction (Sec. 6)
                           .duration_s = duration_s,
                           .sample_rate_Hz = o.sample_rate_Hz,
                           .channels = std::vector<std::string>{"x", "phi", "xdot", "phidot"},
                           .impacts = false};
  return sim::WithValues(sim::Scene{}, v, "the synth options");
}

void CheckBouncing(const sim::SimulationResult& r, const std::string& what) {
  if (r.summary.regime != sim::Regime::kBouncing)
    throw RunFailed(what + ": the simulation ended in regime " + sim::RegimeName(r.summary.regime) +
                    " (" + r.summary.message + ")");
}

// The gauge chain applied to the true displacement (see the header).
struct Gauge {
  const SynthCampaignOptions& o;
  std::mt19937_64 rng;
  long clipped = 0;
  std::vector<double> Measure(std::vector<double> x, const std::vector<double>& runout) {
    const std::size_t n = x.size();
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(std::max<std::size_t>(1, n));
    for (std::size_t k = 0; k < n; ++k) x[k] = x[k] - mean + runout[k];
    // 2nd-order Butterworth low-pass (bilinear transform with pre-warping) at the bandwidth.
    const double K =
        std::tan(kPi * std::min(o.gauge_bandwidth_Hz, 0.49 * o.sample_rate_Hz) / o.sample_rate_Hz);
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * K + K * K);
    const double b0 = K * K * norm, b1 = 2 * b0, b2 = b0;
    const double a1 = 2.0 * (K * K - 1.0) * norm, a2 = (1.0 - std::sqrt(2.0) * K + K * K) * norm;
    double x1 = x.empty() ? 0 : x[0], x2 = x1, y1 = x1, y2 = x1;  // start in steady state
    std::normal_distribution<double> noise(0.0, o.gauge_noise_m);
    for (std::size_t k = 0; k < n; ++k) {
      const double y = b0 * x[k] + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = x[k];
      y2 = y1;
      y1 = y;
      double v = y + noise(rng);
      if (v > o.gauge_range_m || v < -o.gauge_range_m) ++clipped;
      v = std::clamp(v, -o.gauge_range_m, o.gauge_range_m);
      x[k] = o.gauge_resolution_m * std::round(v / o.gauge_resolution_m);
    }
    return x;
  }
};

// Spindle runout at the harmonics of rpm(t) / 60, with random phases.
std::vector<double> Runout(const SynthCampaignOptions& o, const std::vector<double>& rpm, double dt,
                           std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 2 * kPi);
  std::vector<double> phase0(o.runout_m.size());
  for (auto& p : phase0) p = u(rng);
  std::vector<double> out(rpm.size(), 0.0);
  double angle = 0;  // spindle angle [rad]
  for (std::size_t k = 0; k < rpm.size(); ++k) {
    double v = 0;
    for (std::size_t h = 0; h < o.runout_m.size(); ++h)
      v += o.runout_m[h] * std::sin((h + 1.0) * angle + phase0[h]);
    out[k] = v;
    angle += 2 * kPi * rpm[k] / 60.0 * dt;
  }
  return out;
}

io::Record MakeRecord(const SynthCampaignOptions& o, std::vector<double> gauge_m) {
  io::Record r;
  io::Channel c;
  c.name = "displacement";
  c.unit = "m";
  c.original_unit = "m";
  c.dt_s = 1.0 / o.sample_rate_Hz;
  c.samples = std::move(gauge_m);
  r.channels.push_back(std::move(c));
  r.surface = o.surface;
  r.slider.mass_kg = o.mass_kg;
  r.slider.width_m = o.width_m;
  r.gauge.model = o.gauge_model;
  r.gauge.range_m = o.gauge_range_m;
  r.gauge.resolution_m = o.gauge_resolution_m;
  r.gauge.bandwidth_Hz = o.gauge_bandwidth_Hz;
  r.source_format = "hdf5";
  r.attributes["synthetic"] = true;
  r.attributes["generator"] = "roughvib synth";
  r.attributes["true_parameters"] = {
      {"eps", o.eps}, {"xi_deg", o.xi_deg}, {"tooth_height_m", o.tooth_height_m}};
  return r;
}

void Write(const SynthCampaignOptions& o, io::Record& r, const std::string& name, long clipped) {
  if (clipped > 0)
    r.warnings.push_back(name +
                         ": channel \"displacement\": gauge clipping: " + std::to_string(clipped) +
                         " samples beyond the range +-" + FormatNumber(o.gauge_range_m, 6) + " m");
  io::Hdf5WriteOptions w;
  w.deflate_level = 9;
  w.integer_quantum["displacement"] = o.gauge_resolution_m;
  w.command = o.command;
  r.source_file = name;
  io::WriteHdf5Record(r, (fs::path(o.out_dir) / name).string(), w);
}

}  // namespace

SynthCampaignSummary SynthesizeCampaign(const SynthCampaignOptions& o) {
  if (o.out_dir.empty()) throw Error("synth: no output folder (-o DIR)");
  if (!(o.sample_rate_Hz > 0) || !(o.duration_s > 0))
    throw Error("synth: sample rate and duration must be > 0");
  if (!(o.gauge_range_m > 0) || !(o.gauge_resolution_m > 0))
    throw Error("synth: --gauge-range-m and --gauge-resolution-m must be > 0 (got " +
                FormatNumber(o.gauge_range_m, 6) + " and " + FormatNumber(o.gauge_resolution_m, 6) +
                ")");
  if (o.gauge_range_m / o.gauge_resolution_m > 32767)
    throw Error(
        "synth: range / resolution = " + FormatNumber(o.gauge_range_m / o.gauge_resolution_m, 6) +
        " does not fit the 16-bit integer storage");
  const auto t0 = std::chrono::steady_clock::now();
  const ProgressReporter progress(o.progress, "synth");
  fs::create_directories(o.out_dir);
  SynthCampaignSummary sum;
  nlohmann::json recs = nlohmann::json::array();
  const double dt = 1.0 / o.sample_rate_Hz;
  std::size_t index = 0;

  struct Point {
    double load_N, speed_m_s;
    bool in_manifest;
  };
  std::vector<Point> points;
  for (double F : o.loads_N) points.push_back({F, o.load_series_speed_m_s, true});
  for (double v : o.speeds_m_s)
    points.push_back({o.speed_series_load_N, v, !o.manifest_omits_speed_series_points});

  for (const auto& p : points) {
    std::mt19937_64 rng(o.seed + index);
    // Spindle: the 3600 rpm disk if the track fits it, else the 5400 rpm one.
    double rpm = o.rpm_low;
    if (p.speed_m_s / (2 * kPi * o.rpm_low / 60.0) > o.max_radius_m) rpm = o.rpm_high;
    sim::Scene s = RigScene(o, p.load_N, p.speed_m_s, o.duration_s);
    const double lambda = o.tooth_height_m / std::tan(s.surface.xi_rad);
    s.surface.phase_m = std::uniform_real_distribution<double>(0.0, lambda)(rng);
    s.output.channels = {"x"};
    const std::string name = "rec-" + std::string(index < 9 ? "0" : "") +
                             std::to_string(index + 1) + "-F" + FormatNumber(p.load_N, 3) + "N-v" +
                             FormatNumber(p.speed_m_s, 3) + "ms.h5";
    progress.Note(name + " ...");
    const sim::SimulationResult r = sim::Simulate(s);
    CheckBouncing(r, name);
    std::vector<double> x = r.series.channels.at("x");
    const std::vector<double> runout = Runout(o, std::vector<double>(x.size(), rpm), dt, rng);
    Gauge g{o, std::mt19937_64(o.seed * 7919 + index), 0};
    io::Record rec = MakeRecord(o, g.Measure(std::move(x), runout));
    rec.operating_point.load_N = p.load_N;
    rec.operating_point.speed_m_s = p.speed_m_s;
    rec.operating_point.spindle_rpm = rpm;
    Write(o, rec, name, g.clipped);
    nlohmann::json e = {{"file", name}};
    if (p.in_manifest)
      e.update({{"load_N", p.load_N}, {"speed_m_s", p.speed_m_s}, {"spindle_rpm", rpm}});
    recs.push_back(e);
    sum.files.push_back(name);
    sum.lines.push_back(name + ": F = " + FormatNumber(p.load_N, 6) +
                        " N, v_s = " + FormatNumber(p.speed_m_s, 6) + " m/s, spindle " +
                        FormatNumber(rpm, 6) + " rpm, " + std::to_string(r.summary.impacts) +
                        " impacts, " + std::to_string(g.clipped) + " clipped samples");
    ++index;
  }

  if (o.lifted) {
    // The slider lifted off the disk: no bounce, runout and noise only.
    std::mt19937_64 rng(o.seed + index);
    const std::size_t n = static_cast<std::size_t>(std::llround(o.duration_s * o.sample_rate_Hz));
    const std::vector<double> runout = Runout(o, std::vector<double>(n, o.rpm_low), dt, rng);
    Gauge g{o, std::mt19937_64(o.seed * 7919 + index), 0};
    io::Record rec = MakeRecord(o, g.Measure(std::vector<double>(n, 0.0), runout));
    const std::string name = "rec-" + std::to_string(index + 1) + "-lifted.h5";
    rec.operating_point.load_N = o.speed_series_load_N;
    rec.operating_point.speed_m_s = o.load_series_speed_m_s;
    rec.operating_point.spindle_rpm = o.rpm_low;
    rec.attributes["note"] = "slider lifted off the disk: no roughness-induced bounce";
    Write(o, rec, name, g.clipped);
    recs.push_back({{"file", name},
                    {"load_N", o.speed_series_load_N},
                    {"speed_m_s", o.load_series_speed_m_s}});
    sum.files.push_back(name);
    sum.lines.push_back(name + ": slider lifted (no bounce), spindle " +
                        FormatNumber(o.rpm_low, 6) + " rpm");
    ++index;
  }

  if (o.run_up) {
    // Run-up 3600 -> 5400 rpm on the track where 3600 rpm gives run_up_start_speed_m_s.
    std::mt19937_64 rng(o.seed + index);
    const double radius = o.run_up_start_speed_m_s / (2 * kPi * o.rpm_low / 60.0);
    const double seg = 0.1;  // s at constant speed per piece
    const int pieces = std::max(1, static_cast<int>(std::llround(o.run_up_duration_s / seg)));
    std::vector<double> x, rpm;
    sim::Scene s = RigScene(o, o.run_up_load_N, o.run_up_start_speed_m_s, seg + dt);
    const double lambda = o.tooth_height_m / std::tan(s.surface.xi_rad);
    s.surface.phase_m = std::uniform_real_distribution<double>(0.0, lambda)(rng);
    long impacts = 0, restarts = 0;
    const std::string name = "rec-" + std::to_string(index + 1) + "-runup-3600-5400rpm.h5";
    progress.Note(name + " ...");
    const std::size_t per = static_cast<std::size_t>(std::llround(seg * o.sample_rate_Hz));
    for (int k = 0; k < pieces; ++k) {
      const double rk = o.rpm_low + (o.rpm_high - o.rpm_low) * (k + 0.5) / pieces;
      s.speed_m_s = 2 * kPi * rk / 60.0 * radius;
      sim::SimulationResult r = sim::Simulate(s);
      if (r.summary.regime != sim::Regime::kBouncing) {
        // The chaotic two-contact run left the bouncing regime (e.g. tipped over): restart this
        // piece from the closed-form steady state, as a rig slider settles again; counted.
        ++restarts;
        s.initial.kind = sim::InitialKind::kSteady;
        s.surface.phase_m += 0.37 * lambda;
        r = sim::Simulate(s);
        CheckBouncing(r,
                      name + " (piece " + std::to_string(k) + ", restarted from the steady state)");
      }
      impacts += r.summary.impacts;
      const auto& ch = r.series.channels;
      const std::size_t take = std::min(per, ch.at("x").size() - 1);
      x.insert(x.end(), ch.at("x").begin(), ch.at("x").begin() + static_cast<long>(take));
      rpm.insert(rpm.end(), take, rk);
      // Continue from the state at the first sample not kept.
      s.initial.kind = sim::InitialKind::kExplicit;
      s.initial.x_m = ch.at("x")[take];
      s.initial.phi_rad = ch.at("phi")[take];
      s.initial.xdot_m_s = ch.at("xdot")[take];
      s.initial.phidot_rad_s = ch.at("phidot")[take];
      s.surface.phase_m +=
          s.speed_m_s * static_cast<double>(take) * dt;  // surface = y + v t + phase
    }
    const std::vector<double> runout = Runout(o, rpm, dt, rng);
    Gauge g{o, std::mt19937_64(o.seed * 7919 + index), 0};
    io::Record rec = MakeRecord(o, g.Measure(std::move(x), runout));
    // Tachometer channel at 1 kHz in rev/s (SI 1/s), from the rpm profile.
    io::Channel tach;
    tach.name = "spindle";
    tach.unit = "1/s";
    tach.original_unit = "rpm";
    tach.si_scale = 1.0 / 60.0;
    const std::size_t step = static_cast<std::size_t>(std::llround(o.sample_rate_Hz / 1000.0));
    tach.dt_s = dt * static_cast<double>(step);
    for (std::size_t k = 0; k < rpm.size(); k += step) tach.samples.push_back(rpm[k] / 60.0);
    rec.channels.push_back(std::move(tach));
    rec.operating_point.load_N = o.run_up_load_N;
    rec.operating_point.rpm_channel = "spindle";
    rec.attributes["run_up"] = {{"rpm_from", o.rpm_low},
                                {"rpm_to", o.rpm_high},
                                {"track_radius_m", radius},
                                {"pieces", pieces},
                                {"restarts_from_steady_state", restarts}};
    Write(o, rec, name, g.clipped);
    // Mean speed of the run-up as its nominal speed (the analysis tracks the ridges instead).
    const double v_mean = 2 * kPi * 0.5 * (o.rpm_low + o.rpm_high) / 60.0 * radius;
    recs.push_back({{"file", name}, {"speed_m_s", v_mean}});
    sum.files.push_back(name);
    sum.lines.push_back(
        name + ": run-up " + FormatNumber(o.rpm_low, 6) + " -> " + FormatNumber(o.rpm_high, 6) +
        " rpm, F = " + FormatNumber(o.run_up_load_N, 6) + " N, " + std::to_string(impacts) +
        " impacts, " + std::to_string(restarts) + " piece(s) restarted from the steady state");
  }

  const double kappa = std::tan(o.xi_deg * kPi / 180.0) * (1 + o.eps) / (1 - o.eps);
  nlohmann::json m;
  m["$schema"] = "../../data_schema/campaign.schema.json";
  m["name"] = o.name;
  m["comment"] =
      "SYNTHETIC, not measured: made by `" +
      (o.command.empty() ? std::string("roughvib synth") : o.command) +
      "` from the two-contact sawtooth simulator with true eps = " + FormatNumber(o.eps, 6) +
      ", xi = " + FormatNumber(o.xi_deg, 6) +
      " deg (kappa = tan(xi)/K_eps = " + FormatNumber(kappa, 8) + "), tooth height " +
      FormatNumber(o.tooth_height_m, 6) + " m, no friction; gauge +-" +
      FormatNumber(o.gauge_range_m, 6) + " m, resolution " + FormatNumber(o.gauge_resolution_m, 6) +
      " m, bandwidth " + FormatNumber(o.gauge_bandwidth_Hz, 6) + " Hz, noise " +
      FormatNumber(o.gauge_noise_m, 6) + " m RMS; seed " + std::to_string(o.seed) +
      ". The speed-series recordings state their operating point only in their own metadata.";
  m["surface"] = o.surface;
  m["slider"] = {{"mass_kg", o.mass_kg}, {"width_m", o.width_m}, {"kl", o.kl}, {"kr", o.kr}};
  m["recordings"] = recs;
  m["analysis"] = {{"band_lo_Hz", 50.0}, {"band_hi_Hz", 1000.0}, {"window", "hann"}};
  m["fit"] = {{"model", "eq40"}, {"free", {"xi_deg"}}, {"fixed", {{"eps", o.eps}}}};
  m["simulate"] = {
      {"enabled", true}, {"phases", 8}, {"duration_s", 1.0}, {"tooth_height_m", o.tooth_height_m}};
  m["truth"] = {{"eps", o.eps}, {"xi_deg", o.xi_deg}, {"kappa", kappa}, {"seed", o.seed}};
  io::WriteFileAtomic((fs::path(o.out_dir) / "campaign.json").string(), m.dump(2) + "\n");
  sum.files.push_back("campaign.json");
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace roughvib::study
