#include "campaign/synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <utility>

#include <nlohmann/json.hpp>

#include "campaign/manifest.h"
#include "common/errors.h"
#include "common/format.h"
#include "io/atomic_file.h"
#include "io/hdf5_record.h"
#include "io/writers/lab_files.h"
#include "model/closed_form.h"
#include "sim/engine.h"
#include "sim/scene_values.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// The rig's scene: Sec. 4.3's two-contact slider on the sawtooth with the true parameters.
sim::Scene RigScene(const SynthCampaignOptions& o, double load_N, double speed_m_s,
                    double duration_s, std::vector<std::string> channels) {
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
                           .channels = std::move(channels),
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

// ---- Lab-style records (see the header) ----

bool LabStyle(const SynthCampaignOptions& o) {
  return o.sensor != "displacement" || o.format != "hdf5" || o.daq_rate_Hz > 0 ||
         o.tach != "none" || o.mains_Hz > 0 || o.mode_Hz > 0;
}

// What a lab's sensor measures: the derivative of x it is, the factor from SI to the unit it
// writes, its column / struct name and quantity.
struct LabSensor {
  int derivative;
  double si_to_unit;
  std::string column, unit, si_unit;
};
LabSensor SensorOf(const std::string& s) {
  if (s == "displacement") return {0, 1e6, "disp", "um", "m"};
  if (s == "velocity") return {1, 1e3, "vel", "mm/s", "m/s"};
  if (s == "acceleration") return {2, 1.0, "accel", "m/s^2", "m/s^2"};
  throw Error("synth: --sensor \"" + s + "\": expected displacement, velocity or acceleration");
}

// d^order x / dt^order by finite differences (order 1: central, order 2: second difference; the
// end samples repeat their neighbour's value).
std::vector<double> Differentiate(const std::vector<double>& x, int order, double dt) {
  const std::size_t n = x.size();
  if (order == 0 || n < 3) return x;
  std::vector<double> d(n);
  for (std::size_t k = 1; k + 1 < n; ++k)
    d[k] = order == 1 ? (x[k + 1] - x[k - 1]) / (2 * dt)
                      : (x[k + 1] - 2 * x[k] + x[k - 1]) / (dt * dt);
  d[0] = d[1];
  d[n - 1] = d[n - 2];
  return d;
}

// The DAQ's anti-alias filter and decimation by M: y_j = sum_i h_i x_{jM + i - L}, h a Blackman
// windowed sinc of 2L + 1 = 16 M + 1 taps with cutoff 0.4 / M of the input rate (0.4 of the
// output rate: within 0.003 dB below 0.23 of it, -6 dB at 0.4, below -72 dB above 0.57,
// computed for M = 10), unit gain at 0 Hz;
// the signal is continued by its end values beyond its ends.
std::vector<double> Decimate(const std::vector<double>& x, std::size_t M) {
  if (M <= 1 || x.empty()) return x;
  const long L = static_cast<long>(8 * M);
  const double fc = 0.4 / static_cast<double>(M);  // cycles per input sample
  std::vector<double> h(2 * L + 1);
  double sum = 0;
  for (long i = -L; i <= L; ++i) {
    const double w = 0.42 + 0.5 * std::cos(kPi * i / L) + 0.08 * std::cos(2 * kPi * i / L);
    const double sinc = i == 0 ? 2 * fc : std::sin(2 * kPi * fc * i) / (kPi * i);
    h[i + L] = w * sinc;
    sum += h[i + L];
  }
  for (double& v : h) v /= sum;
  const long n = static_cast<long>(x.size());
  std::vector<double> y;
  y.reserve(x.size() / M + 1);
  for (long c = 0; c < n; c += static_cast<long>(M)) {
    double acc = 0;
    for (long i = -L; i <= L; ++i) acc += h[i + L] * x[std::clamp(c + i, 0L, n - 1)];
    y.push_back(acc);
  }
  return y;
}

// The strongest line of y (rate fs) in [lo_Hz, hi_Hz]: the Hann-windowed DFT on a grid of
// 1 / (8 T) (T the duration; its scalloping below 0.3%), amplitude 2 |sum w_k y_k e^(-i w k)| /
// sum w_k (a sine of amplitude A gives A), in y's unit.
struct LabLine {
  double f_Hz = 0, amplitude = 0;
};
LabLine StrongestLine(const std::vector<double>& y, double fs, double lo_Hz, double hi_Hz) {
  const std::size_t n = y.size();
  std::vector<double> wy(n);
  double wsum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double w = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(k) / n);
    wy[k] = w * y[k];
    wsum += w;
  }
  LabLine best;
  const double step = fs / (8.0 * static_cast<double>(n));
  for (double f = lo_Hz; f <= hi_Hz; f += step) {
    // Goertzel: s_k = x_k + 2 cos(w) s_{k-1} - s_{k-2}; |X|^2 = s1^2 + s2^2 - 2 cos(w) s1 s2.
    const double c = 2 * std::cos(2 * kPi * f / fs);
    double s1 = 0, s2 = 0;
    for (double v : wy) {
      const double s0 = v + c * s1 - s2;
      s2 = s1;
      s1 = s0;
    }
    const double a = 2 * std::sqrt(std::max(0.0, s1 * s1 + s2 * s2 - c * s1 * s2)) / wsum;
    if (a > best.amplitude) best = {f, a};
  }
  return best;
}

