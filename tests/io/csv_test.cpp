// CSV/TSV reader: headings with units, metadata lines, decimal comma, time column checks.
#include "io/format.h"
#include "io/formats/readers.h"
#include "io/import.h"
#include "io/metadata.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;

Record Csv(const std::string& text, ImportOptions o = {}) {
  return test::ReadText(CsvFormat(), text, "run.csv", o);
}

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
  const Record r =
      Csv("# rig run 12\n# load_N: 0.45\n# speed_m_s: 16\n# surface: SP400\n# spindle_rpm = 3600\n"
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
  ExpectError([&] { Csv(text); },
              "run.csv:2: column 1 \\(\"time\"\\): \"0,0\" is not a number \\(decimal comma\\? "
              "pass --decimal-comma\\)");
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

TEST(Csv, HeaderlessTablesAnyDelimiter) {
  ImportOptions o;
  o.rate_Hz = 20480;
  for (const std::string text :
       {"-0.022\t-0.039\t1\n-0.105\t-0.017\t2\n", "-0.022,-0.039,1\n-0.105,-0.017,2\n",
        "-0.022;-0.039;1\n-0.105;-0.017;2\n", "  -0.022   -0.039  1\n -0.105 -0.017 2\n"}) {
    const Record r = Csv(text, o);
    ASSERT_EQ(r.channels.size(), 3u) << text;
    EXPECT_EQ(r.channels[0].name, "col1");
    EXPECT_EQ(r.channels[2].name, "col3");
    EXPECT_EQ(r.channels[0].samples, (std::vector<double>{-0.022, -0.105}));
    EXPECT_EQ(r.channels[2].samples, (std::vector<double>{1, 2}));
    EXPECT_EQ(r.channels[1].unit, "");
    EXPECT_EQ(r.channels[1].dt_s, 1.0 / 20480);
  }
  ExpectError(
      [&] { Csv("1\t2\n3\t4\n"); },
      "run.csv: no time column .* and no sample rate: add a '# rate_Hz: N' line or pass --rate-Hz "
      "\\(campaign key \"rate_Hz\"\\)");
}

TEST(Csv, ColumnNamesForHeaderlessTables) {
  ImportOptions o;
  o.rate_Hz = 10;
  o.column_names = {"gap [um]", "force (N)", "spare"};
  const Record r = Csv("1\t2\t3\n4\t5\t6\n", o);
  ASSERT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(r.channels[0].name, "gap");
  EXPECT_EQ(r.channels[0].unit, "m");
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1e-6, 4e-6}));
  EXPECT_EQ(r.channels[1].name, "force");
  EXPECT_EQ(r.channels[1].unit, "N");
  EXPECT_EQ(r.channels[2].name, "spare");
  // Names read as a heading: a time name makes the time column.
  ImportOptions t;
  t.column_names = {"time [ms]", "x"};
  const Record tr = Csv("0\t1\n2\t3\n4\t5\n", t);
  ASSERT_EQ(tr.channels.size(), 1u);
  EXPECT_EQ(tr.channels[0].dt_s, 2e-3);
  o.column_names = {"a", "b"};
  ExpectError([&] { Csv("1\t2\t3\n4\t5\t6\n", o); },
              "run.csv:1: 2 column name\\(s\\) given \\(--names, campaign key \"names\"\\), but "
              "the first data row has "
              "3 columns; give exactly 3");
  ExpectError([&] { Csv("a\tb\n1\t2\n", o); },
              "run.csv:1: the file has a heading row \\(\"a\tb\"\\); --names \\(campaign key "
              "\"names\"\\) is for files "
              "without one");
}

TEST(Csv, SingleColumnWithBlanksInTheHeading) {
  const Record r = Csv("# rate_Hz: 25600\ngap (um)\n1.5\n-2\n");
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].name, "gap");
  EXPECT_EQ(r.channels[0].unit, "m");
  EXPECT_EQ(r.channels[0].original_unit, "um");
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1.5e-6, -2e-6}));
  EXPECT_EQ(r.channels[0].dt_s, 1.0 / 25600);
  ImportOptions o;
  o.rate_Hz = 1000;
  const Record w = Csv("displacement of slider [mm]\n1\n2\n", o);  // several words: one name
  ASSERT_EQ(w.channels.size(), 1u);
  EXPECT_EQ(w.channels[0].name, "displacement of slider");
  EXPECT_EQ(w.channels[0].samples, (std::vector<double>{1e-3, 2e-3}));
  const Record two =
      Csv("time [ms]   gap [um]\n0 1\n1 2\n");  // blank separated, units kept with their word
  ASSERT_EQ(two.channels.size(), 1u);
  EXPECT_EQ(two.channels[0].name, "gap");
  EXPECT_EQ(two.channels[0].dt_s, 1e-3);
}

