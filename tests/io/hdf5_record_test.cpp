// Native HDF5 record: round trip of every reader's output (bit-identical samples), metadata,
// validation against the compiled-in layout.
#include <sys/resource.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/format.h"
#include "io/formats/readers.h"
#include "io/hdf5_record.h"
#include "io/hdf5_tree.h"
#include "io/import.h"
#include "io/internal/hdf5_precheck.h"
#include "io/internal/hdf5_util.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;
using test::Peer;

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void ExpectRoundTrip(const Record& r, const std::string& out) {
  WriteHdf5Record(r, out);
  EXPECT_TRUE(ValidateHdf5Record(out, RecordLayout()).empty());
  const Record b = ReadHdf5Record(out);
  ASSERT_EQ(b.channels.size(), r.channels.size());
  for (std::size_t k = 0; k < r.channels.size(); ++k) {
    const Channel &x = r.channels[k], &y = b.channels[k];
    EXPECT_EQ(y.name, x.name);
    EXPECT_EQ(y.unit, x.unit);
    EXPECT_EQ(y.original_unit, x.original_unit);
    EXPECT_EQ(y.si_scale, x.si_scale);
    EXPECT_EQ(y.t0_s, x.t0_s);
    EXPECT_EQ(y.dt_s, x.dt_s);
    EXPECT_EQ(y.attributes, x.attributes);
    EXPECT_TRUE(SameBits(y.samples, x.samples)) << x.name;
  }
  EXPECT_EQ(b.attributes, r.attributes);
  EXPECT_EQ(b.warnings, r.warnings);
  EXPECT_EQ(b.source_file, r.source_file);
  EXPECT_EQ(b.source_format, r.source_format);
}

TEST(Hdf5Record, RoundTripEveryPeerTextFile) {
  const std::vector<std::string> files = {"ladisk-lvm_read/short.lvm",
                                          "ladisk-lvm_read/with_empty_fields.lvm",
                                          "ladisk-lvm_read/multi_time_column.lvm",
                                          "ladisk-lvm_read/long_single_header_multi_ch.lvm",
                                          "ladisk-pyuff/Sample_UFF58b_bin.uff",
                                          "ladisk-pyuff/binary8byte.uff",
                                          "ladisk-pyuff/non_ascii_header.uff",
                                          "ladisk-pyuff/dataset_milestone_in_header.uff"};
  REQUIRE_PEER(Peer(files[0]));
  test::TempDir d;
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    ExpectRoundTrip(ReadRecord(Peer(f)), d.Path("r.h5"));
  }
}

TEST(Hdf5Record, MetadataAndSpecialValuesSurvive) {
  Record r;
  r.source_file = "rig/run 7.csv";
  r.source_format = "csv";
  r.operating_point = {0.45, 16.0, 3600.0, "", std::nullopt};
  r.surface = "SP400";
  r.slider = {4e-5, 1e-2, 2e-3};
  r.gauge = {"ADE 3046", 50e-6, 1e-6, 40e3, 2e5};
  r.attributes = {{"operator", "JS"}, {"nested", {{"a", 1}}}};
  r.warnings = {"a warning"};
  Channel c;
  c.name = "Dev0/Ai0 \u00b0";  // '/' and non-ASCII in a channel name
  c.unit = "m";
  c.original_unit = "um";
  c.si_scale = 1e-6;
  c.dt_s = 1.0 / 3.0e4;
  c.t0_s = -0.125;
  c.samples = {0.0, -0.0, 5e-324, 1.7976931348623157e308, -1e-300, 0.1};
  r.channels.push_back(c);
  test::TempDir d;
  ExpectRoundTrip(r, d.Path("m.h5"));
  const Record b = ReadHdf5Record(d.Path("m.h5"));
  EXPECT_EQ(b.operating_point.load_N, 0.45);
  EXPECT_EQ(b.operating_point.spindle_rpm, 3600.0);
  EXPECT_EQ(b.surface, "SP400");
  EXPECT_EQ(b.slider.mass_kg, 4e-5);
  EXPECT_EQ(b.gauge.model, "ADE 3046");
  EXPECT_EQ(b.gauge.bandwidth_Hz, 40e3);
  EXPECT_EQ(std::signbit(b.channels[0].samples[1]), true);  // -0.0 kept
  EXPECT_EQ(DetectFormat(d.Path("m.h5")), "hdf5");
  EXPECT_EQ(ReadRecord(d.Path("m.h5")).surface, "SP400");
}