// Mains hum (harmonics 1, 3, 5, 7 of mains_Hz), the structural mode (white noise through the
// resonator H(s) = (w0/Q) s / (s^2 + (w0/Q) s + w0^2), bilinear, scaled to its RMS) and the white
// noise floor, added to y (rate fs) with amplitudes relative to `line` (see the header).
void AddLabDisturbances(const SynthCampaignOptions& o, std::vector<double>& y, double fs,
                        double line, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 2 * kPi);
  std::normal_distribution<double> g(0.0, 1.0);
  if (o.mains_Hz > 0)
    for (std::size_t h = 0; h < o.mains_rel.size(); ++h) {
      const double f = (2.0 * h + 1.0) * o.mains_Hz, phase = u(rng), a = o.mains_rel[h] * line;
      for (std::size_t k = 0; k < y.size(); ++k)
        y[k] += a * std::sin(2 * kPi * f * static_cast<double>(k) / fs + phase);
    }
  if (o.mode_Hz > 0) {
    const double w0 = 2 * kPi * o.mode_Hz / fs, alpha = std::sin(w0) / (2 * o.mode_Q);
    const double b0 = alpha / (1 + alpha), a1 = -2 * std::cos(w0) / (1 + alpha),
                 a2 = (1 - alpha) / (1 + alpha);
    // Settled: started 10 decay times (Q / (pi f0)) before the record.
    const std::size_t warm = static_cast<std::size_t>(10 * o.mode_Q / (kPi * o.mode_Hz) * fs);
    std::vector<double> m(y.size());
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0, ss = 0;
    for (std::size_t k = 0; k < warm + y.size(); ++k) {
      const double x0 = g(rng), v = b0 * (x0 - x2) - a1 * y1 - a2 * y2;
      x2 = x1, x1 = x0, y2 = y1, y1 = v;
      if (k >= warm) m[k - warm] = v, ss += v * v;
    }
    const double scale = o.mode_rel * line / std::sqrt(ss / std::max<std::size_t>(1, y.size()));
    for (std::size_t k = 0; k < y.size(); ++k) y[k] += scale * m[k];
  }
  for (double& v : y) v += o.noise_rel * line * g(rng);
}

// The tach channel at rate fs for n samples of a spindle at `rpm`: an rpm column with jitter, or
// a 0/5 V pulse high for tach_duty of each revolution from a random angle.
std::optional<io::LabChannel> LabTach(const SynthCampaignOptions& o, double rpm, double fs,
                                      std::size_t n, std::mt19937_64& rng) {
  if (o.tach == "none") return std::nullopt;
  io::LabChannel t;
  t.name = "tach";
  t.samples.resize(n);
  if (o.tach == "rpm") {
    t.unit = "rpm";
    std::normal_distribution<double> jitter(0.0, o.tach_rpm_noise);
    for (double& v : t.samples) v = rpm + jitter(rng);
    return t;
  }
  if (o.tach != "pulse")
    throw Error("synth: --tach \"" + o.tach + "\": expected none, rpm or pulse");
  t.unit = "V";
  const double rev0 = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  for (std::size_t k = 0; k < n; ++k) {
    const double rev = rev0 + rpm / 60.0 * static_cast<double>(k) / fs;
    t.samples[k] = rev - std::floor(rev) < o.tach_duty ? 5.0 : 0.0;
  }
  return t;
}

