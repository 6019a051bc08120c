// The one table of record metadata keys (io/metadata.h) and what it drives: SetMetadata and its
// rules, MetadataJson, the record file's /metadata group and its layout, the CSV header keys, and
// the table in data_schema/record.md.
#include "io/metadata.h"

#include <fstream>
#include <iterator>
#include <set>

#include "io/formats/readers.h"
#include "io/hdf5_record.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;

// A value of the key's kind: 2 (in its unit) or "SP400".
std::string SampleValue(const MetadataKey& k) { return k.number ? "2" : "SP400"; }

TEST(MetadataKeys, EachKeyOnceWithOneRecordField) {
  std::set<std::string_view> keys;
  std::set<std::string> fields;
  for (const MetadataKey& k : MetadataKeys()) {
    EXPECT_TRUE(keys.insert(k.key).second) << k.key;
    EXPECT_TRUE(fields.insert(std::string(k.group) + "/" + std::string(k.field)).second) << k.key;
    EXPECT_NE(k.number == nullptr, k.text == nullptr) << k.key;  // one accessor
    EXPECT_EQ(k.text != nullptr, k.rule == MetadataRule::kText) << k.key;
    EXPECT_EQ(k.unit.empty(), k.text != nullptr) << k.key;
    EXPECT_FALSE(k.description.empty()) << k.key;
    EXPECT_EQ(FindMetadataKey(k.key), &k);
  }
  EXPECT_EQ(keys.size(), 14u);
  EXPECT_EQ(FindMetadataKey("Load_N"), nullptr);  // exact spelling only
}

// Every key through SetMetadata, MetadataJson and a record file written and read back: the table
// is the only list they use.
TEST(MetadataKeys, DriveSetMetadataJsonAndTheRecordFile) {
  Record r;
  Channel c;
  c.name = "x";
  c.samples = {1, 2};
  c.dt_s = 0.5;
  r.channels.push_back(c);
  for (const MetadataKey& k : MetadataKeys())
    SetMetadata(r, k.key, SampleValue(k), "--set " + std::string(k.key));
  EXPECT_TRUE(r.attributes.empty());  // every key landed in the record, none in attributes
  const nlohmann::json j = MetadataJson(r);
  test::TempDir d;
  WriteHdf5Record(r, d.Path("r.h5"));
  const Record back = ReadHdf5Record(d.Path("r.h5"));
  for (const MetadataKey& k : MetadataKeys()) {
    const nlohmann::json want =
        k.number ? nlohmann::json(2.0) : nlohmann::json(std::string("SP400"));
    EXPECT_EQ(MetadataValue(k, r), want) << k.key;
    EXPECT_EQ(MetadataValue(k, back), want) << k.key;
    const nlohmann::json& at = k.group.empty() ? j : j.at(std::string(k.group));
    EXPECT_EQ(at.at(std::string(k.field)), want) << k.key;
  }
  // Absent values are absent everywhere.
  const Record none;  // (a temporary here made g++ 12 warn -Wmaybe-uninitialized)
  const nlohmann::json empty = MetadataJson(none);
  for (const char* g : {"operating_point", "slider", "gauge"}) EXPECT_TRUE(empty.at(g).empty());
  EXPECT_FALSE(empty.contains("surface"));
}

TEST(MetadataKeys, RulesAndMessages) {
  Record r;
  ExpectError([&] { SetMetadata(r, "load_N", "0", "--load-N"); },
              "^--load-N: load_N = 0: must be > 0$");
  ExpectError([&] { SetMetadata(r, "gauge_sensitivity_V_per_m", "0", "run.csv:3"); },
              "^run.csv:3: gauge_sensitivity_V_per_m = 0: must be nonzero$");
  SetMetadata(r, "gauge_sensitivity_V_per_m", "-2", "run.csv:3");  // a polarity
  EXPECT_EQ(r.gauge.sensitivity_V_per_m, -2.0);
  ExpectError([&] { SetMetadata(r, "slider_mass_kg", "heavy", "run.csv:4"); },
              "^run.csv:4: slider_mass_kg = \"heavy\" is not a finite number$");
  SetMetadata(r, "surface", "SP400", "run.csv:5");
  ExpectError([&] { SetMetadata(r, "surface", "SP800", "--surface"); },
              "^--surface: contradicting metadata: surface = \"SP800\", but the record already "
              "has surface = \"SP400\"");
  SetMetadata(r, "surface", "SP800", "--surface", MetadataConflict::kOverride);
  EXPECT_EQ(r.attributes["overridden"]["surface"]["replaced"], "SP400");
  SetMetadata(r, "operator", "JS", "run.csv:6");  // not a key: an attribute
  EXPECT_EQ(r.attributes["operator"], "JS");
}

