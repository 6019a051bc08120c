// TDMS importer: peer files (npTDMS, totonga tdms_tools, nidaqmx-python) to the values the
// manifest states, and synthetic files for the layouts and failures the peers do not cover.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "io/formats/readers.h"
#include "io/formats/tdms.h"
#include "test_util.h"
#include "tests/io/tdms_writer.h"

namespace roughvib::io {
namespace {

using ::testing::DoubleEq;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::ThrowsMessage;

std::string Peer(const std::string& rel) {
  return std::string(ROUGHVIB_SHARED_DIR) + "/data/peers/" + rel;
}

Record Read(const std::string& path, const ImportOptions& o = {}) {
  return TdmsFormat().open(path, o)->ReadAll();
}

// Tolerance for values printed by npTDMS tests with 7-8 decimals.
constexpr double kPrinted = 5e-8;

TEST(TdmsPeers, DigitalInputNineSegmentsThreeGroups) {
  auto path = Peer("adamreeve-npTDMS/Digital_Input.tdms");
  REQUIRE_PEER(path);
  tdms::File f = tdms::File::Open(path);
  EXPECT_EQ(f.segments(), 9u);
  Record r = Read(path);
  ASSERT_EQ(r.channels.size(), 3u);
  const std::string g = "07/09/2012 06:58:23 PM - Digital Input - ";
  const auto& all = r.channel(g + "All Data/Dev1_port3_line7 - line 0");
  const auto& l1 = r.channel(g + "Decimated Data_Level1/Dev1_port3_line7 - line 0");
  const auto& l2 = r.channel(g + "Decimated Data_Level2/Dev1_port3_line7 - line 0");
  EXPECT_EQ(all.samples.size(), 20000u);
  EXPECT_EQ(l1.samples.size(), 400u);
  EXPECT_EQ(l2.samples.size(), 8u);
  // npTDMS test_labview_file: Level1 data[:10] == [0,1,0,1,...]
  EXPECT_THAT(std::vector<double>(l1.samples.begin(), l1.samples.begin() + 10),
              ElementsAre(0, 1, 0, 1, 0, 1, 0, 1, 0, 1));
  for (std::size_t k = 0; k < all.samples.size(); ++k) ASSERT_EQ(all.samples[k], k % 2) << k;
  EXPECT_DOUBLE_EQ(all.dt_s, 0.0005);
  EXPECT_DOUBLE_EQ(l1.dt_s, 0.025);
  EXPECT_DOUBLE_EQ(l2.dt_s, 1.25);
  // wf_samples (2000) differs from the stored length (20000): kept as an attribute, not trusted.
  EXPECT_EQ(all.attributes["wf_samples"], 2000);
  EXPECT_EQ(all.attributes["tdms_data_type"], "U8");
  EXPECT_EQ(r.attributes["file_properties"]["Author"], "SV-LAB-DESKTOP#1");
  EXPECT_EQ(r.source_format, "tdms");
}

TEST(TdmsPeers, BigEndianPhaseSweep) {
  auto path = Peer("adamreeve-npTDMS/big_endian.tdms");
  REQUIRE_PEER(path);
  Record r = Read(path);
  const auto& ph = r.channel("Phase sweep");
  const auto& am = r.channel("Amplitude sweep");
  ASSERT_EQ(ph.samples.size(), 3500u);
  ASSERT_EQ(am.samples.size(), 3500u);
  const double want[] = {0.0000000, 0.0634176, 0.1265799, 0.1892325, 0.2511234,
                         0.3120033, 0.3716271, 0.4297548, 0.4861524, 0.5405928};
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(ph.samples[k], want[k], kPrinted) << k;
  EXPECT_EQ(am.samples[0], 0.0);
  EXPECT_DOUBLE_EQ(ph.dt_s, 0.001);
  EXPECT_EQ(ph.attributes["wf_xunit_string"], "s");
  EXPECT_EQ(r.attributes["file_properties"]["Title"], "LabVIEW Example (time domain)");
  EXPECT_EQ(r.attributes["file_properties"]["Author"], "adelcast");
}

TEST(TdmsPeers, DaqmxRawInt16ScaledToVolts) {
  auto path = Peer("adamreeve-npTDMS/raw1.tdms");
  REQUIRE_PEER(path);
  Record r = Read(path);
  ASSERT_EQ(r.channels.size(), 7u);
  EXPECT_EQ(r.channels[0].name, "First  Channel");
  EXPECT_EQ(r.channels[6].name, "Seventh Cha");
  const auto& c = r.channel("First  Channel");
  ASSERT_EQ(c.samples.size(), 2000u);
  const double want[] = {-0.18402661, 0.14801477, -0.24506363, -0.29725028, -0.20020142,
                         0.18158513,  0.02380444, 0.20661031,  0.20447401,  0.2517777};
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(c.samples[k], want[k], kPrinted) << k;
  EXPECT_EQ(c.unit, "V");
  EXPECT_EQ(c.original_unit, "Volts");
  EXPECT_NEAR(c.dt_s, 2e-5, 1e-18);
  EXPECT_NEAR(r.channel("Seventh Cha").samples[0], 5.0431837, kPrinted);
  // Raw int16 -603, 485, -803 (manifest) before scaling.
  tdms::File f = tdms::File::Open(path);
  auto raw = f.ReadChannel(0, /*scaled=*/false);
  EXPECT_THAT(std::vector<double>(raw.begin(), raw.begin() + 3), ElementsAre(-603, 485, -803));
  EXPECT_TRUE(f.channels()[0].daqmx);
  for (const auto& ch : r.channels) EXPECT_EQ(ch.samples.size(), 2000u) << ch.name;
}

TEST(TdmsPeers, RawTimestampsStartTime) {
  auto path = Peer("adamreeve-npTDMS/raw_timestamps.tdms");
  REQUIRE_PEER(path);
  Record r = Read(path);
  const auto& c = r.channel("Untitled");
  ASSERT_EQ(c.samples.size(), 128u);
  EXPECT_NEAR(c.samples[1], 0.0490677, kPrinted);
  EXPECT_NEAR(c.samples.back(), -0.0490677, kPrinted);
  for (int k = 0; k < 128; ++k) EXPECT_NEAR(c.samples[k], std::sin(2 * M_PI * k / 128), 1e-12);
  // 3788905723 s after 1904-01-01 = 2024-01-24 01:48:43 UTC, + 1265713805430620160 / 2^64 s.
  EXPECT_EQ(c.attributes["wf_start_time"], "2024-01-24T01:48:43.068614Z");
  EXPECT_EQ(r.attributes["file_properties"]["name"], "raw_timestamps");
}

struct StepCase {
  int step;
  std::vector<std::vector<double>> values;  // channel1, channel2, voltage
};

std::vector<double> Rep(std::vector<double> v, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.insert(out.end(), v.begin(), v.end());
  return out;
}

TEST(TdmsPeers, IncrementalMetaInformationSteps) {
  std::vector<double> ch2_5 = Rep({4, 5, 6}, 4);
  for (int k = 1; k <= 27; ++k) ch2_5.push_back(k);
  const std::vector<StepCase> cases = {
      {1, {{1, 2, 3}, {4, 5, 6}}},
      {2, {Rep({1, 2, 3}, 2), Rep({4, 5, 6}, 2)}},
      {3, {Rep({1, 2, 3}, 3), Rep({4, 5, 6}, 3)}},
      {4, {Rep({1, 2, 3}, 4), Rep({4, 5, 6}, 4), {7, 8, 9, 10, 11}}},
      {5, {Rep({1, 2, 3}, 5), ch2_5, Rep({7, 8, 9, 10, 11}, 2)}},
      {6, {Rep({1, 2, 3}, 6), ch2_5, Rep({7, 8, 9, 10, 11}, 3)}},
  };
  for (const auto& tc : cases) {
    auto path = Peer("totonga-tdms_tools/IncrementalMetaInformationExample_step" +
                     std::to_string(tc.step) + ".tdms");
    REQUIRE_PEER(path);
    tdms::File f = tdms::File::Open(path);
    ASSERT_EQ(f.channels().size(), tc.values.size()) << "step " << tc.step;
    for (std::size_t i = 0; i < tc.values.size(); ++i)
      EXPECT_EQ(f.ReadChannel(i), tc.values[i])
          << "step " << tc.step << " " << f.channels()[i].path;
    EXPECT_EQ(f.channels()[0].path, "/'group'/'channel1'");
    EXPECT_EQ(f.channels()[0].properties["prop"], tc.step >= 3 ? "error" : "valid") << tc.step;
  }
}

TEST(TdmsPeers, NoTimeBaseNeedsSampleRate) {
  auto path = Peer("totonga-tdms_tools/IncrementalMetaInformationExample_step6.tdms");
  REQUIRE_PEER(path);
  try {
    Read(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("step6.tdms: channel /'group'/'channel1' has no positive wf_increment"));
    EXPECT_THAT(e.what(), HasSubstr("--rate-Hz, campaign key \"rate_Hz\""));
  }
  ImportOptions o;
  o.rate_Hz = 100;
  Record r = Read(path, o);
  EXPECT_DOUBLE_EQ(r.channel("voltage").dt_s, 0.01);
  EXPECT_EQ(r.channel("voltage").attributes["sample_rate_override_Hz"], 100.0);
  EXPECT_EQ(r.channel("channel1").attributes["prop"], "error");
  o.rate_Hz = -1;  // ImportOptions::Validate, before any reader
  EXPECT_THAT([&] { ReadRecord(path, o); },
              ThrowsMessage<Error>(HasSubstr("step6.tdms: rate_Hz = -1: must be finite and > 0")));
}

TEST(TdmsPeers, NidaqmxTestDataInt32) {
  auto path = Peer("ni-nidaqmx-python/TestData.tdms");
  REQUIRE_PEER(path);
  Record r = Read(path);
  const auto& c = r.channel("Dev2/ai0");
  ASSERT_EQ(c.samples.size(), 10u);
  const double want[] = {-0.092010504, 2.943170246, 4.637897291, 4.606361664, 2.805633712};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(c.samples[k], want[k], 1e-9) << k;
  EXPECT_NEAR(c.samples.back(), -2.742870017, 1e-9);
  EXPECT_NEAR(*std::min_element(c.samples.begin(), c.samples.end()), -4.710173888, 1e-9);
  EXPECT_NEAR(*std::max_element(c.samples.begin(), c.samples.end()), 4.637897291, 1e-9);
  EXPECT_DOUBLE_EQ(c.dt_s, 0.00062);
  EXPECT_EQ(c.unit, "V");
  EXPECT_EQ(c.attributes["tdms_group"], "_unnamedTask<0>");
  EXPECT_EQ(c.attributes["wf_samples"], 1);
}

TEST(TdmsPeers, IndexFileSegmentsAndClearError) {
  auto path = Peer("ni-nidaqmx-python/TestData.tdms_index");
  REQUIRE_PEER(path);
  tdms::File f = tdms::File::Open(path);
  EXPECT_TRUE(f.is_index_file());
  EXPECT_THAT(f.segment_offsets(), ElementsAre(0u, 4096u, 4217u));
  EXPECT_THAT(f.data_segment_offsets(), ElementsAre(0u, 4096u, 4257u));
  ASSERT_EQ(f.channels().size(), 1u);
  EXPECT_EQ(f.channels()[0].name, "Dev2/ai0");
  EXPECT_THAT(
      [&] { Read(path); },
      ::testing::ThrowsMessage<Error>(HasSubstr("TestData.tdms_index: this is a TDMS index file")));
  // Same layout in data_ai's index.
  auto path2 = Peer("ni-nidaqmx-python/data_ai.tdms_index");
  REQUIRE_PEER(path2);
  EXPECT_TRUE(tdms::File::Open(path2).is_index_file());
}

TEST(TdmsPeers, NidaqmxDataAiSevenChunks) {
  auto path = Peer("ni-nidaqmx-python/data_ai.tdms");
  REQUIRE_PEER(path);
  Record r = Read(path);
  const auto& a = r.channel("Torque01");
  const auto& b = r.channel("Torque02");
  ASSERT_EQ(a.samples.size(), 7000u);
  ASSERT_EQ(b.samples.size(), 7000u);
  const double wa[] = {-0.149693289, -0.089114048, 0.031586657, -0.035859249, 0.108951079};
  const double wb[] = {0.441602832, 0.518204291, 0.422681356, 0.550553911, 0.508743553};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(a.samples[k], wa[k], 1e-9) << k;
    EXPECT_NEAR(b.samples[k], wb[k], 1e-9) << k;
  }
  EXPECT_NEAR(a.samples.back(), -4.573961608, 1e-9);
  EXPECT_NEAR(b.samples.back(), -4.779351176, 1e-9);
  EXPECT_DOUBLE_EQ(a.dt_s, 0.001);
}

TEST(TdmsPeers, MultiTaskVersion4712SampleRateProperty) {
  auto path = Peer("ni-nidaqmx-python/multi_task_data.tdms");
  REQUIRE_PEER(path);
  tdms::File f = tdms::File::Open(path);
  EXPECT_EQ(f.version(), 4712u);
  EXPECT_EQ(f.segments(), 3u);
  Record r = Read(path);
  ASSERT_EQ(r.channels.size(), 3u);
  const auto& t1 = r.channel("Torque01");
  const auto& t2 = r.channel("Torque02");
  const auto& rot = r.channel("Rotations01");
  ASSERT_EQ(t1.samples.size(), 3000u);
  EXPECT_NEAR(t1.samples[0], -0.0588083, kPrinted);
  EXPECT_NEAR(t1.samples[1], -0.1195335, kPrinted);
  EXPECT_NEAR(t1.samples[2], -0.0997138, kPrinted);
  EXPECT_NEAR(t1.samples.back(), 4.546208653, 1e-9);
  EXPECT_NEAR(t2.samples[0], 0.2771688, kPrinted);
  EXPECT_NEAR(t2.samples.back(), 4.345765373, 1e-9);
  ASSERT_EQ(rot.samples.size(), 3000u);
  for (double v : rot.samples) ASSERT_EQ(v, 0.0);
  // No wf_increment: the plainly named "Sample Rate" = 1000 property gives the time base.
  EXPECT_DOUBLE_EQ(t1.dt_s, 1e-3);
  EXPECT_EQ(t1.attributes["time_base_from"], "property 'Sample Rate' [Hz]");
  EXPECT_EQ(r.attributes["file_properties"]["Creation Time"], "2025-10-14 09:58:11");
}

// ---- synthetic files -------------------------------------------------------------------------

using testing_tdms::Obj;
using testing_tdms::Segment;

std::string WriteTemp(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("roughvib_tdms_test_" + name);
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return p.string();
}

TEST(TdmsSynthetic, InterleavedMixedTypesBothEndians) {
  for (bool be : {false, true}) {
    Segment s;
    s.big_endian = be;
    s.interleaved = true;
    s.objects.push_back(Obj::Group("g", {{"load_N", 2.5}}));
    s.objects.push_back(Obj::Channel("g", "a", tdms::DataType::kI16, 3,
                                     {{"wf_increment", 0.5}, {"unit_string", "mV"}}));
    s.objects.push_back(Obj::Channel("g", "b", tdms::DataType::kDouble, 3,
                                     {{"wf_increment", 0.5}, {"wf_start_offset", 2.0}}));
    // rows: (a, b)
    for (int k = 0; k < 3; ++k) {
      s.raw.put<std::int16_t>(static_cast<std::int16_t>(-k * 1000), be);
      s.raw.put<double>(k + 0.25, be);
    }
    auto path = WriteTemp(s.bytes(), be ? "il_be.tdms" : "il_le.tdms");
    Record r = Read(path);
    EXPECT_THAT(r.channel("a").samples, ElementsAre(0.0, -1.0, -2.0)) << be;  // mV -> V
    EXPECT_EQ(r.channel("a").unit, "V");
    EXPECT_DOUBLE_EQ(r.channel("a").si_scale, 1e-3);
    EXPECT_THAT(r.channel("b").samples, ElementsAre(0.25, 1.25, 2.25));
    EXPECT_DOUBLE_EQ(r.channel("b").t0_s, 2.0);
    EXPECT_EQ(r.operating_point.load_N, 2.5);
    std::filesystem::remove(path);
  }
}

TEST(TdmsSynthetic, PolynomialScaleChain) {
  Segment s;
  // scale 0: polynomial 1 + 2x + 3x^2 on the raw data; scale 1: linear 10*y - 1 on scale 0.
  s.objects.push_back(Obj::Channel("g", "p", tdms::DataType::kI32, 3,
                                   {{"wf_increment", 1.0},
                                    {"NI_Scaling_Status", "unscaled"},
                                    {"NI_Number_Of_Scales", 2},
                                    {"NI_Scale[0]_Scale_Type", "Polynomial"},
                                    {"NI_Scale[0]_Polynomial_Coefficients_Size", 3},
                                    {"NI_Scale[0]_Polynomial_Coefficients[0]", 1.0},
                                    {"NI_Scale[0]_Polynomial_Coefficients[1]", 2.0},
                                    {"NI_Scale[0]_Polynomial_Coefficients[2]", 3.0},
                                    {"NI_Scale[1]_Scale_Type", "Linear"},
                                    {"NI_Scale[1]_Linear_Slope", 10.0},
                                    {"NI_Scale[1]_Linear_Y_Intercept", -1.0},
                                    {"NI_Scale[1]_Linear_Input_Source", 0}}));
  for (std::int32_t v : {0, 1, 2}) s.raw.put(v, false);
  auto path = WriteTemp(s.bytes(), "poly.tdms");
  // x=0: 1 -> 9; x=1: 6 -> 59; x=2: 17 -> 169.
  EXPECT_THAT(Read(path).channel("p").samples, ElementsAre(9.0, 59.0, 169.0));
  std::filesystem::remove(path);
}

TEST(TdmsSynthetic, UnsupportedScaleTypeNamesChannel) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "tc", tdms::DataType::kDouble, 1,
                                   {{"wf_increment", 1.0},
                                    {"NI_Scaling_Status", "unscaled"},
                                    {"NI_Number_Of_Scales", 1},
                                    {"NI_Scale[0]_Scale_Type", "Thermocouple"}}));
  s.raw.put(1.0, false);
  auto path = WriteTemp(s.bytes(), "thermo.tdms");
  EXPECT_THAT([&] { Read(path); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("/'g'/'tc'"), HasSubstr("\"Thermocouple\" is not supported"))));
  std::filesystem::remove(path);
}