TEST(Csv, DecimalCommaSingleColumnAndHeaderless) {
  ImportOptions o;
  o.decimal_comma = true;
  const Record a = Csv("# rate_Hz: 100\ngap (um)\n1,5\n-2,25\n", o);
  ASSERT_EQ(a.channels.size(), 1u);
  EXPECT_EQ(a.channels[0].samples, (std::vector<double>{1.5e-6, -2.25e-6}));
  o.rate_Hz = 50;
  for (const std::string text :
       {"0,5\t-1,25\n1,5\t2\n", "0,5;-1,25\n1,5;2\n", "0,5 -1,25\n1,5 2\n"}) {
    const Record b = Csv(text, o);
    ASSERT_EQ(b.channels.size(), 2u) << text;
    EXPECT_EQ(b.channels[0].samples, (std::vector<double>{0.5, 1.5}));
    EXPECT_EQ(b.channels[1].samples, (std::vector<double>{-1.25, 2}));
    EXPECT_EQ(b.channels[1].dt_s, 0.02);
  }
  const Record c = Csv("1,5\n2,5\n", o);  // one headerless column
  ASSERT_EQ(c.channels.size(), 1u);
  EXPECT_EQ(c.channels[0].samples, (std::vector<double>{1.5, 2.5}));
  ExpectError([&] { Csv("0,5;1,5\n0,5;1.5\n", o); },
              "run.csv:2: column 2 \\(\"col2\"\\): \"1.5\" is not a number \\(a point");
}

TEST(Csv, HeaderMetadataAnyCaseWithUnits) {
  const Record r = Csv(
      "# recorded by JS on rig 2\n# Load: 500 mN\n# speed = 16 m/s\n# rpm: 3600\n# SURFACE: SP400\n"
      "# Slider mass [mg]: 2000\n# Fs: 20 kHz\ngap\n1\n2\n");
  EXPECT_EQ(r.operating_point.load_N, 0.5);
  EXPECT_EQ(r.operating_point.speed_m_s, 16.0);
  EXPECT_EQ(r.operating_point.spindle_rpm, 3600.0);
  EXPECT_EQ(r.surface, "SP400");
  EXPECT_EQ(r.slider.mass_kg, 2e-3);
  EXPECT_EQ(r.channels[0].dt_s, 1 / 20e3);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
  const Record k =
      Csv("# LOAD_N: 0.5\n# load_N = 0.5 N\n# Speed: 5400 rpm\n# Spindle speed [rpm]: "
          "5400\ntime,x\n0,1\n1,2\n");
  EXPECT_EQ(k.operating_point.load_N, 0.5);
  EXPECT_EQ(k.operating_point.spindle_rpm, 5400.0);  // a speed in rpm is the spindle's
  EXPECT_FALSE(k.operating_point.speed_m_s);
  EXPECT_TRUE(k.warnings.empty());
  ExpectError([&] { Csv("# load_N: 0.5 furlong\ntime,x\n0,1\n1,2\n"); },
              "run.csv:1: load_N = \"0.5 furlong\": unit \"furlong\" is not in the unit table");
  ExpectError([&] { Csv("# Fs: 20 m\ntime,x\n0,1\n1,2\n"); },
              "run.csv:1: Fs = \"20 m\": \"m\" is a unit of displacement, not of rotation speed");
}

