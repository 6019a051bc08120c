// WAV importer: scipy's wavfile test files to the values scipy's tests assert, converted to full
// scale (integer PCM / 2^(container bits - 1)); the corrupt ones to clear errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "io/formats/readers.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

std::string Wav(const std::string& f) {
  return std::string(ROUGHVIB_SHARED_DIR) + "/data/peers/scipy-scipy/" + f;
}

Record Read(const std::string& path, const ImportOptions& o = {}) {
  return WavFormat().open(path, o)->ReadAll();
}

// Full-scale value of a raw integer left-justified in a 32- or 64-bit word (scipy's convention).
double Fs32(double v) { return v / 2147483648.0; }
double Fs64(double v) { return std::ldexp(v, -63); }

TEST(WavPeers, Extensible32BitPcm) {
  auto p = Wav("test-44100Hz-le-1ch-4bytes.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  ASSERT_EQ(r.channels.size(), 1u);
  const auto& s = r.channels[0].samples;
  ASSERT_EQ(s.size(), 4410u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 44100);
  EXPECT_EQ(s[0], Fs32(9538171));
  EXPECT_EQ(s[1], Fs32(211394107));
  EXPECT_EQ(s[2], Fs32(428130516));
  EXPECT_EQ(s.back(), Fs32(-212242929));
  EXPECT_EQ(*std::min_element(s.begin(), s.end()), Fs32(-1513966498));
  EXPECT_EQ(*std::max_element(s.begin(), s.end()), Fs32(1513966498));
  EXPECT_EQ(r.attributes["format_tag"], 0xFFFE);
  EXPECT_EQ(r.attributes["calibration"], "uncalibrated, full scale = 1");
  EXPECT_EQ(r.channels[0].unit, "");
  EXPECT_EQ(r.channels[0].name, "ch1");
  EXPECT_EQ(r.source_format, "wav");
  EXPECT_TRUE(r.warnings.empty());
}

TEST(WavPeers, RifxAndRf64EqualRiff) {
  auto le = Wav("test-44100Hz-le-1ch-4bytes.wav");
  REQUIRE_PEER(le);
  Record ref = Read(le);
  for (const char* f : {"test-44100Hz-be-1ch-4bytes.wav", "test-44100Hz-le-1ch-4bytes-rf64.wav"}) {
    Record r = Read(Wav(f));
    EXPECT_EQ(r.channels.at(0).samples, ref.channels[0].samples) << f;
    EXPECT_EQ(r.channels[0].dt_s, ref.channels[0].dt_s) << f;
  }
  EXPECT_EQ(Read(Wav("test-44100Hz-be-1ch-4bytes.wav")).attributes["container"], "RIFX");
  EXPECT_EQ(Read(Wav("test-44100Hz-le-1ch-4bytes-rf64.wav")).attributes["container"], "RF64");
}

TEST(WavPeers, EarlyEofWithDataWarns) {
  auto p = Wav("test-44100Hz-le-1ch-4bytes-early-eof.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  EXPECT_EQ(r.channels.at(0).samples.size(), 236u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 44100);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("reached EOF"));
  EXPECT_THAT(r.warnings[0], HasSubstr("declares 17640 bytes but the file ends after 944"));
  EXPECT_THAT(r.warnings[0], HasSubstr("early-eof.wav"));
}

TEST(WavPeers, CorruptFilesGiveClearErrors) {
  auto p = Wav("test-44100Hz-le-1ch-4bytes-early-eof-no-data.wav");
  REQUIRE_PEER(p);
  EXPECT_THAT([&] { Read(p); },
              ThrowsMessage<Error>(HasSubstr(
                  "unexpected end of file: no data chunk after chunk 'fact' at byte offset 72")));
  EXPECT_THAT([&] { Read(Wav("test-44100Hz-le-1ch-4bytes-incomplete-chunk.wav")); },
              ThrowsMessage<Error>(HasSubstr("incomplete chunk ID 'f'")));
  EXPECT_THAT(
      [&] { Read(Wav("test-8000Hz-le-3ch-5S-24bit-inconsistent.wav")); },
      ThrowsMessage<Error>(HasSubstr("header is invalid: blockAlign 4 but 3 channels x 3 bytes")));
  EXPECT_THAT([&] { Read(Wav("test-8000Hz-le-1ch-1byte-ulaw.wav")); },
              ThrowsMessage<Error>(HasSubstr("unsupported wave format MULAW")));
}

// Issue 17: a damaged RIFF magic left libsndfile guessing; it tried MPEG audio and libmpg123
// printed its own warning to stderr. Without a container header the file is refused in one line.
TEST(WavDamage, NoContainerHeaderIsRefusedBeforeLibsndfile) {
  test::TempDir d;
  std::string bytes(
      "\xff\xff"
      "FX\0\0\0R"
      "WAVEfmt ",
      16);
  bytes += std::string(64, '\x40');
  const std::string p = d.File("m30.wav", bytes);
  EXPECT_THAT([&] { Read(p); },
              ThrowsMessage<Error>(HasSubstr("m30.wav: no audio container header: the file starts "
                                             "with '\\xff\\xffFX' (expected RIFF")));
}

TEST(WavPeers, Unsigned8Bit) {
  auto p = Wav("test-8000Hz-le-2ch-1byteu.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  ASSERT_EQ(r.channels.size(), 2u);
  ASSERT_EQ(r.channels[0].samples.size(), 800u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 8000);
  auto u8 = [](double fs) { return fs * 128 + 128; };  // back to the stored byte
  EXPECT_EQ(u8(r.channels[0].samples[0]), 136);
  EXPECT_EQ(u8(r.channels[1].samples[0]), 136);
  EXPECT_EQ(u8(r.channels[0].samples[1]), 189);
  EXPECT_EQ(u8(r.channels[1].samples[1]), 189);
  EXPECT_EQ(u8(r.channels[0].samples[2]), 217);
  EXPECT_EQ(u8(r.channels[1].samples[2]), 218);
}

TEST(WavPeers, Float32BothEndians) {
  auto le = Wav("test-44100Hz-2ch-32bit-float-le.wav");
  REQUIRE_PEER(le);
  Record r = Read(le);
  ASSERT_EQ(r.channels.size(), 2u);
  ASSERT_EQ(r.channels[0].samples.size(), 441u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 44100);
  // float32 values printed by scipy with 8 significant digits.
  EXPECT_NEAR(r.channels[0].samples[1], 0.050118685, 1e-9);
  EXPECT_NEAR(r.channels[1].samples[1], 0.050118685, 1e-9);
  double mn = 1, mx = -1;
  for (const auto& c : r.channels)
    for (double v : c.samples) mn = std::min(mn, v), mx = std::max(mx, v);
  EXPECT_NEAR(mn, -0.79996574, 1e-8);
  EXPECT_NEAR(mx, 0.7999982, 1e-7);
  // The RIFX copy was written separately: scipy reads both and they differ by <= 1 float32 ulp
  // (max 5.96e-8, checked with scipy.io.wavfile), so compare to that.
  Record be = Read(Wav("test-44100Hz-2ch-32bit-float-be.wav"));
  for (int c = 0; c < 2; ++c) {
    ASSERT_EQ(be.channels[c].samples.size(), 441u);
    for (std::size_t k = 0; k < 441; ++k)
      EXPECT_NEAR(be.channels[c].samples[k], r.channels[c].samples[k], 6e-8) << k;
  }
}

TEST(WavPeers, Float64ExtensibleSkipsPeakChunk) {
  auto p = Wav("test-48000Hz-2ch-64bit-float-le-wavex.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels[0].samples.size(), 480u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 48000);
  EXPECT_THAT(r.attributes["chunks"].get<std::vector<std::string>>(), ::testing::Contains("PEAK"));
}

TEST(WavPeers, FiveBitOddSizeNoPad) {
  auto p = Wav("test-8000Hz-le-5ch-9S-5bit.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  ASSERT_EQ(r.channels.size(), 5u);
  int mx = 0, mn = 255;
  for (const auto& c : r.channels) {
    ASSERT_EQ(c.samples.size(), 9u);
    for (double v : c.samples) {
      int u = static_cast<int>(v * 128 + 128);
      EXPECT_EQ(u & 7, 0);  // low 3 bits of the byte are 0
      mx = std::max(mx, u), mn = std::min(mn, u);
    }
  }
  EXPECT_EQ(mx, 248);
  EXPECT_EQ(mn, 0);
  EXPECT_EQ(r.channels[0].samples[0], 0.0);  // stored 128
}

TEST(WavPeers, TwelveBitEvenSize) {
  auto p = Wav("test-8000Hz-le-4ch-9S-12bit.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  ASSERT_EQ(r.channels.size(), 4u);
  int mx = -32768, mn = 32767;
  for (const auto& c : r.channels) {
    ASSERT_EQ(c.samples.size(), 9u);
    for (double v : c.samples) {
      int i = static_cast<int>(v * 32768);
      EXPECT_EQ(i & 15, 0);
      mx = std::max(mx, i), mn = std::min(mn, i);
    }
  }
  EXPECT_EQ(mx, 32752);
  EXPECT_EQ(mn, -32768);
  EXPECT_EQ(r.channels[0].samples[0], 0.0);
}

TEST(WavPeers, TwentyFourBitAllContainers) {
  auto p = Wav("test-8000Hz-le-3ch-5S-24bit.wav");
  REQUIRE_PEER(p);
  const double want[5][3] = {{-0x80000000LL, -0x7fffff00LL, -0x200},
                             {-0x40000000LL, -0x3fffff00LL, -0x100},
                             {0, 0, 0},
                             {0x40000000LL, 0x3fffff00LL, 0x100},
                             {0x7fffff00LL, 0x7fffff00LL, 0x200}};
  for (const char* f : {"test-8000Hz-le-3ch-5S-24bit.wav", "test-8000Hz-be-3ch-5S-24bit.wav",
                        "test-8000Hz-le-3ch-5S-24bit-rf64.wav"}) {
    Record r = Read(Wav(f));
    ASSERT_EQ(r.channels.size(), 3u) << f;
    for (int k = 0; k < 5; ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(r.channels[c].samples.at(k), Fs32(want[k][c])) << f << " " << k << "," << c;
  }
}

TEST(WavPeers, TwentyBitExtraData) {
  auto p = Wav("test-1234Hz-le-1ch-10S-20bit-extra.wav");
  REQUIRE_PEER(p);
  Record r = Read(p);
  const auto& s = r.channels.at(0).samples;
  ASSERT_EQ(s.size(), 10u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 1234);
  bool extra = false;
  for (int k = 0; k < 5; ++k) {
    double v = static_cast<double>(0x7ffff000LL >> k);
    EXPECT_EQ(s[2 * k], Fs32(v)) << k;
    EXPECT_EQ(s[2 * k + 1], Fs32(-v)) << k;
  }
  for (double v : s) extra |= (static_cast<long long>(v * 2147483648.0) & 0xf00) != 0;
  EXPECT_TRUE(extra);
}

TEST(WavPeers, WideContainers36To64Bit) {
  struct Case {
    const char* file;
    long long a, b;  // column 2/3 magnitude of row 0 (scipy's left-justified int64)
  };
  const Case cases[] = {{"test-8000Hz-le-3ch-5S-36bit.wav", 0x7ffffffff0000000LL, 0x20000000LL},
                        {"test-8000Hz-le-3ch-5S-45bit.wav", 0x7ffffffffff80000LL, 0x100000LL},
                        {"test-8000Hz-le-3ch-5S-53bit.wav", 0x7ffffffffffff800LL, 0x1000LL},
                        {"test-8000Hz-le-3ch-5S-64bit.wav", 0x7fffffffffffffffLL, 2LL}};
  for (const auto& tc : cases) {
    auto p = Wav(tc.file);
    REQUIRE_PEER(p);
    Record r = Read(p);
    ASSERT_EQ(r.channels.size(), 3u) << tc.file;
    const auto& c0 = r.channels[0].samples;
    const auto& c1 = r.channels[1].samples;
    const auto& c2 = r.channels[2].samples;
    ASSERT_EQ(c0.size(), 5u);
    EXPECT_EQ(c0[0], -1.0) << tc.file;  // -2^63
    EXPECT_EQ(c0[1], -0.5) << tc.file;  // -2^62
    EXPECT_EQ(c0[2], 0.0);
    EXPECT_EQ(c0[3], 0.5);
    EXPECT_EQ(c1[0], -Fs64(static_cast<double>(tc.a))) << tc.file;
    EXPECT_EQ(c1[4], Fs64(static_cast<double>(tc.a))) << tc.file;
    EXPECT_EQ(c2[0], -Fs64(static_cast<double>(tc.b))) << tc.file;
    EXPECT_EQ(c2[4], Fs64(static_cast<double>(tc.b))) << tc.file;
    EXPECT_EQ(c2[2], 0.0);
  }
}

TEST(WavCalibration, FullScaleTimesCalibrationInSi) {
  auto p = Wav("test-8000Hz-le-3ch-5S-24bit.wav");
  REQUIRE_PEER(p);
  ImportOptions o;
  o.calibration = 50;  // 50 um per full scale (the paper's +-50 um gauge)
  o.calibration_unit = "um";
  Record r = Read(p, o);
  EXPECT_EQ(r.channels[0].unit, "m");
  EXPECT_EQ(r.channels[0].original_unit, "full scale");
  EXPECT_DOUBLE_EQ(r.channels[0].si_scale, 50e-6);
  EXPECT_DOUBLE_EQ(r.channels[0].samples[0], -50e-6);
  EXPECT_EQ(r.attributes["calibration"]["per_full_scale"], 50.0);
  o.calibration_unit = "inch";  // known to the text importers only, before one unit table
  r = Read(p, o);
  EXPECT_EQ(r.channels[0].unit, "m");
  EXPECT_DOUBLE_EQ(r.channels[0].si_scale, 50 * 0.0254);
  // ImportOptions::Validate, before any reader.
  o.calibration_unit = "furlong";
  EXPECT_THAT(
      [&] { ReadRecord(p, o); },
      ThrowsMessage<Error>(HasSubstr("calibration unit \"furlong\" is not a unit roughvib knows")));
  o.calibration = 0;
  o.calibration_unit = "m";
  EXPECT_THAT([&] { ReadRecord(p, o); },
              ThrowsMessage<Error>(HasSubstr("calibration = 0: must be finite and non-zero")));
}

TEST(WavSniff, ByMagic) {
  auto f = WavFormat();
  const std::uint8_t riff[] = {'R', 'I', 'F', 'F', 0, 0, 0, 0, 'W', 'A', 'V', 'E'};
  const std::uint8_t rifx[] = {'R', 'I', 'F', 'X', 0, 0, 0, 0, 'W', 'A', 'V', 'E'};
  const std::uint8_t tdms[] = {'T', 'D', 'S', 'm'};
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(riff), ".bin"), 100);
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(rifx), ""), 100);
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(tdms), ".tdms"), 0);
}

// Issue 34: a rate field of 2^31 Hz or more reached libsndfile, which keeps the rate in an int,
// as a negative rate: "Internal error : SF_INFO struct incomplete." (7 mutants). The pre-check
// refuses it naming the field's byte offset, the value and the range. Crafted 16-bit mono PCM,
// 4 frames; `lead` bytes of a "junk" chunk before fmt move the field (offset 24 without).
std::string CraftedWav(std::uint32_t rate, std::size_t lead = 0) {
  std::string b;
  auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
  };
  auto u16 = [&](std::uint16_t v) {
    b.push_back(static_cast<char>(v & 0xFF));
    b.push_back(static_cast<char>(v >> 8));
  };
  b += "RIFF";
  u32(0);  // patched below
  b += "WAVE";
  if (lead) {
    b += "junk";
    u32(static_cast<std::uint32_t>(lead));
    b.append(lead, '\0');
  }
  b += "fmt ";
  u32(16);
  u16(1);         // PCM
  u16(1);         // channels
  u32(rate);      // nSamplesPerSec
  u32(rate * 2);  // nAvgBytesPerSec (not checked: libsndfile ignores it too)
  u16(2);         // blockAlign
  u16(16);        // bits
  b += "data";
  u32(8);
  for (std::int16_t v : {0, 1000, -1000, 32767}) u16(static_cast<std::uint16_t>(v));
  const auto riff = static_cast<std::uint32_t>(b.size() - 8);
  for (int k = 0; k < 4; ++k) b[4 + k] = static_cast<char>((riff >> (8 * k)) & 0xFF);
  return b;
}