TEST(Hdf5Record, ImportCsvThenReadBackBitIdentical) {
  test::TempDir d;
  const std::string in =
      d.File("r.csv", "time_s,gap [um]\n0,0.1\n1e-5,0.30000000000000004\n2e-5,-7.25\n");
  const Record direct = ReadRecord(in);
  ImportToHdf5(in, d.Path("r.h5"), {});
  const Record back = ReadRecord(d.Path("r.h5"));
  EXPECT_TRUE(SameBits(back.channels[0].samples, direct.channels[0].samples));
}

// A record of one channel of three samples.
Record OneChannel(const std::string& name, double dt_s) {
  Record r;
  Channel c;
  c.name = name;
  c.dt_s = dt_s;
  c.samples = {1, 2, 3};
  r.channels.push_back(c);
  return r;
}

// The bytes of the file at `path`.
std::string Bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(Hdf5Record, ReadErrorsNameTheFile) {
  test::TempDir d;
  ExpectError([&] { ReadHdf5Record(d.File("t.h5", "not hdf5")); }, "t.h5: not an HDF5 file");
  WriteHdf5Record(OneChannel("x", 1), d.Path("ok.h5"));
  // Truncated file: HDF5 cannot open it, or the data read fails; either way named.
  const std::string bytes = Bytes(d.Path("ok.h5"));
  const std::string cut = d.File("cut.h5", bytes.substr(0, bytes.size() / 2));
  ExpectError([&] { ReadHdf5Record(cut); }, "cut.h5: ");
  EXPECT_FALSE(ValidateHdf5Record(cut, RecordLayout()).empty());
}

// Issue 17: libhdf5 1.10 dies with SIGSEGV on a string whose global heap reference names an
// object its collection does not hold (H5HG_read does not check the index); the pre-check
// refuses it with the byte offset, and does not take other bytes for references.
TEST(Hdf5Record, GlobalHeapReferenceToAMissingObjectIsRefused) {
  test::TempDir d;
  Record r = OneChannel("gap", 1e-5);
  r.surface = "SP400";  // variable-length string attributes: one global heap collection
  r.gauge = {"ADE 3046", 50e-6, 1e-6, 40e3, 2e5};
  WriteHdf5Record(r, d.Path("ok.h5"));
  const std::string bytes = Bytes(d.Path("ok.h5"));
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  EXPECT_TRUE(internal::ScanHdf5GlobalHeaps(u, bytes.size(), "ok.h5").empty());
  EXPECT_NO_THROW(internal::CheckHdf5BeforeReading(d.Path("ok.h5")));
  // The collection, and the reference to the object holding "SP400" (length 5, then the
  // collection's 8-byte address, then the 4-byte index), found as the spec lays them out.
  const std::size_t gcol = bytes.find(std::string("GCOL\x01\0\0\0", 8));
  ASSERT_NE(gcol, std::string::npos);
  std::string ref("\x05\0\0\0", 4);
  for (int i = 0; i < 8; ++i) ref.push_back(static_cast<char>((gcol >> (8 * i)) & 0xff));
  const std::size_t at = bytes.find(ref);
  ASSERT_NE(at, std::string::npos);
  std::string bad = bytes;
  bad[at + 12 + 1] = static_cast<char>(106);  // index n -> n + 106 * 256, as in the mutant
  const auto suspects = internal::ScanHdf5GlobalHeaps(
      reinterpret_cast<const unsigned char*>(bad.data()), bad.size(), "bad.h5");
  ASSERT_EQ(suspects.size(), 1u);
  EXPECT_EQ(suspects[0].offset, at);
  const std::string path = d.File("bad.h5", bad);
  // Not inside any dataset's raw data: a damaged reference, refused before a string is read.
  ExpectError([&] { internal::CheckHdf5BeforeReading(path); },
              "bad.h5: damaged HDF5 file: global heap reference at byte " + std::to_string(at) +
                  ": object [0-9]+ of the collection at byte " + std::to_string(gcol) +
                  ", which holds no such object");
  ExpectError([&] { ReadHdf5Record(path); }, "bad.h5: damaged HDF5 file: global heap reference");
  // The same address after a length no object has (an object header's small field followed
  // by zero padding looks like this) is not even a suspect.
  std::string lookalike = bytes;
  std::string fake("\x00\x01\0\0", 4);
  fake += ref.substr(4);
  fake += std::string("\x00\x10\x00\x10", 4);
  lookalike += fake;
  EXPECT_TRUE(
      internal::ScanHdf5GlobalHeaps(reinterpret_cast<const unsigned char*>(lookalike.data()),
                                    lookalike.size(), "lookalike.h5")
          .empty());
}

