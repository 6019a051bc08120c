#include "fit/spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/errors.h"

namespace roughvib::fit {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const nlohmann::json& j) {
  try {
    FitOptionsFromJson(j, "spec.json", "/base");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FitSpec, ParsesEveryField) {
  auto j = nlohmann::json::parse(R"({
    "name": "x", "series": ["a.csv", "/abs/b.json"], "model": "eq28",
    "free": ["xi"], "priors": {"eps": {"mean": 0.1, "sigma": 0.05}},
    "initial": {"xi_deg": 2}, "bounds": {"xi_deg": [0.5, 10]},
    "loss": "cauchy:2", "sigma_mode": "scaled", "errors_in_variables": false, "profile": false,
    "slider": {"mass_kg": 0.002, "kl": 0.2, "kr": 0.25}})");
  FitOptions o = FitOptionsFromJson(j, "spec.json", "/base");
  EXPECT_EQ(o.series[0], "/base/a.csv");
  EXPECT_EQ(o.series[1], "/abs/b.json");
  EXPECT_EQ(o.model, ModelKind::kEq28);
  ASSERT_EQ(o.free.size(), 1u);
  EXPECT_EQ(o.free[0], "xi_deg");  // alias
  EXPECT_DOUBLE_EQ(o.priors["eps"].sigma, 0.05);
  EXPECT_EQ(o.loss.kind, LossKind::kCauchy);
  EXPECT_DOUBLE_EQ(o.loss.scale, 2);
  EXPECT_EQ(o.sigma_mode, SigmaMode::kScaled);
  EXPECT_FALSE(o.errors_in_variables);
  EXPECT_FALSE(o.profile);
  EXPECT_DOUBLE_EQ(*o.slider.mass_kg, 0.002);
}

TEST(FitSpec, ErrorsNameTheKey) {
  EXPECT_THAT(ErrorOf({{"free", {"xi"}}, {"fixed", {{"eps", 1.0}}}}),
              HasSubstr("spec.json: fixed.eps: value 1 is outside the allowed range 0 <= eps < 1"));
  EXPECT_THAT(ErrorOf({{"free", {"mu"}}}),
              HasSubstr("spec.json: free: \"mu\" is not a fit parameter"));
  EXPECT_THAT(ErrorOf({{"free", {"xi"}}, {"fixed", {{"eps", 0.1}}}, {"loss", "huber:-1"}}),
              HasSubstr("spec.json: loss: loss \"huber:-1\": scale must be a number > 0"));
  EXPECT_THAT(ErrorOf({{"free", {"xi"}}, {"fixed", {{"eps", 0.1}}}, {"model", "eq41"}}),
              HasSubstr("spec.json: model: \"eq41\" is not one of: eq8, eq28, eq40"));
  EXPECT_THAT(
      ErrorOf({{"free", {"xi"}}, {"fixed", {{"eps", 0.1}}}, {"bounds", {{"xi_deg", {3, 1}}}}}),
      HasSubstr("bounds.xi_deg = [3, 1] is empty"));
  EXPECT_THAT(
      ErrorOf({{"free", {"xi"}}, {"fixed", {{"eps", 0.1}}}, {"bounds", {{"xi_deg", {1, 50}}}}}),
      HasSubstr("bounds.xi_deg: upper bound 50 is outside the physical range 0 < xi_deg < 45 deg"));
  EXPECT_THAT(ErrorOf({{"free", {"xi"}},
                       {"fixed", {{"eps", 0.1}}},
                       {"initial", {{"xi_deg", 5}}},
                       {"bounds", {{"xi_deg", {1, 3}}}}}),
              HasSubstr("initial xi_deg = 5 deg is outside its bounds 1 <= xi_deg <= 3 deg"));
  EXPECT_THAT(ErrorOf({{"free", {"xi"}}, {"priors", {{"eps", {{"mean", 0.1}, {"sigma", 0}}}}}}),
              HasSubstr("priors.eps.sigma: value 0 is outside the allowed range 0 < sigma"));
  EXPECT_THAT(ErrorOf({{"free", {"xi"}}, {"fixed", {{"eps", 0.1}}}, {"colour", 1}}),
              HasSubstr("spec.json: colour: unknown key"));
}

TEST(FitSpec, LossParsing) {
  EXPECT_EQ(ParseLoss("squared").kind, LossKind::kSquared);
  EXPECT_DOUBLE_EQ(ParseLoss("huber").scale, 1.0);
  EXPECT_DOUBLE_EQ(ParseLoss("huber:0.5").scale, 0.5);
  EXPECT_THROW(ParseLoss("l1"), Error);
  EXPECT_THROW(ParseLoss("squared:2"), Error);
  EXPECT_EQ(LossName(ParseLoss("cauchy:2")), "cauchy:2");
}

}  // namespace
}  // namespace roughvib::fit