// A segment cut inside its raw data (writer stopped): complete values are read, with a warning.
TEST(TdmsSynthetic, TruncatedFinalSegmentKeepsCompleteValues) {
  Segment s1, s2;
  s1.objects.push_back(Obj::Channel("g", "x", tdms::DataType::kDouble, 4, {{"wf_increment", 1.0}}));
  for (int k = 0; k < 4; ++k) s1.raw.put<double>(k, false);
  s2.new_obj_list = false;
  s2.objects.push_back(Obj::Reuse("g", "x"));
  for (int k = 4; k < 8; ++k) s2.raw.put<double>(k, false);
  auto bytes = s1.bytes();
  auto b2 = s2.bytes();
  bytes.insert(bytes.end(), b2.begin(), b2.end());
  bytes.resize(bytes.size() - 12);  // last value gone, and half of the one before
  auto path = WriteTemp(bytes, "trunc.tdms");
  Record r = Read(path);
  EXPECT_THAT(r.channel("x").samples, ElementsAre(0, 1, 2, 3, 4, 5));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_THAT(r.warnings[0], HasSubstr("segment 1"));
  EXPECT_THAT(r.warnings[0], HasSubstr("is incomplete"));
  EXPECT_THAT(r.warnings[0], HasSubstr("trunc.tdms"));
  std::filesystem::remove(path);
}

