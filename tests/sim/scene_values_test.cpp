// Scenes built from values (sim/scene_values.h): the values land where a scene file or `--set`
// puts them, exactly, and out-of-range or inconsistent values are refused with the parser's
// message, naming where they came from.
#include "sim/scene_values.h"

#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"

namespace roughvib::sim {
namespace {

using ::testing::HasSubstr;

// A two-contact sawtooth scene as a file states it (Section 4.3, Table 1 as printed).
const char* kSawtooth = R"({
  "body": {"kind": "slider", "mass_kg": 2e-5, "width_m": 0.01, "kl": 0.2},
  "contacts": {"kind": "pair", "kr": 0.25},
  "surface": {"kind": "sawtooth", "xi_deg": 4, "tooth_height_m": 4e-6},
  "load_N": 2, "speed_m_s": 10,
  "restitution": {"normal": 0.5, "tangential": 0.5},
  "friction": 0.5, "duration_s": 0.01
})";

Scene Base() { return SceneFromJson(nlohmann::json::parse(kSawtooth), "base.json"); }

// The ConfigError message of `f()` ("" if it does not throw one).
template <typename F>
std::string ConfigMessage(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneValues, SetValuesLandOnTheirKeysAndTheRestIsTheBase) {
  SceneValues v;
  v.mass_kg = 4e-5;
  v.load_N = 3;
  v.eps_T = 0.25;
  v.channels = std::vector<std::string>{"xdot"};
  v.impacts = false;
  const Scene s = WithValues(Base(), v, "test values");
  EXPECT_EQ(s.body.mass_kg, 4e-5);
  EXPECT_EQ(s.load_N, 3);
  EXPECT_EQ(s.restitution.tangential, 0.25);
  EXPECT_EQ(s.output.channels, std::vector<std::string>{"xdot"});
  EXPECT_FALSE(s.output.impacts);
  // Untouched keys: the base's, exactly.
  const Scene b = Base();
  EXPECT_EQ(s.speed_m_s, b.speed_m_s);
  EXPECT_EQ(s.surface.xi_rad, b.surface.xi_rad);
  EXPECT_EQ(s.friction, b.friction);
  EXPECT_EQ(s.source, "base.json");
}

// Every value as the same `--set` would give it: the two scenes write the same JSON.
TEST(SceneValues, SameSceneAsTheParserWithTheSameSets) {
  SceneValues v;
  v.body_kind = BodyKind::kSlider;
  v.kl = 0.5;
  v.kr = 0.2;
  v.xi_rad = model::DegToRad(2.5);
  v.tooth_height_m = 1e-6;
  v.speed_m_s = 5;
  v.eps = 0.25;
  v.friction = 0;
  v.duration_s = 0.002;
  v.sample_rate_Hz = 1e6;
  const Scene typed = WithValues(Base(), v, "test values");
  const Scene text =
      SceneFromJson(nlohmann::json::parse(kSawtooth), "base.json",
                    {"body.kind=slider", "body.kl=0.5", "contacts.kr=0.2", "surface.xi_deg=2.5",
                     "surface.tooth_height_m=1e-6", "speed_m_s=5", "restitution.normal=0.25",
                     "friction=0", "duration_s=0.002", "output.sample_rate_Hz=1e6"});
  EXPECT_EQ(SceneToJson(typed), SceneToJson(text));
  EXPECT_EQ(typed.surface.xi_rad, text.surface.xi_rad);
}

// xi is stored as given in radians, not through the file's degrees (RadToDeg then DegToRad
// need not return the same double; the chaotic sawtooth runs would notice).
TEST(SceneValues, XiIsStoredExactly) {
  for (double xi : {0.07, std::numbers::pi / 45, 1.3, 0.123456789}) {
    SceneValues v;
    v.xi_rad = xi;
    EXPECT_EQ(WithValues(Base(), v, "test values").surface.xi_rad, xi);
  }
}