TEST(WavRate, RateFromTwoToThe31IsRefusedBeforeLibsndfile) {
  test::TempDir dir;
  for (const std::uint32_t rate : {0x80000000u, 0xFFFFFFFFu, 0x80000001u}) {
    const std::string p = dir.File("r.wav", CraftedWav(rate));
    EXPECT_THAT([&] { Read(p); },
                ThrowsMessage<Error>(AllOf(
                    HasSubstr("sample rate (nSamplesPerSec) = " + std::to_string(rate) + " Hz"),
                    HasSubstr("expected 1 to 2147483647 Hz"), HasSubstr("at byte offset 24"),
                    Not(HasSubstr("SF_INFO")))))
        << rate;
  }
  // The field's offset follows the fmt chunk: after a 10-byte chunk before it, 24 + 18.
  const std::string moved = dir.File("m.wav", CraftedWav(0x80000000u, 10));
  EXPECT_THAT([&] { Read(moved); }, ThrowsMessage<Error>(HasSubstr("at byte offset 42")));
  const std::string zero = dir.File("z.wav", CraftedWav(0));
  EXPECT_THAT([&] { Read(zero); },
              ThrowsMessage<Error>(AllOf(HasSubstr("sample rate (nSamplesPerSec) = 0 Hz"),
                                         HasSubstr("at byte offset 24"))));
}

TEST(WavRate, LargestIntRateStillReads) {
  // 2^31 - 1 Hz: libsndfile's largest; the record holds it (CheckTimeBase allows up to 1e12).
  test::TempDir dir;
  const Record r = Read(dir.File("max.wav", CraftedWav(0x7FFFFFFFu)));
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_DOUBLE_EQ(r.channels[0].rate_Hz(), 2147483647.0);
  ASSERT_EQ(r.channels[0].samples.size(), 4u);
  EXPECT_EQ(r.channels[0].samples[3], 32767 / 32768.0);  // full scale: value / 2^15
}

}  // namespace
}  // namespace roughvib::io
