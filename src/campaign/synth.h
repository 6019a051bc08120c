// `roughvib synth`: a realistic synthetic rig campaign made by the simulator with stated true
// parameters (the shipped examples/campaign-sp400/ and the campaign tests).
//
// Each steady recording: the two-contact slider on a sawtooth (Sec. 4.3; the default is the
// paper's Section 6 experiment, m = 2 g, k_l = 0.2, k_r = 0.25, eps = 0.1, xi = 2 deg) simulated
// at its load and speed, its vertical displacement x(t) measured by a model of the ADE 3046
// capacitance gauge (Sec. 6): zero at the record's mean stand-off, plus spindle runout at the
// harmonics of the spindle rotation, through a 2nd-order Butterworth low-pass at the gauge
// bandwidth (40 kHz), plus white electronic noise, clipped to the range and quantised to the
// resolution (1 um). With the paper's mass, loads and speeds the simulated bounce is 0.5-2.3 mm
// peak to peak (h ~ v_s^2 m / F), 10-46 times the paper's +-50 um gauge range, so the default
// gauge here has +-2.5 mm (below); with the paper's range the records clip, as that gauge would,
// and the importer and the report say so.
// Spindles: the paper's disks turn at 3600 rpm (Conner) and 5400 rpm (Maxtor); a record uses
// the 3600 rpm disk when the track radius v_s / (2 pi f_rot) fits it (<= max_radius_m), else
// the 5400 rpm one. One run-up record accelerates 3600 -> 5400 rpm on one track (12 -> 18 m/s)
// (speed proportional to rpm; simulated piecewise at constant speed, state carried over), with an
// rpm channel; one record has the slider lifted off the disk (no bounce: runout and noise only),
// the "recording without a clear peak".
// Reproducible: std::mt19937_64 seeded with `seed` per record (seed + index).
// The records are written as HDF5 (io/hdf5_record.h), the manifest through the campaign binding
// (WriteManifest, manifest.h): what `roughvib analyze` reads is what it parses.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"

