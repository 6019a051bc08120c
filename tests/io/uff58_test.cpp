// UFF dataset 58/58b reader against the ladisk/pyuff files and MANIFEST.md expectations, plus
// synthesized 58b variants for every byte order and precision.
#include <bit>
#include <cstring>
#include <numeric>

#include "io/format.h"
#include "io/formats/readers.h"
#include "io/internal/text.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;
using test::Peer;

TEST(Uff58, AsciiMicrophone) {
  const std::string f = Peer("ladisk-pyuff/Sample_UFF58_ascii.uff");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 1u);
  const Channel& c = r.channels[0];
  const auto& h = c.attributes["uff58"];
  EXPECT_EQ(c.name, "Mic 01.0Scalar");  // pyuff: id1
  EXPECT_EQ(h["id1"], "Mic 01.0Scalar");
  EXPECT_EQ(h["rsp_dir"], 1);
  EXPECT_EQ(h["func_type"], 1);
  EXPECT_EQ(c.samples.size(), 79292u);  // len(data) == num_pts
  EXPECT_EQ(c.samples.front(), -1.47553E-02);
  EXPECT_EQ(c.samples.back(), -4.31469E-03);
  EXPECT_EQ(c.t0_s, 0.0);  // x == arange(num_pts) * dx
  EXPECT_EQ(c.dt_s, 1.52588E-05);
  EXPECT_EQ(c.unit, "Pa");
  // Computed (manifest): sum 5.71504 of the values as printed (5 significant digits each).
  EXPECT_NEAR(std::accumulate(c.samples.begin(), c.samples.end(), 0.0), 5.71504, 5e-5);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Uff58, BinaryEqualsAscii) {
  const std::string fa = Peer("ladisk-pyuff/Sample_UFF58_ascii.uff");
  const std::string fb = Peer("ladisk-pyuff/Sample_UFF58b_bin.uff");
  REQUIRE_PEER(fb);
  const Record a = ReadRecord(fa), b = ReadRecord(fb);
  ASSERT_EQ(b.channels.size(), 1u);
  const Channel &ca = a.channels[0], &cb = b.channels[0];
  EXPECT_EQ(cb.name, ca.name);
  EXPECT_EQ(cb.attributes["uff58"]["rsp_dir"], ca.attributes["uff58"]["rsp_dir"]);
  EXPECT_EQ(cb.attributes["uff58"]["byte_order"], "little");
  EXPECT_EQ(cb.dt_s, ca.dt_s);
  EXPECT_EQ(cb.t0_s, ca.t0_s);
  ASSERT_EQ(cb.samples.size(), ca.samples.size());
  // pyuff: almost equal to 6 decimals. The ASCII file prints 6 significant digits of the
  // float32 values, so the difference is below 0.5e-5 relative: check both.
  for (std::size_t k = 0; k < ca.samples.size(); ++k) {
    ASSERT_NEAR(cb.samples[k], ca.samples[k], 1.5e-6) << k;
    ASSERT_NEAR(cb.samples[k], ca.samples[k], 5.1e-6 * std::fabs(ca.samples[k]) + 1e-12) << k;
  }
  EXPECT_EQ(cb.samples.front(), static_cast<double>(-0.014755260f));  // computed: float32 values
  EXPECT_EQ(cb.samples.back(), static_cast<double>(-0.004314689f));
}

TEST(Uff58, BinaryDouble) {
  const std::string f = Peer("ladisk-pyuff/binary8byte.uff");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 1u);
  const Channel& c = r.channels[0];
  EXPECT_EQ(c.name, "sine 5 Hz");  // id1 NONE: the response entity names it
  EXPECT_EQ(c.original_unit, "g");
  ASSERT_EQ(c.samples.size(), 250u);
  EXPECT_EQ(c.dt_s, 0.01);
  const double g = c.si_scale;
  EXPECT_EQ(c.samples[0] / g, 0.0);
  EXPECT_NEAR(c.samples[1] / g, 0.30901697, 5e-9);
  EXPECT_NEAR(c.samples[2] / g, 0.58778524, 5e-9);
  EXPECT_NEAR(c.samples[249] / g, 0.30901936, 5e-9);
  double sum = 0;
  for (double v : c.samples) sum += v / g;
  EXPECT_NEAR(sum, 6.313748, 5e-7);
}

