// The reader interface (io/source.h): the header before the samples, whole and streamed reads
// giving the same samples (CSV and TDMS stream, LVM is read whole), streaming chosen by the
// source, the one sample-rate rule per format class, and the import of a streamed source.
#include "io/source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>

#include "io/format.h"
#include "io/formats/readers.h"
#include "io/hdf5_record.h"
#include "io/import.h"
#include "tests/io/tdms_writer.h"
#include "tests/io/test_util.h"

namespace roughvib::io {
namespace {

using ::testing::HasSubstr;
using testing_tdms::Obj;
using testing_tdms::Segment;

// 3000 rows of time_s, gap [um], volt [mV] at 10 kHz with a load line.
std::string CsvText() {
  std::string text = "# load_N: 2\ntime_s,gap [um],volt [mV]\n";
  for (int k = 0; k < 3000; ++k)
    text += std::to_string(k * 1e-4) + "," + std::to_string(k % 97) + ".25," + std::to_string(-k) +
            "\n";
  return text;
}

// Two channels of 5000 values, 0.5 s apart, in mV and degC; `nan_at` puts a NaN into the second.
std::vector<std::uint8_t> TdmsBytes(std::optional<int> nan_at = std::nullopt) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "a", tdms::DataType::kI16, 5000,
                                   {{"wf_increment", 0.5}, {"unit_string", "mV"}}));
  s.objects.push_back(Obj::Channel("g", "t", tdms::DataType::kDouble, 5000,
                                   {{"wf_increment", 0.5}, {"unit_string", "degC"}}));
  for (int k = 0; k < 5000; ++k)
    s.raw.put<std::int16_t>(static_cast<std::int16_t>(k - 2500), false);
  for (int k = 0; k < 5000; ++k)
    s.raw.put<double>(nan_at && k == *nan_at ? std::nan("") : 0.01 * k, false);
  return s.bytes();
}