TEST(TdmsSynthetic, UnfinishedSegmentOffsetAllOnes) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "x", tdms::DataType::kU16, 2, {{"wf_increment", 1.0}}));
  for (std::uint16_t v : {1, 2, 3, 4, 5}) s.raw.put(v, false);  // 2.5 chunks of 2
  s.next_offset_override = 0xFFFFFFFFFFFFFFFFull;
  auto path = WriteTemp(s.bytes(), "unfinished.tdms");
  Record r = Read(path);
  EXPECT_THAT(r.channel("x").samples, ElementsAre(1, 2, 3, 4, 5));
  EXPECT_THAT(r.warnings.at(0), HasSubstr("0xFFFFFFFFFFFFFFFF"));
  std::filesystem::remove(path);
}

TEST(TdmsSynthetic, CorruptStructureErrorsNameOffsetAndField) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "x", tdms::DataType::kDouble, 1, {{"wf_increment", 1.0}}));
  s.raw.put(1.0, false);
  const auto good = s.bytes();
  auto err = [&](std::vector<std::uint8_t> b) {
    try {
      tdms::File::FromBytes(b, "mem.tdms");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto bad = good;
  bad[0] = 'X';
  EXPECT_THAT(err(bad), HasSubstr("mem.tdms: segment 0 (lead-in at byte 0): lead-in tag is "
                                  "\"XDSm\", expected \"TDSm\" at byte offset 0"));
  bad = good;
  bad[8] = 0x99;  // version
  EXPECT_THAT(err(bad), MatchesRegex(".*version [0-9]+, expected 4712 or 4713 at byte offset 8"));
  bad = good;
  bad[20] = 0xFF;  // raw-data offset past the segment
  bad[21] = 0xFF;
  EXPECT_THAT(err(bad), HasSubstr("raw-data offset"));
  // Property count far beyond the metadata.
  bad = good;
  auto off = testing_tdms::Find(bad, "wf_increment") - 8;  // u32 count before the u32 name length
  bad[off] = 0xFF;
  bad[off + 1] = 0xFF;
  EXPECT_THAT(err(bad), HasSubstr("truncated"));
  // Unknown data type in the raw-data index.
  bad = good;
  off = testing_tdms::Find(bad, "'x'") + 3 + 4;  // after the path: index length, then type
  bad[off] = 0x77;
  EXPECT_THAT(err(bad), HasSubstr("unsupported data type"));
  // Raw-data index 0 without an earlier index.
  Segment r;
  r.objects.push_back(Obj::Reuse("g", "x"));
  EXPECT_THAT(err(r.bytes()),
              HasSubstr("raw-data index 0 (same as previous) but no earlier index"));
  // A few trailing bytes (not a lead-in) are reported, not silently dropped.
  auto tail = good;
  tail.insert(tail.end(), {'T', 'D', 'S'});
  tdms::File f = tdms::File::FromBytes(tail, "tail.tdms");
  EXPECT_THAT(f.warnings().at(0), HasSubstr("3 trailing bytes"));
}

TEST(TdmsSynthetic, ChunkedReadMatchesWholeRead) {
  Segment s;
  s.objects.push_back(
      Obj::Channel("g", "x", tdms::DataType::kSingle, 1000, {{"wf_increment", 1.0}}));
  s.objects.push_back(Obj::Channel("g", "y", tdms::DataType::kI8, 1000, {{"wf_increment", 1.0}}));
  for (int k = 0; k < 1000; ++k) s.raw.put<float>(k * 0.5f, false);
  for (int k = 0; k < 1000; ++k)
    s.raw.put<std::int8_t>(static_cast<std::int8_t>(k % 100 - 50), false);
  auto one = s.bytes();
  std::vector<std::uint8_t> file;
  for (int i = 0; i < 3; ++i) file.insert(file.end(), one.begin(), one.end());
  tdms::File f = tdms::File::FromBytes(file, "chunks.tdms");
  auto whole = f.ReadChannel(0);
  ASSERT_EQ(whole.size(), 3000u);
  for (std::size_t block : {1u, 7u, 999u, 1000u, 4096u}) {
    std::vector<double> got;
    std::size_t max_block = 0;
    f.ReadChannel(0, block, [&](std::span<const double> b) {
      max_block = std::max(max_block, b.size());
      got.insert(got.end(), b.begin(), b.end());
    });
    EXPECT_EQ(got, whole) << block;
    EXPECT_LE(max_block, block);
  }
  auto y = f.ReadChannel(1);
  EXPECT_EQ(y[0], -50);
  EXPECT_EQ(y[2999], 49);
}

TEST(TdmsSynthetic, StreamedSourceMatchesWholeRecord) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "a", tdms::DataType::kI16, 5000,
                                   {{"wf_increment", 0.5}, {"unit_string", "mV"}}));
  s.objects.push_back(Obj::Channel("g", "t", tdms::DataType::kSingle, 5000,
                                   {{"wf_increment", 0.5}, {"unit_string", "degC"}}));
  for (int k = 0; k < 5000; ++k)
    s.raw.put<std::int16_t>(static_cast<std::int16_t>(k - 2500), false);
  for (int k = 0; k < 5000; ++k) s.raw.put<float>(static_cast<float>(k) * 0.01f, false);
  auto bytes = s.bytes();
  const std::string_view data(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const Record whole = TdmsFormat().open_bytes(data, "plan.tdms", {})->ReadAll();
  ImportOptions o;
  o.piece_bytes = 777 * sizeof(double);
  const auto src = TdmsFormat().open_bytes(data, "plan.tdms", o);
  ASSERT_TRUE(src->streams());
  ASSERT_TRUE(src->header_final());
  ASSERT_EQ(src->header().channels.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(src->header().channels[k].samples.empty());
    EXPECT_EQ(src->sample_count(k), 5000u);
    EXPECT_EQ(src->header().channels[k].unit, whole.channels[k].unit);
    EXPECT_EQ(src->header().channels[k].dt_s, 0.5);
  }
  std::vector<std::vector<double>> got(2);
  std::size_t last = 0;
  src->Read([&](std::size_t k, std::span<const double> b) {
    EXPECT_LE(b.size(), 777u);
    EXPECT_GE(k, last);  // channel after channel
    last = k;
    got[k].insert(got[k].end(), b.begin(), b.end());
  });
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(got[k], whole.channels[k].samples) << k;
  EXPECT_EQ(whole.channel("a").samples[0], -2.5);             // -2500 mV
  EXPECT_DOUBLE_EQ(whole.channel("t").samples[100], 274.15);  // 1 degC in K
}

