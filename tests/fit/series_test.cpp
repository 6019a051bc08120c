#include "fit/series.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/errors.h"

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
  EXPECT_THAT(ErrorOf([&] { SeriesFromCsv(head, "a.csv"); }), HasSubstr("a.csv: the series has no points"));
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
  EXPECT_THAT(ErrorOf([&] { SeriesFromJson(j, "load.json"); }),
              HasSubstr("load.json: points[1].frequency_sigma_Hz: value -2 Hz is outside the allowed range"));
  j["points"][1]["frequency_sigma_Hz"] = 2;
  j["points"][1]["freq"] = 2;
  EXPECT_THAT(ErrorOf([&] { SeriesFromJson(j, "load.json"); }),
              HasSubstr("load.json: points[1].freq: unknown key"));
}

TEST(Series, CompleteSliderFillsFromDefaultsAndChecksRanges) {
  Series s = SeriesFromCsv("load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n0.3,16,96,1\n", "b.csv");
  EXPECT_THAT(ErrorOf([&] { CompleteSlider(s, {}); }),
              HasSubstr("b.csv: the slider is incomplete; missing: mass_kg (--mass-kg) kl (--kl) kr (--kr)"));
  CompleteSlider(s, {0.002, 0.0109, 0.2, 0.25});
  EXPECT_DOUBLE_EQ(*s.slider.kr, 0.25);
  Series u = SeriesFromCsv("load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz\n0.3,16,96,1\n", "b.csv");
  EXPECT_THAT(ErrorOf([&] { CompleteSlider(u, {0.002, 0.0109, 0.2, 0.7}); }),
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
  nlohmann::json wrapped = {{"records", config::ReadJsonFile(ROUGHVIB_FIT_TEST_DATA "/peaks-small.json")}};
  EXPECT_EQ(SeriesFromPeaksJson(wrapped, "w.json").points.size(), 3u);
}

TEST(Series, ReadSeriesNamesAMissingFile) {
  EXPECT_THAT(ErrorOf([] { ReadSeries("/nonexistent/x.csv"); }),
              HasSubstr("/nonexistent/x.csv: cannot open file for reading"));
}

}  // namespace
}  // namespace roughvib::fit
