#include "common/output.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace roughvib::output {
namespace {

using ::testing::HasSubstr;

enum class Colour { kRed, kBlue };
const config::EnumNames<Colour>& ColourNames() {
  static const config::EnumNames<Colour> n{{Colour::kRed, "red"}, {Colour::kBlue, "blue"}};
  return n;
}

struct Inner {
  double f_Hz = 0;
  std::string label;
};
struct Outer {
  std::string file;
  double load_N = 0;
  std::optional<double> peak_Hz;
  std::size_t samples = 0;
  bool clipped = false;
  Colour colour = Colour::kRed;
  std::optional<Colour> other;
  std::vector<double> spectrum;
  std::vector<std::string> warnings;
  Inner main;
  std::optional<Inner> best;
  std::vector<Inner> peaks;
  nlohmann::json extra;
  std::string note;  // model only
};

const Description<Inner>& InnerFields() {
  static const auto d =
      Description<Inner>("inner", "A peak.")
          .Add("f_Hz", &Inner::f_Hz, Doc("Frequency.", kCache | kTable).Unit("Hz"))
          .Add("label", &Inner::label, Doc("Label.", kCache));
  return d;
}

const Description<Outer>& OuterFields() {
  static const auto d =
      Description<Outer>("outer", "A record.")
          .Add("file", &Outer::file, Doc("File.", kEverywhere))
          .Add("load_N", &Outer::load_N, Doc("Load.", kCache | kSummary).Unit("N"))
          .Add("peak_Hz", &Outer::peak_Hz, Doc("Peak.", kCache | kSummary).Unit("Hz"))
          .Add("samples", &Outer::samples, Doc("Samples.", kCache))
          .Add("clipped", &Outer::clipped, Doc("Clipped.", kCache))
          .Add("colour", &Outer::colour, ColourNames(), Doc("Colour.", kCache))
          .Add("other", &Outer::other, ColourNames(), Doc("Other colour.", kCache))
          .Add("spectrum", &Outer::spectrum, Doc("Spectrum.", kCache).ChannelUnit())
          .Add("warnings", &Outer::warnings, Doc("Warnings.", kCache | kSummary))
          .Add("main", &Outer::main, InnerFields(), Doc("Main peak.", kCache))
          .Add("best", &Outer::best, InnerFields(), Doc("Best peak.", kCache))
          .Add("peaks", &Outer::peaks, InnerFields(), Doc("Peaks.", kCache))
          .Computed(
              "peaks", [](const Outer& o) { return o.peaks.size(); },
              Doc("How many peaks.", kSummary))
          .Add("extra", &Outer::extra, Doc("Free JSON.", kSummary).OmitEmpty())
          .Add("note", &Outer::note, Doc("A note.", kModelOnly));
  return d;
}

Outer Full() {
  Outer o;
  o.file = "a.h5";
  o.load_N = 0.45;
  o.peak_Hz = 123.25;
  o.samples = 20000;
  o.clipped = true;
  o.colour = Colour::kBlue;
  o.other = Colour::kRed;
  o.spectrum = {1e-6, 0.1 + 0.2, 3};
  o.warnings = {"w1", "w2"};
  o.main = {100.5, "roughness"};
  o.best = Inner{200.25, "unknown"};
  o.peaks = {{1, "a"}, {2, "b"}};
  o.note = "kept in memory";
  return o;
}

std::string ReadError(const nlohmann::json& j) {
  try {
    OuterFields().Read(j, kCache, "entry.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(OutputDescription, WritesTheFieldsOfOneTarget) {
  const nlohmann::json s = OuterFields().Write(Full(), kSummary);
  EXPECT_EQ(s, nlohmann::json::parse(R"({"file": "a.h5", "load_N": 0.45, "peak_Hz": 123.25,
                                         "warnings": ["w1", "w2"], "peaks": 2})"));
  const nlohmann::json c = OuterFields().Write(Full(), kCache);
  EXPECT_FALSE(c.contains("note"));
  EXPECT_FALSE(c.contains("extra"));
  EXPECT_EQ(c["peaks"].size(), 2u);  // the same key, another field: the peaks themselves
  EXPECT_EQ(c["colour"], "blue");
  EXPECT_EQ(c["main"], nlohmann::json::parse(R"({"f_Hz": 100.5, "label": "roughness"})"));
}

TEST(OutputDescription, MissingValuesAreNullAndOmitEmptyLeavesTheKeyOut) {
  Outer o = Full();
  o.peak_Hz.reset();
  o.best.reset();
  o.other.reset();
  nlohmann::json c = OuterFields().Write(o, kCache);
  EXPECT_TRUE(c["peak_Hz"].is_null());
  EXPECT_TRUE(c["best"].is_null());
  EXPECT_TRUE(c["other"].is_null());
  o.peak_Hz = std::numeric_limits<double>::quiet_NaN();  // JSON has no NaN: null as well
  EXPECT_TRUE(OuterFields().Write(o, kSummary)["peak_Hz"].is_null());
  EXPECT_FALSE(OuterFields().Write(o, kSummary).contains("extra"));
  o.extra = {{"eps", 0.1}};
  EXPECT_EQ(OuterFields().Write(o, kSummary)["extra"]["eps"], 0.1);
}

// OmitEmpty leaves out an empty string too ("regime_reason" of the closed forms), not only
// null and [].
TEST(OutputDescription, OmitEmptyLeavesAnEmptyStringOut) {
  struct S {
    std::string why;
  };
  static const auto d =
      Description<S>("s", "", kSummary).Add("why", &S::why, Doc("Why.").OmitEmpty());
  EXPECT_FALSE(d.Write(S{}, kSummary).contains("why"));
  EXPECT_EQ(d.Write(S{"because"}, kSummary)["why"], "because");
}

TEST(OutputDescription, CacheEntryReadsBackEqual) {
  for (Outer o : {Full(), Outer{}}) {
    const nlohmann::json text = nlohmann::json::parse(OuterFields().Write(o, kCache).dump());
    const Outer back = OuterFields().Read(text, kCache, "entry.json");
    o.note.clear();  // not cached: the read-back struct has the default
    o.extra = nullptr;
    EXPECT_EQ(OuterFields().Write(back, kAny), OuterFields().Write(o, kAny));
    EXPECT_EQ(back.spectrum, o.spectrum);  // every double exactly (0.1 + 0.2 too)
  }
}

TEST(OutputDescription, ReadIsStrictAndNamesTheKeyPath) {
  nlohmann::json j = OuterFields().Write(Full(), kCache);
  EXPECT_EQ(ReadError(j), "accepted");
  nlohmann::json k = j;
  k["colour_name"] = "red";
  EXPECT_THAT(ReadError(k), HasSubstr("entry.json.colour_name: unknown key"));
  k = j;
  k.erase("samples");
  EXPECT_THAT(ReadError(k), HasSubstr("entry.json.samples: missing"));
  k = j;
  k["peaks"][1]["label"] = 3;
  EXPECT_THAT(ReadError(k), HasSubstr("entry.json.peaks[1].label: "));
  k = j;
  k["colour"] = "green";
  EXPECT_THAT(ReadError(k), HasSubstr("\"green\" is not one of: red, blue"));
  k = j;
  k["main"]["amplitude"] = 1;  // a field the cache does not have
  EXPECT_THAT(ReadError(k), HasSubstr("entry.json.main.amplitude: unknown key"));
  EXPECT_THAT(ReadError(nlohmann::json::array()), HasSubstr("entry.json: expected an object"));
}

TEST(OutputDescription, ComputedFieldsAreNeverCachedAndKeysNeverRepeat) {
  EXPECT_THROW(Description<Outer>("x", "").Computed(
                   "n", [](const Outer& o) { return o.samples; }, Doc("", kCache)),
               std::logic_error);
  EXPECT_THROW(Description<Outer>("x", "")
                   .Add("load_N", &Outer::load_N, Doc("", kSummary | kCache))
                   .Add("load_N", &Outer::samples, Doc("", kSummary)),
               std::logic_error);
}

struct Row {
  std::size_t record = 0;
  Inner peak;
  bool main = false;
};

TEST(OutputDescription, IncludeFlattensAStructIntoTheTargetsAsked) {
  const auto d = Description<Row>("row", "")
                     .Add("record", &Row::record, Doc("Record.", kTable))
                     .Include(&Row::peak, InnerFields(), kTable)
                     .Add("main", &Row::main, Doc("Main.", kTable));
  const Row r{3, {42.5, "unknown"}, true};
  EXPECT_EQ(d.Write(r, kTable),
            nlohmann::json::parse(R"({"record": 3, "f_Hz": 42.5, "main": true})"));
  EXPECT_EQ(d.Write(r, kCache), nlohmann::json::object());  // label: kCache only, masked out
  ASSERT_EQ(d.schema()->fields.size(), 4u);
  EXPECT_EQ(d.schema()->fields[1].unit, "Hz");
}

TEST(OutputDescription, ForEachGivesEveryFieldWithUnitDocAndValue) {
  std::vector<std::string> seen;
  OuterFields().ForEach(Full(), [&](const Field& f, const nlohmann::json& v) {
    seen.push_back(f.key);
    if (f.key == "load_N") {
      EXPECT_EQ(f.unit, "N");
      EXPECT_EQ(f.description, "Load.");
      EXPECT_EQ(v, 0.45);
    }
    if (f.key == "note") {
      EXPECT_EQ(v, "kept in memory");  // model-only fields are walked too
    }
    if (f.key == "main") {
      EXPECT_EQ(v["label"], "roughness");
    }
  });
  EXPECT_EQ(seen.size(), OuterFields().schema()->fields.size());
}

TEST(OutputDescription, MarkdownListsTheFieldsOfATargetNested) {
  const std::string md = MarkdownFields(*OuterFields().schema(), kCache);
  EXPECT_THAT(md, HasSubstr("| `load_N` | number | N | Load. |"));
  EXPECT_THAT(md, HasSubstr("| `peak_Hz` | number or null | Hz | Peak. |"));
  EXPECT_THAT(md, HasSubstr("| `colour` | string |  | Colour. One of: `red`, `blue`. |"));
  EXPECT_THAT(md, HasSubstr("| `spectrum` | array of numbers | channel unit | Spectrum. |"));
  EXPECT_THAT(md, HasSubstr("| `peaks[].label` | string |  | Label. |"));
  EXPECT_THAT(md, HasSubstr("| `best.f_Hz` | number | Hz | Frequency. |"));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("note")));
}

}  // namespace
}  // namespace roughvib::output