// Spellings the text importers knew before every importer shared one unit table (io/units.h).
TEST(TdmsSynthetic, UnitsFormerlyKnownToTextImportersOnly) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "tach", tdms::DataType::kDouble, 2,
                                   {{"wf_increment", 0.5}, {"unit_string", "RPM"}}));
  s.objects.push_back(Obj::Channel("g", "gap", tdms::DataType::kDouble, 2,
                                   {{"wf_increment", 0.5}, {"unit_string", "mil\r\n"}}));
  s.objects.push_back(Obj::Channel("g", "x", tdms::DataType::kDouble, 2,
                                   {{"wf_increment", 0.5}, {"unit_string", "furlong"}}));
  for (double v : {3000.0, 3600.0, 2.0, 4.0, 1.0, 2.0}) s.raw.put<double>(v, false);
  auto bytes = s.bytes();
  Record r = tdms::OpenSource(tdms::File::FromBytes(bytes, "units.tdms"), {})->ReadAll();
  EXPECT_EQ(r.channel("tach").unit, "1/s");
  EXPECT_EQ(r.channel("tach").original_unit, "RPM");
  // rpm -> rev/s as scale * value with scale = 1/60 (TDMS multiplies): a few ulp off the quotient.
  EXPECT_THAT(r.channel("tach").samples, ElementsAre(DoubleEq(50), DoubleEq(60)));
  EXPECT_EQ(r.channel("gap").unit, "m");  // a line end after the unit is trimmed
  EXPECT_DOUBLE_EQ(r.channel("gap").samples[1], 4 * 25.4e-6);
  EXPECT_EQ(r.channel("x").unit, "");  // unknown: kept as stored, with a warning
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "units.tdms: channel /'g'/'x': unit \"furlong\" not recognised; samples kept as "
            "stored, unit left empty");
}

