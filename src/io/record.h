// The canonical record: what every importer produces and every analysis consumes.
// Layout on disk: data_schema/record.md (HDF5). SI units inside.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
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
  std::optional<double> spindle_rpm;  // constant speed; or name an rpm channel below
  std::string rpm_channel;            // name of a tachometer channel, empty if none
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

// The channel a spectral analysis reads, and why that one (for the user: commands print it).
struct ChannelChoice {
  const Channel* channel = nullptr;
  std::string
      reason;  // e.g. "the first of 3 acceleration channels (a, b, c); --channel picks another"
};
// `wanted` if given; else a channel named "displacement"; else the vibration channels, best
// quantity first: displacement (unit m), velocity (m/s), acceleration (m/s^2), then channels
// whose unit states no quantity (none, V), then other physical quantities (force, pressure,
// ...). Never a tachometer (the operating point's rpm_channel, unit 1/s or file unit rpm), a
// time, angle or temperature channel, or a constant one. Among several of the best quantity the
// first in file order, saying which others there are. Peak frequencies do not depend on the
// derivative; amplitudes keep their channel's unit. Throws roughvib::Error starting with `where`,
// listing the channels, and ending with `hint` (how the user names a channel, e.g. "pass
// --channel NAME") when `wanted` is absent or no channel qualifies.
ChannelChoice ChooseAnalysisChannel(const Record& r, const std::string& wanted,
                                    const std::string& where, const std::string& hint);

}  // namespace roughvib::io
