// CSV/TSV reader: headings with units, metadata lines, decimal comma, time column checks.
#include "io/format.h"
#include "io/formats/readers.h"
#include "io/import.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;

Record Csv(const std::string& text, ImportOptions o = {}) { return ParseCsv(text, "run.csv", o); }

TEST(Csv, UnitsInHeadingsConvertToSi) {
  const Record r = Csv("time_s,displacement [um],x (mm),v_m_s,force\n0,1,2,3,4\n0.5,5,6,7,8\n");
  ASSERT_EQ(r.channels.size(), 4u);
  EXPECT_EQ(r.channels[0].name, "displacement");
  EXPECT_EQ(r.channels[0].original_unit, "um");
  EXPECT_EQ(r.channels[0].unit, "m");
  EXPECT_EQ(r.channels[0].si_scale, 1e-6);
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1e-6, 5e-6}));
  EXPECT_EQ(r.channels[1].name, "x");
  EXPECT_EQ(r.channels[1].samples[1], 6 * 1e-3);
  EXPECT_EQ(r.channels[2].name, "v");
  EXPECT_EQ(r.channels[2].unit, "m/s");
  EXPECT_EQ(r.channels[3].unit, "");  // none given
  EXPECT_EQ(r.channels[3].samples[1], 8.0);
  EXPECT_EQ(r.channels[0].t0_s, 0.0);
  EXPECT_EQ(r.channels[0].dt_s, 0.5);
  EXPECT_EQ(r.attributes["time_column"]["name"], "time");
}

TEST(Csv, MetadataLinesFillTheRecord) {
  const Record r = Csv(
      "# rig run 12\n# load_N: 0.45\n# speed_m_s: 16\n# surface: SP400\n# spindle_rpm = 3600\n"
      "# gauge_range_m: 50e-6\n# operator: JS\ntime [ms]\tgap [um]\n0\t1\n1\t2\n2\t3\n");
  EXPECT_EQ(r.operating_point.load_N, 0.45);
  EXPECT_EQ(r.operating_point.speed_m_s, 16.0);
  EXPECT_EQ(r.operating_point.spindle_rpm, 3600.0);
  EXPECT_EQ(r.surface, "SP400");
  EXPECT_EQ(r.gauge.range_m, 50e-6);
  EXPECT_EQ(r.attributes["operator"], "JS");
  EXPECT_EQ(r.channels[0].dt_s, 1e-3);  // time in ms
}

TEST(Csv, DecimalCommaOnlyWhenAsked) {
  const std::string text = "t;gap [mm]\n0,0;1,5\n0,1;2,5\n";
  ImportOptions o;
  o.decimal_comma = true;
  const Record r = Csv(text, o);
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1.5e-3, 2.5e-3}));
  EXPECT_EQ(r.channels[0].dt_s, 0.1);
  ExpectError([&] { Csv(text); }, "run.csv:2: column 1 \\(\"time\"\\): \"0,0\" is not a number \\(decimal comma\\? pass --decimal-comma\\)");
}

TEST(Csv, UnitsRowAndNoHeading) {
  const Record a = Csv("time,gap\ns,um\n0,1\n1,2\n");
  EXPECT_EQ(a.channels[0].original_unit, "um");
  EXPECT_EQ(a.channels[0].samples[0], 1e-6);
  ImportOptions o;
  o.rate_Hz = 1000;
  const Record b = Csv("1 2\n3 4\n", o);  // blank separated, no heading, rate from the caller
  ASSERT_EQ(b.channels.size(), 2u);
  EXPECT_EQ(b.channels[1].name, "col2");
  EXPECT_EQ(b.channels[1].samples, (std::vector<double>{2, 4}));
  EXPECT_EQ(b.channels[0].dt_s, 1e-3);
  const Record c = Csv("# rate_Hz: 25600\ngap_um\n1\n2\n");
  EXPECT_EQ(c.channels[0].dt_s, 1.0 / 25600);
  EXPECT_EQ(c.channels[0].unit, "m");
}