// Out of range: the message the parser gives the same value through --set, with the values'
// origin beside the scene file.
TEST(SceneValues, OutOfRangeIsRefusedWithTheParsersMessage) {
  struct Case {
    SceneValues v;
    const char* set;
  };
  const std::vector<Case> cases = {
      {SceneValues{.load_N = -1}, "load_N=-1"},
      {SceneValues{.eps = 1.5}, "restitution.normal=1.5"},
      {SceneValues{.kr = 0.75}, "contacts.kr=0.75"},
      {SceneValues{.xi_rad = model::DegToRad(95)}, "surface.xi_deg=95"},
      {SceneValues{.sample_rate_Hz = 0}, "output.sample_rate_Hz=0"},
      {SceneValues{.wear_cycles = -2}, "wear.cycles=-2"},
  };
  for (const auto& c : cases) {
    const std::string typed = ConfigMessage([&] { WithValues(Base(), c.v, "test values"); });
    const std::string text = ConfigMessage(
        [&] { SceneFromJson(nlohmann::json::parse(kSawtooth), "base.json", {c.set}); });
    ASSERT_THAT(text, HasSubstr("base.json: ")) << c.set;
    EXPECT_EQ(typed,
              "base.json with test values: " + text.substr(std::string("base.json: ").size()))
        << c.set;
  }
  EXPECT_THAT(ConfigMessage([] { WithValues(Base(), {.load_N = -1}, "test values"); }),
              HasSubstr("load_N: value -1 N is outside the allowed range 0 < load_N N"));
}

// A consistent set of values on its own can make an inconsistent scene: Scene::Validate's rule.
TEST(SceneValues, InconsistentResultIsRefusedByValidate) {
  const std::string m = ConfigMessage(
      [] { WithValues(Base(), {.body_kind = BodyKind::kPoint}, "the campaign's values"); });
  EXPECT_EQ(m,
            "base.json with the campaign's values: contacts.kind: \"pair\" needs body.kind "
            "\"slider\" (a point mass has one contact point)");
  const std::string unknown = ConfigMessage([] {
    WithValues(Base(), {.channels = std::vector<std::string>{"x", "y"}}, "test values");
  });
  EXPECT_THAT(unknown, HasSubstr("base.json with test values: output.channels: unknown channel"));
}

TEST(SceneValues, ACodeBuiltSceneIsNamedScene) {
  EXPECT_THAT(ConfigMessage([] { WithValues(Scene{}, {.mass_kg = 0}, "the preset"); }),
              HasSubstr("scene with the preset: body.mass_kg: value 0 kg is outside"));
}

// SliderValues is the inverse of ClosedFormParameters.
TEST(SceneValues, SliderValuesRoundTripTheClosedFormParameters) {
  const model::SliderParameters p = model::Preset("paper-table1-corrected");
  SceneValues v = SliderValues(p);
  v.body_kind = BodyKind::kSlider;
  v.contacts_kind = ContactsKind::kPair;
  v.surface_kind = SurfaceKind::kSawtooth;
  const model::SliderParameters q = ClosedFormParameters(WithValues(Scene{}, v, "the preset"));
  EXPECT_EQ(q.mass_kg, p.mass_kg);
  EXPECT_EQ(q.load_N, p.load_N);
  EXPECT_EQ(q.speed_m_s, p.speed_m_s);
  EXPECT_EQ(q.xi_rad, p.xi_rad);
  EXPECT_EQ(q.eps, p.eps);
  EXPECT_EQ(q.kl, p.kl);
  EXPECT_EQ(q.kr, p.kr);
  EXPECT_EQ(q.width_m, p.width_m);
}

TEST(SceneValues, JsonStatesOnlyTheValuesSet) {
  const nlohmann::json j = SceneValuesJson(
      {.surface_kind = SurfaceKind::kRough, .xi_rad = std::numbers::pi / 45, .load_N = 2});
  EXPECT_EQ(j.size(), 2u);
  EXPECT_EQ(j["surface"]["kind"], "rough");
  EXPECT_NEAR(j["surface"]["xi_deg"].get<double>(), 4.0, 1e-13);  // pi/45 rad, rounded once
  EXPECT_EQ(j["load_N"], 2.0);
}

}  // namespace
}  // namespace roughvib::sim
