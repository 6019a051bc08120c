// MAT importer: scipy, matio and vibration-toolbox files to the values their tests assert
// (through the record where the variable is a signal, through ReadMatVariables otherwise), and
// the corrupt files to clear errors instead of libmatio's silent garbage.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <matio.h>
#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "io/formats/mat.h"
#include "io/formats/readers.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::string Peer(const std::string& rel) {
  return std::string(ROUGHVIB_SHARED_DIR) + "/data/peers/" + rel;
}
std::string Sci(const std::string& f) { return Peer("scipy-scipy/" + f); }

Record Read(const std::string& path, std::optional<double> rate = 1.0) {
  ImportOptions o;
  o.rate_Hz = rate;
  return MatFormat().open(path, o)->ReadAll();
}
json Vars(const std::string& path, std::vector<std::string>* w = nullptr) {
  return mat::ReadMatVariables(path, w);
}
std::vector<double> Re(const json& v) { return v.at("re").get<std::vector<double>>(); }

std::vector<double> Theta() {
  std::vector<double> t;
  for (int k = 0; k < 9; ++k) t.push_back(M_PI / 4 * k);
  return t;
}
// A = [[1,2,3,4,5],[2,0,0,0,0],[3,0,0,0,0]], column-major.
const std::vector<double> kA = {1, 2, 3, 2, 0, 0, 3, 0, 0, 4, 0, 0, 5, 0, 0};

void ExpectNear(const std::vector<double>& got, const std::vector<double>& want, double tol,
                const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k)
    EXPECT_NEAR(got[k], want[k], tol) << what << " [" << k << "]";
}

TEST(MatPeers, TestDoubleAllVersions) {
  const std::pair<const char*, const char*> files[] = {
      {"testdouble_4.2c_SOL2.mat", "4"},    {"testdouble_6.1_SOL2.mat", "5"},
      {"testdouble_6.5.1_GLNX86.mat", "5"}, {"testdouble_7.1_GLNX86.mat", "5"},
      {"testdouble_7.4_GLNX86.mat", "5"},   {"testhdf5_7.4_GLNX86.mat", "7.3"}};
  for (auto [f, ver] : files) {
    auto p = Sci(f);
    REQUIRE_PEER(p);
    Record r = Read(p);
    ASSERT_EQ(r.channels.size(), 1u) << f;
    EXPECT_EQ(r.channels[0].name, "testdouble");
    ExpectNear(r.channels[0].samples, Theta(), 1e-15, f);
    EXPECT_EQ(r.attributes["mat_version"], ver) << f;
    EXPECT_EQ(r.source_format, "mat");
  }
}

TEST(MatPeers, MatrixColumnsAreChannelsIncludingUint8StorageAndSparse) {
  for (const char* f : {"testmatrix_4.2c_SOL2.mat", "testmatrix_6.1_SOL2.mat",
                        "testmatrix_7.4_GLNX86.mat", "testsparse_7.4_GLNX86.mat"}) {
    auto p = Sci(f);
    REQUIRE_PEER(p);
    auto v = Vars(p);
    const std::string name = std::string(f).starts_with("testsparse") ? "testsparse" : "testmatrix";
    EXPECT_THAT(v[name]["dims"].get<std::vector<int>>(), ElementsAre(3, 5)) << f;
    EXPECT_EQ(Re(v[name]), kA) << f;
    Record r = Read(p);
    ASSERT_EQ(r.channels.size(), 5u) << f;
    EXPECT_EQ(r.channels[0].name, name + "(:,1)");
    EXPECT_THAT(r.channels[0].samples, ElementsAre(1, 2, 3));
    EXPECT_THAT(r.channels[4].samples, ElementsAre(5, 0, 0));
  }
}

TEST(MatPeers, ComplexGivesReAndIm) {
  for (const char* f : {"testcomplex_4.2c_SOL2.mat", "testcomplex_6.5.1_GLNX86.mat",
                        "testcomplex_7.4_GLNX86.mat"}) {
    auto p = Sci(f);
    REQUIRE_PEER(p);
    Record r = Read(p);
    std::vector<double> c, s;
    for (double t : Theta()) c.push_back(std::cos(t)), s.push_back(std::sin(t));
    ExpectNear(r.channel("testcomplex.re").samples, c, 1e-15, f);
    ExpectNear(r.channel("testcomplex.im").samples, s, 1e-15, f);
  }
}

