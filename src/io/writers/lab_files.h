// Recordings as a lab's DAQ writes them (not roughvib's record layout): a CSV with `# key: value
// unit` header lines and a time column, or a MATLAB v5 file of channel structs. `roughvib synth`
// writes its lab-style campaigns with these (campaign/synth.h); the importers read them back
// (formats/csv.cpp, formats/mat.cpp) by the rules of data_schema/record.md.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace roughvib::io {

// One channel in the unit it is written in (a lab's unit: "m/s^2", "mm/s", "um", "rpm", "V").
struct LabChannel {
  std::string name;             // CSV column / MAT struct name: "accel", "vel", "disp", "tach"
  std::string unit;             // written beside the name: `accel [m/s^2]`, accel.units
  std::vector<double> samples;  // in `unit`, at the file's rate
};

// A file of one vibration channel, an optional tachometer channel (same rate and length) and
// the operating point, all sampled at rate_Hz from t = 0.
struct LabFile {
  double rate_Hz = 0;  // > 0
  LabChannel vibration;
  std::optional<LabChannel> tach;  // none: no tach column / struct
  double load_N = 0;               // written as `# load: 450 mN` (CSV) or info.load_N [N] (MAT)
  double speed_m_s = 0;            // `# speed: 16 m/s`, info.speed_m_s [m/s]
  std::string surface;             // `# surface: SP400`, info.surface
};

// CSV: `# load: <F in mN> mN`, `# speed: <v> m/s`, `# surface: <text>`, then the column header
// `time [s],<vibration> [<unit>][,tach [<unit>]]` and one row per sample (time with enough
// decimals for the rate, values with 7 significant digits: the DAQ's 24-bit converter resolves
// about 1e-7 of full scale). Written atomically; throws roughvib::Error naming `path`.
void WriteLabCsv(const LabFile& f, const std::string& path);

// MAT v5 (uncompressed): the tach struct FIRST when there is one (tach.data column vector,
// tach.units, tach.fs [Hz]), then the vibration struct (<name>.data, <name>.units, <name>.fs), then
// info (info.load_N [N], info.speed_m_s [m/s], info.surface). The 116-byte text header is fixed
// (no creation date), so the same content gives the same bytes. Written atomically; throws
// roughvib::Error naming `path`.
void WriteLabMat(const LabFile& f, const std::string& path);

}  // namespace roughvib::io
