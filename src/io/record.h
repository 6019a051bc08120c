// The canonical record: what every importer produces and every analysis consumes.
// Layout on disk: data_schema/record.md (HDF5). SI units inside.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/units.h"

namespace roughvib::io {

// One channel of samples on a uniform time base t_k = t0_s + k * dt_s.
struct Channel {
  std::string name;           // as in the source file ("displacement", "Ch 1", ...)
  std::string unit;           // SI unit of `samples` ("m", "m/s", "V", "1/s", "" if unknown)
  std::string original_unit;  // unit as written in the source ("um", "mV", "rpm")
  double si_scale = 1.0;      // samples = si_scale * source_value + si_offset (what was done)
  double si_offset = 0.0;
  std::vector<double> samples;                           // SI
  double t0_s = 0.0;                                     // time of the first sample [s]
  double dt_s = 0.0;                                     // sample interval [s], > 0
  nlohmann::json attributes = nlohmann::json::object();  // per-channel properties from the file

  double rate_Hz() const { return dt_s > 0 ? 1.0 / dt_s : 0.0; }
  // What `unit` measures, from the unit table (io/units.h): a tachometer's 1/s is
  // Quantity::kRotationSpeed. nullopt for an empty unit or one the table does not know.
  std::optional<Quantity> quantity() const { return QuantityOf(unit); }
};

// Capacitance gauge (the paper's ADE 3046: range +-50 um, resolution 1 um, bandwidth 40 kHz).
struct GaugeInfo {
  std::string model;
  std::optional<double> range_m;              // +- full scale [m]
  std::optional<double> resolution_m;         // [m]
  std::optional<double> bandwidth_Hz;         // [Hz]
  std::optional<double> sensitivity_V_per_m;  // [V/m]
};

struct SliderInfo {
  std::optional<double> mass_kg;
  std::optional<double> width_m;
  std::optional<double> height_m;
};

// Operating point of the rig while the record was taken.
struct OperatingPoint {
  std::optional<double> load_N;
  std::optional<double> speed_m_s;
  std::optional<double> spindle_rpm;     // constant speed; or name an rpm channel below
  std::string rpm_channel;               // name of a tachometer channel, empty if none
  std::optional<double> pulses_per_rev;  // a pulse-train tachometer's pulses per revolution
};

struct Record {
  std::vector<Channel> channels;
  OperatingPoint operating_point;
  std::string surface;  // e.g. "SP400"
  SliderInfo slider;
  GaugeInfo gauge;
  std::string source_file;    // path as given
  std::string source_format;  // "csv", "lvm", "uff58", "tdms", "mat", "wav", "mdf", "hdf5"
  nlohmann::json attributes = nlohmann::json::object();  // file-level properties, free-form
  std::vector<std::string> warnings;  // e.g. clipping; each names file, channel, sample, value

  // Throws roughvib::Error naming the record and the known channels when `name` is absent.
  const Channel& channel(const std::string& name) const;
  Channel& channel(const std::string& name);
  bool has_channel(const std::string& name) const;
};

// State levels of a two-level signal (a tachometer's pulse train), as MATLAB's `statelevels`
// finds them: a histogram of the samples in kStateLevelBins bins over [min, max]; low = the mean
// of the samples in the fullest bin of the lower half, high = of the upper half.
inline constexpr std::size_t kStateLevelBins = 100;
struct StateLevels {
  double low = 0, high = 0;
  double fraction_near = 0;  // of the samples within kStateBand (high - low) of either level
  std::size_t low_count = 0, high_count = 0;  // samples within that band of each level
  bool two_level = false;                     // fraction_near >= kTwoLevelFraction, both seen
};
// Half-width of a state's band, relative to high - low: 0.2 holds a level with noise of sigma up
// to 5 % of the pulse height at 4 sigma, and leaves the mid-level (0.5) outside both bands.
inline constexpr double kStateBand = 0.2;
// A pulse train spends nearly all its time at its two levels; a sine has 41 % of its samples
// within 0.2 of its range's ends, a run-up speed ramp 40 %, Gaussian noise less still.
inline constexpr double kTwoLevelFraction = 0.9;
// Empty or constant samples: two_level false, levels at the value.
StateLevels FindStateLevels(std::span<const double> samples);

// A tachometer channel and what its samples are.
enum class TachometerKind {
  kRotationSpeed,  // samples are the speed (rpm, Hz or 1/s by unit; no unit: rpm)
  kPulseTrain,     // samples are pulses, pulses_per_rev of them per revolution
};
struct Tachometer {
  const Channel* channel = nullptr;
  TachometerKind kind = TachometerKind::kRotationSpeed;
  std::string reason;  // "named by rpm_channel", "unit rpm", "named like a tachometer, ..."
};
// Whether `name` is spelled like a tachometer's: a word (case-insensitive; words split at
// non-letters, letter/digit and lower/upper case changes) tach, tacho, tachometer, rpm,
// keyphasor, keyphase, trigger, trig, encoder, or "rev" after "1", "per" or "once" (1/rev,
// once-per-rev, OncePerRev).
bool NamedLikeTachometer(std::string_view name);
// The one rule for "this channel is a tachometer", in order:
//  1. the channel the operating point's rpm_channel names (a two-level pulse train in V or
//     without a unit is a pulse train, anything else a speed);
//  2. else the first channel whose unit (SI or as written) is a rotation speed (rpm, Hz, 1/s);
//  3. else the first channel named like a tachometer (NamedLikeTachometer) whose unit states no
//     vibration quantity (none, V, ratio) and whose samples are a two-level pulse train
//     (FindStateLevels) or, without a unit, a speed (every sample > 0, not constant).
// nullopt when no channel qualifies. Channels listed without their samples (a streamed HDF5
// record) are judged by steps 1-2 only.
std::optional<Tachometer> FindTachometer(const Record& r);

// The channel a spectral analysis reads, and why that one (for the user: commands print it).
struct ChannelChoice {
  const Channel* channel = nullptr;
  std::string
      reason;  // e.g. "the first of 3 acceleration channels (a, b, c); --channel picks another"
  // Every other channel with why it was not analysed ("tachometer: unit rpm", "constant",
  // "counter or timer: ...", "velocity, ranked below displacement"), in file order.
  std::vector<std::pair<std::string, std::string>> skipped;
  // Set when the choice is worth a warning: several channels could have been analysed, or a
  // channel stored before the analysed one was skipped (a tachometer first in a MAT file). Says
  // which channel was analysed, which were skipped and why, and ends with the caller's `hint`.
  std::string warning;
};
// `wanted` if given; else a channel named "displacement"; else the vibration channels, best
// quantity first: displacement (unit m), velocity (m/s), acceleration (m/s^2), then channels
// whose unit states no quantity (none, V), then other physical quantities (force, pressure,
// ...). Never a tachometer (FindTachometer), a timer or counter (named counter, count, cnt,
// timer, timestamp, tick(s), index, idx, sample number; or samples that are a monotonic integer
// ramp, wraps allowed), a time, angle or temperature channel, or a constant one. Among several
// of the best quantity the first in file order, saying which others there are. Peak frequencies
// do not depend on the derivative; amplitudes keep their channel's unit. Throws roughvib::Error
// starting with `where`, listing the channels, and ending with `hint` (how the user names a
// channel, e.g. "pass --channel NAME") when `wanted` is absent or no channel qualifies.
ChannelChoice ChooseAnalysisChannel(const Record& r, const std::string& wanted,
                                    const std::string& where, const std::string& hint);

}  // namespace roughvib::io