TEST(MatPeers, MultiAndVariableNames) {
  for (const char* f : {"testmulti_4.2c_SOL2.mat", "testmulti_7.4_GLNX86.mat"}) {
    auto p = Sci(f);
    REQUIRE_PEER(p);
    auto v = Vars(p);
    std::vector<std::string> keys;
    for (auto& [k, _] : v.items()) keys.push_back(k);
    EXPECT_THAT(keys, ElementsAre("a", "theta")) << f;
    ExpectNear(Re(v["theta"]), Theta(), 1e-15, f);
    EXPECT_EQ(Re(v["a"]), kA) << f;
  }
}

TEST(MatPeers, ScalarsAndStringsAreAttributes) {
  auto p = Sci("testminus_4.2c_SOL2.mat");
  REQUIRE_PEER(p);
  EXPECT_EQ(Vars(p)["testminus"], -1.0);
  EXPECT_EQ(Vars(Sci("testminus_7.4_GLNX86.mat"))["testminus"], -1.0);
  // A file with nothing to make a channel of is an error, not an empty record.
  EXPECT_THAT([&] { Read(p); },
              ThrowsMessage<Error>(HasSubstr("no numeric variable with 2 or more elements")));
  EXPECT_EQ(Vars(Sci("testonechar_4.2c_SOL2.mat"))["testonechar"], "r");
  const std::string nine = "\"Do nine men interpret?\" \"Nine men,\" I nod.";
  EXPECT_EQ(Vars(Sci("teststring_4.2c_SOL2.mat"))["teststring"], nine);
  EXPECT_EQ(Vars(Sci("teststring_7.4_GLNX86.mat"))["teststring"], nine);
  EXPECT_EQ(Vars(Sci("teststringarray_7.4_GLNX86.mat"))["teststringarray"],
            json({"one  ", "two  ", "three"}));
  std::ifstream jf(Sci("japanese_utf8.txt"), std::ios::binary);
  std::stringstream ss;
  ss << jf.rdbuf();
  EXPECT_EQ(Vars(Sci("testunicode_7.4_GLNX86.mat"))["testunicode"], ss.str());
  EXPECT_EQ(Vars(Sci("broken_utf8.mat"))["bad_string"], "\xEF\xBF\xBD am broken");
  EXPECT_EQ(Vars(Sci("single_empty_string.mat"))["a"], "");
  EXPECT_EQ(Vars(Sci("one_by_zero_char.mat"))["var"], "");
  // scipy accepts an miUTF8 name (test_miutf8_for_miint8_compromise); libmatio returns garbage
  // for it, so we refuse clearly.
  EXPECT_THAT([&] { Vars(Sci("miutf8_array_name.mat")); },
              ThrowsMessage<Error>(HasSubstr("name stored as miUTF8")));
  EXPECT_EQ(Vars(Sci("test_empty_struct.mat"))["a"], json::object());
}

TEST(MatPeers, ThreeDimensionalArray) {
  for (const char* f : {"test3dmatrix_6.5.1_GLNX86.mat", "test3dmatrix_7.4_GLNX86.mat"}) {
    auto p = Sci(f);
    REQUIRE_PEER(p);
    Record r = Read(p);
    ASSERT_EQ(r.channels.size(), 12u) << f;  // 2 samples x (3 x 4) channels
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) {
        const auto& c = r.channel("test3dmatrix(:," + std::to_string(j + 1) + "," +
                                  std::to_string(k + 1) + ")");
        for (int i = 0; i < 2; ++i) EXPECT_EQ(c.samples[i], 1 + i + 2 * j + 6 * k) << f;
      }
  }
}

