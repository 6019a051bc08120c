#include "common/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"

namespace roughvib::config {
namespace {

using ::testing::HasSubstr;

ObjectSpec NestedSpec() {
  auto body = std::make_shared<ObjectSpec>();
  Field kind;
  kind.key = "kind";
  kind.type = Type::kString;
  kind.enum_values = {"point", "slider"};
  Field mass;
  mass.key = "mass_kg";
  mass.unit = "kg";
  mass.minimum = 0;
  mass.exclusive_minimum = true;
  body->fields = {kind, mass};
  ObjectSpec top;
  Field b;
  b.key = "body";
  b.type = Type::kObject;
  b.object = body;
  Field n;
  n.key = "count";
  n.type = Type::kInteger;
  n.required = false;
  n.default_value = 3;
  top.fields = {b, n};
  return top;
}

std::string CheckMessage(const nlohmann::json& j) {
  try {
    NestedSpec().Check(j, "scene.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Config, NestedErrorsNameKeyPath) {
  EXPECT_EQ(CheckMessage({{"body", {{"kind", "point"}, {"mass_kg", 1e-5}}}}), "accepted");
  EXPECT_THAT(CheckMessage({{"body", {{"kind", "ball"}, {"mass_kg", 1e-5}}}}),
              HasSubstr("scene.json: body.kind: \"ball\" is not one of: point, slider"));
  EXPECT_THAT(
      CheckMessage({{"body", {{"kind", "point"}, {"mass_kg", -1}}}}),
      HasSubstr(
          "scene.json: body.mass_kg: value -1 kg is outside the allowed range 0 < mass_kg kg"));
  EXPECT_THAT(CheckMessage({{"body", {{"kind", "point"}, {"mass_kg", 1}, {"colour", 1}}}}),
              HasSubstr("scene.json: body.colour: unknown key (known keys: kind, mass_kg)"));
  EXPECT_THAT(CheckMessage({{"body", {{"kind", "point"}}}}),
              HasSubstr("scene.json: body.mass_kg: required key is missing (unit kg)"));
  EXPECT_THAT(CheckMessage({{"body", {{"kind", "point"}, {"mass_kg", 1}}}, {"count", 2.5}}),
              HasSubstr("scene.json: count: expected integer, got 2.5"));
}

TEST(Config, SchemaCarriesRangesEnumsAndDefaults) {
  const nlohmann::json s = NestedSpec().JsonSchema();
  EXPECT_EQ(s["additionalProperties"], false);
  EXPECT_EQ(s["properties"]["body"]["properties"]["mass_kg"]["exclusiveMinimum"], 0);
  EXPECT_EQ(s["properties"]["body"]["properties"]["kind"]["enum"][1], "slider");
  EXPECT_EQ(s["properties"]["count"]["default"], 3);
  EXPECT_EQ(s["required"], nlohmann::json::array({"body"}));
}

TEST(Config, ParseErrorNamesLineColumnAndByte) {
  try {
    ParseJson("{\n  \"a\": 1,\n  \"b\": }\n", "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.json:3:8"));
    EXPECT_THAT(e.what(), HasSubstr("byte 19"));
  }
}

TEST(Config, ReadJsonFileNamesMissingFile) {
  EXPECT_THROW(
      {
        try {
          ReadJsonFile("/nonexistent/dir/p.json");
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/p.json: cannot open"));
          throw;
        }
      },
      Error);
}

TEST(Config, OverridesSetNestedKeys) {
  nlohmann::json j = {{"body", {{"mass_kg", 2e-5}}}};
  ApplyOverride(j, "body.mass_kg=4e-5", "--set");
  ApplyOverride(j, "surface.kind=sawtooth", "--set");
  EXPECT_EQ(j["body"]["mass_kg"], 4e-5);
  EXPECT_EQ(j["surface"]["kind"], "sawtooth");
  EXPECT_THROW(ApplyOverride(j, "novalue", "--set"), ConfigError);
  EXPECT_THROW(ApplyOverride(j, "body.mass_kg.x=1", "--set"), ConfigError);
}

}  // namespace
}  // namespace roughvib::config
