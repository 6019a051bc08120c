// `roughvib synth`'s campaign (campaign/synth.h) and the manifest writer it uses
// (campaign/manifest.h, ManifestJson / WriteManifest): what synth writes is what the campaign
// parser reads back, key for key.
#include "campaign/synth.h"

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign/manifest.h"
#include "common/config.h"
#include "common/errors.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh folder, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("roughvib-synth-test-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::set<std::string> Keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

CampaignRecording Recording(const std::string& file) {
  CampaignRecording r;
  r.file = file;
  return r;
}

// Two short steady records (one of the load series, one of the speed series), nothing else.
SynthCampaignOptions Small(const std::string& dir) {
  SynthCampaignOptions o;
  o.out_dir = dir;
  o.name = "synth-test";
  o.loads_N = {0.45};
  o.speeds_m_s = {12};
  o.duration_s = 0.2;
  o.sample_rate_Hz = 50e3;
  o.run_up = false;
  o.lifted = false;
  o.seed = 5;
  return o;
}

TEST(Synth, ManifestReadsBackAsTheCampaignItDescribes) {
  TempDir tmp;
  const std::string dir = tmp.Path("campaign");
  const SynthCampaignSummary sum = SynthesizeCampaign(Small(dir));
  ASSERT_EQ(sum.files.size(), 3u);
  EXPECT_EQ(sum.files.back(), "campaign.json");
  const Campaign c = ReadCampaign(dir);
  EXPECT_EQ(c.name, "synth-test");
  EXPECT_EQ(c.surface, "SP400");
  ASSERT_EQ(c.recordings.size(), 2u);
  EXPECT_EQ(c.recordings[0].file, sum.files[0]);
  EXPECT_EQ(c.recordings[0].load_N, 0.45);
  EXPECT_EQ(c.recordings[0].speed_m_s, 16.0);
  EXPECT_EQ(c.recordings[0].spindle_rpm, 3600.0);
  // The speed series states its operating point in the record's metadata only.
  EXPECT_FALSE(c.recordings[1].load_N || c.recordings[1].speed_m_s || c.recordings[1].spindle_rpm);
  EXPECT_EQ(c.slider.mass_kg, 2e-3);
  EXPECT_EQ(c.slider.kr, 0.25);
  EXPECT_EQ(c.analysis.band_lo_Hz, 50.0);
  EXPECT_EQ(c.analysis.band_hi_Hz, 1000.0);
  EXPECT_EQ(c.fit.model, fit::ModelKind::kEq40);
  EXPECT_EQ(c.fit.free, std::vector<std::string>{"xi_deg"});
  EXPECT_EQ(c.fit.fixed.at("eps"), 0.1);
  EXPECT_EQ(c.simulate.phases, 8);
  EXPECT_EQ(c.simulate.tooth_height_m, 20e-6);
  EXPECT_EQ(c.truth["xi_deg"], 2.0);
  EXPECT_EQ(c.truth["seed"], 5);
  EXPECT_THAT(c.comment, HasSubstr("SYNTHETIC, not measured"));
}

// A manifest `analyze` would refuse is refused before any record is written (the records of a
// full campaign take minutes): nothing is left behind, and the message names the key and rule.
TEST(Synth, RefusesABadManifestBeforeWritingAnyRecord) {
  TempDir tmp;
  const std::string dir = tmp.Path("campaign");
  SynthCampaignOptions o = Small(dir);
  o.xi_deg = 50;  // the truth's xi_deg is at most 45 deg (campaign.schema.json)
  EXPECT_THAT([&] { SynthesizeCampaign(o); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr(
                  "campaign.json: truth.xi_deg: value 50 deg is outside the allowed range")));
  EXPECT_FALSE(fs::exists(dir));
}

// The file states what synth sets and leaves the analysis's other settings to their defaults,
// as the shipped examples/campaign-sp400/campaign.json does.
TEST(Synth, ManifestStatesTheSettingsSynthSetsOnly) {
  TempDir tmp;
  const std::string dir = tmp.Path("campaign");
  SynthesizeCampaign(Small(dir));
  const nlohmann::json j = config::ReadJsonFile(dir + "/campaign.json");
  EXPECT_EQ(Keys(j),
            (std::set<std::string>{"$schema", "analysis", "comment", "fit", "name", "recordings",
                                   "simulate", "slider", "surface", "truth"}));
  EXPECT_EQ(j["$schema"], "../../data_schema/campaign.schema.json");
  EXPECT_EQ(Keys(j["analysis"]), (std::set<std::string>{"band_hi_Hz", "band_lo_Hz", "window"}));
  EXPECT_EQ(j["analysis"]["window"], "hann");
  EXPECT_EQ(Keys(j["fit"]), (std::set<std::string>{"fixed", "free", "model"}));
  EXPECT_EQ(j["fit"]["model"], "eq40");
  EXPECT_EQ(Keys(j["simulate"]),
            (std::set<std::string>{"duration_s", "enabled", "phases", "tooth_height_m"}));
  EXPECT_EQ(Keys(j["recordings"][0]),
            (std::set<std::string>{"file", "load_N", "speed_m_s", "spindle_rpm"}));
  EXPECT_EQ(Keys(j["recordings"][1]), std::set<std::string>{"file"});
  EXPECT_EQ(Keys(j["truth"]), (std::set<std::string>{"eps", "kappa", "seed", "xi_deg"}));
}

TEST(ManifestJson, WritesEveryKeyOfAnUnstatedObject) {
  Campaign c;
  c.name = "c";
  c.slider = {1e-3, 0.01, 0.2, 0.25};
  c.recordings = {Recording("a.h5")};
  const nlohmann::json j = ManifestJson(c, {});
  EXPECT_EQ(Keys(j["analysis"]), (std::set<std::string>{"band_hi_Hz", "band_lo_Hz", "min_snr_dB",
                                                        "runup_segment_s", "window"}));
  EXPECT_FALSE(j.contains("$schema"));
  EXPECT_FALSE(j.contains("truth"));  // none held
  EXPECT_FALSE(j["fit"].contains("series"));
  const nlohmann::json s = ManifestJson(c, {"x.json", {"analysis.window"}});
  EXPECT_EQ(Keys(s["analysis"]), std::set<std::string>{"window"});
  EXPECT_EQ(s["$schema"], "x.json");
}

TEST(ManifestJson, AStatedKeyTheCampaignDoesNotWriteIsAnError) {
  Campaign c;
  c.recordings = {Recording("a.h5")};
  try {
    ManifestJson(c, {"", {"analysis.band_Hz"}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "manifest layout: \"analysis.band_Hz\" is not a key the campaign writes");
  }
}

// WriteManifest reads the manifest back before writing it: one naming a recording that does not
// exist is refused with the parser's message, and no file is written.
TEST(ManifestJson, WriteManifestRefusesWhatTheParserRefuses) {
  TempDir tmp;
  Campaign c;
  c.name = "c";
  c.slider = {1e-3, 0.01, 0.2, 0.25};
  c.recordings = {Recording("nope.h5")};
  const std::string path = tmp.Path("campaign.json");
  try {
    WriteManifest(path, c, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("campaign.json: recordings[0].file: \"nope.h5\": no such file"));
  }
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace roughvib::campaign