TEST(MatPeers, StructsFlattened) {
  for (const char* f : {"teststruct_6.1_SOL2.mat", "teststruct_7.4_GLNX86.mat"}) {
    auto p = Sci(f);
    REQUIRE_PEER(p);
    auto v = Vars(p);
    EXPECT_EQ(v["teststruct.stringfield"], "Rats live on no evil star.") << f;
    const std::vector<double> d = {std::sqrt(2.0), std::exp(1.0), M_PI};
    ExpectNear(Re(v["teststruct.doublefield"]), d, 1e-15, f);
    ExpectNear(Re(v["teststruct.complexfield"]), d, 1e-15, f);
    ExpectNear(v["teststruct.complexfield"]["im"].get<std::vector<double>>(), d, 1e-15, f);
  }
  auto n = Vars(Sci("teststructnest_7.4_GLNX86.mat"));
  EXPECT_EQ(n["teststructnest.one"], 1.0);
  EXPECT_EQ(n["teststructnest.two.three"], "number 3");
  auto a = Vars(Sci("teststructarr_7.4_GLNX86.mat"));
  EXPECT_EQ(a["teststructarr(1).one"], 1.0);
  EXPECT_EQ(a["teststructarr(1).two"], 2.0);
  EXPECT_EQ(a["teststructarr(2).one"], "number 1");
  EXPECT_EQ(a["teststructarr(2).two"], "number 2");
}

TEST(MatPeers, CellsFlattened) {
  auto p = Sci("testcell_7.4_GLNX86.mat");
  REQUIRE_PEER(p);
  auto c = Vars(p);
  EXPECT_EQ(c["testcell{1}"], "This cell contains this string and 3 arrays of increasing length");
  EXPECT_EQ(c["testcell{2}"], 1.0);
  EXPECT_THAT(Re(c["testcell{3}"]), ElementsAre(1, 2));
  EXPECT_THAT(Re(c["testcell{4}"]), ElementsAre(1, 2, 3));
  auto n = Vars(Sci("testcellnest_7.4_GLNX86.mat"));
  EXPECT_EQ(n["testcellnest{1}"], 1.0);
  EXPECT_EQ(n["testcellnest{2}{1}"], 2.0);
  EXPECT_EQ(n["testcellnest{2}{2}"], 3.0);
  EXPECT_EQ(n["testcellnest{2}{3}{1}"], 4.0);
  EXPECT_EQ(n["testcellnest{2}{3}{2}"], 5.0);
  auto e = Vars(Sci("testemptycell_7.4_GLNX86.mat"));
  EXPECT_EQ(e["testemptycell{1}"], 1.0);
  EXPECT_EQ(e["testemptycell{2}"], 2.0);
  EXPECT_EQ(e["testemptycell{3}"], json::array());
  EXPECT_EQ(e["testemptycell{4}"], json::array());
  EXPECT_EQ(e["testemptycell{5}"], 3.0);
  EXPECT_EQ(Vars(Sci("testscalarcell_7.4_GLNX86.mat"))["testscalarcell{1}"], 1.0);
  auto s = Vars(Sci("testsimplecell.mat"));
  EXPECT_EQ(s["s.mycell{1}"], "a");
  EXPECT_EQ(s["s.mycell{2}"], "b");
  EXPECT_EQ(s["s.mycell{3}"], "c");
}

TEST(MatPeers, LogicalVectorsMat4LittleEndianAndBothEndianV5) {
  auto p = Sci("testbool_8_WIN64.mat");
  REQUIRE_PEER(p);
  Record b = Read(p);
  EXPECT_THAT(b.channel("testbools").samples, ElementsAre(1, 0));
  EXPECT_EQ(b.channel("testbools").attributes["logical"], true);
  auto v4 = Vars(Sci("testvec_4_GLNX86.mat"));
  ExpectNear(Re(v4["fit_params"]), {1.27661364e+09, 7.51130256e-03}, 1e-8 * 1.27661364e+09,
             "fit_params");
  EXPECT_NEAR(Re(v4["fit_params"])[1], 7.51130256e-03, 1e-11);
  EXPECT_NEAR(Re(v4["xdot_filt"])[0], 8.11154475e-13, 1e-20);
  EXPECT_NEAR(Re(v4["xdot_filt"])[1], 1.28504039e-11, 1e-19);
  EXPECT_THAT(Read(Sci("test_mat4_le_floats.mat")).channel("a").samples, ElementsAre(0.1, 1.2));
  for (const char* f : {"big_endian.mat", "little_endian.mat"}) {
    auto v = Vars(Sci(f));
    EXPECT_EQ(v["strings{1}"], "hello") << f;
    EXPECT_EQ(v["strings{2}"], "world") << f;
    EXPECT_THAT(Re(v["floats"]), ElementsAre(2, 3, 3, 4)) << f;  // [[2,3],[3,4]] column-major
  }
  auto sk = Vars(Sci("test_skip_variable.mat"));
  EXPECT_EQ(sk["second"], "Hello, world");
  EXPECT_THAT(sk["first"]["dims"].get<std::vector<int>>(), ElementsAre(100, 100));
}