TEST(Hdf5Record, ValidateReportsLayoutViolations) {
  test::TempDir d;
  Record r;
  Channel c;
  c.name = "x";
  c.dt_s = 1;
  c.samples = {1, 2, 3};
  r.channels.push_back(c);
  WriteHdf5Record(r, d.Path("ok.h5"));
  EXPECT_TRUE(ValidateHdf5Record(d.Path("ok.h5"), RecordLayout()).empty());
  nlohmann::json strict = RecordLayout();
  strict["objects"][0]["attributes"]["extra"] = {{"type", "string"}, {"required", true}};
  const auto p = ValidateHdf5Record(d.Path("ok.h5"), strict);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_THAT(p[0], ::testing::HasSubstr("ok.h5: /: attribute extra missing"));
}

}  // namespace
}  // namespace roughvib::io

namespace roughvib::io {
namespace {

// Issue 17: libhdf5 read an attribute message whose dataspace size was damaged (0xfffe, beyond
// its 72-byte message) past its buffer: SIGSEGV under AddressSanitizer, and in release wherever
// the read reaches unmapped memory. The library now reads a file's structure first in a child
// process (roughvib-hdf5-probe); a crash or hang there is an error naming the file. Stand-in
// probes make both happen on demand; the real one passes a sound record.
TEST(Hdf5Probe, ACrashOrAHangOfTheLibraryIsAnErrorNamingTheFile) {
  test::TempDir d;
  const std::string rec = d.Path("sound.h5");
  Record r;
  Channel c;
  c.name = "x";
  c.unit = "m";
  c.original_unit = "m";
  c.dt_s = 1e-3;
  c.samples = {1e-6, 2e-6, 3e-6};
  r.channels.push_back(c);
  WriteHdf5Record(r, rec, {});
  auto script = [&](const std::string& name, const std::string& body) {
    const std::string p = d.File(name, "#!/bin/sh\n" + body + "\n");
    std::filesystem::permissions(p, std::filesystem::perms::owner_all);
    return p;
  };
  test::ExpectError(
      [&] { internal::ProbeHdf5Structure(rec, script("segv.sh", "kill -SEGV $$"), 10); },
      "sound\\.h5: the HDF5 library crashed \\(signal 11\\) reading this file's structure: the "
      "file is damaged");
  test::ExpectError(
      [&] { internal::ProbeHdf5Structure(rec, script("asan.sh", "exit 1"), 10); },
      "sound\\.h5: the HDF5 library failed \\(probe exit status 1\\)");  // a sanitizer's report
                                                                         // ends so
  test::ExpectError(
      [&] { internal::ProbeHdf5Structure(rec, script("hang.sh", "exec sleep 30"), 0.3); },
      "sound\\.h5: the HDF5 library did not finish reading this file's structure within 0\\.3 s");
  // The library's own error (exit 3) is left to the reader, which names it; exit 0 passes.
  EXPECT_NO_THROW(internal::ProbeHdf5Structure(rec, script("err.sh", "exit 3"), 10));
  // The real probe, beside this test binary in bin/, reads the record through.
  const auto probe =
      std::filesystem::read_symlink("/proc/self/exe").parent_path() / "roughvib-hdf5-probe";
  ASSERT_TRUE(std::filesystem::exists(probe)) << probe;
  EXPECT_NO_THROW(internal::ProbeHdf5Structure(rec, probe.string(), 10));
  EXPECT_EQ(ReadHdf5Record(rec).channels.at(0).samples, c.samples);
}

// Issue 34: a failed write (here the file-size limit, as a full disk fails it) made libhdf5's
// H5Fclose fail, which left a freed file in its identifier table: SIGSEGV at exit, or at the
// next call that walks the table. Now every failure is an Error naming the file and the cause,
// and the library stays usable in the same process (this test's own exit runs H5_term_library:
// a dangling file would crash the test binary there).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead
    getrlimit(RLIMIT_FSIZE, &old_);
    rlimit l = old_;
    l.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit old_{};
  void (*old_handler_)(int) = SIG_DFL;
};

Record NoiseRecord(std::size_t n) {  // noise: deflate cannot shrink it below the limits below
  Record r;
  r.source_file = "noise";
  r.source_format = "test";
  Channel c;
  c.name = "gap";
  c.unit = "m";
  c.original_unit = "m";
  c.dt_s = 1e-5;
  std::mt19937_64 g(1);
  std::normal_distribution<double> d;
  for (std::size_t k = 0; k < n; ++k) c.samples.push_back(d(g));
  r.channels.push_back(std::move(c));
  return r;
}

TEST(Hdf5Write, FailedWritesAreErrorsAndLeaveTheLibrarySound) {
  test::TempDir dir;
  const std::string rec = dir.Path("rec.h5"), tree = dir.Path("tree.h5");
  const Record big = NoiseRecord(1 << 18);  // 2 MiB of doubles
  {
    FileSizeLimit limit(256 << 10);
    for (int attempt = 0; attempt < 2; ++attempt) {  // twice: the first left nothing behind
      ExpectError([&] { WriteHdf5Record(big, rec); },
                  "^" + rec +
                      ": cannot write: File too large \\(the file size limit, ulimit -f, "
                      "was reached\\) \\(a write at byte offset [0-9]+\\); the original file is "
                      "untouched$");
      ExpectError(
          [&] {
            Hdf5Tree t(tree);
            t.Doubles("/x", big.channels[0].samples, "m");
            t.Close();
          },
          "^" + tree + ": cannot write: File too large .*a write at byte offset");
    }
  }
  {
    // A file whose only write is the metadata flushed by the close: the failure is met inside
    // H5Fclose itself, which is where libhdf5 could not recover.
    FileSizeLimit limit(1024);
    ExpectError(
        [&] {
          Hdf5Tree t(tree);
          t.Attr("/", "long", std::string(4096, 'a'));
          t.Close();
        },
        "^" + tree + ": cannot write: File too large");
  }
  EXPECT_FALSE(std::filesystem::exists(rec));
  EXPECT_EQ(dir.Count(), 1u);  // tree.h5 (written in place), no temporary of rec.h5
  // The same process writes and reads sound files afterwards.
  const Record small = NoiseRecord(1000);
  ExpectRoundTrip(small, rec);
}

TEST(Hdf5Write, TreeFilesAreOrdinaryHdf5) {
  // Written through roughvib's own file driver; read back by the library's default one.
  test::TempDir dir;
  const std::string p = dir.Path("t.h5");
  {
    Hdf5Tree t(p);
    t.Group("/g");
    t.Attr("/g", "note", "written");
    t.Doubles("/g/x", std::vector<double>(10000, 2.5), "m");
    t.Close();
  }
  {
    Hdf5Tree t(p, Hdf5Tree::Mode::kAppend);  // read-write through the driver
    t.ScalarDouble("/g/y", 7.0, "s");
    t.Close();
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  std::vector<double> x(10000);
  const hid_t d = H5Dopen2(f, "/g/x", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()), 0);
  EXPECT_EQ(x.front(), 2.5);
  EXPECT_EQ(x.back(), 2.5);
  double y = 0;
  const hid_t s = H5Dopen2(f, "/g/y", H5P_DEFAULT);
  ASSERT_GE(s, 0);
  EXPECT_GE(H5Dread(s, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &y), 0);
  EXPECT_EQ(y, 7.0);
  EXPECT_EQ(internal::AttrString(H5Gopen2(f, "/g", H5P_DEFAULT), "note").value_or(""), "written");
  H5Dclose(s);
  H5Dclose(d);
  H5Fclose(f);
}

}  // namespace
}  // namespace roughvib::io