TEST(Csv, ExcelBomQuotesAndCrlf) {
  const Record r = Csv("\xEF\xBB\xBF\"time_s\",\"gap [um]\"\r\n\"0.0\",\"1\"\r\n\"0.5\",\"2\"\r\n");
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].name, "gap");
  EXPECT_EQ(r.channels[0].unit, "m");
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1e-6, 2e-6}));
  EXPECT_EQ(r.channels[0].dt_s, 0.5);
}

TEST(Csv, PrintedTimeResolutionIsTolerated) {
  // 25.6 kHz printed to 6 decimals: steps alternate 0.000039/0.000040, within the printed
  // resolution (half a unit in the last place each).
  std::string text = "time,x\n";
  for (int k = 0; k < 100; ++k) {
    char line[64];
    std::snprintf(line, sizeof line, "%.6f,%d\n", k / 25600.0, k);
    text += line;
  }
  const Record r = Csv(text);
  EXPECT_NEAR(r.channels[0].dt_s, 1 / 25600.0, 1e-8);
}

TEST(Csv, NonUniformTimeNamesTheRow) {
  // One sample missing (t = 3): the least-squares grid has dt = 1.3 s and t = 2 s lies 0.4 s off
  // it, more than 0.25 dt + 0.05 s (half the printed resolution).
  ExpectError([&] { Csv("time,x\n0.0,1\n1.0,2\n2.0,3\n4.0,4\n5.0,5\n"); },
              "run.csv: time column, data row 3: time is not uniform: t = 2 s lies 0.4 s from the least-squares grid "
              "t0 \\+ i dt \\(dt = 1.3 s\\), more than 0.25 dt.*--resample");
}

TEST(Csv, JitteredTimeIsUniformAndItsJitterRecorded) {
  // A DAQ's stamps: dt = 0.01 s with +-2 ms latency (0.2 dt, below the 0.25 dt rule).
  std::string text = "time,x\n";
  for (int k = 0; k < 200; ++k) {
    char line[64];
    std::snprintf(line, sizeof line, "%.6f,%d\n", 0.01 * k + (k % 3 == 1 ? 0.002 : k % 3 == 2 ? -0.002 : 0.0), k);
    text += line;
  }
  const Record r = Csv(text);
  EXPECT_NEAR(r.channels[0].dt_s, 0.01, 1e-6);
  const double j = r.channels[0].attributes.at("time_jitter_max_s").get<double>();
  EXPECT_GT(j, 0.0019);
  EXPECT_LT(j, 0.0021);  // +-2 ms about a grid the fit recovers to ~1e-5 s
  EXPECT_FALSE(r.attributes.contains("resampled"));
}

TEST(Csv, NonMonotonicTimeNamesTheLine) {
  ExpectError([&] { Csv("time,x\n0,1\n1,2\n0.5,3\n"); },
              "run.csv:4: time column is not increasing: t = 0.5 s follows t = 1 s");
}