TEST(Uff58, ComplexLatin1Header) {
  const std::string f = Peer("ladisk-pyuff/non_ascii_header.uff");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 2u);  // real and imaginary parts
  const Channel &re = r.channels[0], &im = r.channels[1];
  EXPECT_EQ(re.name, "ref6_23_Mar (re)");
  EXPECT_EQ(re.attributes["uff58"]["id1"], "ref6_23_Mar");
  EXPECT_EQ(re.attributes["uff58"]["rsp_dir"], 0);
  EXPECT_EQ(re.attributes["uff58"]["id3"], "23-Mar-17 19:02:23");
  EXPECT_EQ(re.attributes["uff58"]["id4"], "Record 1 of Dataset no 58");
  EXPECT_EQ(re.original_unit, "(1/N)*(m/s\u00b2)");  // Latin-1 0xB2 decoded
  ASSERT_EQ(re.samples.size(), 6u);
  EXPECT_EQ(re.samples[0], 0.407994);  // pyuff: data[0] == 0.407994+0j
  EXPECT_EQ(im.samples[0], 0.0);
  EXPECT_EQ(re.samples[5], 3.75037);  // data[-1] == 3.75037+2.93363j
  EXPECT_EQ(im.samples[5], 2.93363);
  EXPECT_EQ(re.t0_s, 0.0);
  EXPECT_EQ(re.dt_s, 0.195313);  // frequency abscissa, said so in attributes
  EXPECT_TRUE(re.attributes.contains("abscissa"));
}

TEST(Uff58, CatmanPartialLastLine) {
  const std::string f = Peer("ladisk-pyuff/time-history-not-all-columns-filled.uff");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 1u);
  const Channel& c = r.channels[0];
  ASSERT_EQ(c.samples.size(), 13u);
  EXPECT_EQ(c.original_unit, "m/s\u00b2");  // UTF-8 in the file
  EXPECT_EQ(c.unit, "m/s^2");
  EXPECT_EQ(c.samples.front(), -3.81956);
  EXPECT_EQ(c.samples.back(), -5.84096);
  EXPECT_NEAR(std::accumulate(c.samples.begin(), c.samples.end(), 0.0), -47.70823, 1e-9);
  EXPECT_EQ(c.dt_s, 5.0E-05);
}

TEST(Uff58, UnevenComplexPsdTriplets) {
  const std::string f = Peer("ladisk-pyuff/sample_dataset58_psd.uff");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 2u);
  const Channel& re = r.channels[0];
  ASSERT_EQ(re.samples.size(), 3201u);
  EXPECT_EQ(re.t0_s, 0.0);  // x = 0..3200 Hz step 1: uniform
  EXPECT_EQ(re.dt_s, 1.0);
  EXPECT_EQ(re.samples[0], 0.0);
  EXPECT_EQ(re.samples[1], 1.255863E-06);
  EXPECT_EQ(re.samples[3200], 2.634827E-10);
  for (double v : r.channels[1].samples) ASSERT_EQ(v, 0.0);
  EXPECT_EQ(re.attributes["uff58"]["id1"], "Power Spectral Density (PSD)");
}

TEST(Uff58, FewerPointsThanHeaderIsAWarning) {
  const std::string f = Peer("ladisk-pyuff/dataset_milestone_in_header.uff");
  REQUIRE_PEER(f);
  const Record r = ReadRecord(f);
  ASSERT_EQ(r.channels.size(), 1u);
  const Channel& c = r.channels[0];
  ASSERT_EQ(c.samples.size(), 42u);
  EXPECT_EQ(c.samples.front(), -6.73633E-03);
  EXPECT_EQ(c.samples.back(), 5.39653E-03);
  EXPECT_EQ(c.t0_s, 1.11858E-05);  // non-zero xmin
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], ::testing::HasSubstr("header num_pts 2508876 but 42 points present"));
}

TEST(Uff58, Dataset1858AloneIsSkippedCleanly) {
  const std::string f = Peer("ladisk-pyuff/1858.uff");
  REQUIRE_PEER(f);
  EXPECT_EQ(DetectFormat(f), "uff58");
  ExpectError([&] { ReadRecord(f); },
              "1858.uff: no dataset 58/58b found \\(2 other datasets skipped\\)");
}