// Eq. (40)'s f_m [Hz] at (F, v_s) for the options' slider (model/closed_form.h).
double Eq40Hz(const SynthCampaignOptions& o, double load_N, double speed_m_s) {
  model::SliderParameters p;
  p.mass_kg = o.mass_kg, p.load_N = load_N, p.speed_m_s = speed_m_s;
  p.xi_rad = model::DegToRad(o.xi_deg), p.eps = o.eps, p.kl = o.kl, p.kr = o.kr;
  p.width_m = o.width_m;
  const auto r = model::SolveClosedForm(p);
  if (!r.f_m_Hz)
    throw RunFailed("synth: Eq. (40) has no frequency at F = " + FormatNumber(load_N) +
                    " N, v_s = " + FormatNumber(speed_m_s) + " m/s (" + r.regime_reason + ")");
  return *r.f_m_Hz;
}

// The decimation factor M = sample_rate_Hz / daq_rate_Hz (1 without a DAQ rate).
std::size_t DecimationFactor(const SynthCampaignOptions& o) {
  if (!(o.daq_rate_Hz > 0)) return 1;
  const double r = o.sample_rate_Hz / o.daq_rate_Hz;
  const long long M = std::llround(r);
  if (M < 1 || std::abs(r - static_cast<double>(M)) > 1e-9 * r)
    throw Error("synth: --daq-rate-Hz " + FormatNumber(o.daq_rate_Hz) +
                ": expected the simulation rate " + FormatNumber(o.sample_rate_Hz) +
                " Hz divided by a whole number (e.g. 10000 for 100000)");
  return static_cast<std::size_t>(M);
}

// The file format of record `index`: "hdf5", "csv" or "mat".
std::string LabFormat(const SynthCampaignOptions& o, std::size_t index) {
  if (o.format == "mixed") return index % 2 == 0 ? "mat" : "csv";
  if (o.format == "hdf5" || o.format == "csv" || o.format == "mat") return o.format;
  throw Error("synth: --format \"" + o.format + "\": expected hdf5, csv, mat or mixed");
}

// A lab file as roughvib's own record (format hdf5): the channel in SI with its lab unit as the
// original one, the tach beside it (rpm as 1/s), the operating point in the metadata.
void WriteLabHdf5(const SynthCampaignOptions& o, const io::LabFile& f, const LabSensor& s,
                  const std::string& name) {
  io::Record r;
  io::Channel c;
  c.name = o.sensor;
  c.unit = s.si_unit;
  c.original_unit = s.unit;
  c.si_scale = 1.0 / s.si_to_unit;
  c.dt_s = 1.0 / f.rate_Hz;
  for (double v : f.vibration.samples) c.samples.push_back(v / s.si_to_unit);
  r.channels.push_back(std::move(c));
  if (f.tach) {
    io::Channel t;
    t.name = f.tach->name;
    t.dt_s = 1.0 / f.rate_Hz;
    const bool rpm = f.tach->unit == "rpm";
    t.unit = rpm ? "1/s" : "V";
    t.original_unit = f.tach->unit;
    t.si_scale = rpm ? 1.0 / 60.0 : 1.0;
    for (double v : f.tach->samples) t.samples.push_back(v * t.si_scale);
    r.channels.push_back(std::move(t));
  }
  r.operating_point.load_N = f.load_N;
  r.operating_point.speed_m_s = f.speed_m_s;
  r.surface = f.surface;
  r.slider.mass_kg = o.mass_kg;
  r.slider.width_m = o.width_m;
  r.source_format = "hdf5";
  r.source_file = name;
  r.attributes["synthetic"] = true;
  r.attributes["generator"] = "roughvib synth";
  io::Hdf5WriteOptions w;
  w.deflate_level = 9;
  w.command = o.command;
  io::WriteHdf5Record(r, (fs::path(o.out_dir) / name).string(), w);
}

// What the records made so far give: their files, a line each, and the manifest's entries.
struct Made {
  const SynthCampaignOptions& o;
  const ProgressReporter& progress;
  SynthCampaignSummary summary;
  std::vector<CampaignRecording> recordings;
  std::size_t index = 0;  // of the next record (its generators are seeded from it)
  nlohmann::json truth = nlohmann::json::array();  // lab-style records: truth.json's "files"

  // Writes `rec` as `name`, listed in the manifest as `entry`.
  void Add(io::Record& rec, const std::string& name, long clipped, CampaignRecording entry,
           std::string line) {
    Write(o, rec, name, clipped);
    entry.file = name;
    recordings.push_back(std::move(entry));
    summary.files.push_back(name);
    summary.lines.push_back(std::move(line));
    ++index;
  }
};

