#include "fit/series.h"

#include <cstdio>
#include <fstream>

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/errors.h"
#include "fit/fit.h"

namespace roughvib::fit {
namespace {

using ::testing::HasSubstr;

template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kCsv =
    "# name: sp400-load\n"
    "# surface: SP400\n"
    "# mass_kg: 0.002\n"
    "# kl: 0.2\n"
    "# kr: 0.25\n"
    "# a free comment line\n"
    "speed_m_s, load_N, frequency_Hz, frequency_sigma_Hz, load_sigma_N, record\n"
    "16, 0.3, 96.5, 1.5, 0.01, r1\n"
    "\n"
    "16, 0.45, 145, 2, , r2\n";

TEST(Series, CsvWithHeaderLinesAnyColumnOrderAndOptionalCells) {
  Series s = SeriesFromCsv(kCsv, "load.csv");
  EXPECT_EQ(s.name, "sp400-load");
  EXPECT_EQ(s.surface, "SP400");
  EXPECT_DOUBLE_EQ(*s.slider.mass_kg, 0.002);
  EXPECT_DOUBLE_EQ(*s.slider.kr, 0.25);
  EXPECT_FALSE(s.slider.width_m.has_value());
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_DOUBLE_EQ(s.points[0].load_N, 0.3);
  EXPECT_DOUBLE_EQ(s.points[0].speed_m_s, 16);
  EXPECT_DOUBLE_EQ(*s.points[0].load_sigma_N, 0.01);
  EXPECT_FALSE(s.points[1].load_sigma_N.has_value());
  EXPECT_EQ(s.points[1].record, "r2");
  EXPECT_EQ(s.points[1].location, "load.csv:10");
  // Round trip through our writer.
  Series t = SeriesFromCsv(SeriesToCsv(s), "again.csv");
  EXPECT_EQ(t.points.size(), 2u);
  EXPECT_DOUBLE_EQ(t.points[1].frequency_Hz, 145);
  EXPECT_DOUBLE_EQ(*t.slider.kl, 0.2);
}

TEST(Series, CsvErrorsNameFileLineAndColumn) {
  EXPECT_THAT(ErrorOf([] { SeriesFromCsv("load_N,speed_m_s,frequency_Hz\n", "a.csv"); }),
              HasSubstr("a.csv:1: header row lacks the column frequency_sigma_Hz"));
  EXPECT_THAT(ErrorOf([] { SeriesFromCsv("load_N,speed,frequency_Hz\n", "a.csv"); }),
              HasSubstr("a.csv:1: unknown column \"speed\""));
  const std::string head = "load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n";
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head + "0.3,16,abc,1\n", "a.csv"); }),
              HasSubstr("a.csv:2: column frequency_Hz: \"abc\" is not a number"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head + "0.3,16,96\n", "a.csv"); }),
              HasSubstr("a.csv:2: 3 cells, expected 4"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head + "0.3,16,nan,1\n", "a.csv"); }),
              HasSubstr("a.csv:2: frequency_Hz = nan Hz must be finite and > 0"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head + "-0.3,16,96,1\n", "a.csv"); }),
              HasSubstr("a.csv:2: load_N = -0.3 N must be finite and > 0"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head + "0.3,0,96,1\n", "a.csv"); }),
              HasSubstr("a.csv:2: speed_m_s = 0 m/s must be finite and > 0"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head + "0.3,16,96,0\n", "a.csv"); }),
              HasSubstr("a.csv:2: frequency_sigma_Hz = 0 Hz must be finite and > 0"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head, "a.csv"); }),
              HasSubstr("a.csv: the series has no points"));
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv("# mass_kg: heavy\n" + head, "a.csv"); }),
              HasSubstr("a.csv:1: column # mass_kg: \"heavy\" is not a number"));
}

TEST(Series, JsonIsStrictAndRoundTrips) {
  Series s = SeriesFromCsv(kCsv, "load.csv");
  nlohmann::json j = SeriesToJson(s);
  Series t = SeriesFromJson(j, "load.json");
  ASSERT_EQ(t.points.size(), 2u);
  EXPECT_DOUBLE_EQ(*t.points[0].load_sigma_N, 0.01);
  EXPECT_EQ(t.points[0].location, "load.json: points[0]");
  j["points"][1]["frequency_sigma_Hz"] = -2;
  EXPECT_THAT(
      ErrorOf([&] { SeriesFromJson(j, "load.json"); }),
      HasSubstr(
          "load.json: points[1].frequency_sigma_Hz: value -2 Hz is outside the allowed range"));
  j["points"][1]["frequency_sigma_Hz"] = 2;
  j["points"][1]["freq"] = 2;
  EXPECT_THAT(ErrorOf([&] { SeriesFromJson(j, "load.json"); }),
              HasSubstr("load.json: points[1].freq: unknown key"));
}