// The record layout (data_schema/record.layout.json, what `validate` checks) holds each key where
// the writer puts it, with the table's unit.
TEST(MetadataKeys, InTheRecordLayoutWithTheirUnits) {
  std::map<std::string, nlohmann::json> objects;
  for (const auto& o : RecordLayout().at("objects")) objects[o.at("path")] = o;
  for (const MetadataKey& k : MetadataKeys()) {
    const std::string path =
        "/metadata/" + (k.group.empty() ? "" : std::string(k.group) + "/") + std::string(k.field);
    ASSERT_TRUE(objects.contains(path)) << path;
    const nlohmann::json& o = objects[path];
    EXPECT_EQ(o.at("type"), k.number ? "float" : "string") << path;
    if (k.number) {
      EXPECT_EQ(o.at("attributes").at("units").at("const"), k.unit) << path;
    }
  }
}

// A CSV header line under each key's looser spelling, its value in the key's unit.
TEST(MetadataKeys, TextHeadersTakeEveryLooserSpelling) {
  for (const MetadataKey& k : MetadataKeys())
    for (std::string_view alias : k.aliases) {
      const std::string text =
          "# " + std::string(alias) + ": 2 " + std::string(k.unit) + "\n# rate_Hz: 10\nx\n1\n2\n";
      const Record r = test::ReadText(CsvFormat(), text, "run.csv");
      EXPECT_EQ(MetadataValue(k, r), 2.0) << text;
      EXPECT_TRUE(r.warnings.empty()) << text;
      if (k.aliases_imply_unit) {  // a bare number is in the key's unit
        const Record bare = test::ReadText(
            CsvFormat(), "# " + std::string(alias) + ": 3\n# rate_Hz: 10\nx\n1\n2\n", "run.csv");
        EXPECT_EQ(MetadataValue(k, bare), 3.0) << alias;
      }
    }
}

TEST(MetadataKeys, DocumentedInRecordMd) {
  std::ifstream in(std::string(ROUGHVIB_SOURCE_DIR) + "/data_schema/record.md");
  const std::string md((std::istreambuf_iterator<char>(in)), {});
  const std::string begin = "<!-- metadata-keys:", end = "<!-- end metadata-keys -->";
  const std::size_t a = md.find(begin), b = md.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  const std::size_t table = md.find('\n', a) + 1;
  EXPECT_EQ(md.substr(table, b - table), MetadataKeysMarkdown())
      << "data_schema/record.md's table of metadata keys is out of date; replace it with:\n"
      << MetadataKeysMarkdown();
}

// Values written as text with their unit (CSV headers, MAT strings): one rule.
TEST(MetadataText, ReadMetadataNumber) {
  const MetadataKey& load = *FindMetadataKey("load_N");
  // 450 mN = 450 / 1000 N: SiScaler divides by 1000 (one rounding), so 0.45 exactly as printed.
  EXPECT_EQ(ReadMetadataNumber(load, " 450 mN ", "").value, 0.45);
  EXPECT_EQ(ReadMetadataNumber(load, "0.45", "N").value, 0.45);  // the key's own unit implied
  EXPECT_EQ(ReadMetadataNumber(load, "0.45", "").why,
            "no unit: write it after the number, e.g. \"0.45 N\"");
  EXPECT_EQ(ReadMetadataNumber(load, "3 bar", "").why,
            "\"bar\" is a unit of pressure, not of force");
  EXPECT_EQ(ReadMetadataNumber(load, "3 zorks", "").why, "unit \"zorks\" is not in the unit table");
  EXPECT_EQ(ReadMetadataNumber(load, "heavy", "N").why, "\"heavy\" is not a finite number");
  // 1 lbf = 4.4482216152605 N exactly (NIST SP 811): one multiplication.
  EXPECT_DOUBLE_EQ(*ReadMetadataNumber(load, "2 lbf", "").value, 2 * 4.4482216152605);
  const MetadataKey& rpm = *FindMetadataKey("spindle_rpm");
  EXPECT_DOUBLE_EQ(*ReadMetadataNumber(rpm, "60 Hz", "").value, 3600);
}

TEST(MetadataText, NotUsedSurvivesTheRecordFileAndIgnoresMalformedEntries) {
  Record r;
  NoteMetadataNotUsed(r, {"load_N", "x.mat", "variable meta.load = \"3 bar\"", "why"});
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "x.mat: variable meta.load = \"3 bar\" looks like metadata but is not understood "
            "(why); not used");
  // No line number: the place is named by `what` alone.
  EXPECT_EQ(MetadataNotUsedNote(r, "load_N"),
            "; the recording's variable meta.load = \"3 bar\" was not used: why");
  r.attributes["metadata_not_used"].push_back(42);  // a hand-edited record file
  EXPECT_EQ(MetadataNotUsedOf(r, "load_N").size(), 1u);
  r.attributes["metadata_not_used"] = "junk";
  EXPECT_TRUE(MetadataNotUsedOf(r, "load_N").empty());
}

}  // namespace
}  // namespace roughvib::io
