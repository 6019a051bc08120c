// The paper's scenes as built in code (sim/paper_scenes.h) are the ones examples/scenes/ states
// for the corrected reading of Table 1: same body, contacts, surface, loads, impact laws,
// duration and seed (the files' outputs differ: they write what a user looks at).
#include "sim/paper_scenes.h"

#include <string>

#include <gtest/gtest.h>

#include "sim/scene_values.h"

namespace roughvib::sim {
namespace {

const model::SliderParameters kCorrected = model::Preset("paper-table1-corrected");

nlohmann::json File(const char* name) {
  return SceneToJson(ReadScene(std::string(ROUGHVIB_SOURCE_DIR) + "/examples/scenes/" + name));
}

// The physics of a scene: every block but the outputs and the numerics.
void ExpectSamePhysics(const nlohmann::json& code, const nlohmann::json& file) {
  for (const char* key : {"body", "contacts", "surface", "load_N", "speed_m_s", "restitution",
                          "friction", "duration_s", "initial"})
    EXPECT_EQ(code[key], file[key]) << key;
}

TEST(PaperScenes, Section42BallIsBallSawtoothCorrected) {
  const nlohmann::json code = SceneToJson(Section42Ball(kCorrected));
  nlohmann::json file = File("ball-sawtooth-corrected.json");
  // A point body's eps_T does nothing without friction (the file states 0.5, the code 0).
  ASSERT_EQ(file["friction"], 0.0);
  file["restitution"]["tangential"] = code["restitution"]["tangential"];
  ExpectSamePhysics(code, file);
  EXPECT_EQ(code["output"]["channels"], nlohmann::json::array());  // the summary is the result
  EXPECT_FALSE(code["output"]["impacts"].get<bool>());
}

TEST(PaperScenes, Section43SliderIsSliderSawtoothCorrected) {
  const Scene s = Section43Slider(kCorrected, 0.5);
  ExpectSamePhysics(SceneToJson(s), File("slider-sawtooth-corrected.json"));
  EXPECT_EQ(s.output.sample_rate_Hz, 2e6);
  EXPECT_EQ(Section43Slider(kCorrected, 1.0).friction, 1.0);
}

TEST(PaperScenes, Section44RoughIsRoughFig11Corrected) {
  const nlohmann::json code = SceneToJson(Section44Rough(kCorrected, 0.5, 1.0, 20));
  const nlohmann::json file = File("rough-fig11-corrected.json");
  ExpectSamePhysics(code, file);
  EXPECT_EQ(code["seed"], file["seed"]);
  EXPECT_EQ(code["wear"], file["wear"]);
  EXPECT_EQ(code["output"]["sample_rate_Hz"], file["output"]["sample_rate_Hz"]);
}

// Table 2's variations: the parameter set moves its keys only; the roughness scale both
// profiles' heights.
TEST(PaperScenes, VariationsMoveTheirKeysOnly) {
  model::SliderParameters half = kCorrected;
  half.mass_kg /= 2;
  const Scene a = Section43Slider(kCorrected, 0.5), b = Section43Slider(half, 0.5);
  EXPECT_EQ(b.body.mass_kg, 2e-5);
  nlohmann::json ja = SceneToJson(a), jb = SceneToJson(b);
  jb["body"]["mass_kg"] = ja["body"]["mass_kg"];
  EXPECT_EQ(ja, jb);
  const Scene r = Section44Rough(kCorrected, 0.0, 0.5, 3);
  EXPECT_EQ(r.contacts.profile.height_range_m, 0.5e-6);
  EXPECT_EQ(r.surface.profile.height_range_m, 1e-6);
  EXPECT_EQ(r.wear.cycles, 3);
  EXPECT_EQ(r.friction, 0.0);
}

}  // namespace
}  // namespace roughvib::sim
