// MDF importer: asammdf's files to the values the manifest states (computed by an independent
// python block walker), MDF3 vs MDF4 copies of one measurement, DZ transposition, and corrupt or
// unsupported input to clear errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "common/errors.h"
#include "io/formats/binary_common.h"
#include "io/formats/mdf.h"
#include "io/formats/readers.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::string Mdf(const std::string& f) {
  return std::string(ROUGHVIB_SHARED_DIR) + "/data/peers/danielhrisca-asammdf/" + f;
}

std::size_t Find(const mdf::File& f, const std::string& name,
                 std::size_t group = static_cast<std::size_t>(-1)) {
  for (std::size_t i = 0; i < f.channels().size(); ++i)
    if (f.channels()[i].name == name &&
        (group == static_cast<std::size_t>(-1) || f.channels()[i].group == group))
      return i;
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

// Values printed with 6-7 decimals in the manifest.
constexpr double kPrinted = 5e-7;

TEST(MdfPeers, Meas320And410AreTheSameMeasurement) {
  auto p3 = Mdf("test_meas_3.20.mdf"), p4 = Mdf("test_meas_4.10.mf4");
  REQUIRE_PEER(p3);
  mdf::File f3 = mdf::File::Open(p3), f4 = mdf::File::Open(p4);
  EXPECT_EQ(f3.version(), 320);
  EXPECT_EQ(f4.version(), 410);
  for (const mdf::File* f : {&f3, &f4}) {
    ASSERT_EQ(f->groups().size(), 1u);
    EXPECT_EQ(f->groups()[0].records, 1483u);
    auto t = f->ReadPhysical(Find(*f, "t"));
    auto clock = f->ReadPhysical(Find(*f, "MAIN_CLOCK"));
    ASSERT_EQ(t.size(), 1483u);
    EXPECT_NEAR(t[0], 0.186888, kPrinted);
    EXPECT_NEAR(t[1], 0.196907, kPrinted);
    EXPECT_NEAR(t[2], 0.206927, kPrinted);
    EXPECT_NEAR(t.back(), 15.037571, kPrinted);
    EXPECT_THAT(std::vector<double>(clock.begin(), clock.begin() + 3),
                ElementsAre(1123, 1124, 1125));
    EXPECT_EQ(clock.back(), 2605);
    EXPECT_TRUE(f->channels()[Find(*f, "t")].master);
    EXPECT_EQ(f->channels()[Find(*f, "t")].conversion, "linear");  // raw ns, factor 1e-9
  }
  EXPECT_EQ(f3.ReadPhysical(Find(f3, "t")), f4.ReadPhysical(Find(f4, "t")));
  EXPECT_EQ(f3.ReadPhysical(Find(f3, "MAIN_CLOCK")), f4.ReadPhysical(Find(f4, "MAIN_CLOCK")));
  EXPECT_EQ(f3.header()["date"], "09:12:2015");
  EXPECT_EQ(f3.header()["time"], "18:40:54");
  EXPECT_EQ(f3.header()["program"], "MCD12.07");
  EXPECT_EQ(f4.header()["start_time_ns"], 1449679254000000000ull);
  EXPECT_EQ(f4.header()["start_time"], "2015-12-09T16:40:54.000000Z");
}

TEST(MdfPeers, JitteredMasterIsUniformWithItsJitterRecorded) {
  // asammdf's test_meas_4.10.mf4: a ~0.01 s master printed with rounding jitter (0.010019 vs
  // 0.01002 s steps): uniform by the 0.25 dt rule, its largest deviation recorded.
  auto p = Mdf("test_meas_4.10.mf4");
  REQUIRE_PEER(p);
  Record u = MdfFormat().open(p, {})->ReadAll();
  const auto& cu = u.channel("MAIN_CLOCK");
  EXPECT_EQ(cu.samples.size(), 1483u);
  EXPECT_NEAR(cu.dt_s, (15.037571 - 0.186888) / 1482,
              1e-6);  // the least-squares step, ~ the span's
  const double j = cu.attributes.at("time_jitter_max_s").get<double>();
  EXPECT_GT(j, 0);
  EXPECT_LT(j, 0.25 * cu.dt_s);
  EXPECT_FALSE(u.attributes["groups"][0].contains("resampled"));
  // Stricter than the file's jitter: an error naming the group and --resample ...
  ImportOptions strict;
  strict.max_time_jitter = j / cu.dt_s / 2;
  EXPECT_THAT([&] { MdfFormat().open(p, strict)->ReadAll(); },
              ThrowsMessage<Error>(
                  AllOf(HasSubstr("test_meas_4.10.mf4: master channel \"t\" of group 0, sample "),
                        HasSubstr("time is not uniform"), HasSubstr("--resample"))));
  // ... which then resamples onto the span's grid.
  ImportOptions o = strict;
  o.resample = true;
  Record r = MdfFormat().open(p, o)->ReadAll();
  ASSERT_EQ(r.channels.size(), 1u);
  const auto& c = r.channel("MAIN_CLOCK");
  EXPECT_EQ(c.samples.size(), 1483u);
  EXPECT_NEAR(c.t0_s, 0.186888, kPrinted);
  EXPECT_NEAR(c.dt_s, (15.037571 - 0.186888) / 1482, 1e-9);
  EXPECT_EQ(c.samples.front(), 1123);
  EXPECT_EQ(c.samples.back(), 2605);
  EXPECT_EQ(r.attributes["groups"][0]["resampled"]["method"], "linear");
  EXPECT_THAT(r.warnings, ::testing::Contains(HasSubstr("resampled linearly")));
  EXPECT_EQ(r.source_format, "mdf");
  // A user-given rate replaces the master channel.
  ImportOptions s;
  s.rate_Hz = 100;
  EXPECT_DOUBLE_EQ(MdfFormat().open(p, s)->ReadAll().channel("MAIN_CLOCK").dt_s, 0.01);
}

TEST(MdfPeers, Asap2DemoDataListsAndConversions) {
  auto p = Mdf("ASAP2_Demo_V171.mf4");
  REQUIRE_PEER(p);
  mdf::File f = mdf::File::Open(p);
  ASSERT_EQ(f.groups().size(), 7u);
  const std::uint64_t recs[] = {124, 1240, 12402, 12402, 12402, 12402, 2};
  for (int g = 0; g < 7; ++g) EXPECT_EQ(f.groups()[g].records, recs[g]) << g;
  std::size_t n = 0;
  for (const auto& c : f.channels()) n += !c.master;
  EXPECT_EQ(f.channels().size(), 45u);
  (void)n;
  auto t0 = f.ReadPhysical(Find(f, "time", 0));
  EXPECT_NEAR(t0[0], 0.1127576, kPrinted);
  EXPECT_NEAR(t0[1], 0.2127576, kPrinted);
  EXPECT_NEAR(t0.back(), 12.412773, kPrinted);
  auto d = f.ReadPhysical(Find(f, "ASAM.M.SCALAR.SBYTE.IDENTICAL.DISCRETE"));
  EXPECT_THAT(std::vector<double>(d.begin(), d.begin() + 3), ElementsAre(0, 10, 20));
  EXPECT_EQ(d.back(), -26);
  auto t2 = f.ReadPhysical(Find(f, "time", 2));  // DG2: three DT blocks in a DL
  ASSERT_EQ(t2.size(), 12402u);
  EXPECT_NEAR(t2[0], 0.0132693, kPrinted);
  EXPECT_NEAR(t2.back(), 12.4142847, kPrinted);
  const std::size_t lin = Find(f, "ASAM.M.SCALAR.SBYTE.LINEAR_MUL_2");
  EXPECT_EQ(f.channels()[lin].conversion, "linear");
  EXPECT_EQ(f.channels()[lin].unit, "m/s");
  auto raw = f.ReadRaw(lin), phys = f.ReadPhysical(lin);
  for (std::size_t k = 0; k < raw.size(); ++k) ASSERT_EQ(phys[k], 2.0 * raw[k]) << k;
  const std::size_t vt = Find(f, "ASAM.M.SCALAR.UBYTE.TAB_VERB_DEFAULT_VALUE");
  EXPECT_EQ(f.channels()[vt].conversion, "value to text");
  EXPECT_FALSE(f.channels()[vt].attributes["text_table"].empty());
  EXPECT_EQ(f.ReadPhysical(vt), f.ReadRaw(vt));  // raw kept, table in attributes
  EXPECT_EQ(f.channels()[Find(f, "ASAM.M.SCALAR.UBYTE.FORM_X_PLUS_4")].conversion, "rational");
  ImportOptions o;
  o.resample = true;
  Record r = MdfFormat().open(p, o)->ReadAll();
  EXPECT_THAT(r.warnings,
              ::testing::Contains(HasSubstr("\"$CalibrationLog\" (group 6) is not numeric")));
  EXPECT_EQ(r.channel("ASAM.M.SCALAR.SBYTE.LINEAR_MUL_2").unit, "m/s");
}

TEST(MdfPeers, DzTransposedDeflateBatchCuts) {
  auto p0 = Mdf("test_batch_cut_0.mf4"), p1 = Mdf("test_batch_cut_1.mf4");
  REQUIRE_PEER(p0);
  struct Case {
    std::string path;
    std::size_t n;
    std::vector<double> t3, v3;
    double t_last, v_last;
  };
  const Case cases[] = {{p0, 12, {1.0, 1.0127576, 1.1127576}, {80, 90, 100}, 2.0, -76},
                        {p1, 32, {6.0, 6.0127576, 6.1127576}, {68, 78, 88}, 9.0, 112}};
  std::vector<double> concat_t, concat_v;
  for (const auto& c : cases) {
    mdf::File f = mdf::File::Open(c.path);
    auto t = f.ReadPhysical(Find(f, "time"));
    auto v = f.ReadPhysical(Find(f, "ASAM.M.SCALAR.SBYTE.IDENTICAL.DISCRETE"));
    ASSERT_EQ(t.size(), c.n);
    ASSERT_EQ(v.size(), c.n);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(t[k], c.t3[k], kPrinted) << c.path;
      EXPECT_EQ(v[k], c.v3[k]) << c.path;
    }
    EXPECT_DOUBLE_EQ(t.back(), c.t_last);
    EXPECT_EQ(v.back(), c.v_last);
    concat_t.insert(concat_t.end(), t.begin(), t.end());
    concat_v.insert(concat_v.end(), v.begin(), v.end());
  }
  EXPECT_EQ(concat_t.size(), 44u);  // asammdf's concatenation test: cut_0 then cut_1
  EXPECT_EQ(concat_v[12], 68);
}

