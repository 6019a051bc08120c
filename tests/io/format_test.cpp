// Detection by content, unsupported files, and the checks every record gets (CheckRecord).
#include "io/format.h"
#include "io/metadata.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;

TEST(Format, RegistryListsTheTextReaders) {
  std::vector<std::string> names;
  for (const auto& f : Formats()) names.push_back(f.name);
  EXPECT_THAT(names, ::testing::IsSupersetOf({"csv", "lvm", "uff58", "hdf5"}));
}

TEST(Format, ContentWinsOverExtension) {
  test::TempDir d;
  EXPECT_EQ(DetectFormat(d.File("a.uff", "time,x\n0,1\n1,2\n")), "csv");
  EXPECT_EQ(DetectFormat(d.File("b.csv", "LabVIEW Measurement\t\n***End_of_Header***\n")), "lvm");
  EXPECT_EQ(DetectFormat(d.File("c.txt", "    -1\n    58\n")), "uff58");
}

TEST(Format, UnsupportedAndEmptyFiles) {
  test::TempDir d;
  const std::string bin = d.File("x.bin", std::string("\x01\x02\x00\xff\xfe garbage", 13));
  ExpectError([&] { ReadRecord(bin); },
              "x.bin: unsupported or unrecognised file format \\(content matches none of: .*csv");
  ExpectError([&] { ReadRecord(d.File("e.csv", "")); }, "e.csv: empty file");
  ExpectError([&] { ReadRecord(d.Path("missing.csv")); }, "missing.csv: cannot open");
  ImportOptions o;
  o.format = "xyz";
  ExpectError([&] { ReadRecord(d.File("f.csv", "1\n"), o); }, "format \"xyz\" is not supported");
}

// Formats roughvib cannot read are named, with a way to convert them (data_schema/record.md).
TEST(Format, ForeignFormatsSayHowToConvert) {
  test::TempDir d;
  const std::string npy =
      d.File("x.npy", std::string("\x93NUMPY\x01\x00v\x00{'descr': '<f8'}", 30));
  ExpectError([&] { ReadRecord(npy); },
              "x.npy: recognised as NumPy .npy array, a format roughvib cannot read; convert it.*"
              "numpy.load\\('x.npy'\\); numpy.savetxt\\('x.csv', a, delimiter=','.*roughvib "
              "reads CSV/TSV.*MATLAB .mat");
  // Renamed: the magic bytes decide, not the extension.
  ExpectError([&] { ReadRecord(d.File("y.csv", std::string("\x93NUMPY\x01\x00", 8))); },
              "y.csv: recognised as NumPy .npy array");
  ExpectError([&] { ReadRecord(d.File("z.dat", std::string("PAR1\x00\x00PAR1", 10))); },
              "z.dat: recognised as Apache Parquet table");
  // A lone 0x80 is not a pickle without the extension (a MAT v4 file may open with it).
  const std::string p80 = d.File("q.bin", std::string("\x80\x04\x95\x00", 4));
  ExpectError([&] { ReadRecord(p80); }, "q.bin: unsupported or unrecognised file format");
  ExpectError([&] { ReadRecord(d.File("q.pkl", std::string("\x80\x04\x95\x00", 4))); },
              "q.pkl: recognised as Python pickle");
  ExpectError([&] { ReadRecord(d.File("j.json", " {\"a\": [1, 2]}")); },
              "j.json: recognised as JSON document");
  // A CSV named .json is still a CSV.
  EXPECT_EQ(DetectFormat(d.File("k.json", "time,x\n0,1\n1,2\n")), "csv");
}

Record OneChannel(std::vector<double> s) {
  Record r;
  r.source_file = "rig.tdms";
  Channel c;
  c.name = "gap";
  c.unit = "m";
  c.dt_s = 1e-5;
  c.samples = std::move(s);
  r.channels.push_back(c);
  return r;
}

TEST(CheckRecord, NanNamesFileChannelAndSample) {
  Record r = OneChannel({0, 1, std::nan(""), 2});
  ExpectError([&] { CheckRecord(r); },
              "rig.tdms: channel \"gap\": sample 2 is NaN \\(t = 2e-05 s\\)");
  Record i = OneChannel({0, -INFINITY});
  ExpectError([&] { CheckRecord(i); }, "rig.tdms: channel \"gap\": sample 1 is -Inf");
  Record z = OneChannel({1});
  z.channels[0].dt_s = 0;
  ExpectError(
      [&] { CheckRecord(z); },
      "sample interval dt_s = 0 s, a rate of inf Hz; expected a rate between 1e-06 and 1e.12 Hz");
}

TEST(CheckRecord, ClippingIsAWarningWithIndexAndValue) {
  std::vector<double> s(100, 1e-6);
  for (int k = 30; k < 45; ++k) s[k] = -50e-6;  // 15 samples pinned at -range
  for (int k = 60; k < 65; ++k) s[k] = 50e-6;   // 5: shorter than kClipRun, not clipping
  Record r = OneChannel(s);
  r.gauge.range_m = 50e-6;
  CheckRecord(r);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0],
              ::testing::ContainsRegex("rig.tdms: channel \"gap\": gauge clipping: 15 samples from "
                                       "sample 30 pinned at value -5e-05 m"));
}

TEST(CheckRecord, CheckingAgainSaysNothingTwice) {
  // Commands check a record after reading it and again after flags (a gauge range) were applied.
  std::vector<double> s(100, 1e-6);
  for (int k = 30; k < 45; ++k) s[k] = -50e-6;
  Record r = OneChannel(s);
  r.gauge.range_m = 50e-6;
  CheckRecord(r);
  CheckRecord(r);
  EXPECT_EQ(r.warnings.size(), 1u);
}

TEST(Metadata, FlagsAgainstFileMetadata) {
  Record r;
  SetMetadata(r, "load_N", "0.45", "run.csv:2");
  SetMetadata(r, "load_N", "0.45", "--load-N");  // same value: fine
  ExpectError(
      [&] { SetMetadata(r, "load_N", "0.5", "--load-N"); },
      "--load-N: contradicting metadata: load_N = 0.5, but the record already has load_N = 0.45");
  SetMetadata(r, "load_N", "0.5", "--load-N", MetadataConflict::kOverride);
  EXPECT_EQ(r.operating_point.load_N, 0.5);
  EXPECT_EQ(r.attributes["overridden"]["load_N"]["replaced"], 0.45);
}

}  // namespace
}  // namespace roughvib::io