// 58b for both byte orders and both precisions, from the ASCII sample's header and values.
std::string Make58b(int byte_order, int ord_type, const std::vector<double>& v) {
  const bool dbl = ord_type == 4;
  std::string bin;
  for (double x : v) {
    unsigned char b[8];
    if (dbl)
      std::memcpy(b, &x, 8);
    else {
      const float f = static_cast<float>(x);
      std::memcpy(b, &f, 4);
    }
    const std::size_t n = dbl ? 8 : 4;
    if ((byte_order == 2) != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    bin.append(reinterpret_cast<char*>(b), n);
  }
  char id[128];
  std::snprintf(id, sizeof id, "    58b%6d%6d%12d%12zu%6d%6d%12d%12d\n", byte_order, 2, 11,
                bin.size(), 0, 0, 0, 0);
  char r7[128];
  std::snprintf(r7, sizeof r7, "%10d%10zu%10d%13.5E%13.5E%13.5E\n", ord_type, v.size(), 1, 0.0,
                1e-3, 0.0);
  return std::string("    -1\n") + id + "gap\nNONE\nNONE\nNONE\nNONE\n" +
         "    1         0    0         0 NONE               0   0 NONE               0   0\n" + r7 +
         "        17    0    0    0 Time                 s                   \n"
         "         1    0    0    0 gap                  um                  \n"
         "         0    0    0    0 NONE                 NONE                \n"
         "         0    0    0    0 NONE                 NONE                \n" +
         bin + "    -1\n";
}

TEST(Uff58, BinaryEveryByteOrderAndPrecision) {
  const std::vector<double> v = {0.0, -1.5, 3.25, 1e-7, -2.5e6, 0.1};
  for (int bo : {1, 2}) {
    for (int ord : {2, 4}) {
      const Record r = test::ReadText(Uff58Format(), Make58b(bo, ord, v), "mem.uff", {});
      ASSERT_EQ(r.channels.size(), 1u);
      const Channel& c = r.channels[0];
      EXPECT_EQ(c.attributes["uff58"]["byte_order"], bo == 1 ? "little" : "big");
      ASSERT_EQ(c.samples.size(), v.size());
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double want = (ord == 4 ? v[k] : static_cast<double>(static_cast<float>(v[k]))) /
                            1e6;  // um -> m, one rounding
        EXPECT_EQ(c.samples[k], want) << "byte order " << bo << " ord type " << ord << " k " << k;
      }
      EXPECT_EQ(c.dt_s, 1e-3);
    }
  }
}

// "kV" was known to the binary importers only before every importer shared one unit table.
TEST(Uff58, OrdinateUnitFormerlyKnownToBinaryImportersOnly) {
  std::string s = Make58b(1, 4, {1.5, -2});
  const std::string um = "gap                  um  ";
  ASSERT_NE(s.find(um), std::string::npos);
  s.replace(s.find(um), um.size(), "gap                  kV  ");
  const Record r = test::ReadText(Uff58Format(), s, "kv.uff", {});
  const Channel& c = r.channels.at(0);
  EXPECT_EQ(c.unit, "V");
  EXPECT_EQ(c.original_unit, "kV");
  EXPECT_EQ(c.samples, (std::vector<double>{1500, -2000}));
}

TEST(Uff58, TruncatedBinaryNamesByteOffset) {
  std::string s = Make58b(1, 4, {1, 2, 3, 4});
  s.resize(s.size() - 7 - 9);  // cut the delimiter and part of the last value
  ExpectError(
      [&] { test::ReadText(Uff58Format(), s, "cut.uff", {}); },
      "cut.uff: byte offset [0-9]+: truncated 58b data: header says 32 bytes, file holds 23");
}

TEST(Uff58, UnsupportedPrecisionIsAnError) {
  std::string s = Make58b(1, 4, {1, 2});
  s.replace(s.find("    58b     1     2"), 19, "    58b     1     1");
  ExpectError([&] { test::ReadText(Uff58Format(), s, "vax.uff", {}); },
              "vax.uff:2: 58b floating-point format 1 is not supported");
}

TEST(Uff58, TruncatedAscii) {
  const std::string f = Peer("ladisk-pyuff/Sample_UFF58_ascii.uff");
  REQUIRE_PEER(f);
  std::string s = internal::ReadFile(f);
  std::string at_line = s.substr(0, s.rfind('\n', s.size() / 2) + 1);
  ExpectError([&] { test::ReadText(Uff58Format(), at_line, "half.uff", {}); },
              "half.uff:[0-9]+: dataset 58 data not closed by .*truncated");
  s.resize(s.size() / 2 + 5);  // possibly mid-value
  ExpectError([&] { test::ReadText(Uff58Format(), s, "half.uff", {}); },
              "half.uff:[0-9]+: (data value [0-9]: .* is not a number|dataset 58 data not closed)");
}

}  // namespace
}  // namespace roughvib::io