std::vector<std::uint8_t> Bytes(const std::string& p) { return binary::ReadWholeFile(p); }

std::string Err(std::vector<std::uint8_t> b) {
  try {
    mdf::File f = mdf::File::FromBytes(std::move(b), "mem.mf4");
    for (std::size_t i = 0; i < f.channels().size(); ++i)
      if (f.channels()[i].numeric) f.ReadPhysical(i);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MdfCorrupt, ClearErrors) {
  auto p = Mdf("test_meas_4.10.mf4");
  REQUIRE_PEER(p);
  const auto good = Bytes(p);
  auto b = good;
  b[0] = 'X';
  EXPECT_THAT(
      Err(b),
      HasSubstr("mem.mf4: file identifier is \"XDF\", expected \"MDF     \" at byte offset 0"));
  b = good;
  b[28] = 0x99;
  b[29] = 0x09;
  EXPECT_THAT(Err(b), HasSubstr("MDF version number 2457"));
  b = good;
  b.resize(b.size() / 2);  // links point past the end
  EXPECT_THAT(Err(b), AnyOf(HasSubstr("points outside the file"), HasSubstr("exceeds the file")));
  b.resize(40);
  EXPECT_THAT(Err(b), HasSubstr("too short for an MDF identification block"));
  // First DG's next link pointing at itself: a loop, not a hang.
  b = good;
  std::uint64_t dg = binary::Load<std::uint64_t>(b.data() + 64 + 24, false);
  std::memcpy(b.data() + dg + 24, &dg, 8);
  EXPECT_THAT(Err(b), HasSubstr("data group list loops"));
  // Linear CC of the master turned into an algebraic (text formula) conversion.
  b = good;
  for (std::size_t at = 64; at + 4 < b.size(); ++at) {
    if (std::memcmp(b.data() + at, "##CC", 4) != 0) continue;
    const auto links = binary::Load<std::uint64_t>(b.data() + at + 16, false);
    const std::size_t data = at + 24 + 8 * links;
    if (b[data] == 1 && binary::Load<double>(b.data() + data + 32, false) == 1e-9) {
      b[data] = 3;
      break;
    }
  }
  EXPECT_THAT(Err(b),
              HasSubstr("channel \"t\" uses MDF4 conversion type 3 (algebraic (text formula))"));
}

TEST(MdfCorrupt, DamagedDeflateStream) {
  auto p = Mdf("test_batch_cut_0.mf4");
  REQUIRE_PEER(p);
  auto b = Bytes(p);
  for (std::size_t at = 64; at + 4 < b.size(); ++at)
    if (std::memcmp(b.data() + at, "##DZ", 4) == 0) {
      for (std::size_t k = 0; k < 16; ++k)
        b[at + 24 + 24 + 2 + k] ^= 0x5A;  // inside the zlib payload
      break;
    }
  EXPECT_THAT(Err(b), HasSubstr("##DZ block"));
}

TEST(MdfSniff, ByMagic) {
  auto f = MdfFormat();
  const std::uint8_t mdf[] = {'M', 'D', 'F', ' ', ' ', ' ', ' ', ' ', '4', '.', '1', '0'};
  const std::uint8_t tdms[] = {'T', 'D', 'S', 'm'};
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(mdf), ".dat"), 100);
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(tdms), ".mf4"), 5);
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(tdms), ".tdms"), 0);
}

}  // namespace
}  // namespace roughvib::io

