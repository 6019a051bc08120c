// LabVIEW .lvm reader against the ladisk/lvm_read files and the expectations in
// ../shared/data/peers/MANIFEST.md (each row's "expected values" is a test here).
#include "io/format.h"
#include "io/formats/readers.h"
#include "io/internal/text.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;
using test::Peer;

constexpr double kG = 9.80665;
// Values printed with 6 decimals; the reader parses them exactly, so after the SI scale the
// only error is one rounding of the multiplication: compare relative 1e-15.
void ExpectRaw(const Channel& c, std::size_t k, double printed) {
  EXPECT_NEAR(c.samples.at(k) / c.si_scale, printed, 1e-15 * std::fabs(printed) + 1e-300)
      << c.name << "[" << k << "]";
}

TEST(Lvm, ShortDecimalCommaXColumnsNo) {
  const std::string f = Peer("ladisk-lvm_read/short.lvm");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  EXPECT_EQ(r.source_format, "lvm");
  ASSERT_EQ(r.channels.size(), 2u);  // the Comment heading is not a channel
  EXPECT_EQ(r.channels[0].name, "Excitation (Trigger)");
  EXPECT_EQ(r.channels[1].name, "Response (Trigger)");
  EXPECT_EQ(r.channels[0].original_unit, "Newtons");
  EXPECT_EQ(r.channels[0].unit, "N");
  EXPECT_EQ(r.channels[1].unit, "m/s^2");
  ASSERT_EQ(r.channels[0].samples.size(), 10u);
  EXPECT_EQ(r.channels[0].samples[0], 0.914018);  // lvm_read: data[0]["data"][0,0]
  EXPECT_EQ(r.channels[0].samples[9], 0.680572);  // computed: last row
  EXPECT_EQ(r.channels[1].samples[9], 1.212775);
  EXPECT_EQ(r.channels[0].dt_s, 3.906250E-5);  // Delta_X with a decimal comma
  EXPECT_EQ(r.channels[0].t0_s, 0.0);
}

TEST(Lvm, TrailingBlankLineMakesNoSegment) {
  const std::string f = Peer("ladisk-lvm_read/short_new_line_end.lvm");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels[0].samples.size(), 10u);
  EXPECT_EQ(r.channels[0].samples[0], 0.914018);
}

TEST(Lvm, EmptyFieldsAndEmptyChannels) {
  const std::string f = Peer("ladisk-lvm_read/with_empty_fields.lvm");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  // Untitled, Untitled 1..3 hold no data (Samples 0): skipped and listed.
  ASSERT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(r.attributes["lvm_empty_channels"].size(), 4u);
  const Channel& last = r.channel("Dev0/Ai0 1");  // lvm_read column 7
  ASSERT_EQ(last.samples.size(), 7u);             // 7 rows present although Samples says 100
  EXPECT_EQ(last.samples[0], -0.011923);
  EXPECT_EQ(r.channel("Dev0/Ai2").samples[0], 7.254639);
  EXPECT_EQ(r.channel("Dev0/Ai0").samples, last.samples);  // columns 1 and 7 identical
  EXPECT_NEAR(last.dt_s, 0.001, 1e-15);
}

TEST(Lvm, MultiTimeColumns) {
  const std::string f = Peer("ladisk-lvm_read/multi_time_column.lvm");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 2u);
  // lvm_read: data[0] == [0.000000, -0.035229, 0.000000, 0.532608] (X, Voltage, X, Acceleration)
  EXPECT_EQ(r.channel("Voltage").samples[0], -0.035229);
  ExpectRaw(r.channel("Acceleration"), 0, 0.532608);
  EXPECT_EQ(r.channel("Acceleration").si_scale, kG);
  EXPECT_EQ(r.channel("Voltage").t0_s, 0.0);
  EXPECT_NEAR(r.channel("Voltage").dt_s, 1.953125E-5, 1e-18);
  EXPECT_EQ(r.channel("Voltage").samples.size(), 3u);
}

TEST(Lvm, NoDecimalSeparatorKeyDefaultsToPoint) {
  const std::string f = Peer("ladisk-lvm_read/no_decimal_separator.lvm");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 3u);
  ExpectRaw(r.channel("ax"), 0, -0.008807);  // lvm_read: data[0]["data"][0,1]
  ExpectRaw(r.channel("ay"), 0, -0.028189);
  ExpectRaw(r.channel("az"), 0, 0.021503);
  EXPECT_EQ(r.channel("ax").samples.size(), 4u);
  EXPECT_NEAR(r.channel("az").dt_s, 0.00025, 1e-18);
}