std::string_view View(const std::vector<std::uint8_t>& b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

// Every sample, by channel, as Read delivers them; `pieces` counts the calls.
std::vector<std::vector<double>> ReadPieces(RecordSource& src, std::size_t* pieces = nullptr) {
  std::vector<std::vector<double>> out(src.header().channels.size());
  src.Read([&](std::size_t k, std::span<const double> p) {
    out.at(k).insert(out[k].end(), p.begin(), p.end());
    if (pieces) ++*pieces;
  });
  return out;
}

void ExpectSameSamples(const std::vector<std::vector<double>>& streamed, const Record& whole) {
  ASSERT_EQ(streamed.size(), whole.channels.size());
  for (std::size_t k = 0; k < streamed.size(); ++k)
    EXPECT_EQ(streamed[k], whole.channels[k].samples) << whole.channels[k].name;
}

TEST(RecordSource, CsvHeaderBeforeSamplesThenCompletedByRead) {
  const std::string text = CsvText();
  ImportOptions o;
  o.piece_bytes = 500;  // many pieces, lines cut across them
  test::TempDir d;
  const auto src = CsvFormat().open(d.File("run.csv", text), o);
  ASSERT_TRUE(src->streams());
  EXPECT_EQ(src->format(), "csv");
  // Known from the first rows: channels, units and so quantities, metadata.
  const Record& h = src->header();
  ASSERT_EQ(h.channels.size(), 2u);
  EXPECT_EQ(h.channels[0].name, "gap");
  EXPECT_EQ(h.channels[0].quantity(), Quantity::kDisplacement);
  EXPECT_EQ(h.channels[1].quantity(), Quantity::kVoltage);
  EXPECT_EQ(h.operating_point.load_N, 2.0);
  EXPECT_TRUE(h.channels[0].samples.empty());
  // Only the whole time column gives the time base and the count.
  EXPECT_FALSE(src->header_final());
  EXPECT_EQ(src->sample_count(0), std::nullopt);
  std::size_t pieces = 0;
  const auto streamed = ReadPieces(*src, &pieces);
  EXPECT_GT(pieces, 20u);
  EXPECT_TRUE(src->header_final());
  EXPECT_EQ(src->sample_count(1), 3000u);
  EXPECT_NEAR(src->header().channels[0].dt_s, 1e-4, 1e-12);  // the least-squares grid
  ExpectSameSamples(streamed, test::ReadText(CsvFormat(), text, "run.csv"));
  EXPECT_EQ(src->header().channels[0].dt_s,
            test::ReadText(CsvFormat(), text, "run.csv").channels[0].dt_s);
}

TEST(RecordSource, TdmsHeaderIsFinalBeforeItsSamples) {
  const auto bytes = TdmsBytes();
  const auto src = TdmsFormat().open_bytes(View(bytes), "rig.tdms", {});
  ASSERT_TRUE(src->streams());
  ASSERT_TRUE(src->header_final());
  const Record& h = src->header();
  ASSERT_EQ(h.channels.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(h.channels[k].samples.empty());
    EXPECT_EQ(src->sample_count(k), 5000u);
    EXPECT_EQ(h.channels[k].dt_s, 0.5);
  }
  EXPECT_EQ(h.channels[0].quantity(), Quantity::kVoltage);
  EXPECT_EQ(h.channels[1].quantity(), Quantity::kTemperature);
  ExpectSameSamples(ReadPieces(*src),
                    TdmsFormat().open_bytes(View(bytes), "rig.tdms", {})->ReadAll());
}

TEST(RecordSource, AFormatReadWholeHandsOverEachChannelOnce) {
  const std::string text =
      "LabVIEW Measurement\t\nSeparator\tTab\nDecimal_Separator\t.\nX_Columns\tNo\n"
      "***End_of_Header***\t\n\nChannels\t2\t\t\nY_Unit_Label\tum\tV\t\nDelta_X\t0.5\t0.5\t\n"
      "***End_of_Header***\t\t\t\nX_Value\tgap\tu\tComment\n\t1\t2\n\t3\t4\n\t5\t6\n";
  const auto src = LvmFormat().open_bytes(text, "mem.lvm", {});
  EXPECT_FALSE(src->streams());
  EXPECT_TRUE(src->header_final());
  EXPECT_EQ(src->sample_count(0), 3u);
  EXPECT_TRUE(src->header().channels[0].samples.empty());
  std::size_t pieces = 0;
  const auto streamed = ReadPieces(*src, &pieces);
  EXPECT_EQ(pieces, 2u);
  ExpectSameSamples(streamed, test::ReadText(LvmFormat(), text, "mem.lvm"));
}

TEST(RecordSource, StreamingIsTheSourcesChoice) {
  test::TempDir d;
  const std::string csv = d.File("run.csv", CsvText());
  EXPECT_TRUE(OpenRecord(csv)->streams());
  ImportOptions resample;
  resample.resample = true;  // needs the whole time column: read whole
  EXPECT_FALSE(OpenRecord(csv, resample)->streams());
  const auto bytes = TdmsBytes();
  const std::string tdms = d.File("rig.tdms", std::string(View(bytes)));
  EXPECT_TRUE(OpenRecord(tdms)->streams());
  const std::string h5 = d.Path("rig.h5");
  WriteHdf5Record(ReadRecord(tdms), h5);
  const auto rec = OpenRecord(h5);
  EXPECT_FALSE(rec->streams());
  EXPECT_EQ(rec->format(), "hdf5");
  EXPECT_EQ(rec->header().source_format, "tdms");  // the format it was imported from
  // The import streams what streams, whatever the format's name.
  EXPECT_TRUE(ImportToHdf5(csv, d.Path("a.h5"), {}).streamed);
  EXPECT_TRUE(ImportToHdf5(tdms, d.Path("b.h5"), {}).streamed);
  EXPECT_FALSE(ImportToHdf5(h5, d.Path("c.h5"), {}).streamed);
  ImportSettings s;
  s.read.resample = true;
  EXPECT_FALSE(ImportToHdf5(csv, d.Path("d.h5"), s).streamed);
}

// What a streamed import writes is what the whole read gives: samples, time base, units, metadata,
// attributes and warnings.
void ExpectSameRecord(const Record& a, const Record& b) {
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t k = 0; k < a.channels.size(); ++k) {
    EXPECT_EQ(a.channels[k].name, b.channels[k].name);
    EXPECT_EQ(a.channels[k].samples, b.channels[k].samples) << a.channels[k].name;
    EXPECT_EQ(a.channels[k].dt_s, b.channels[k].dt_s);
    EXPECT_EQ(a.channels[k].t0_s, b.channels[k].t0_s);
    EXPECT_EQ(a.channels[k].unit, b.channels[k].unit);
    EXPECT_EQ(a.channels[k].attributes, b.channels[k].attributes);
  }
  EXPECT_EQ(a.operating_point.load_N, b.operating_point.load_N);
  EXPECT_EQ(a.gauge.range_m, b.gauge.range_m);
  EXPECT_EQ(a.attributes, b.attributes);
  EXPECT_EQ(a.warnings, b.warnings);
}