// NI's custom scales (and DIAdem) state the unit as NI_UnitDescription; unit_string wins when
// both are there (DAQmx writes unit_string; a scale's description is the same unit or absent).
TEST(TdmsSynthetic, UnitFromNiUnitDescription) {
  Segment s;
  s.objects.push_back(Obj::Channel("g", "acc", tdms::DataType::kDouble, 2,
                                   {{"wf_increment", 0.5}, {"NI_UnitDescription", "g"}}));
  s.objects.push_back(
      Obj::Channel("g", "both", tdms::DataType::kDouble, 2,
                   {{"wf_increment", 0.5}, {"unit_string", "mm/s"}, {"NI_UnitDescription", "V"}}));
  s.objects.push_back(Obj::Channel("g", "odd", tdms::DataType::kDouble, 2,
                                   {{"wf_increment", 0.5}, {"NI_UnitDescription", "furlong"}}));
  for (double v : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}) s.raw.put<double>(v, false);
  auto bytes = s.bytes();
  Record r = tdms::OpenSource(tdms::File::FromBytes(bytes, "nud.tdms"), {})->ReadAll();
  EXPECT_EQ(r.channel("acc").unit, "m/s^2");
  EXPECT_EQ(r.channel("acc").original_unit, "g");
  // g = 9.80665 m/s^2 exactly (CGPM 1901); the importer multiplies: within one rounding.
  EXPECT_DOUBLE_EQ(r.channel("acc").samples[1], 2 * 9.80665);
  EXPECT_EQ(r.channel("both").unit, "m/s");
  EXPECT_EQ(r.channel("both").original_unit, "mm/s");
  EXPECT_DOUBLE_EQ(r.channel("both").samples[0], 3e-3);
  EXPECT_EQ(r.channel("odd").unit, "");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "nud.tdms: channel /'g'/'odd': unit \"furlong\" (property NI_UnitDescription) not "
            "recognised; samples kept as stored, unit left empty");
}