TEST(Csv, MetadataShapedLinesNotUnderstoodWarn) {
  const Record r =
      Csv("# Test date: 2003-10-22\n# load: 7\n# Speed: fast\n# Load: 3 bar\n# operator: JS\n# see "
          "the log book\n"
          "time,x\n0,1\n1,2\n");
  ASSERT_EQ(r.warnings.size(), 4u);
  EXPECT_THAT(r.warnings[0],
              ::testing::HasSubstr("run.csv:1: header line \"# Test date: 2003-10-22\" looks like "
                                   "metadata but is not understood (\"Test date\" is "
                                   "not a key"));
  EXPECT_THAT(r.warnings[1], ::testing::HasSubstr("run.csv:2: header line \"# load: 7\" looks like "
                                                  "metadata but is not understood (no unit"));
  EXPECT_THAT(r.warnings[1], ::testing::HasSubstr("--load-N"));
  EXPECT_THAT(r.warnings[2], ::testing::HasSubstr("run.csv:3: header line \"# Speed: fast\""));
  EXPECT_THAT(r.warnings[2], ::testing::HasSubstr("\"fast\" is not a finite number"));
  EXPECT_THAT(r.warnings[3], ::testing::HasSubstr("\"bar\" is a unit of pressure, not of force"));
  EXPECT_FALSE(r.operating_point.load_N);
  EXPECT_FALSE(r.operating_point.speed_m_s);
  // What was refused is kept per key, with the same reason (io::MetadataNotUsedOf).
  const std::vector<MetadataNotUsed> load = MetadataNotUsedOf(r, "load_N");
  ASSERT_EQ(load.size(), 2u);
  EXPECT_EQ(load[0].where, "run.csv:2");
  EXPECT_EQ(load[0].what, "header line \"# load: 7\"");
  EXPECT_THAT(load[0].reason, ::testing::StartsWith("no unit: write it after the number"));
  EXPECT_EQ(MetadataNotUsedWarning(load[0]), r.warnings[1]);
  EXPECT_THAT(load[1].reason, ::testing::HasSubstr("\"bar\" is a unit of pressure"));
  EXPECT_EQ(MetadataNotUsedOf(r, "speed_m_s").size(), 1u);
  EXPECT_THAT(MetadataNotUsedNote(r, "load_N"),
              ::testing::StartsWith("; the recording's header line \"# load: 7\" (line 2) was not "
                                    "used: no unit: write it after the number, e.g. \"7 N\""));
  EXPECT_EQ(MetadataNotUsedNote(r, "surface"), "");
  EXPECT_EQ(r.attributes["operator"], "JS");  // one word: a free-form attribute, as before
}

TEST(Csv, HeaderlessStreamedAndDetectedWithoutExtension) {
  test::TempDir d;
  std::string text;
  for (int k = 0; k < 3000; ++k)
    text += std::to_string(k * 1e-3) + "\t" + std::to_string(-k) + "\n";
  const std::string in = d.File("2003.10.22.12.06.24", text);
  EXPECT_EQ(DetectFormat(in), "csv");
  ImportSettings s;
  s.read.piece_bytes = 700;
  s.read.rate_Hz = 20480;
  const ImportSummary sum = ImportToHdf5(in, d.Path("x.h5"), s);
  EXPECT_TRUE(sum.streamed);
  const Record back = ReadRecord(d.Path("x.h5"));
  ASSERT_EQ(back.channels.size(), 2u);
  EXPECT_EQ(back.channels[1].name, "col2");
  EXPECT_EQ(back.channels[1].samples.size(), 3000u);
  EXPECT_EQ(back.channels[1].samples[2999], -2999.0);
  EXPECT_EQ(back.channels[0].dt_s, 1.0 / 20480);
  // The text formats with their own readers keep them.
  EXPECT_EQ(DetectFormat(d.File("u", "    -1\n    58\nID\n")), "uff58");
  EXPECT_EQ(DetectFormat(d.File("l", "LabVIEW Measurement\t\n***End_of_Header***\n1\t2\n")), "lvm");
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
              "run.csv: time column, data row 3: time is not uniform: t = 2 s lies 0.4 s from the "
              "least-squares grid "
              "t0 \\+ i dt \\(dt = 1.3 s\\), more than 0.25 dt.*--resample");
}