TEST(Lvm, CommentsLatin1AndIrregularXNeedResample) {
  const std::string f = Peer("ladisk-lvm_read/with_comments.lvm");
  REQUIRE_PEER(f);
  // X = 0.0, 0.328878, 1.208397, ...: not a uniform time base -> error naming the row ...
  ExpectError([&] { ReadRecord(f); },
              "with_comments.lvm: segment 1, channel \"Pressão ABS. \\(MPa\\)\", data row [0-9]+: "
              "X column time is not uniform.*--resample");
  // ... or, when asked, resampled (first sample kept exactly at t0) and recorded.
  ImportOptions o;
  o.resample = true;
  const Record r = ReadRecord(f, o);
  ASSERT_EQ(r.channels.size(), 3u);
  const Channel& p = r.channel("Pressão ABS. (MPa)");  // Latin-1 0xE3 decoded to UTF-8
  EXPECT_EQ(p.original_unit, "MPa");
  EXPECT_EQ(p.unit, "Pa");
  EXPECT_NEAR(p.samples[0], 1.833787e6, 1e-9);  // lvm_read: data[0]["data"][0,1] == 1.833787 MPa
  EXPECT_EQ(r.channel("Temperatura (°C)").original_unit, "°C");
  EXPECT_EQ(p.samples.size(), 9u);
  EXPECT_TRUE(p.attributes.contains("resampled"));
  // Comment column kept where it changes: rows 0 (LOST), 1 (OK), 7 (LOST).
  const auto& c = r.attributes["lvm_comments_segment_1"];
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0]["comment"], "LOST COMMUNICATION");
  EXPECT_EQ(c[2]["row"], 7);
  // Last row 9.723275 -> 1.717152 MPa stays at the last grid point (t = last X).
  EXPECT_NEAR(p.samples[8], 1.717152e6, 1e-9);
}

TEST(Lvm, LongSingleHeaderCountsRowsNotSamples) {
  const std::string f = Peer("ladisk-lvm_read/long_single_header_multi_ch.lvm");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 3u);
  const Channel& F = r.channel("F");
  ASSERT_EQ(F.samples.size(), 16384u);  // header says 8192
  ExpectRaw(F, 0, 0.052530);
  ExpectRaw(r.channel("m_1"), 0, 0.234571);
  ExpectRaw(r.channel("m_2"), 0, 0.244440);
  ExpectRaw(F, 16383, 0.052073);
  ExpectRaw(r.channel("m_1"), 16383, 0.235689);
  ExpectRaw(r.channel("m_2"), 16383, 0.263686);
  EXPECT_EQ(F.dt_s, 0.000977);  // the declared (rounded) Delta_X
}

TEST(Lvm, DetectedByContentNotExtension) {
  const std::string f = Peer("ladisk-lvm_read/short.lvm");
  REQUIRE_PEER(f);
  test::TempDir d;
  const std::string renamed = d.File("recording.txt", internal::ReadFile(f));
  EXPECT_EQ(DetectFormat(renamed), "lvm");
}

TEST(Lvm, TwoSegmentsContinueOneChannel) {
  auto seg = [](const std::string& x0) {
    return "Channels\t1\t\nSamples\t2\t\nY_Unit_Label\tum\t\nX0\t" + x0 +
           "\t\nDelta_X\t0.5\t\n***End_of_Header***\t\t\nX_Value\tgap\tComment\n";
  };
  const std::string a = seg("0"), b = seg("1");
  const std::string text =
      "LabVIEW "
      "Measurement\t\nSeparator\tTab\nDecimal_Separator\t.\nX_Columns\tNo\n***End_of_Header***"
      "\t\n\n" +
      a + "\t1\n\t2\n\n" + b + "\t3\n\t4\n";
  const Record r = test::ReadText(LvmFormat(), text, "mem.lvm", {});
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].samples, (std::vector<double>{1e-6, 2e-6, 3e-6, 4e-6}));
  EXPECT_EQ(r.channels[0].dt_s, 0.5);
}

TEST(Lvm, CommaSeparatorAndDecimalConflict) {
  const std::string text =
      "LabVIEW "
      "Measurement,\nSeparator,Comma\nDecimal_Separator,.\nX_Columns,One\n***End_of_Header***,\n\n"
      "Channels,2,\nY_Unit_Label,mm,V\nDelta_X,0.25,0.25\n***End_of_Header***,,\nX_Value,a,b,"
      "Comment\n"
      "0.00,1.5,-2\n0.25,2.5,-3\n0.50,3.5,-4\n";
  const Record r = test::ReadText(LvmFormat(), text, "comma.lvm", {});
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channel("a").samples, (std::vector<double>{1.5e-3, 2.5e-3, 3.5e-3}));
  EXPECT_EQ(r.channel("b").samples[2], -4.0);
  EXPECT_EQ(r.channel("b").dt_s, 0.25);
  ImportOptions comma;
  comma.decimal_comma = true;
  ExpectError([&] { test::ReadText(LvmFormat(), text, "comma.lvm", comma); },
              "comma.lvm:[0-9]+: --decimal-comma contradicts the file's Decimal_Separator");
}

TEST(Lvm, BadNumberNamesLineChannelAndValue) {
  const std::string text =
      "LabVIEW "
      "Measurement\t\nSeparator\tTab\nDecimal_Separator\t.\nX_Columns\tNo\n***End_of_Header***"
      "\t\n\n"
      "Channels\t1\t\nDelta_X\t0.5\t\n***End_of_Header***\t\t\nX_Value\tgap\tComment\n\t1\n\t1,5\n";
  ExpectError([&] { test::ReadText(LvmFormat(), text, "bad.lvm", {}); },
              "bad.lvm:12: channel \"gap\" \\(column 2\\): \"1,5\" is not a number");
}

TEST(Lvm, TruncatedHeader) {
  ExpectError(
      [&] {
        test::ReadText(LvmFormat(), "LabVIEW Measurement\t\nWriter_Version\t2\n", "cut.lvm", {});
      },
      "cut.lvm:2: file header not closed by \\*\\*\\*End_of_Header\\*\\*\\*");
}

}  // namespace
}  // namespace roughvib::io