TEST(Series, CompleteSliderFillsFromDefaultsAndChecksRanges) {
  Series s =
      SeriesFromCsv("load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n0.3,16,96,1\n", "b.csv");
  EXPECT_THAT(
      ErrorOf([&] { CompleteSlider(s, {}); }),
      HasSubstr(
          "b.csv: the slider is incomplete; missing: mass_kg (--mass-kg) kl (--kl) kr (--kr)"));
  CompleteSlider(s, {0.002, 0.0109, 0.2, 0.25});
  EXPECT_DOUBLE_EQ(*s.slider.kr, 0.25);
  Series u =
      SeriesFromCsv("load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n0.3,16,96,1\n", "b.csv");
  EXPECT_THAT(ErrorOf([&] {
                CompleteSlider(u, {0.002, 0.0109, 0.2, 0.7});
              }),
              HasSubstr("kr = 0.7 is outside the allowed range 0 <= kr <= 0.5"));
}

// The `peaks` command's output (issue 4's layout) turned into a series.
TEST(Series, FromPeaksJson) {
  Series s = ReadSeries(ROUGHVIB_FIT_TEST_DATA "/peaks-small.json");
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_DOUBLE_EQ(s.points[0].load_N, 0.30);
  EXPECT_DOUBLE_EQ(s.points[0].frequency_Hz, 96.5);  // the main peak, not the spindle harmonic
  EXPECT_DOUBLE_EQ(s.points[0].frequency_sigma_Hz, 1.5);
  EXPECT_EQ(s.points[1].record, "rig/sp400-0.45N-16ms.csv");
  EXPECT_DOUBLE_EQ(s.points[2].frequency_Hz, 190.2);
  EXPECT_FALSE(s.slider.mass_kg.has_value());  // peaks know no slider: flags or spec give it
  EXPECT_THAT(ErrorOf([] { ReadSeries(ROUGHVIB_FIT_TEST_DATA "/peaks-no-main.json"); }),
              HasSubstr("peaks-no-main.json: [1] (b.csv).main_peak: record has no main peak"));
  EXPECT_THAT(ErrorOf([] { ReadSeries(ROUGHVIB_FIT_TEST_DATA "/peaks-no-load.json"); }),
              HasSubstr("peaks-no-load.json: [0].load_N: missing for c.csv"));
  nlohmann::json wrapped = {
      {"records", config::ReadJsonFile(ROUGHVIB_FIT_TEST_DATA "/peaks-small.json")}};
  EXPECT_EQ(SeriesFromPeaksJson(wrapped, "w.json").points.size(), 3u);
}

// series.csv as `roughvib analyze examples/campaign-sp400 -o DIR` writes it (report/
// campaign_outputs.cpp SeriesCsv), with the second series name quoted as CsvField quotes a name
// with a comma (CSV allows quotes around any field).
const char* kAnalyzeCsv =
    "series,file,load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz,model_Hz,residual_Hz,normalized_"
    "residual\n"
    "frequency vs load at 16 "
    "m/s,rec-01-F0.3N-v16ms.h5,0.3,16,84.6379612,0.382716973,92.10553876,-7.467577558,-19.5120104\n"
    "frequency vs load at 16 "
    "m/"
    "s,rec-02-F0.4N-v16ms.h5,0.4,16,118.2954964,0.207040055,122.807385,-4.511888565,-21.79234624\n"
    "frequency vs load at 16 "
    "m/"
    "s,rec-03-F0.45N-v16ms.h5,0.45,16,135.0381507,0.1701517198,138.1583081,-3.120157486,-18."
    "33750191\n"
    "frequency vs load at 16 "
    "m/"
    "s,rec-04-F0.55N-v16ms.h5,0.55,16,167.3642357,0.1405655014,168.8601544,-1.495918659,-10."
    "6421465\n"
    "frequency vs load at 16 "
    "m/"
    "s,rec-05-F0.65N-v16ms.h5,0.65,16,199.0573653,0.1266755648,199.5620006,-0.5046353395,-3."
    "983683358\n"
    "\"frequency vs speed at 0.45 "
    "N\",rec-06-F0.45N-v10ms.h5,0.45,10,224.2822896,0.1204451637,221.053293,3.228996585,26."
    "80885214\n"
    "\"frequency vs speed at 0.45 "
    "N\",rec-07-F0.45N-v12ms.h5,0.45,12,185.4181066,0.1115379748,184.2110775,1.207029044,10."
    "82168693\n"
    "\"frequency vs speed at 0.45 "
    "N\",rec-08-F0.45N-v14ms.h5,0.45,14,156.8509109,0.1684182725,157.8952093,-1.044298371,-6."
    "200623935\n"
    "\"frequency vs speed at 0.45 "
    "N\",rec-09-F0.45N-v18ms.h5,0.45,18,116.6753927,0.2787732413,122.807385,-6.131992353,-21."
    "99634485\n";