TEST(Csv, JitteredTimeIsUniformAndItsJitterRecorded) {
  // A DAQ's stamps: dt = 0.01 s with +-2 ms latency (0.2 dt, below the 0.25 dt rule).
  std::string text = "time,x\n";
  for (int k = 0; k < 200; ++k) {
    char line[64];
    std::snprintf(line, sizeof line, "%.6f,%d\n",
                  0.01 * k + (k % 3 == 1   ? 0.002
                              : k % 3 == 2 ? -0.002
                                           : 0.0),
                  k);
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
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_NEAR(c.samples[k], 1.2 * k, 1e-12);  // x = t: linear is exact
  ASSERT_TRUE(r.attributes.contains("resampled"));
  EXPECT_THAT(r.attributes["resampled"]["reason"].get<std::string>(),
              ::testing::HasSubstr("data row"));
}

TEST(Csv, NanAndInfRejectedWithLocation) {
  ExpectError([&] { Csv("time,gap\n0,1\n1,nan\n"); },
              "run.csv:3: column 2 \\(\"gap\"\\): value \"nan\" is not finite");
  ExpectError([&] { Csv("time,gap\n0,1\n1,-inf\n"); },
              "run.csv:3: column 2 .*\"-inf\" is not finite");
}

TEST(Csv, MalformedRowsNameLineColumnValue) {
  ExpectError([&] { Csv("time,gap\n0,1\n1,abc\n"); },
              "run.csv:3: column 2 \\(\"gap\"\\): \"abc\" is not a number");
  ExpectError([&] { Csv("time,gap\n0,1\n1\n"); }, "run.csv:3: expected 2 fields, found 1");
  ExpectError([&] { Csv("time,gap\n0,1\n1,\n"); }, "run.csv:3: column 2 \\(\"gap\"\\) is empty");
  ExpectError([&] { Csv("gap\n1\n2\n"); }, "run.csv: no time column .* and no sample rate");
  ExpectError([&] { Csv("time,gap\n"); }, "run.csv: no data rows");
}

TEST(Csv, ContradictingMetadata) {
  ExpectError(
      [&] { Csv("# load_N: 0.45\n# load_N: 0.5\ntime,x\n0,1\n1,2\n"); },
      "run.csv:2: contradicting metadata: load_N = 0.5, but the record already has load_N = 0.45");
  ExpectError(
      [&] { Csv("# rate_Hz: 1000\ntime,x\n0,1\n1,2\n"); },
      "contradicting metadata: the time column gives dt = 1 s but the header declares dt = 0.001");
  ExpectError([&] { Csv("# load_N: heavy\ntime,x\n0,1\n1,2\n"); },
              "run.csv:1: load_N = \"heavy\" is not a finite number");
}

TEST(Csv, StreamingImportEqualsWholeRead) {
  test::TempDir d;
  std::string text = "# load_N: 2\ntime_s,gap [um],volt [mV]\n";
  for (int k = 0; k < 5000; ++k)
    text += std::to_string(k * 1e-4) + "," + std::to_string(k % 97) + ".25," + std::to_string(-k) +
            "\n";
  const std::string in = d.File("big.csv", text);
  ImportSettings s;
  s.read.piece_bytes = 1000;  // many pieces, lines cut across them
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
  ExpectError([&] { ImportToHdf5(in, out, {}); },
              "bad.csv:4: column 2 \\(\"x\"\\): \"oops\" is not a number");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(d.Count(), 1u);  // no temporary left behind
}

TEST(Csv, ClippingWarningStreamed) {
  test::TempDir d;
  std::string text = "# gauge_range_m: 50e-6\ntime_s,gap [um]\n";
  for (int k = 0; k < 40; ++k)
    text += std::to_string(k) + "," + (k >= 10 && k < 20 ? "50" : "1") + "\n";
  const std::string in = d.File("clip.csv", text);
  const ImportSummary sum = ImportToHdf5(in, d.Path("clip.h5"), {});
  ASSERT_EQ(sum.warnings.size(), 1u);
  EXPECT_THAT(
      sum.warnings[0],
      ::testing::ContainsRegex("clip.csv: channel \"gap\": gauge clipping: 10 samples from sample "
                               "10 pinned at value 5e-05 m \\(gauge range \\+-5e-05 m\\)"));
}

TEST(Csv, HeaderValuesReadWithTheDecimalComma) {
  // A lab writing decimal commas writes them in its header lines too.
  ImportOptions o;
  o.decimal_comma = true;
  const Record r =
      Csv("# Load: 0,45 N\n# speed = 16,5 m/s\n# rate_Hz: 1000\ngap (um)\n1,5\n2,5\n", o);
  EXPECT_EQ(r.operating_point.load_N, 0.45);
  EXPECT_EQ(r.operating_point.speed_m_s, 16.5);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1.5e-6, 2.5e-6}));
}

}  // namespace
}  // namespace roughvib::io