// Spindle: the 3600 rpm disk if the track v_s / (2 pi f_rot) fits it, else the 5400 rpm one.
double SpindleRpm(const SynthCampaignOptions& o, double speed_m_s) {
  return speed_m_s / (2 * kPi * o.rpm_low / 60.0) > o.max_radius_m ? o.rpm_high : o.rpm_low;
}

// "rec-NN-F<load>N-v<speed>ms.<ext>", NN the 1-based index.
std::string RecordName(std::size_t index, double load_N, double speed_m_s, const std::string& ext) {
  return "rec-" + std::string(index < 9 ? "0" : "") + std::to_string(index + 1) + "-F" +
         FormatNumber(load_N, 3) + "N-v" + FormatNumber(speed_m_s, 3) + "ms." + ext;
}

// The slider at (F, v_s) on the sawtooth at a random phase (the first draw of `rng`), simulated
// and checked to bounce.
sim::SimulationResult SimulatePoint(Made& m, double load_N, double speed_m_s, std::mt19937_64& rng,
                                    const std::string& name) {
  sim::Scene s = RigScene(m.o, load_N, speed_m_s, m.o.duration_s, {"x"});
  const double lambda = m.o.tooth_height_m / std::tan(s.surface.xi_rad);
  s.surface.phase_m = std::uniform_real_distribution<double>(0.0, lambda)(rng);
  m.progress.Note(name + " ...");
  sim::SimulationResult r = sim::Simulate(s);
  CheckBouncing(r, name);
  return r;
}

// A steady recording at (F, v_s); `in_manifest`: its operating point stated in campaign.json
// too.
void SteadyRecord(Made& m, double load_N, double speed_m_s, bool in_manifest) {
  const SynthCampaignOptions& o = m.o;
  const double dt = 1.0 / o.sample_rate_Hz;
  std::mt19937_64 rng(o.seed + m.index);
  const double rpm = SpindleRpm(o, speed_m_s);
  const std::string name = RecordName(m.index, load_N, speed_m_s, "h5");
  const sim::SimulationResult r = SimulatePoint(m, load_N, speed_m_s, rng, name);
  std::vector<double> x = r.series.channels.at("x");
  const std::vector<double> runout = Runout(o, std::vector<double>(x.size(), rpm), dt, rng);
  Gauge g{o, std::mt19937_64(o.seed * 7919 + m.index), 0};
  io::Record rec = MakeRecord(o, g.Measure(std::move(x), runout));
  rec.operating_point.load_N = load_N;
  rec.operating_point.speed_m_s = speed_m_s;
  rec.operating_point.spindle_rpm = rpm;
  CampaignRecording entry;
  if (in_manifest) entry.load_N = load_N, entry.speed_m_s = speed_m_s, entry.spindle_rpm = rpm;
  m.Add(rec, name, g.clipped, entry,
        name + ": F = " + FormatNumber(load_N, 6) + " N, v_s = " + FormatNumber(speed_m_s, 6) +
            " m/s, spindle " + FormatNumber(rpm, 6) + " rpm, " + std::to_string(r.summary.impacts) +
            " impacts, " + std::to_string(g.clipped) + " clipped samples");
}