TEST(MatPeers, CorruptFilesGiveClearErrors) {
  auto p = Sci("corrupted_zlib_data.mat");
  REQUIRE_PEER(p);
  EXPECT_THAT(
      [&] { Read(p); },
      ThrowsMessage<Error>(HasSubstr("corrupted_zlib_data.mat: corrupt compressed variable")));
  EXPECT_THAT([&] { Read(Sci("corrupted_zlib_checksum.mat")); },
              ThrowsMessage<Error>(HasSubstr("zlib: incorrect data check at byte offset 128")));
  EXPECT_THAT([&] { Read(Sci("malformed1.mat")); },
              ThrowsMessage<Error>(
                  HasSubstr("declares 658840 bytes but only 2072 remain at byte offset 128")));
  EXPECT_THAT([&] { Read(Sci("bad_miuint32.mat")); },
              ThrowsMessage<Error>(HasSubstr("dimensions must be >= 0")));
  EXPECT_THAT([&] { Read(Sci("debigged_m4.mat")); },
              ThrowsMessage<Error>(HasSubstr("not enough bytes to read matrix 'a'")));
  // scipy accepts miUINT32 dimensions (test_miuint32_compromise); libmatio does not read them, so
  // we refuse clearly instead of returning nothing.
  EXPECT_THAT([&] { Read(Sci("miuint32_for_miint32.mat")); },
              ThrowsMessage<Error>(HasSubstr("dimensions stored as miUINT32")));
}

// Truncated copies of peer files (written to /tmp): clear errors for v5 and v7.3.
TEST(MatPeers, TruncatedFilesGiveClearErrors) {
  auto v5 = Peer("vibrationtoolbox-vibration_toolbox/case1.mat");
  auto v73 = Peer("openmeeg-matio_test_data/matio_test_cases_hdf_le.mat");
  REQUIRE_PEER(v5);
  auto cut = [](const std::string& from, const std::string& name, std::size_t n) {
    std::ifstream in(from, std::ios::binary);
    std::vector<char> b(n);
    in.read(b.data(), static_cast<std::streamsize>(n));
    auto p = (std::filesystem::temp_directory_path() / ("roughvib_mat_test_" + name)).string();
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(n));
    return p;
  };
  auto p5 = cut(v5, "trunc5.mat", 100000);
  EXPECT_THAT([&] { Read(p5); }, ThrowsMessage<Error>(HasSubstr(
                                     "top-level element 13: element (type 14) declares 12872 bytes "
                                     "but only 4992 remain at byte offset 95000")));
  auto p73 = cut(v73, "trunc73.mat", 100000);
  // Our words, not libmatio's forwarded HDF5 error stack (issue 17); that with ROUGHVIB_VERBOSE=1.
  EXPECT_THAT([&] { Read(p73); },
              ThrowsMessage<Error>(AllOf(
                  HasSubstr("trunc73.mat: corrupt or unreadable variable (the file is damaged"),
                  Not(HasSubstr("HDF5 error")))));
  ::setenv("ROUGHVIB_VERBOSE", "1", 1);
  EXPECT_THAT([&] { Read(p73); },
              ThrowsMessage<Error>(
                  HasSubstr("trunc73.mat: corrupt or unreadable variable; matio: HDF5 error")));
  ::unsetenv("ROUGHVIB_VERBOSE");
  std::filesystem::remove(p5);
  std::filesystem::remove(p73);
}

TEST(MatPeers, ObjectsFunctionsAndOpaqueAreSkippedWithWarnings) {
  auto p = Sci("testobject_7.4_GLNX86.mat");
  REQUIRE_PEER(p);
  std::vector<std::string> w;
  Vars(p, &w);
  EXPECT_THAT(w, ElementsAre(HasSubstr("testobject is a MATLAB object: not imported")));
  Vars(Sci("testfunc_7.4_GLNX86.mat"), &w);
  EXPECT_THAT(w, ElementsAre(HasSubstr("testfunc is a MATLAB function handle")));
  Vars(Sci("testmatlabstring_7_WIN64.mat"), &w);
  EXPECT_THAT(w, ElementsAre(HasSubstr("opaque (MCOS)"), HasSubstr("opaque (MCOS)")));
}