TEST(Csv, ResampleWhenAskedAndRecorded) {
  ImportOptions o;
  o.resample = true;
  const Record r = Csv("time,x\n0.0,0\n1.0,1\n2.0,2\n4.0,4\n5.0,5\n6.0,6\n", o);
  const Channel& c = r.channels[0];
  EXPECT_EQ(c.dt_s, 1.2);
  ASSERT_EQ(c.samples.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(c.samples[k], 1.2 * k, 1e-12);  // x = t: linear is exact
  ASSERT_TRUE(r.attributes.contains("resampled"));
  EXPECT_THAT(r.attributes["resampled"]["reason"].get<std::string>(), ::testing::HasSubstr("data row"));
}

TEST(Csv, NanAndInfRejectedWithLocation) {
  ExpectError([&] { Csv("time,gap\n0,1\n1,nan\n"); },
              "run.csv:3: column 2 \\(\"gap\"\\): value \"nan\" is not finite");
  ExpectError([&] { Csv("time,gap\n0,1\n1,-inf\n"); }, "run.csv:3: column 2 .*\"-inf\" is not finite");
}

TEST(Csv, MalformedRowsNameLineColumnValue) {
  ExpectError([&] { Csv("time,gap\n0,1\n1,abc\n"); }, "run.csv:3: column 2 \\(\"gap\"\\): \"abc\" is not a number");
  ExpectError([&] { Csv("time,gap\n0,1\n1\n"); }, "run.csv:3: expected 2 fields, found 1");
  ExpectError([&] { Csv("time,gap\n0,1\n1,\n"); }, "run.csv:3: column 2 \\(\"gap\"\\) is empty");
  ExpectError([&] { Csv("gap\n1\n2\n"); }, "run.csv: no time column .* and no sample rate");
  ExpectError([&] { Csv("time,gap\n"); }, "run.csv: no data rows");
}

TEST(Csv, ContradictingMetadata) {
  ExpectError([&] { Csv("# load_N: 0.45\n# load_N: 0.5\ntime,x\n0,1\n1,2\n"); },
              "run.csv:2: contradicting metadata: load_N = 0.5, but the record already has load_N = 0.45");
  ExpectError([&] { Csv("# rate_Hz: 1000\ntime,x\n0,1\n1,2\n"); },
              "contradicting metadata: the time column gives dt = 1 s but the header declares dt = 0.001");
  ExpectError([&] { Csv("# load_N: heavy\ntime,x\n0,1\n1,2\n"); }, "run.csv:1: load_N = \"heavy\" is not a finite number");
}

TEST(Csv, StreamingImportEqualsWholeRead) {
  test::TempDir d;
  std::string text = "# load_N: 2\ntime_s,gap [um],volt [mV]\n";
  for (int k = 0; k < 5000; ++k) text += std::to_string(k * 1e-4) + "," + std::to_string(k % 97) + ".25," + std::to_string(-k) + "\n";
  const std::string in = d.File("big.csv", text);
  ImportSettings s;
  s.chunk_bytes = 1000;  // many pieces, lines cut across them
  const std::string out = d.Path("big.h5");
  const ImportSummary sum = ImportToHdf5(in, out, s);
  EXPECT_TRUE(sum.streamed);
  EXPECT_EQ(sum.samples, 5000u);
  const Record whole = ReadRecord(in);
  const Record back = ReadRecord(out);
  ASSERT_EQ(back.channels.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back.channels[k].samples, whole.channels[k].samples);
    EXPECT_EQ(back.channels[k].dt_s, whole.channels[k].dt_s);
    EXPECT_EQ(back.channels[k].unit, whole.channels[k].unit);
  }
  EXPECT_EQ(back.operating_point.load_N, 2.0);
}

TEST(Csv, FailedImportLeavesNoOutput) {
  test::TempDir d;
  const std::string in = d.File("bad.csv", "time,x\n0,1\n1,2\n2,oops\n");
  const std::string out = d.Path("out.h5");
  ExpectError([&] { ImportToHdf5(in, out, {}); }, "bad.csv:4: column 2 \\(\"x\"\\): \"oops\" is not a number");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(d.Count(), 1u);  // no temporary left behind
}

TEST(Csv, ClippingWarningStreamed) {
  test::TempDir d;
  std::string text = "# gauge_range_m: 50e-6\ntime_s,gap [um]\n";
  for (int k = 0; k < 40; ++k) text += std::to_string(k) + "," + (k >= 10 && k < 20 ? "50" : "1") + "\n";
  const std::string in = d.File("clip.csv", text);
  const ImportSummary sum = ImportToHdf5(in, d.Path("clip.h5"), {});
  ASSERT_EQ(sum.warnings.size(), 1u);
  EXPECT_THAT(sum.warnings[0], ::testing::ContainsRegex(
      "clip.csv: channel \"gap\": gauge clipping: 10 samples from sample 10 pinned at value 5e-05 m \\(gauge range \\+-5e-05 m\\)"));
}

}  // namespace
}  // namespace roughvib::io