// A lab-style steady recording at (F, v_s): simulated as SteadyRecord does, measured by the lab
// chain of the header, written as CSV, MAT or HDF5, its truth added to m.truth.
void LabRecord(Made& m, double load_N, double speed_m_s) {
  const SynthCampaignOptions& o = m.o;
  const double dt = 1.0 / o.sample_rate_Hz;
  std::mt19937_64 rng(o.seed + m.index);
  const double rpm = SpindleRpm(o, speed_m_s);
  const std::string format = LabFormat(o, m.index);
  const std::string name = RecordName(m.index, load_N, speed_m_s, format == "hdf5" ? "h5" : format);
  const sim::SimulationResult r = SimulatePoint(m, load_N, speed_m_s, rng, name);
  std::vector<double> x = r.series.channels.at("x");
  const std::vector<double> runout = Runout(o, std::vector<double>(x.size(), rpm), dt, rng);
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(std::max<std::size_t>(1, x.size()));
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = x[k] - mean + runout[k];
  const LabSensor sensor = SensorOf(o.sensor);
  const std::size_t M = DecimationFactor(o);
  std::vector<double> y = Decimate(Differentiate(x, sensor.derivative, dt), M);
  const double fs = o.sample_rate_Hz / static_cast<double>(M);
  const double f40 = Eq40Hz(o, load_N, speed_m_s);
  const LabLine line = StrongestLine(y, fs, 0.75 * f40, 1.25 * f40);
  std::mt19937_64 lab_rng(o.seed * 104729 + m.index);
  AddLabDisturbances(o, y, fs, line.amplitude, lab_rng);
  for (double& v : y) v *= sensor.si_to_unit;
  const std::size_t n_out = y.size();
  io::LabFile f{fs,
                {sensor.column, sensor.unit, std::move(y)},
                LabTach(o, rpm, fs, n_out, lab_rng),
                load_N,
                speed_m_s,
                o.surface};
  const std::string path = (fs::path(o.out_dir) / name).string();
  if (format == "csv")
    io::WriteLabCsv(f, path);
  else if (format == "mat")
    io::WriteLabMat(f, path);
  else
    WriteLabHdf5(o, f, sensor, name);
  nlohmann::json mains = nullptr;
  if (o.mains_Hz > 0) {
    mains = {{"base_Hz", o.mains_Hz},
             {"harmonics_Hz", nlohmann::json::array()},
             {"amplitudes", nlohmann::json::array()}};
    for (std::size_t h = 0; h < o.mains_rel.size(); ++h) {
      mains["harmonics_Hz"].push_back((2.0 * h + 1.0) * o.mains_Hz);
      mains["amplitudes"].push_back(o.mains_rel[h] * line.amplitude * sensor.si_to_unit);
    }
  }
  m.truth.push_back({{"file", name},
                     {"format", format},
                     {"load_N", load_N},
                     {"speed_m_s", speed_m_s},
                     {"spindle_rpm", rpm},
                     {"f_eq40_Hz", f40},
                     {"line_Hz", line.f_Hz},
                     {"line_amplitude", line.amplitude * sensor.si_to_unit},
                     {"impacts", r.summary.impacts},
                     {"mains", mains},
                     {"mode", o.mode_Hz > 0 ? nlohmann::json{{"f_Hz", o.mode_Hz}, {"Q", o.mode_Q}}
                                            : nlohmann::json(nullptr)},
                     {"tach", o.tach}});
  CampaignRecording entry;
  entry.file = name;
  m.recordings.push_back(std::move(entry));
  m.summary.files.push_back(name);
  m.summary.lines.push_back(name + ": F = " + FormatNumber(load_N, 6) +
                            " N, v_s = " + FormatNumber(speed_m_s, 6) + " m/s, spindle " +
                            FormatNumber(rpm, 6) + " rpm, " + std::to_string(r.summary.impacts) +
                            " impacts, Eq. (40) " + FormatNumber(f40, 6) + " Hz, simulated line " +
                            FormatNumber(line.f_Hz, 6) + " Hz, " + o.sensor + " in " + sensor.unit);
  ++m.index;
}

// The slider lifted off the disk: no bounce, runout and noise only.
void LiftedRecord(Made& m) {
  const SynthCampaignOptions& o = m.o;
  const double dt = 1.0 / o.sample_rate_Hz;
  std::mt19937_64 rng(o.seed + m.index);
  const std::size_t n = static_cast<std::size_t>(std::llround(o.duration_s * o.sample_rate_Hz));
  const std::vector<double> runout = Runout(o, std::vector<double>(n, o.rpm_low), dt, rng);
  Gauge g{o, std::mt19937_64(o.seed * 7919 + m.index), 0};
  io::Record rec = MakeRecord(o, g.Measure(std::vector<double>(n, 0.0), runout));
  const std::string name = "rec-" + std::to_string(m.index + 1) + "-lifted.h5";
  rec.operating_point.load_N = o.speed_series_load_N;
  rec.operating_point.speed_m_s = o.load_series_speed_m_s;
  rec.operating_point.spindle_rpm = o.rpm_low;
  rec.attributes["note"] = "slider lifted off the disk: no roughness-induced bounce";
  CampaignRecording entry;
  entry.load_N = o.speed_series_load_N;
  entry.speed_m_s = o.load_series_speed_m_s;
  m.Add(rec, name, g.clipped, entry,
        name + ": slider lifted (no bounce), spindle " + FormatNumber(o.rpm_low, 6) + " rpm");
}