TEST(Series, AnalyzeSeriesCsvSplitsBySeriesColumn) {
  const std::vector<Series> list = SeriesListFromCsv(kAnalyzeCsv, "series.csv");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].name, "frequency vs load at 16 m/s");
  EXPECT_EQ(list[1].name, "frequency vs speed at 0.45 N");
  ASSERT_EQ(list[0].points.size(), 5u);
  ASSERT_EQ(list[1].points.size(), 4u);
  EXPECT_EQ(list[0].points[0].record, "rec-01-F0.3N-v16ms.h5");  // the "file" column
  EXPECT_EQ(list[0].points[0].load_N, 0.3);
  EXPECT_EQ(list[1].points[3].speed_m_s, 18.0);
  EXPECT_EQ(list[1].points[3].frequency_Hz, 116.6753927);
  EXPECT_EQ(list[1].points[3].frequency_sigma_Hz, 0.2787732413);
  EXPECT_EQ(list[1].points[0].location, "series.csv:7");
  // One series expected, several found: named.
  EXPECT_THAT(ErrorOf([] { SeriesFromCsv(kAnalyzeCsv, "series.csv"); }),
              HasSubstr("series.csv: the file holds 2 series"));
  // Still strict: a column analyze does not write is rejected, an empty series name too.
  EXPECT_THAT(ErrorOf([] {
                SeriesListFromCsv(
                    "series,load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz,peak_amp\n", "s.csv");
              }),
              HasSubstr("s.csv:1: unknown column \"peak_amp\""));
  EXPECT_THAT(ErrorOf([] {
                SeriesListFromCsv(
                    "series,load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n,0.3,16,96,1\n",
                    "s.csv");
              }),
              HasSubstr("s.csv:2: column series is empty"));
  EXPECT_THAT(ErrorOf([] {
                SeriesListFromCsv("series,load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n",
                                  "s.csv");
              }),
              HasSubstr("s.csv: the series has no points"));
}

// Fitting analyze's series.csv with the campaign's own fit (examples/campaign-sp400/campaign.json:
// eq40, eps = 0.1 fixed, xi free, its slider) gives back the model_Hz column analyze wrote
// (printed to 10 digits): the file round-trips through `roughvib fit --series`.
TEST(Series, AnalyzeSeriesCsvFitsToAnalyzesModel) {
  const std::string path = ::testing::TempDir() + "/roughvib-analyze-series.csv";
  { std::ofstream(path) << kAnalyzeCsv; }
  FitOptions o;
  o.series = {path};
  o.free = {"xi_deg"};
  o.fixed = {{"eps", 0.1}};
  o.slider.mass_kg = 0.002;
  o.slider.kl = 0.2;
  o.slider.kr = 0.25;
  const FitResult r = FitFiles(o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.residuals.size(), 9u);
  const std::vector<Series> list = SeriesListFromCsv(kAnalyzeCsv, "series.csv");
  const double model[] = {92.10553876, 122.807385,  138.1583081, 168.8601544, 199.5620006,
                          221.053293,  184.2110775, 157.8952093, 122.807385};
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(r.residuals[i].model_Hz, model[i], 1e-6) << i;
  std::remove(path.c_str());
}

TEST(Series, ReadSeriesNamesAMissingFile) {
  EXPECT_THAT(ErrorOf([] { ReadSeries("/nonexistent/x.csv"); }),
              HasSubstr("/nonexistent/x.csv: cannot open file for reading"));
}

}  // namespace
}  // namespace roughvib::fit