TEST(RecordSource, StreamedImportWritesTheWholeReadsRecord) {
  test::TempDir d;
  const auto bytes = TdmsBytes();
  const std::string tdms = d.File("rig.tdms", std::string(View(bytes)));
  ImportSettings s;
  s.read.piece_bytes = 4096;
  s.channels = {"t"};
  s.metadata.push_back({"load_N", "0.5", "--load-N"});
  s.metadata.push_back({"gauge_range_m", "1e-9", "--set gauge_range_m"});  // no length channel
  const ImportSummary sum = ImportToHdf5(tdms, d.Path("rig.h5"), s);
  EXPECT_TRUE(sum.streamed);
  EXPECT_EQ(sum.samples, 5000u);
  ExpectSameRecord(ReadHdf5Record(d.Path("rig.h5")), ReadRecord(tdms, s));
  const std::string csv = d.File("run.csv", CsvText());
  ImportSettings c;
  c.read.piece_bytes = 700;
  c.units = "um";  // the file states another unit: an error naming both
  test::ExpectError([&] { ImportToHdf5(csv, d.Path("x.h5"), c); },
                    "run.csv: channel \"volt\": contradicting metadata: the file gives unit \"mV\" "
                    "but --units says \"um\" \\(use --override to reinterpret\\)");
  c.units.clear();
  c.metadata.push_back({"gauge_range_m", "30e-6", "--set gauge_range_m"});  // gap clips at 30 um
  ASSERT_TRUE(ImportToHdf5(csv, d.Path("run.h5"), c).streamed);
  const Record back = ReadHdf5Record(d.Path("run.h5"));
  ExpectSameRecord(back, ReadRecord(csv, c));
  EXPECT_THAT(back.warnings, ::testing::Contains(HasSubstr("gauge clipping")));
}

TEST(RecordSource, ANonFiniteSampleWhileStreamingIsReadWholeAsCheckRecordSays) {
  test::TempDir d;
  const auto bytes = TdmsBytes(/*nan_at=*/1234);
  const std::string tdms = d.File("nan.tdms", std::string(View(bytes)));
  const ImportSummary sum = ImportToHdf5(tdms, d.Path("nan.h5"), {});
  EXPECT_FALSE(sum.streamed);  // read again whole
  const Record back = ReadHdf5Record(d.Path("nan.h5"));
  ASSERT_EQ(back.channels.size(), 1u);
  EXPECT_EQ(back.channels[0].name, "a");
  EXPECT_THAT(back.warnings, ::testing::ElementsAre(HasSubstr(
                                 "nan.tdms: channel \"t\": sample 1234 is NaN (t = 617 s); "
                                 "expected finite samples; that channel is left out")));
  ExpectSameRecord(back, ReadRecord(tdms, ImportSettings{}));
}