TEST(MatPeers, MatioTestCasesV4V5V73) {
  const char* files[] = {"matio_test_cases_v4_le.mat", "matio_test_cases_v4_be.mat",
                         "matio_test_cases_compressed_le.mat", "matio_test_cases_hdf_le.mat"};
  std::vector<double> one_to_20, im;
  for (int k = 1; k <= 20; ++k) one_to_20.push_back(k), im.push_back(k + 20);
  std::vector<double> diag(25, 0.0);
  for (int k = 0; k < 5; ++k) diag[k * 6] = k + 1;
  for (const char* f : files) {
    auto p = Peer(std::string("openmeeg-matio_test_data/") + f);
    REQUIRE_PEER(p);
    auto v = Vars(p);
    EXPECT_THAT(v["var1"]["dims"].get<std::vector<int>>(), ElementsAre(4, 5)) << f;
    EXPECT_EQ(Re(v["var1"]), one_to_20) << f;
    EXPECT_EQ(Re(v["var11"]), one_to_20) << f;
    EXPECT_EQ(v["var11"]["im"].get<std::vector<double>>(), im) << f;
    EXPECT_EQ(Re(v["var21"]), diag) << f;
    EXPECT_EQ(v["var24"], json({"abcdefghijklmnopqrstuvwxyz", "ABCDEFGHIJKLMNOPQRSTUVWXYZ",
                                "1234567890!@#$%^&*()-_=+`~", "[{]}\\|;:'\",<.>/?          "}))
        << f;
    if (std::string(f).find("v4") != std::string::npos) continue;
    for (int k = 2; k <= 10; ++k)
      EXPECT_EQ(Re(v["var" + std::to_string(k)]), one_to_20) << f << " var" << k;
    EXPECT_EQ(v["var23"], json::array()) << f;
    EXPECT_EQ(v["var28(1).field1"], 1.0) << f;
    EXPECT_EQ(v["var28(2).field1"], 14.0) << f;
    std::vector<double> r2_13, r15_26;
    for (int k = 2; k <= 13; ++k) r2_13.push_back(k), r15_26.push_back(k + 13);
    EXPECT_EQ(Re(v["var28(1).field2"]), r2_13) << f;
    EXPECT_EQ(Re(v["var28(2).field2"]), r15_26) << f;
    // var53 = {[1 2;3 4] [5 6 7;8 9 10] [11..18 2x4]; [19 20;21 22] [23..28 3x2] [29..36 4x2]},
    // cells in column-major order; contents column-major.
    EXPECT_THAT(Re(v["var53{1}"]), ElementsAre(1, 3, 2, 4)) << f;
    EXPECT_THAT(Re(v["var53{2}"]), ElementsAre(19, 21, 20, 22)) << f;
    EXPECT_THAT(Re(v["var53{3}"]), ElementsAre(5, 8, 6, 9, 7, 10)) << f;
  }
  for (const char* f : {"small_v4_le.mat", "small_v4_be.mat"}) {
    auto v = Vars(Peer(std::string("openmeeg-matio_test_data/") + f));
    EXPECT_DOUBLE_EQ(v["x"].get<double>(), M_PI) << f;
  }
}

