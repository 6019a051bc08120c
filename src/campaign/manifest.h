// A rig campaign: a folder with a manifest `campaign.json` (data_schema/campaign.schema.json)
// naming each recording with its operating point, the slider, the surface, the analysis settings,
// the fit (fit-spec fields, data_schema/fitspec.schema.json) and the simulator prediction.
// Strict: unknown keys, wrong types and out-of-range values are errors naming the manifest, the
// key path, the value and what was expected. Values a recording's own metadata gives fill what
// the manifest omits; a value given by both that differs is an error (ResolveOperatingPoint).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/fit.h"
#include "io/record.h"
#include "signal/window.h"

#include "common/config_fwd.h"

namespace roughvib::campaign {

// How recordings are read, as `roughvib import`'s flags say it: the `import` object of
// campaign.json applies to every recording, a recording's own `import` object over it, and
// `roughvib analyze` flags over both. Absent = the reader's default.
struct CampaignImport {
  std::optional<double> rate_Hz;       // --rate-Hz: files that store no time base
  std::optional<bool> decimal_comma;   // --decimal-comma
  std::optional<bool> resample;        // --resample
  std::optional<std::string> format;   // --format
  std::optional<std::string> units;    // --units: unit of channels whose file states none
  std::optional<std::string> channel;  // the channel to analyse (a recording's `channel` too)
  std::vector<std::string> names;      // --names: columns of a headerless table (empty: none)
};
// Every field `over` gives, over `base`.
CampaignImport MergeImport(const CampaignImport& base, const CampaignImport& over);

struct CampaignRecording {
  std::string file;                   // as written in the manifest
  std::string path;                   // resolved against the campaign folder
  std::optional<double> load_N;       // F [N]; else the recording's metadata
  std::optional<double> speed_m_s;    // v_s [m/s]; else the recording's metadata
  std::optional<double> spindle_rpm;  // spindle speed [rpm]; else metadata or rpm channel
  std::string channel;                // channel to analyse; "" = io::ChooseAnalysisChannel's choice
  std::optional<CampaignImport> import;  // this recording's `import` object, as written
  std::string location;                  // "campaign.json: recordings[3]" for messages
};

struct CampaignAnalysis {
  double band_lo_Hz = 20;    // roughness peaks are searched in [band_lo_Hz, band_hi_Hz]: below,
  double band_hi_Hz = 2000;  // the suspension (~40 Hz, Sec. 6); above, nothing in Figs. 14-15
  signal::WindowType window = signal::WindowType::kHann;
  double min_snr_dB = 12;         // as `roughvib peaks --min-snr-dB`
  std::optional<int> threads;     // records imported/analysed at once; absent: all cores
  double runup_segment_s = 0.16;  // spectrogram frame of run-up records (6 Hz bins at 0.16 s)
};

// The simulator's prediction at the fitted parameters: the two-contact sawtooth of Sec. 4.3 with
// the slider of the campaign, tooth height `tooth_height_m` and the sawtooth angle and
// restitution of the fit (eps and xi must then both be known: fixed, or fitted with the other
// fixed), averaged over `phases` sawtooth phases (the runs are chaotic, physics notes).
// Rough-surface ensembles at the fitted parameters (Sec. 4.4, report::RunRoughEnsemble), run
// only when the manifest asks (`simulate.rough`). The scene file gives what the campaign cannot:
// the slider's contact profile and the counter surface (generated statistics or measured traces),
// seed, numerics and wear; the campaign sets the rest at each operating point (slider mass,
// width, k_l, k_r, load, speed, the fitted eps and xi, simulate.friction and
// simulate.restitution_tangential, duration, output rate). A generated slider profile is
// stretched to span the campaign's slider width. The prediction is the maximum of the
// realisation-mean |Xdot| spectrum in the analysis band (Fig. 11's reading).
struct CampaignRoughEnsemble {
  std::string scene_file;     // as written in the manifest
  std::string scene;          // resolved against the campaign folder
  nlohmann::json scene_json;  // its contents, read once with the manifest
  int realisations = 8;
  int wear_cycles = 0;               // > 0: also the worn shape's peak (Eq. (39) run-in)
  std::optional<double> duration_s;  // per run; absent: simulate.duration_s
  double smooth_Hz =
      60;  // moving average over the mean spectrum before its maximum (see campaign.cpp)
};

struct CampaignSimulation {
  bool enabled = true;
  int phases = 4;
  double duration_s = 1.0;        // per run
  double tooth_height_m = 20e-6;  // H of the sawtooth
  double sample_rate_Hz = 5000;   // output rate of the runs (> 2 band_hi_Hz)
  double friction = 0.0;          // Coulomb mu at the contacts
  double restitution_tangential = 0.0;
  int corrected_iterations = 3;                // rounds of the simulator-corrected fit (0 = none)
  std::optional<CampaignRoughEnsemble> rough;  // absent: no rough-surface ensembles
};

struct Campaign {
  std::string name, comment, surface;
  std::string manifest;  // path of campaign.json
  std::string dir;       // the campaign folder
  // Recordings may lie outside `dir` ("allow_outside": true); default: an error naming the entry.
  bool allow_outside = false;
  fit::Slider slider;
  std::vector<CampaignRecording> recordings;
  std::optional<CampaignImport> import;  // the campaign's `import` object (every recording)
  CampaignAnalysis analysis;
  fit::FitOptions fit;   // series empty: the campaign makes them
  std::string fit_spec;  // the fit spec file used, if any
  CampaignSimulation simulate;
  nlohmann::json truth;  // synthetic campaigns: the generator's true parameters
  nlohmann::json json;   // the manifest as read
  // Said while reading the manifest (CampaignFromJson), e.g. a name cut to kMaxStoredNameBytes;
  // AnalyzeCampaign puts them first among the campaign's warnings.
  std::vector<std::string> warnings;
};

// How recording `cr` of `c` is read: the campaign's import settings, the recording's over them,
// the recording's `channel` over both, then `flags` (roughvib analyze's) over all.
CampaignImport EffectiveImport(const Campaign& c, const CampaignRecording& cr,
                               const CampaignImport& flags = {});
// As campaign.json writes it ({} when nothing is set).
nlohmann::json ImportJson(const CampaignImport& im);

// How a manifest is read beyond what it says itself.
struct CampaignReadOptions {
  // `roughvib analyze --allow-outside`: recordings outside the campaign folder are read, as with
  // "allow_outside": true in the manifest. Default false: such a recording is an error.
  bool allow_outside = false;
};

// `path` is the campaign folder (reads path/campaign.json) or the manifest itself. Throws
// roughvib::Error / ConfigError naming the manifest, key path, value and rule; a recording file
// that does not exist is an error naming its recordings[i] entry, and so is one outside the
// campaign folder unless allowed: outside lexically (its path normalised against the folder:
// "../x", an absolute path elsewhere) or through a symbolic link (fs::weakly_canonical of it and of
// the folder), data_schema/campaign.md.
Campaign ReadCampaign(const std::string& path, const CampaignReadOptions& options = {});
Campaign CampaignFromJson(const nlohmann::json& j, const std::string& manifest,
                          const CampaignReadOptions& options = {});
// The fit of a manifest with neither `fit` nor `fit_spec`: Eq. (40), eps fixed at 0.1, xi_deg
// free (the paper's Section 6 choice; eps and xi are not separately identifiable), as fit-spec
// JSON without name and series.
nlohmann::json DefaultFitJson();
// The manifest's layout (data_schema/campaign.schema.json): parses and documents a Campaign.
const config::Binding<Campaign>& CampaignBinding();

// Writing a manifest (`roughvib synth`): `c` as the campaign binding writes it, so with the key
// names, enum spellings and numbers CampaignFromJson reads back; `fit` by the fit-spec binding
// (without series), `truth` as held. A manifest states some settings and leaves the others to
// the reader's defaults, as a hand-written one does: `stated` lists key paths such as
// "analysis.band_lo_Hz", and an object some of whose keys are listed is written with those keys
// only (the others whole); `defaulted` lists top-level keys left out altogether, as a lab's
// manifest leaves out "fit" (WriteManifest checks the reader's default gives what `c` holds).
// Throws roughvib::Error for a listed key the campaign does not write.
struct ManifestLayout {
  std::string schema;                  // "$schema" reference ("" = none)
  std::vector<std::string> stated;     // "object.key" paths
  std::vector<std::string> defaulted;  // top-level keys left to the reader's default
};
nlohmann::json ManifestJson(const Campaign& c, const ManifestLayout& layout);
// ManifestJson(c, layout) written atomically to `path` (a campaign.json), once CampaignFromJson
// has read it back (the recordings must exist): a generator never writes a manifest that
// `analyze` refuses. Throws ConfigError / roughvib::Error as CampaignFromJson does.
void WriteManifest(const std::string& path, const Campaign& c, const ManifestLayout& layout);

// The operating point of a recording: the manifest's value where it gives one, else the record's
// metadata. Both given and different (beyond 1e-9 relative) is an error naming the file, the key
// and both values; neither given is an error for load and speed (the fit needs them). The slider
// mass and width and the surface are checked the same way against the campaign's.
struct ResolvedPoint {
  double load_N = 0, speed_m_s = 0;
  std::optional<double> spindle_rpm;
  std::vector<std::string> filled;  // "load_N from the file", ... (what metadata supplied)
};
ResolvedPoint ResolveOperatingPoint(const Campaign& c, const CampaignRecording& r,
                                    const io::Record& rec);

}  // namespace roughvib::campaign