TEST(TdmsSynthetic, SniffByContent) {
  auto fmt = TdmsFormat();
  const std::uint8_t tdsm[] = {'T', 'D', 'S', 'm', 0, 0};
  const std::uint8_t other[] = {'R', 'I', 'F', 'F'};
  EXPECT_EQ(fmt.sniff(std::span<const std::uint8_t>(tdsm), ".dat"), 100);
  EXPECT_EQ(fmt.sniff(std::span<const std::uint8_t>(other), ".tdms"), 5);
  EXPECT_EQ(fmt.sniff(std::span<const std::uint8_t>(other), ".wav"), 0);
  EXPECT_EQ(fmt.name, "tdms");
}

// A DAQ's clock written beside the data: a timestamp channel (i64 s since 1904 + u64 2^-64 s
// fractions) with latency jitter, no wf_increment. The stamps are the time base.
std::vector<std::uint8_t> StampedFile(const std::vector<double>& t_rel, bool be) {
  Segment s;
  s.big_endian = be;
  const std::size_t n = t_rel.size();
  s.objects.push_back(Obj::Group("Wagon"));
  s.objects.push_back(Obj::Channel("Wagon", "Time", tdms::DataType::kTimeStamp, n));
  s.objects.push_back(Obj::Channel("Wagon", "x", tdms::DataType::kDouble, n));
  const std::int64_t sec0 = 3660296982;  // 2019-12-27T13:09:42Z in s since 1904-01-01
  for (double t : t_rel) {
    const double whole = std::floor(t);
    const auto frac = static_cast<std::uint64_t>((t - whole) * 0x1p64);
    if (be) {
      s.raw.put<std::int64_t>(sec0 + static_cast<std::int64_t>(whole), true);
      s.raw.put<std::uint64_t>(frac, true);
    } else {
      s.raw.put<std::uint64_t>(frac, false);
      s.raw.put<std::int64_t>(sec0 + static_cast<std::int64_t>(whole), false);
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    s.raw.put<double>(t_rel[k], be);  // x = t: resampling is exact
  return s.bytes();
}

TEST(TdmsSynthetic, TimeStampChannelIsTheTimeBase) {
  for (bool be : {false, true}) {
    std::vector<double> t;
    for (int k = 0; k < 400; ++k)
      t.push_back(0.5 + 0.01 * k + (k % 4 == 1 ? 0.002 : k % 4 == 3 ? -0.002 : 0.0));
    auto path = WriteTemp(StampedFile(t, be), be ? "stamps_be.tdms" : "stamps_le.tdms");
    Record r = Read(path);
    ASSERT_EQ(r.channels.size(), 1u) << "the timestamp channel is the time base, not a channel";
    const Channel& x = r.channel("x");
    // The +-2 ms pattern (0, +a, 0, -a, ...) correlates with i: it tilts the least-squares line by
    // 2a (n/4) / (n (n^2 - 1)/12) = 7.5e-8 s per step and shifts t0 by ~1.5e-5 s; bounds twice
    // that.
    EXPECT_NEAR(x.dt_s, 0.01, 1.5e-7);
    EXPECT_NEAR(x.t0_s, 0.0, 3e-5);  // counted from the first stamp (0.5 s after 13:09:42)
    EXPECT_EQ(x.attributes.at("start_time"), "2019-12-27T13:09:42.500000Z");
    EXPECT_NEAR(x.attributes.at("time_jitter_max_s").get<double>(), 0.002,
                3e-5);  // a, plus the tilt
    EXPECT_EQ(x.attributes.at("time_base_from"), "timestamp channel /'Wagon'/'Time'");
    std::filesystem::remove(path);
  }
}

TEST(TdmsSynthetic, IrregularTimeStampsNeedResample) {
  std::vector<double> t;
  for (int k = 0; k < 100; ++k)
    t.push_back(0.01 * (k < 50 ? k : k + 1));  // one sample lost at k = 50
  auto path = WriteTemp(StampedFile(t, false), "stamps_gap.tdms");
  EXPECT_THAT([&] { Read(path); },
              ::testing::ThrowsMessage<Error>(::testing::AllOf(
                  HasSubstr("stamps_gap.tdms: timestamp channel /'Wagon'/'Time', value "),
                  HasSubstr("time is not uniform"), HasSubstr("--resample"))));
  ImportOptions o;
  o.resample = true;
  Record r = Read(path, o);
  const Channel& x = r.channel("x");
  EXPECT_NEAR(x.dt_s, 1.0 / 99, 1e-12);  // the span's grid
  ASSERT_EQ(x.samples.size(), 100u);
  for (std::size_t k = 0; k < 100; ++k) EXPECT_NEAR(x.samples[k], k / 99.0, 1e-9);  // x = t
  EXPECT_TRUE(r.attributes.contains("resampled"));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace roughvib::io
