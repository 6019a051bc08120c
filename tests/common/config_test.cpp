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

// Issue 34: nesting deeper than JsonLimits::max_depth is refused by the scan before nlohmann
// builds the value, at the offset of the first bracket too many, with the key path.
std::string ParseMessage(const std::string& text, const JsonLimits& limits = {}) {
  try {
    ParseJson(text, "deep.json", limits);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Config, NestingLimitCheckedBeforeParsing) {
  const std::size_t n = 100000;
  const std::string deep = std::string(n, '[') + std::string(n, ']');
  const std::string msg = ParseMessage(deep);
  // The 257th '[' is byte 256 (0-based), column 257.
  EXPECT_THAT(msg, HasSubstr("deep.json:1:257 (byte 256)"));
  EXPECT_THAT(msg, HasSubstr("nested deeper than 256 levels"));
  EXPECT_LT(msg.size(), 400u);  // bounded, whatever the input
  // Exactly at the limit is read; one more is not (the top-level value is depth 1).
  EXPECT_EQ(ParseMessage(std::string(256, '[') + std::string(256, ']')), "accepted");
  EXPECT_THAT(ParseMessage(std::string(257, '[') + std::string(257, ']')), HasSubstr("byte 256"));
  EXPECT_EQ(ParseMessage(std::string(3, '[') + std::string(3, ']'), JsonLimits{3}), "accepted");
  EXPECT_THAT(ParseMessage("{\"a\": {\"b\": [1, {\"c\": [2]}]}}", JsonLimits{4}),
              HasSubstr("deep.json:1:23 (byte 22): a.b[1].c: JSON nested deeper than 4"));
  // Brackets inside strings (and escaped quotes) are not nesting.
  EXPECT_EQ(ParseMessage("{\"s\": \"" + std::string(1000, '[') + "\\\"[[[\"}"), "accepted");
}

TEST(Config, NumbersBeyondDoubleNamedWithKeyAndOffset) {
  EXPECT_THAT(ParseMessage("{\n  \"body\": {\"mass_kg\": 1e999}\n}"),
              HasSubstr("deep.json:2:23 (byte 24): body.mass_kg: number 1e999 is beyond the range "
                        "of a double"));
  EXPECT_THAT(ParseMessage("[1, 2, -1e999]"), HasSubstr("[2]: number -1e999"));
  EXPECT_THAT(ParseMessage("{\"x\": 1" + std::string(400, '0') + "}"),
              HasSubstr("x: number 1000000000000000000000000000000000000..."));
  EXPECT_THAT(ParseMessage("{\"x\": 0.00001e314}"), HasSubstr("expected a finite number"));
  // The largest double and numbers too small for one (read as 0, as strtod does) are fine.
  EXPECT_EQ(ParseJson("1.7976931348623157e308", "a").get<double>(), 1.7976931348623157e308);
  EXPECT_EQ(ParseJson("[1e-999, -1e-400]", "a"), nlohmann::json::parse("[0.0, -0.0]"));
  EXPECT_EQ(ParseJson("[1" + std::string(300, '0') + "e-400]", "a")[0].get<double>(), 1e-100);
}

TEST(Config, ShortDumpIsBounded) {
  nlohmann::json deep = 1;
  for (int i = 0; i < 100000; ++i) deep = nlohmann::json::array({std::move(deep)});
  const std::string s = ShortDump(deep);
  // 32 levels shown, then "..." for the rest, cut to 60 characters.
  EXPECT_EQ(s, std::string(33, '[') + "..." + std::string(21, ']') + "...");
  EXPECT_EQ(ShortDump(nlohmann::json::parse("{\"a\":[1,2.5,\"x\"],\"b\":null}")),
            "{\"a\":[1,2.5,\"x\"],\"b\":null}");  // as dump() when short
  EXPECT_EQ(ShortDump(std::string(10'000'000, 'a')), "\"" + std::string(56, 'a') + "...");
  // A string cut inside a UTF-8 sequence is replaced, not thrown on.
  EXPECT_NO_THROW(ShortDump(std::string(59, 'a') + "\xc3\xa9\xc3\xa9"));
  nlohmann::json wide = nlohmann::json::array();
  for (int i = 0; i < 1'000'000; ++i) wide.push_back(i);
  EXPECT_EQ(ShortDump(wide, 10), "[0,1,2,...");
}

TEST(Config, PatternCheckedOnlyOnShortStrings) {
  ObjectSpec spec;
  Field set;
  set.key = "set";
  set.type = Type::kArray;
  set.item_type = Type::kString;
  set.pattern = "^[^=]+=.*$";
  spec.fields = {set};
  EXPECT_NO_THROW(spec.Check({{"set", {"a=" + std::string(kMaxPatternBytes - 2, 'x')}}}, "s"));
  try {
    spec.Check({{"set", {std::string(2'000'000, 'x')}}}, "sweep.json");  // crashed std::regex
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sweep.json: set[0]: \"xxx"));
    EXPECT_THAT(e.what(), HasSubstr("is 2000000 bytes long, above the 4096"));
  }
}

TEST(Config, OverrideValuesUnderTheLimits) {
  nlohmann::json j = {{"body", {{"mass_kg", 2e-5}}}};
  auto message = [&](const std::string& assignment) {
    try {
      ApplyOverride(j, assignment, "scene.json (--set)");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("body.mass_kg=1e999"),
              HasSubstr("value:1:1 (byte 0): body.mass_kg: number 1e999 is beyond"));
  EXPECT_THAT(message("comment=" + std::string(100000, '[')), HasSubstr("nested deeper than 256"));
  // The key path counts: 2 keys down, a value may nest 254 more.
  EXPECT_EQ(message("a.b=" + std::string(254, '[') + std::string(254, ']')), "accepted");
  EXPECT_THAT(message("a.b=" + std::string(255, '[') + std::string(255, ']')),
              HasSubstr("byte 254"));
  std::string keys;
  for (int i = 0; i < 1000; ++i) keys += "a.";
  EXPECT_THAT(message(keys + "b=1"), HasSubstr("key path of 1001 keys"));
  EXPECT_LT(message(keys + "b=1").size(), 400u);
  // Bare words stay strings, also when they hold digits.
  EXPECT_EQ(message("name=3rd-run"), "accepted");
  EXPECT_EQ(j["name"], "3rd-run");
  EXPECT_EQ(message("label=a1e999"), "accepted");
  EXPECT_EQ(j["label"], "a1e999");
}

}  // namespace
}  // namespace roughvib::config