TEST(MatPeers, VibrationToolboxRecordsTimeBaseFromFile) {
  for (int k : {1, 2}) {
    auto p = Peer("vibrationtoolbox-vibration_toolbox/case" + std::to_string(k) + ".mat");
    REQUIRE_PEER(p);
    Record r = Read(p, std::nullopt);
    ASSERT_EQ(r.channels.size(),
              2u);  // Time_chan_1/2; the 1601/3199-long spectra are listed in a warning
    const auto& c1 = r.channel("Time_chan_1");
    const auto& c2 = r.channel("Time_chan_2");
    ASSERT_EQ(c1.samples.size(), 4096u);
    EXPECT_DOUBLE_EQ(c1.dt_s, 1.0 / 1280);  // Time_Sample_Rate
    EXPECT_EQ(r.attributes["time_vector"], "Time_domain");
    EXPECT_EQ(r.attributes["time_base_from"], "variable Time_Sample_Rate [Hz]");
    // float32 values as printed by scipy (8 significant digits).
    const std::vector<double> w1 =
        k == 1 ? std::vector<double>{0.030021405, 0.070477635, 0.069026366}
               : std::vector<double>{-0.012170717, -0.012025360, -0.012071123};
    const std::vector<double> w2 = k == 1
                                       ? std::vector<double>{-0.74866325, -1.94204402, 3.71657991}
                                       : std::vector<double>{0.16320477, -1.19322085, -1.31169164};
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(c1.samples[i], w1[i], 5e-9);
      EXPECT_NEAR(c2.samples[i], w2[i], 5e-8);
    }
    EXPECT_THAT(r.warnings.back(), HasSubstr("Hf_chan_2"));
    auto v = Vars(p);
    EXPECT_NEAR(Re(v["Time_domain"]).back(), 3.199342, 1e-6);
    const double re = k == 1 ? 38.984665 : -40.590923, im = k == 1 ? 6.208820 : -1229.866089;
    EXPECT_NEAR(Re(v["Hf_chan_2"])[500], re, 1e-6);
    EXPECT_NEAR(v["Hf_chan_2"]["im"][500].get<double>(), im, 1e-6);
  }
  auto p = Peer("vibrationtoolbox-vibration_toolbox/frf_data1.mat");
  REQUIRE_PEER(p);
  Record r = Read(p, std::nullopt);
  EXPECT_DOUBLE_EQ(r.channel("x").dt_s, 0.1);  // variable dt
  EXPECT_EQ(r.attributes["variables"]["n"], 256.0);
  ExpectNear({r.channel("x").samples.begin(), r.channel("x").samples.begin() + 3},
             {0.1, 0.17359628, 0.33559362}, 5e-9, "x");
  ExpectNear({r.channel("f").samples.begin(), r.channel("f").samples.begin() + 3},
             {0.32272087, 0.79001024, -0.67343685}, 5e-9, "f");
  EXPECT_NEAR(r.channel("x").samples.back(), -0.43182811, 5e-9);
  EXPECT_NEAR(r.channel("f").samples.back(), 0.56565778, 5e-9);
}

TEST(MatPeers, NoTimeBaseAsksForSampleRate) {
  auto p = Sci("testdouble_7.4_GLNX86.mat");
  REQUIRE_PEER(p);
  EXPECT_THAT([&] { Read(p, std::nullopt); },
              ThrowsMessage<Error>(AllOf(HasSubstr("no time base"), HasSubstr("[testdouble]"),
                                         HasSubstr("--rate-Hz"))));
}

// Writes a v5 file with a time vector `t` and a signal `x` through matio.
std::string WriteTimeSeries(const std::string& name, const std::vector<double>& t,
                            const std::vector<double>& x) {
  auto path = (std::filesystem::temp_directory_path() / ("roughvib_mat_test_" + name)).string();
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  for (auto [n, v] : {std::pair{"t", &t}, std::pair{"x", &x}}) {
    std::size_t dims[2] = {v->size(), 1};
    matvar_t* var =
        Mat_VarCreate(n, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v->data()), 0);
    Mat_VarWrite(m, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
  }
  Mat_Close(m);
  return path;
}

TEST(MatTimeVector, UniformGivesTimeBaseNonUniformErrorsOrResamples) {
  auto ok = WriteTimeSeries("uniform.mat", {0.5, 0.75, 1.0, 1.25}, {1, 2, 3, 4});
  Record r = Read(ok, std::nullopt);
  EXPECT_DOUBLE_EQ(r.channel("x").t0_s, 0.5);
  EXPECT_DOUBLE_EQ(r.channel("x").dt_s, 0.25);
  EXPECT_FALSE(r.has_channel("t"));
  auto bad = WriteTimeSeries("nonuniform.mat", {0, 1, 2, 4}, {0, 10, 20, 40});
  EXPECT_THAT([&] { Read(bad, std::nullopt); },
              ThrowsMessage<Error>(
                  AllOf(HasSubstr("time vector t, sample 2: time is not uniform: t = 2 s lies 0.4"),
                        HasSubstr("--resample"))));
  ImportOptions o;
  o.resample = true;
  Record rs = MatFormat().open(bad, o)->ReadAll();
  EXPECT_DOUBLE_EQ(rs.channel("x").dt_s, 4.0 / 3);
  ExpectNear(rs.channel("x").samples, {0, 40.0 / 3, 80.0 / 3, 40}, 1e-12, "resampled");
  EXPECT_EQ(rs.attributes["resampled"]["from"], "t");
  std::filesystem::remove(ok);
  std::filesystem::remove(bad);
}