// A WAV of 4 PCM16 frames at `rate` Hz.
std::string WavBytes(std::uint32_t rate) {
  std::string b;
  auto put = [&](std::uint32_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  b += "RIFF";
  put(36 + 8, 4);
  b += "WAVEfmt ";
  put(16, 4);
  put(1, 2);  // PCM
  put(1, 2);  // one channel
  put(rate, 4);
  put(rate * 2, 4);
  put(2, 2);
  put(16, 2);
  b += "data";
  put(8, 4);
  for (std::uint32_t v : {0u, 1000u, 2000u, 0xFC18u}) put(v, 2);
  return b;
}

// A MAT v5 file holding x (5 samples) and fs = 50.
void WriteMat(const std::string& path) {
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(m, nullptr);
  double x[5] = {1, 2, 3, 2, 1}, fs = 50;
  std::size_t dx[2] = {5, 1}, ds[2] = {1, 1};
  matvar_t* vx = Mat_VarCreate("x", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dx, x, 0);
  matvar_t* vf = Mat_VarCreate("fs", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, ds, &fs, 0);
  Mat_VarWrite(m, vx, MAT_COMPRESSION_NONE);
  Mat_VarWrite(m, vf, MAT_COMPRESSION_NONE);
  Mat_VarFree(vx);
  Mat_VarFree(vf);
  Mat_Close(m);
}

// Each format's declared rate class, and what --rate-Hz 1000 does to a file of it.
TEST(RateUse, OneRulePerFormatClass) {
  test::TempDir d;
  auto dt = [&](const std::string& path, std::optional<double> rate) {
    ImportOptions o;
    o.rate_Hz = rate;
    return ReadRecord(path, o).channels.at(0).dt_s;
  };
  std::map<std::string, RateUse> declared;
  for (const FormatReader& f : Formats()) declared[f.name] = f.rate_use;
  // kWhenAbsent: the rate of a table without a time base; the file's own wins.
  EXPECT_EQ(declared["csv"], RateUse::kWhenAbsent);
  EXPECT_EQ(dt(d.File("bare.csv", "1\t2\n3\t4\n"), 1000), 1e-3);
  EXPECT_EQ(dt(d.File("rate.csv", "# rate_Hz: 50\n1\t2\n3\t4\n"), 1000), 0.02);
  EXPECT_EQ(dt(d.File("time.csv", "time,x\n0,1\n0.5,2\n"), 1000), 0.5);
  // kOverrides: over every time base the file states.
  EXPECT_EQ(declared["tdms"], RateUse::kOverrides);
  EXPECT_EQ(declared["mdf"], RateUse::kOverrides);
  EXPECT_EQ(declared["mat"], RateUse::kOverrides);
  const auto bytes = TdmsBytes();
  const std::string tdms = d.File("rig.tdms", std::string(View(bytes)));
  EXPECT_EQ(dt(tdms, std::nullopt), 0.5);
  EXPECT_EQ(dt(tdms, 1000), 1e-3);
  const std::string mat = d.Path("fs.mat");
  WriteMat(mat);
  EXPECT_EQ(dt(mat, std::nullopt), 0.02);
  EXPECT_EQ(dt(mat, 1000), 1e-3);
  const std::string mf4 = test::Peer("danielhrisca-asammdf/test_meas_4.10.mf4");
  if (std::filesystem::exists(mf4)) {
    EXPECT_EQ(dt(mf4, 1000), 1e-3);
  }
  // kUnused: the time base is part of the format.
  for (const char* f : {"lvm", "uff58", "wav", "hdf5"})
    EXPECT_EQ(declared[f], RateUse::kUnused) << f;
  const std::string wav = d.File("tone.wav", WavBytes(8000));
  EXPECT_EQ(dt(wav, 1000), 1.0 / 8000);
  const std::string h5 = d.Path("rig.h5");
  WriteHdf5Record(ReadRecord(tdms), h5);
  EXPECT_EQ(dt(h5, 1000), 0.5);
  EXPECT_EQ(declared.size(), 8u);  // every format has its class
}

}  // namespace
}  // namespace roughvib::io