// The run-up's displacement and rpm profile: pieces of seg seconds at constant speed, the state
// carried over; a piece that leaves the bouncing regime restarts from the steady state.
struct RunUp {
  std::vector<double> x, rpm;
  double radius_m = 0;
  int pieces = 0;
  long impacts = 0, restarts = 0;
};
RunUp SimulateRunUp(const SynthCampaignOptions& o, std::mt19937_64& rng, const std::string& name) {
  const double dt = 1.0 / o.sample_rate_Hz;
  RunUp u;
  u.radius_m = o.run_up_start_speed_m_s / (2 * kPi * o.rpm_low / 60.0);
  const double seg = 0.1;  // s at constant speed per piece
  u.pieces = std::max(1, static_cast<int>(std::llround(o.run_up_duration_s / seg)));
  sim::Scene s = RigScene(o, o.run_up_load_N, o.run_up_start_speed_m_s, seg + dt,
                          {"x", "phi", "xdot", "phidot"});
  const double lambda = o.tooth_height_m / std::tan(s.surface.xi_rad);
  s.surface.phase_m = std::uniform_real_distribution<double>(0.0, lambda)(rng);
  const std::size_t per = static_cast<std::size_t>(std::llround(seg * o.sample_rate_Hz));
  for (int k = 0; k < u.pieces; ++k) {
    const double rk = o.rpm_low + (o.rpm_high - o.rpm_low) * (k + 0.5) / u.pieces;
    s.speed_m_s = 2 * kPi * rk / 60.0 * u.radius_m;
    sim::SimulationResult r = sim::Simulate(s);
    if (r.summary.regime != sim::Regime::kBouncing) {
      // The chaotic two-contact run left the bouncing regime (e.g. tipped over): restart this
      // piece from the closed-form steady state, as a rig slider settles again; counted.
      ++u.restarts;
      s.initial.kind = sim::InitialKind::kSteady;
      s.surface.phase_m += 0.37 * lambda;
      r = sim::Simulate(s);
      CheckBouncing(r,
                    name + " (piece " + std::to_string(k) + ", restarted from the steady state)");
    }
    u.impacts += r.summary.impacts;
    const auto& ch = r.series.channels;
    const std::size_t take = std::min(per, ch.at("x").size() - 1);
    u.x.insert(u.x.end(), ch.at("x").begin(), ch.at("x").begin() + static_cast<long>(take));
    u.rpm.insert(u.rpm.end(), take, rk);
    // Continue from the state at the first sample not kept.
    s.initial.kind = sim::InitialKind::kExplicit;
    s.initial.x_m = ch.at("x")[take];
    s.initial.phi_rad = ch.at("phi")[take];
    s.initial.xdot_m_s = ch.at("xdot")[take];
    s.initial.phidot_rad_s = ch.at("phidot")[take];
    s.surface.phase_m += s.speed_m_s * static_cast<double>(take) * dt;  // surface = y + v t + phase
  }
  return u;
}

// Run-up 3600 -> 5400 rpm on the track where 3600 rpm gives run_up_start_speed_m_s, with a
// tachometer channel.
void RunUpRecord(Made& m) {
  const SynthCampaignOptions& o = m.o;
  const double dt = 1.0 / o.sample_rate_Hz;
  std::mt19937_64 rng(o.seed + m.index);
  const std::string name = "rec-" + std::to_string(m.index + 1) + "-runup-3600-5400rpm.h5";
  m.progress.Note(name + " ...");
  RunUp u = SimulateRunUp(o, rng, name);
  const std::vector<double> runout = Runout(o, u.rpm, dt, rng);
  Gauge g{o, std::mt19937_64(o.seed * 7919 + m.index), 0};
  io::Record rec = MakeRecord(o, g.Measure(std::move(u.x), runout));
  // Tachometer channel at 1 kHz in rev/s (SI 1/s), from the rpm profile.
  io::Channel tach;
  tach.name = "spindle";
  tach.unit = "1/s";
  tach.original_unit = "rpm";
  tach.si_scale = 1.0 / 60.0;
  const std::size_t step = static_cast<std::size_t>(std::llround(o.sample_rate_Hz / 1000.0));
  tach.dt_s = dt * static_cast<double>(step);
  for (std::size_t k = 0; k < u.rpm.size(); k += step) tach.samples.push_back(u.rpm[k] / 60.0);
  rec.channels.push_back(std::move(tach));
  rec.operating_point.load_N = o.run_up_load_N;
  rec.operating_point.rpm_channel = "spindle";
  rec.attributes["run_up"] = {{"rpm_from", o.rpm_low},
                              {"rpm_to", o.rpm_high},
                              {"track_radius_m", u.radius_m},
                              {"pieces", u.pieces},
                              {"restarts_from_steady_state", u.restarts}};
  // Mean speed of the run-up as its nominal speed (the analysis tracks the ridges instead).
  CampaignRecording entry;
  entry.speed_m_s = 2 * kPi * 0.5 * (o.rpm_low + o.rpm_high) / 60.0 * u.radius_m;
  m.Add(rec, name, g.clipped, entry,
        name + ": run-up " + FormatNumber(o.rpm_low, 6) + " -> " + FormatNumber(o.rpm_high, 6) +
            " rpm, F = " + FormatNumber(o.run_up_load_N, 6) + " N, " + std::to_string(u.impacts) +
            " impacts, " + std::to_string(u.restarts) +
            " piece(s) restarted from the steady state");
}