// A v5 file with struct s {gs: 4 doubles, sr: class double stored as uint16, rate: shaft Hz,
// load: '25'}, and, if `stray`, a top-level vector y outside the struct.
std::string WriteStruct(const std::string& name, bool stray) {
  auto path = (std::filesystem::temp_directory_path() / ("roughvib_mat_test_" + name)).string();
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  std::vector<double> gs = {0.5, -0.25, 0.125, 1};
  std::uint16_t sr = 48828;
  double rate = 25;
  char load[] = "25";
  std::size_t vec[2] = {4, 1}, one[2] = {1, 1}, str[2] = {1, 2};
  const char* fields[] = {"gs", "sr", "rate", "load"};
  matvar_t* s = Mat_VarCreateStruct("s", 2, one, fields, 4);
  Mat_VarSetStructFieldByName(
      s, "gs", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, vec, gs.data(), MAT_F_DONT_COPY_DATA));
  Mat_VarSetStructFieldByName(
      s, "sr", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_UINT16, 2, one, &sr, MAT_F_DONT_COPY_DATA));
  Mat_VarSetStructFieldByName(
      s, "rate", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &rate, MAT_F_DONT_COPY_DATA));
  Mat_VarSetStructFieldByName(
      s, "load", 0,
      Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, str, load, MAT_F_DONT_COPY_DATA));
  Mat_VarWrite(m, s, MAT_COMPRESSION_ZLIB);
  Mat_VarFree(s);
  if (stray) {
    matvar_t* y =
        Mat_VarCreate("y", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, vec, gs.data(), MAT_F_DONT_COPY_DATA);
    Mat_VarWrite(m, y, MAT_COMPRESSION_NONE);
    Mat_VarFree(y);
  }
  Mat_Close(m);
  return path;
}

TEST(MatStructs, RateBelongsToItsStructAndScalarsBecomeMetadata) {
  auto p = WriteStruct("struct.mat", false);
  Record r = Read(p, std::nullopt);
  ASSERT_EQ(r.channels.size(), 1u);
  EXPECT_EQ(r.channels[0].name, "s.gs");
  EXPECT_DOUBLE_EQ(r.channels[0].dt_s, 1.0 / 48828);  // uint16 storage read as the double class
  EXPECT_THAT(r.channels[0].samples, ElementsAre(0.5, -0.25, 0.125, 1));
  EXPECT_EQ(r.attributes["time_base_from"], "variable s.sr [Hz]");
  EXPECT_EQ(r.operating_point.spindle_rpm, 1500.0);  // s.rate [Hz] beside s.sr, x 60
  EXPECT_EQ(r.attributes["spindle_rpm_from"], "variable s.rate = 25 Hz (shaft rate) x 60");
  EXPECT_FALSE(r.operating_point.load_N);  // '25' states no unit
  EXPECT_EQ(r.attributes["variables"]["s.load"], "25");
  EXPECT_EQ(r.attributes["variables"]["s.sr"], 48828.0);
  auto stray = WriteStruct("struct_stray.mat", true);
  EXPECT_THAT([&] { Read(stray, std::nullopt); },
              ThrowsMessage<Error>(AllOf(HasSubstr(stray + ": no time base for y:"),
                                         HasSubstr("s.gs, y, s.load"), HasSubstr("--rate-Hz"))));
  Record given = Read(stray, 1000.0);
  EXPECT_EQ(given.channels.size(), 2u);
  EXPECT_THAT(given.warnings.back(),
              HasSubstr("replaces what the file states: variable s.sr [Hz] = 48828 Hz"));
  std::filesystem::remove(p);
  std::filesystem::remove(stray);
}

TEST(MatSniff, HeaderAndV4) {
  auto f = MatFormat();
  std::string v5 = "MATLAB 5.0 MAT-file, Platform: GLNX86";
  EXPECT_EQ(f.sniff(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(v5.data()),
                                                  v5.size()),
                    ".bin"),
            100);
  auto p = Peer("openmeeg-matio_test_data/small_v4_le.mat");
  REQUIRE_PEER(p);
  std::ifstream in(p, std::ios::binary);
  std::vector<std::uint8_t> head((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(f.sniff(head, ".mat"), 60);  // 30-byte v4 file: no 128-byte header needed
  EXPECT_EQ(f.sniff(head, ".dat"), 0);
}

}  // namespace
}  // namespace roughvib::io