namespace roughvib::campaign {

struct SynthCampaignOptions {
  std::string out_dir;  // created if absent; files are written atomically
  std::string name = "campaign-sp400";
  std::string surface = "SP400";
  // True parameters.
  double eps = 0.1, xi_deg = 2.0;                                // restitution, sawtooth angle
  double mass_kg = 2e-3, width_m = 0.0109, kl = 0.2, kr = 0.25;  // Sec. 6 slider
  double tooth_height_m = 20e-6;                                 // sawtooth height H
  // Operating points (Figs. 14-15): loads at one speed, speeds at one load.
  std::vector<double> loads_N = {0.3, 0.4, 0.45, 0.55, 0.65};
  double load_series_speed_m_s = 16;
  std::vector<double> speeds_m_s = {10, 12, 14, 18};
  double speed_series_load_N = 0.45;
  // Recording.
  double duration_s = 2.0;        // per steady record
  double sample_rate_Hz = 100e3;  // DAQ rate (above twice the gauge bandwidth)
  // Gauge: Sec. 6's ADE MicroSense 3046 (1 um resolution, 40 kHz) but with a +-2.5 mm range.
  // The bounce is up to 2.3 mm peak to peak (see above), so the 3046's +-50 um range pins
  // 83-96% of the samples at its limits; a rig engineer would choose a longer-range probe.
  // --gauge-range-m 5e-5 gives the paper's gauge, clipped records and all.
  double gauge_range_m = 2.5e-3, gauge_resolution_m = 1e-6, gauge_bandwidth_Hz = 40e3;
  std::string gauge_model = "capacitance gauge, +-2.5 mm range (simulated)";
  double gauge_noise_m = 0.4e-6;  // RMS white electronic noise before quantisation
  // Spindle runout amplitudes of harmonics 1, 2, ... [m].
  std::vector<double> runout_m = {3e-6, 1.5e-6, 1e-6, 0.7e-6, 0.5e-6};
  double rpm_low = 3600, rpm_high = 5400;
  double max_radius_m = 0.045;  // largest usable track radius of the 3600 rpm disk
  bool run_up = true;           // add the run-up record
  double run_up_duration_s = 6.0;
  double run_up_load_N = 0.45;
  // Track of the run-up: 3600 rpm gives this speed (12 m/s: r = 31.8 mm, 18 m/s at 5400 rpm; on
  // the 16 m/s track, 24 m/s at 5400 rpm, the simulated slider tips over within 0.1 s).
  double run_up_start_speed_m_s = 12;
  bool lifted = true;                              // add the record without a bounce
  bool manifest_omits_speed_series_points = true;  // their operating point only in the files
  // Lab-style records (the defaults keep the HDF5 capacitance-gauge records above, byte for
  // byte). Any of sensor != "displacement", format != "hdf5", daq_rate_Hz > 0, tach != "none",
  // mains_Hz > 0 or mode_Hz > 0 makes every steady record a lab's: the simulated x(t) [m] plus
  // the spindle runout, differentiated by finite differences at the simulation rate (velocity:
  // central difference, response sin(w dt)/dt; acceleration: second difference, response
  // (2 sin(w dt/2)/dt)^2: within 0.27% and 0.14% of w, w^2 below 2 kHz at 100 kHz), BEFORE the
  // anti-alias filter (as the sensor sees it), then low-passed by a linear-phase FIR (Blackman
  // windowed sinc, 16 M + 1 taps, cutoff 0.4 daq_rate_Hz) and decimated by M = sample_rate_Hz /
  // daq_rate_Hz (an integer), then mains hum, the structural mode and the noise floor added at
  // the DAQ rate, and written in the lab's unit: displacement in um, velocity in mm/s,
  // acceleration in m/s^2. No gauge clipping or quantisation (those are the HDF5 gauge's). The
  // amplitudes of hum, mode and noise are relative to the record's roughness line (the strongest
  // line of the clean signal within +-25% of Eq. (40)), so a campaign looks alike in every
  // sensor. Lab-style campaigns have no lifted and no run-up record (the summary says so), a
  // campaign.json naming only the files, the slider and the fit (eps fixed, xi free), and a
  // truth.json beside it.
  std::string sensor = "displacement";  // displacement | velocity | acceleration
  std::string format = "hdf5";          // hdf5 | csv | mat | mixed (MAT for records 1, 3, ...)
  double daq_rate_Hz = 0;               // 0: the simulation rate, no decimation
  std::string tach = "none";            // none | rpm (column in rpm) | pulse (1/rev TTL 0/5 V)
  double tach_duty = 0.1;               // fraction of a revolution the pulse is high
  double tach_rpm_noise = 0.2;          // RMS jitter of an rpm column [rpm]
  double mains_Hz = 0;                  // 0: none; else the hum's base (50 or 60 Hz)
  // Amplitudes of the hum's harmonics 1, 3, 5, 7 relative to the roughness line (issue 27's
  // lab: 150/250/350 Hz stronger than the line).
  std::vector<double> mains_rel = {1.0, 2.0, 1.6, 1.3};
  double mode_Hz = 0;       // 0: none; else a structural mode rung by white noise
  double mode_Q = 50;       // its quality factor (half-power bandwidth mode_Hz / Q)
  double mode_rel = 0.5;    // its RMS relative to the roughness line's amplitude
  double noise_rel = 0.02;  // white sensor noise RMS relative to the roughness line's amplitude
  std::uint64_t seed = 400;
  std::string command;           // provenance of the files
  Progress* progress = nullptr;  // a line per record (null: silent)
};

struct SynthCampaignSummary {
  std::vector<std::string> files;  // written, relative to out_dir
  std::vector<std::string> lines;  // per record: what was simulated
  double wall_s = 0;
};

// Throws roughvib::Error for invalid options or a simulation that does not bounce (naming it).
SynthCampaignSummary SynthesizeCampaign(const SynthCampaignOptions& o);

}  // namespace roughvib::campaign