// campaign.json: what the analysis of the records needs (the slider, the recordings, the band,
// the fit of xi with eps fixed at its true value, the simulator) and the truth.
Campaign Manifest(const SynthCampaignOptions& o, std::vector<CampaignRecording> recordings) {
  const double kappa = std::tan(o.xi_deg * kPi / 180.0) * (1 + o.eps) / (1 - o.eps);
  Campaign c;
  c.name = o.name;
  c.comment =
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
  c.surface = o.surface;
  c.slider = {o.mass_kg, o.width_m, o.kl, o.kr};
  c.recordings = std::move(recordings);
  c.analysis.band_lo_Hz = 50.0;
  c.analysis.band_hi_Hz = 1000.0;
  c.analysis.window = signal::WindowType::kHann;
  c.fit.model = fit::ModelKind::kEq40;
  c.fit.free = {"xi_deg"};
  c.fit.fixed = {{"eps", o.eps}};
  c.simulate.enabled = true;
  c.simulate.phases = 8;
  c.simulate.duration_s = 1.0;
  c.simulate.tooth_height_m = o.tooth_height_m;
  c.truth = {{"eps", o.eps}, {"xi_deg", o.xi_deg}, {"kappa", kappa}, {"seed", o.seed}};
  return c;
}

// The settings the manifest states; the rest are the analysis's defaults.
const ManifestLayout& SynthLayout() {
  static const ManifestLayout layout{
      "../../data_schema/campaign.schema.json",
      {"analysis.band_lo_Hz", "analysis.band_hi_Hz", "analysis.window", "fit.model", "fit.free",
       "fit.fixed", "simulate.enabled", "simulate.phases", "simulate.duration_s",
       "simulate.tooth_height_m"}};
  return layout;
}

// A lab-style campaign.json: the files and the slider only, as a lab writes it: the operating
// points are in the files, and the analysis and fit take their defaults (Eq. (40), eps fixed at
// 0.1, xi free: a lab does not know eps, and eps and xi are not separately identifiable; with
// --eps other than 0.1 the fitted xi is conditional on the wrong eps, as a lab's would be).
Campaign LabManifest(const SynthCampaignOptions& o, std::vector<CampaignRecording> recordings) {
  Campaign c;
  c.name = o.name;
  c.comment = "SYNTHETIC, not measured: lab-style " + o.sensor + " records made by `" +
              (o.command.empty() ? std::string("roughvib synth") : o.command) +
              "`; the true parameters are in truth.json";
  c.slider = {o.mass_kg, o.width_m, o.kl, o.kr};
  c.recordings = std::move(recordings);
  nlohmann::json fit = DefaultFitJson();
  fit["name"] = c.name;
  c.fit = fit::FitOptionsFromJson(fit, "the default fit", "");
  c.fit.slider = c.slider;
  return c;
}
const ManifestLayout& LabLayout() {
  static const ManifestLayout layout{"../../data_schema/campaign.schema.json", {}, {"fit"}};
  return layout;
}

