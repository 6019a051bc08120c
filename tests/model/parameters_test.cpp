// Every validation rule of the parameter set, with its message.
#include "model/parameters.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/errors.h"

namespace roughvib::model {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

struct BadCase {
  const char* name;
  void (*spoil)(SliderParameters&);
  const char* message_regex;
};

class ParameterValidation : public ::testing::TestWithParam<BadCase> {};

TEST_P(ParameterValidation, RejectsWithMessageNamingParameterValueUnitAndRange) {
  SliderParameters p = Preset("paper-table1");
  GetParam().spoil(p);
  try {
    p.Validate();
    FAIL() << "accepted " << GetParam().name;
  } catch (const ParameterError& e) {
    EXPECT_THAT(e.what(), MatchesRegex(GetParam().message_regex)) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryRule, ParameterValidation,
    ::testing::Values(BadCase{"mass_zero", [](SliderParameters& p) { p.mass_kg = 0; },
                              "m = 0 kg is outside the allowed range 0 < m kg"},
                      BadCase{"mass_negative", [](SliderParameters& p) { p.mass_kg = -1e-5; },
                              "m = -1e-05 kg is outside the allowed range 0 < m kg"},
                      BadCase{"load", [](SliderParameters& p) { p.load_N = -2; },
                              "F = -2 N is outside the allowed range 0 < F N"},
                      BadCase{"speed", [](SliderParameters& p) { p.speed_m_s = 0; },
                              "v_s = 0 m/s is outside the allowed range 0 < v_s m/s"},
                      BadCase{"xi_zero", [](SliderParameters& p) { p.xi_rad = 0; },
                              "xi = 0 deg is outside the allowed range 0 < xi < 90 deg"},
                      BadCase{"xi_90", [](SliderParameters& p) { p.xi_rad = DegToRad(90); },
                              "xi = 90 deg is outside the allowed range 0 < xi < 90 deg"},
                      BadCase{"eps_one", [](SliderParameters& p) { p.eps = 1; },
                              "eps = 1 is outside the allowed range 0 <= eps < 1"},
                      BadCase{"eps_negative", [](SliderParameters& p) { p.eps = -0.1; },
                              "eps = -0.1 is outside the allowed range 0 <= eps < 1"},
                      BadCase{"kl", [](SliderParameters& p) { p.kl = -0.2; },
                              "k_l = -0.2 is outside the allowed range 0 <= k_l"},
                      BadCase{"kr_big", [](SliderParameters& p) { p.kr = 0.6; },
                              "k_r = 0.6 is outside the allowed range 0 <= k_r <= 0.5"},
                      BadCase{"kr_negative", [](SliderParameters& p) { p.kr = -0.01; },
                              "k_r = -0.01 is outside the allowed range 0 <= k_r <= 0.5"},
                      BadCase{"width", [](SliderParameters& p) { p.width_m = 0; },
                              "w = 0 m is outside the allowed range 0 < w m"},
                      BadCase{"nan", [](SliderParameters& p) { p.eps = std::nan(""); },
                              "eps = nan is outside the allowed range 0 <= eps < 1"},
                      BadCase{"inf",
                              [](SliderParameters& p) {
                                p.load_N = std::numeric_limits<double>::infinity();
                              },
                              "F = inf N is outside the allowed range 0 < F N"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Parameters, PresetsAreValidAndUnknownPresetListsKnown) {
  for (const auto& n : PresetNames()) EXPECT_NO_THROW(Preset(n).Validate()) << n;
  try {
    Preset("paper-table3");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown preset \"paper-table3\""));
    EXPECT_THAT(e.what(), HasSubstr("paper-table1-corrected"));
  }
}

TEST(Parameters, ViolationsListsEveryBrokenRule) {
  SliderParameters p = Preset("paper-table1");
  p.eps = 2;
  p.kr = 1;
  EXPECT_EQ(p.Violations().size(), 2u);
}

TEST(Parameters, JsonRoundTripAndOverrides) {
  const SliderParameters p = Preset("paper-experiment");
  const SliderParameters q = ParametersFromJson(ParametersToJson(p), "roundtrip");
  EXPECT_DOUBLE_EQ(q.mass_kg, p.mass_kg);
  EXPECT_NEAR(q.xi_rad, p.xi_rad, 1e-16);
  const SliderParameters r =
      ParametersFromJson(nlohmann::json{{"preset", "paper-table1"}, {"mass_kg", 4e-5}}, "x.json");
  EXPECT_EQ(r.mass_kg, 4e-5);
  EXPECT_EQ(r.load_N, 2.0);
}

TEST(Parameters, JsonErrorsNameFileAndKey) {
  auto message = [](const nlohmann::json& j) -> std::string {
    try {
      ParametersFromJson(j, "p.json");
    } catch (const Error& e) {
      return e.what();
    }
    return "accepted";
  };
  nlohmann::json full = ParametersToJson(Preset("paper-table1"));
  nlohmann::json j = full;
  j["eps"] = 1.5;
  EXPECT_THAT(message(j),
              HasSubstr("p.json: eps: value 1.5 is outside the allowed range 0 <= eps < 1"));
  j = full;
  j["mass"] = 1;
  EXPECT_THAT(message(j), HasSubstr("p.json: mass: unknown key"));
  j = full;
  j.erase("kr");
  EXPECT_THAT(message(j), HasSubstr("p.json: kr: required key is missing"));
  j = full;
  j["xi_deg"] = "4";
  EXPECT_THAT(message(j), HasSubstr("p.json: xi_deg: expected number, got \"4\""));
  j = full;
  j["xi_deg"] = 95;
  EXPECT_THAT(
      message(j),
      HasSubstr("p.json: xi_deg: value 95 deg is outside the allowed range 0 < xi_deg < 90 deg"));
}

}  // namespace
}  // namespace roughvib::model