extern "C" int MdfFuzzOneInput(const std::uint8_t* data, std::size_t size);

namespace roughvib::io {
namespace {

// Minimal MDF 4.10 writer: ID, HD, one DG / CG with a float64 time master and an int16 channel,
// data as given (a DT or a DZ block). Offsets are assigned in order of creation.
struct Mdf4Builder {
  std::vector<std::uint8_t> b = std::vector<std::uint8_t>(64, 0);
  Mdf4Builder() {
    std::memcpy(b.data(), "MDF     4.10    synth   ", 24);
    const std::uint16_t v = 410;
    std::memcpy(b.data() + 28, &v, 2);
  }
  std::uint64_t Block(const char* id, std::vector<std::uint64_t> links,
                      std::vector<std::uint8_t> data) {
    const std::uint64_t at = b.size();
    const std::uint64_t len = 24 + 8 * links.size() + data.size();
    const std::uint64_t nl = links.size();
    b.insert(b.end(), id, id + 4);
    b.insert(b.end(), 4, 0);
    b.insert(b.end(), reinterpret_cast<const std::uint8_t*>(&len),
             reinterpret_cast<const std::uint8_t*>(&len) + 8);
    b.insert(b.end(), reinterpret_cast<const std::uint8_t*>(&nl),
             reinterpret_cast<const std::uint8_t*>(&nl) + 8);
    for (auto l : links)
      b.insert(b.end(), reinterpret_cast<const std::uint8_t*>(&l),
               reinterpret_cast<const std::uint8_t*>(&l) + 8);
    b.insert(b.end(), data.begin(), data.end());
    while (b.size() % 8) b.push_back(0);
    return at;
  }
  void Patch(std::uint64_t at, std::uint64_t value) { std::memcpy(b.data() + at, &value, 8); }
  template <typename T>
  static void Put(std::vector<std::uint8_t>& d, std::size_t at, T v) {
    if (d.size() < at + sizeof(T)) d.resize(at + sizeof(T));
    std::memcpy(d.data() + at, &v, sizeof(T));
  }
  std::uint64_t Text(const std::string& s) {
    std::vector<std::uint8_t> d(s.begin(), s.end());
    d.push_back(0);
    return Block("##TX", {}, d);
  }
  std::uint64_t Channel(const std::string& name, std::uint8_t type, std::uint8_t sync,
                        std::uint8_t dtype, std::uint32_t byte_offset, std::uint32_t bits) {
    std::vector<std::uint8_t> d(72, 0);
    d[0] = type, d[1] = sync, d[2] = dtype;
    Put<std::uint32_t>(d, 4, byte_offset);
    Put<std::uint32_t>(d, 8, bits);
    return Block("##CN", {0, 0, Text(name), 0, 0, 0, 0, 0}, d);
  }
  // Records: f64 time at byte 0, i16 value at byte 8 (10 bytes). cg_flags bit 0 = VLSD.
  std::vector<std::uint8_t> Build(std::uint64_t data_block, std::uint64_t cycles,
                                  std::uint16_t cg_flags = 0) {
    std::uint64_t value = Channel("value", 0, 0, 2, 8, 16);
    std::uint64_t time = Channel("time", 2, 1, 4, 0, 64);
    Patch(time + 24, value);  // time.next = value
    std::vector<std::uint8_t> cgd(32, 0);
    Put<std::uint64_t>(cgd, 8, cycles);
    Put<std::uint16_t>(cgd, 16, cg_flags);
    Put<std::uint32_t>(cgd, 24, 10);
    std::uint64_t cg = Block("##CG", {0, time, 0, 0, 0, 0}, cgd);
    std::uint64_t dg = Block("##DG", {0, cg, data_block, 0}, std::vector<std::uint8_t>(8, 0));
    std::vector<std::uint8_t> hd(32, 0);
    auto hd_at = b.size();
    (void)hd_at;
    // HD must sit at 64: move everything written so far behind it.
    std::vector<std::uint8_t> rest(b.begin() + 64, b.end());
    b.resize(64);
    const std::uint64_t shift = 24 + 48 + 32;
    Block("##HD", {dg + shift, 0, 0, 0, 0, 0}, hd);
    const std::uint64_t base = b.size();
    b.insert(b.end(), rest.begin(), rest.end());
    // Relocate every link in the moved blocks by `shift`.
    for (std::uint64_t at = base; at + 24 <= b.size();) {
      std::uint64_t len, nl;
      std::memcpy(&len, b.data() + at + 8, 8);
      std::memcpy(&nl, b.data() + at + 16, 8);
      for (std::uint64_t i = 0; i < nl; ++i) {
        std::uint64_t l;
        std::memcpy(&l, b.data() + at + 24 + 8 * i, 8);
        if (l) Patch(at + 24 + 8 * i, l + shift);
      }
      at += (len + 7) / 8 * 8;
    }
    return b;
  }
  std::uint64_t Dt(std::size_t records) {
    std::vector<std::uint8_t> d;
    for (std::size_t k = 0; k < records; ++k) {
      Put<double>(d, d.size(), 0.5 * static_cast<double>(k));
      Put<std::int16_t>(d, d.size(), static_cast<std::int16_t>(-3 * static_cast<int>(k)));
    }
    return Block("##DT", {}, d);
  }
};

TEST(MdfSynthetic, BuilderRoundTripAndShortData) {
  Mdf4Builder m;
  auto bytes = m.Build(m.Dt(4), 6);  // 6 records declared, 4 present
  mdf::File f = mdf::File::FromBytes(bytes, "synth.mf4");
  EXPECT_EQ(f.groups().at(0).records, 4u);
  EXPECT_THAT(f.warnings().at(0), HasSubstr("declares 6 records but the data blocks hold 4"));
  EXPECT_THAT(f.ReadPhysical(Find(f, "value")), ElementsAre(0, -3, -6, -9));
  Record r = mdf::ReadRecordFromFile(f, {});
  EXPECT_DOUBLE_EQ(r.channel("value").dt_s, 0.5);  // uniform master
  EXPECT_EQ(r.attributes["groups"][0]["time_base_from"], "master channel time");
}

// Fuzz finding 1: a (VLSD-flagged) channel group with a master channel but no records indexed
// t[0] of an empty vector.
TEST(MdfFuzzRegressions, MasterWithoutRecords) {
  Mdf4Builder m;
  auto bytes = m.Build(m.Dt(0), 3, /*VLSD*/ 1);
  EXPECT_EQ(MdfFuzzOneInput(bytes.data(), bytes.size()), 0);
  EXPECT_THAT(Err(bytes), HasSubstr("no error"));  // parses; the group is simply empty
  EXPECT_THAT([&] { mdf::ReadRecordFromFile(mdf::File::FromBytes(bytes, "v.mf4"), {}); },
              ThrowsMessage<Error>(HasSubstr("no numeric channel")));
}

// Fuzz finding 2: a ##DZ block claiming 4 GiB from 16 compressed bytes allocated it first.
TEST(MdfFuzzRegressions, DzClaimBeyondDeflateRatio) {
  Mdf4Builder m;
  std::vector<std::uint8_t> dz(24 + 16, 0);
  dz[0] = 'D', dz[1] = 'T', dz[2] = 0;
  Mdf4Builder::Put<std::uint64_t>(dz, 8, std::uint64_t{4} << 30);
  Mdf4Builder::Put<std::uint64_t>(dz, 16, 16);
  auto bytes = m.Build(m.Block("##DZ", {}, dz), 3);
  EXPECT_EQ(MdfFuzzOneInput(bytes.data(), bytes.size()), 0);
  EXPECT_THAT(Err(bytes), HasSubstr("beyond deflate's 1032:1 limit"));
}

// A zlib stream holding `d` in one stored (uncompressed) deflate block (RFC 1950/1951), so the
// test needs no zlib of its own.
std::vector<std::uint8_t> ZlibStored(const std::vector<std::uint8_t>& d) {
  std::vector<std::uint8_t> z = {0x78, 0x01, 0x01};
  const auto n = static_cast<std::uint16_t>(d.size());
  const auto nn = static_cast<std::uint16_t>(~n);
  z.insert(z.end(), {static_cast<std::uint8_t>(n), static_cast<std::uint8_t>(n >> 8),
                     static_cast<std::uint8_t>(nn), static_cast<std::uint8_t>(nn >> 8)});
  z.insert(z.end(), d.begin(), d.end());
  std::uint32_t a = 1, b = 0;  // Adler-32, stored big-endian
  for (auto c : d) a = (a + c) % 65521, b = (b + a) % 65521;
  const std::uint32_t adler = (b << 16) | a;
  for (int k = 3; k >= 0; --k) z.push_back(static_cast<std::uint8_t>(adler >> (8 * k)));
  return z;
}

// Fuzz finding 3: a ##DZ transposition parameter of 4,177,526,793 columns on 288 bytes ran the
// column loop 4e9 times with no row to move (2 s in release on a 3.5 KB file). A parameter wider
// than the data transposes nothing: the records read as stored. (The old loop gave the same
// values, only late; scripts/fuzz.sh mdf's 10 s per-input limit is what catches a relapse.)
TEST(MdfFuzzRegressions, DzTranspositionWiderThanTheData) {
  Mdf4Builder plain;
  const std::uint64_t dt = plain.Dt(3);
  const std::vector<std::uint8_t> records(
      plain.b.begin() + static_cast<std::ptrdiff_t>(dt + 24),
      plain.b.begin() + static_cast<std::ptrdiff_t>(dt + 24 + 30));
  Mdf4Builder m;
  std::vector<std::uint8_t> dz(24, 0);
  dz[0] = 'D', dz[1] = 'T', dz[2] = 1;  // transposition + deflate
  Mdf4Builder::Put<std::uint32_t>(dz, 4, 0xFFFFFFFFu);
  Mdf4Builder::Put<std::uint64_t>(dz, 8, records.size());
  const auto z = ZlibStored(records);
  Mdf4Builder::Put<std::uint64_t>(dz, 16, z.size());
  dz.insert(dz.end(), z.begin(), z.end());
  auto bytes = m.Build(m.Block("##DZ", {}, dz), 3);
  EXPECT_EQ(MdfFuzzOneInput(bytes.data(), bytes.size()), 0);
  mdf::File f = mdf::File::FromBytes(bytes, "wide.mf4");
  EXPECT_THAT(f.ReadPhysical(Find(f, "value")), ElementsAre(0, -3, -6));
}

}  // namespace
}  // namespace roughvib::io