// truth.json: the generator's parameters and, per file, what it put in (the test's reference).
nlohmann::json LabTruth(const SynthCampaignOptions& o, nlohmann::json files) {
  const LabSensor s = SensorOf(o.sensor);
  return {{"comment",
           "what `roughvib synth` put into these files; f_eq40_Hz is Eq. (40)'s f_m = "
           "f_c / 2 at each file's load and speed, line_Hz the strongest line of the "
           "clean simulated signal within +-25% of it (before hum, mode and noise)"},
          {"command", o.command.empty() ? std::string("roughvib synth") : o.command},
          {"seed", o.seed},
          {"sensor", o.sensor},
          {"unit", s.unit},
          {"differentiation",
           s.derivative == 0 ? "none"
           : s.derivative == 1
               ? "central difference of x at the simulation rate, before the anti-alias filter"
               : "second difference of x at the simulation rate, before the anti-alias filter"},
          {"simulation_rate_Hz", o.sample_rate_Hz},
          {"daq_rate_Hz", o.sample_rate_Hz / static_cast<double>(DecimationFactor(o))},
          {"anti_alias", "Blackman windowed-sinc FIR, 16 M + 1 taps, cutoff 0.4 x DAQ rate"},
          {"duration_s", o.duration_s},
          {"surface", o.surface},
          {"slider", {{"mass_kg", o.mass_kg}, {"width_m", o.width_m}, {"kl", o.kl}, {"kr", o.kr}}},
          {"eps", o.eps},
          {"xi_deg", o.xi_deg},
          {"tooth_height_m", o.tooth_height_m},
          {"mains_Hz", o.mains_Hz > 0 ? nlohmann::json(o.mains_Hz) : nlohmann::json(nullptr)},
          {"mode", o.mode_Hz > 0 ? nlohmann::json{{"f_Hz", o.mode_Hz}, {"Q", o.mode_Q}}
                                 : nlohmann::json(nullptr)},
          {"tach", o.tach},
          {"files", std::move(files)}};
}

// The lab-style campaign: the steady records, campaign.json and truth.json.
void SynthesizeLab(const SynthCampaignOptions& o, Made& m) {
  SensorOf(o.sensor);
  DecimationFactor(o);
  LabFormat(o, 0);
  if (o.tach != "none" && o.tach != "rpm" && o.tach != "pulse")
    throw Error("synth: --tach \"" + o.tach + "\": expected none, rpm or pulse");
  CampaignRecording stand_in;
  stand_in.file = "rec.h5";
  CampaignBinding().Read(ManifestJson(LabManifest(o, {stand_in}), LabLayout()),
                         {(fs::path(o.out_dir) / "campaign.json").string(), ""});
  fs::create_directories(o.out_dir);
  for (double F : o.loads_N) LabRecord(m, F, o.load_series_speed_m_s);
  for (double v : o.speeds_m_s) LabRecord(m, o.speed_series_load_N, v);
  if (o.lifted || o.run_up)
    m.summary.lines.push_back("lab-style records: no lifted and no run-up record made");
  io::WriteFileAtomic((fs::path(o.out_dir) / "truth.json").string(),
                      LabTruth(o, std::move(m.truth)).dump(2) + "\n");
  m.summary.files.push_back("truth.json");
  // As WriteManifest, without the analysis and simulate objects (their defaults apply): what a
  // user writes. Read back before it is written, as WriteManifest does.
  const std::string manifest = (fs::path(o.out_dir) / "campaign.json").string();
  nlohmann::json j = ManifestJson(LabManifest(o, std::move(m.recordings)), LabLayout());
  j.erase("analysis");
  j.erase("simulate");
  CampaignFromJson(j, manifest);
  io::WriteFileAtomic(manifest, j.dump(2) + "\n");
  m.summary.files.push_back("campaign.json");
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
  // What `analyze` would refuse in the manifest (e.g. a true xi above the truth's 45 deg) is
  // refused before any record is written: the manifest's own values checked by the campaign
  // binding, with one stand-in recording (the files it names do not exist yet).
  CampaignRecording stand_in;
  stand_in.file = "rec.h5";
  CampaignBinding().Read(ManifestJson(Manifest(o, {stand_in}), SynthLayout()),
                         {(fs::path(o.out_dir) / "campaign.json").string(), ""});
  const auto t0 = std::chrono::steady_clock::now();
  const ProgressReporter progress(o.progress, "synth");
  if (LabStyle(o)) {
    Made m{o, progress, {}, {}, 0};
    SynthesizeLab(o, m);
    m.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return m.summary;
  }
  fs::create_directories(o.out_dir);
  Made m{o, progress, {}, {}, 0};
  for (double F : o.loads_N) SteadyRecord(m, F, o.load_series_speed_m_s, true);
  for (double v : o.speeds_m_s)
    SteadyRecord(m, o.speed_series_load_N, v, !o.manifest_omits_speed_series_points);
  if (o.lifted) LiftedRecord(m);
  if (o.run_up) RunUpRecord(m);
  WriteManifest((fs::path(o.out_dir) / "campaign.json").string(),
                Manifest(o, std::move(m.recordings)), SynthLayout());
  m.summary.files.push_back("campaign.json");
  m.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m.summary;
}

}  // namespace roughvib::campaign
