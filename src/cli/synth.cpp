// `roughvib synth -o DIR [--seed N] [--duration-s T] [--eps E] [--xi-deg X] ...`: a synthetic rig
// campaign from the simulator with stated true parameters (campaign::SynthesizeCampaign; the
// header says what the gauge model does). The shipped examples/campaign-sp400/ is
//   roughvib synth -o examples/campaign-sp400
// and examples/campaign-lab/ (lab-style records) is made by the command in its README.md.

#include <memory>
#include <ostream>

#include "campaign/synth.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "common/format.h"
#include "common/text.h"
#include "io/atomic_file.h"

namespace roughvib::cli {

void SetupSynth(CLI::App& app, const Streams& io) {
  auto o = std::make_shared<campaign::SynthCampaignOptions>();
  CLI::App* sub = app.add_subcommand("synth",
                                     "Generate a synthetic rig campaign (recordings + "
                                     "campaign.json) from the simulator with known parameters");
  sub->add_option("-o,--out", o->out_dir, "Output folder")->required();
  sub->add_option("--name", o->name, "Campaign name")->capture_default_str();
  sub->add_option("--seed", o->seed, "Random seed (phases, runout, noise)")->capture_default_str();
  sub->add_option("--eps", o->eps, "True restitution eps")->capture_default_str();
  sub->add_option("--xi-deg", o->xi_deg, "True sawtooth angle xi [deg]")->capture_default_str();
  sub->add_option("--tooth-height-m", o->tooth_height_m, "Sawtooth height H [m]")
      ->capture_default_str();
  sub->add_option("--mass-kg", o->mass_kg, "Slider mass [kg]")->capture_default_str();
  sub->add_option("--loads-N", o->loads_N, "Loads of the frequency-vs-load series [N]")
      ->capture_default_str();
  sub->add_option("--load-series-speed-m-s", o->load_series_speed_m_s,
                  "Speed of the load series [m/s]")
      ->capture_default_str();
  sub->add_option("--speeds-m-s", o->speeds_m_s, "Speeds of the frequency-vs-speed series [m/s]")
      ->capture_default_str();
  sub->add_option("--speed-series-load-N", o->speed_series_load_N, "Load of the speed series [N]")
      ->capture_default_str();
  sub->add_option("--duration-s", o->duration_s, "Duration of each steady recording [s]")
      ->capture_default_str();
  sub->add_option("--sample-rate-Hz", o->sample_rate_Hz, "DAQ sample rate [Hz]")
      ->capture_default_str();
  sub->add_option("--gauge-range-m", o->gauge_range_m,
                  "Gauge range +-R [m] (the paper's ADE 3046: 5e-05, which these bounces exceed)")
      ->capture_default_str();
  sub->add_option("--gauge-resolution-m", o->gauge_resolution_m, "Gauge resolution [m]")
      ->capture_default_str();
  sub->add_option("--gauge-model", o->gauge_model, "Gauge description stored in each record")
      ->capture_default_str();
  sub->add_option("--gauge-noise-m", o->gauge_noise_m, "RMS gauge noise [m]")
      ->capture_default_str();
  sub->add_option("--run-up-duration-s", o->run_up_duration_s, "Duration of the run-up record [s]")
      ->capture_default_str();
  // Lab-style records (campaign/synth.h says how each is made).
  sub->add_option("--sensor", o->sensor,
                  "Lab-style: displacement (um) | velocity (mm/s) | acceleration (m/s^2)")
      ->capture_default_str();
  sub->add_option(
         "--format", o->format,
         "hdf5 (roughvib records) | csv | mat (MAT v5 structs) | mixed (half MAT, half CSV)")
      ->capture_default_str();
  sub->add_option("--daq-rate-Hz", o->daq_rate_Hz,
                  "Lab-style: DAQ rate [Hz]: the simulation decimated to it through an anti-alias "
                  "filter (0: the simulation rate)")
      ->capture_default_str();
  sub->add_option("--tach", o->tach,
                  "Lab-style tach channel: none | rpm (column in rpm) | pulse (1/rev, 0/5 V)")
      ->capture_default_str();
  sub->add_option("--mains-Hz", o->mains_Hz,
                  "Lab-style: mains hum base [Hz] (50 or 60) with harmonics 3, 5, 7 (0: none)")
      ->capture_default_str();
  sub->add_option("--mains-rel", o->mains_rel,
                  "Amplitudes of hum harmonics 1, 3, 5, 7 relative to the roughness line")
      ->capture_default_str();
  sub->add_option("--mode-Hz", o->mode_Hz,
                  "Lab-style: structural mode rung by noise [Hz] (0: none)")
      ->capture_default_str();
  sub->add_option("--mode-Q", o->mode_Q, "Quality factor of the structural mode")
      ->capture_default_str();
  sub->add_option("--mode-rel", o->mode_rel, "RMS of the mode relative to the roughness line")
      ->capture_default_str();
  sub->add_option("--noise-rel", o->noise_rel,
                  "Lab-style: RMS of the sensor noise floor relative to the roughness line")
      ->capture_default_str();
  sub->add_flag("!--no-run-up", o->run_up, "Leave out the run-up record");
  sub->add_flag("!--no-lifted", o->lifted, "Leave out the record without a bounce");
  sub->callback([o, io, sub] {
    const auto progress = ProgressFor(io);
    o->progress = progress.get();
    // The command as given (every option set on the line), for the files' provenance.
    o->command = "roughvib synth";
    for (const CLI::Option* opt : sub->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      o->command += " " + opt->get_name();
      if (opt->get_expected_min() > 0)
        for (const auto& v : opt->results()) o->command += " " + v;
    }
    roughvib::io::EnsureOutputFolder(o->out_dir);  // a clear message for a folder it cannot write
    const auto s = campaign::SynthesizeCampaign(*o);
    for (const auto& l : s.lines) *io.out << PrintableText(l) << "\n";
    *io.out << "wrote " << s.files.size() << " files to " << PrintableText(o->out_dir) << " in "
            << FormatNumber(s.wall_s) << " s\n";
  });
}

}  // namespace roughvib::cli