namespace roughvib::io {
namespace {

// Minimal MDF 3.30 writer (little-endian): one DG with the given channel groups, each a f64
// time master at byte 0 and a u16 value at byte 8 with a linear conversion 0.5 * raw + 1 [unit].
struct Mdf3Builder {
  std::vector<std::uint8_t> b = std::vector<std::uint8_t>(64, 0);
  std::string unit = "mm";  // of the value channels' conversion, at most 19 characters
  std::uint16_t cc_type = 0, cc_count = 2;  // the conversion: parametric linear, 2 parameters
  std::uint16_t value_bits = 16, value_dtype = 0,
                record_bytes = 10;  // u16 values after the f64 time
  Mdf3Builder() {
    std::memcpy(b.data(), "MDF     3.30    synth   ", 24);
    Put<std::uint16_t>(28, 330);
  }
  template <typename T>
  void Put(std::size_t at, T v) {
    std::memcpy(b.data() + at, &v, sizeof(T));
  }
  std::uint32_t Block(const char* id, std::uint16_t size) {
    const auto at = static_cast<std::uint32_t>(b.size());
    b.resize(b.size() + size, 0);
    std::memcpy(b.data() + at, id, 2);
    Put<std::uint16_t>(at + 2, size);
    return at;
  }
  std::uint32_t Channel(const char* name, std::uint16_t type, std::uint16_t bit, std::uint16_t bits,
                        std::uint16_t dtype, std::uint32_t next, bool conv) {
    std::uint32_t cc = 0;
    if (conv) {
      cc = Block("CC", 62);
      std::memcpy(b.data() + cc + 22, unit.data(), unit.size());
      Put<std::uint16_t>(cc + 42, cc_type);
      Put<std::uint16_t>(cc + 44, cc_count);
      Put<double>(cc + 46, 1.0);  // P1 offset
      Put<double>(cc + 54, 0.5);  // P2 factor
    }
    std::uint32_t cn = Block("CN", 228);
    Put<std::uint32_t>(cn + 4, next);
    Put<std::uint32_t>(cn + 8, cc);
    Put<std::uint16_t>(cn + 24, type);
    std::memcpy(b.data() + cn + 26, name, std::strlen(name));
    Put<std::uint16_t>(cn + 186, bit);
    Put<std::uint16_t>(cn + 188, bits);
    Put<std::uint16_t>(cn + 190, dtype);
    return cn;
  }
  // groups: {record id, records}; data: raw bytes of the DG data section.
  std::vector<std::uint8_t> Build(
      std::uint16_t n_ids, const std::vector<std::pair<std::uint16_t, std::uint32_t>>& groups,
      const std::vector<std::uint8_t>& data) {
    std::uint32_t hd = Block("HD", 164);
    (void)hd;
    std::uint32_t next_cg = 0;
    for (auto it = groups.rbegin(); it != groups.rend(); ++it) {
      std::string vname(1, 'v');
      vname.append(std::to_string(it->first));
      std::uint32_t v = Channel(vname.c_str(), 0, 64, value_bits, value_dtype, 0, true);
      std::uint32_t t = Channel("t", 1, 0, 64, 3, v, false);
      std::uint32_t cg = Block("CG", 30);
      Put<std::uint32_t>(cg + 4, next_cg);
      Put<std::uint32_t>(cg + 8, t);
      Put<std::uint16_t>(cg + 16, it->first);
      Put<std::uint16_t>(cg + 18, 2);
      Put<std::uint16_t>(cg + 20, record_bytes);
      Put<std::uint32_t>(cg + 22, it->second);
      next_cg = cg;
    }
    std::uint32_t dg = Block("DG", 28);
    Put<std::uint32_t>(dg + 8, next_cg);
    Put<std::uint16_t>(dg + 20, static_cast<std::uint16_t>(groups.size()));
    Put<std::uint16_t>(dg + 22, n_ids);
    Put<std::uint32_t>(64 + 4, dg);
    Put<std::uint16_t>(64 + 16, 1);
    const auto at = static_cast<std::uint32_t>(b.size());
    b.insert(b.end(), data.begin(), data.end());
    Put<std::uint32_t>(dg + 16, at);
    return b;
  }
};

void Record3(std::vector<std::uint8_t>& d, int id_before, int id_after, double t, std::uint16_t v) {
  if (id_before >= 0) d.push_back(static_cast<std::uint8_t>(id_before));
  const auto at = d.size();
  d.resize(at + 10);
  std::memcpy(d.data() + at, &t, 8);
  std::memcpy(d.data() + at + 8, &v, 2);
  if (id_after >= 0) d.push_back(static_cast<std::uint8_t>(id_after));
}

TEST(MdfSynthetic, Mdf3RecordIdsBeforeAndAfter) {
  std::vector<std::uint8_t> d;
  for (int k = 0; k < 4; ++k) Record3(d, 7, 7, 0.25 * k, static_cast<std::uint16_t>(10 * k));
  Mdf3Builder m;
  auto bytes = m.Build(2, {{7, 4}}, d);
  mdf::File f = mdf::File::FromBytes(bytes, "ids.mdf");
  EXPECT_EQ(f.version(), 330);
  EXPECT_THAT(f.ReadPhysical(Find(f, "t")), ElementsAre(0, 0.25, 0.5, 0.75));
  EXPECT_THAT(f.ReadPhysical(Find(f, "v7")), ElementsAre(1, 6, 11, 16));  // 0.5 * raw + 1
  Record r = mdf::ReadRecordFromFile(f, {});
  const auto& c = r.channel("v7");
  EXPECT_EQ(c.unit, "m");
  EXPECT_EQ(c.original_unit, "mm");
  EXPECT_DOUBLE_EQ(c.samples[1], 6e-3);
  EXPECT_DOUBLE_EQ(c.dt_s, 0.25);
}

// Fuzz finding 3 (issue 17's 10-minute run, an MDF 3.20 mutant): a table conversion declaring
// 0 entries was read at p[0] (UBSan: reference binding to a null pointer).
TEST(MdfFuzzRegressions, Mdf3TableConversionWithoutEntries) {
  std::vector<std::uint8_t> d;
  for (int k = 0; k < 3; ++k) Record3(d, -1, -1, 0.25 * k, static_cast<std::uint16_t>(2 * k));
  Mdf3Builder m;
  m.cc_type = 1, m.cc_count = 0;  // table with interpolation, no (key, value) pair
  auto bytes = m.Build(0, {{0, 3}}, d);
  EXPECT_EQ(MdfFuzzOneInput(bytes.data(), bytes.size()), 0);
  mdf::File f = mdf::File::FromBytes(bytes, "cc.mdf");
  EXPECT_THAT([&] { (void)f.ReadPhysical(Find(f, "v0")); },
              ThrowsMessage<Error>(
                  HasSubstr("channel \"v0\": its conversion holds 0 parameter(s), needs 2")));
}

// Fuzz finding: a NaN sample through a one-entry table (key 1, value 0.5) passed both end tests
// and read the table past its end. NaN stays NaN; other samples take the one value. (The read past
// the end shows only under AddressSanitizer, as in scripts/fuzz.sh mdf; here the values.)
TEST(MdfFuzzRegressions, Mdf3NanThroughAOneEntryTable) {
  std::vector<std::uint8_t> d;
  for (float v : {std::numeric_limits<float>::quiet_NaN(), 3.0f, -2.0f}) {
    const double t = 0.25 * static_cast<double>(d.size() / 12);
    const auto at = d.size();
    d.resize(at + 12);
    std::memcpy(d.data() + at, &t, 8);
    std::memcpy(d.data() + at + 8, &v, 4);
  }
  Mdf3Builder m;
  m.cc_type = 1, m.cc_count = 1;  // table with interpolation, one (key, value) pair
  m.value_bits = 32, m.value_dtype = 2, m.record_bytes = 12;  // IEEE float32
  auto bytes = m.Build(0, {{0, 3}}, d);
  EXPECT_EQ(MdfFuzzOneInput(bytes.data(), bytes.size()), 0);
  const mdf::File f = mdf::File::FromBytes(bytes, "nan.mdf");
  const auto v = f.ReadPhysical(Find(f, "v0"));
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(std::isnan(v[0]));
  EXPECT_EQ(v[1], 0.5);
  EXPECT_EQ(v[2], 0.5);
}

// "in/s" was known to the text importers only before every importer shared one unit table.
TEST(MdfSynthetic, UnitFormerlyKnownToTextImportersOnly) {
  std::vector<std::uint8_t> d;
  for (int k = 0; k < 3; ++k) Record3(d, -1, -1, 0.25 * k, static_cast<std::uint16_t>(2 * k));
  Mdf3Builder m;
  m.unit = "in/s";
  Record r = mdf::ReadRecordFromFile(mdf::File::FromBytes(m.Build(0, {{0, 3}}, d), "ips.mdf"), {});
  const Channel& c = r.channel("v0");
  EXPECT_EQ(c.unit, "m/s");
  EXPECT_EQ(c.original_unit, "in/s");
  EXPECT_DOUBLE_EQ(c.samples[2], (0.5 * 4 + 1) * 0.0254);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(MdfSynthetic, Mdf3UnsortedTwoGroups) {
  std::vector<std::uint8_t> d;
  // Interleaved records of group ids 1 and 2.
  for (int k = 0; k < 3; ++k) {
    Record3(d, 1, -1, 0.1 * k, static_cast<std::uint16_t>(k));
    Record3(d, 2, -1, 0.2 * k, static_cast<std::uint16_t>(100 + k));
  }
  Mdf3Builder m;
  auto bytes = m.Build(1, {{1, 3}, {2, 3}}, d);
  mdf::File f = mdf::File::FromBytes(bytes, "unsorted.mdf");
  ASSERT_EQ(f.groups().size(), 2u);
  EXPECT_THAT(f.ReadRaw(Find(f, "v1")), ElementsAre(0, 1, 2));
  EXPECT_THAT(f.ReadRaw(Find(f, "v2")), ElementsAre(100, 101, 102));
  EXPECT_THAT(f.ReadPhysical(Find(f, "t", 1)), ElementsAre(0, 0.2, 0.4));
  // An unknown record id is an error naming the offset.
  d[11] = 9;
  Mdf3Builder m2;
  auto bad = m2.Build(1, {{1, 3}, {2, 3}}, d);
  EXPECT_THAT(Err(bad), HasSubstr("record id 9 matches no channel group"));
}

}  // namespace
}  // namespace roughvib::io
