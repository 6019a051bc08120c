// The readers' warnings (campaign/warnings.h): a warning repeating per record given once, and the
// display units of report.html's axes (report/internal/display_unit.h). Expected lines written
// out by hand from the rules in the headers.
#include "campaign/warnings.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/internal/display_unit.h"

namespace roughvib {
namespace {

using campaign::GroupWarnings;
using campaign::RecordWarnings;
using campaign::WarningLine;

std::vector<std::string> Lines(const std::vector<std::string>& campaign_warnings,
                               const std::vector<RecordWarnings>& records) {
  std::vector<std::string> out;
  for (const auto& g : GroupWarnings(campaign_warnings, records))
    out.push_back(WarningLine(g, records.size()));
  return out;
}

TEST(GroupWarnings, APerRecordWarningBecomesOneLineWithItsRecordsAndTheNumbersRange) {
  std::vector<RecordWarnings> recs;
  for (int i = 1; i <= 7; ++i) recs.push_back({"rec-0" + std::to_string(i) + ".csv", "", {}});
  std::vector<std::string> cw;
  const char* f[] = {"330.2", "330.5", "329.9", "330.1"};
  for (int i = 0; i < 4; ++i)
    cw.push_back(recs[i].file + ": the strongest line, " + f[i] +
                 " Hz, is structural; the main peak is the next, " + std::to_string(100 + i) +
                 " Hz");
  cw.push_back("closed-form fit (Eq. (40)): poor fit");
  const auto lines = Lines(cw, recs);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "in 4 of 7 recordings (rec-01.csv, rec-02.csv, rec-03.csv, rec-04.csv): the strongest "
            "line, 329.9 to 330.5 Hz, is structural; the main peak is the next, 100 to 103 Hz");
  EXPECT_EQ(lines[1], "closed-form fit (Eq. (40)): poor fit");  // one warning: as written
}

TEST(GroupWarnings, RecordWarningsGroupedAcrossRecordsListingAtMostFiveNames) {
  std::vector<RecordWarnings> recs;
  for (int i = 0; i < 10; ++i) {
    const std::string file = "r" + std::to_string(i) + ".mat";
    recs.push_back({file,
                    "/data/" + file,
                    {"/data/" + file + ": channel \"tach\" skipped: a tachometer (unit rpm)"}});
  }
  recs[3].warnings.push_back("r3.mat: rate 9999 Hz read from the time column");
  const auto lines = Lines({}, recs);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "in 10 of 10 recordings (r0.mat, r1.mat, r2.mat, r3.mat, r4.mat, ...): channel "
            "\"tach\" skipped: a tachometer (unit rpm)");
  EXPECT_EQ(lines[1], "r3.mat: rate 9999 Hz read from the time column");  // one: as written
}

TEST(GroupWarnings, NamesAreMatchedAsWholeNamesAndWordsWithDigitsStayWords) {
  // "rec-1.csv" must not be found in "rec-10.csv"; "ch_1" and "ch_2" are different words.
  std::vector<RecordWarnings> recs = {{"rec-1.csv", "", {}}, {"rec-10.csv", "", {}}};
  const auto lines =
      Lines({"rec-10.csv: channel ch_1 is constant", "rec-1.csv: channel ch_2 is constant"}, recs);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "rec-10.csv: channel ch_1 is constant");
  EXPECT_EQ(lines[1], "rec-1.csv: channel ch_2 is constant");
}

TEST(GroupWarnings, CampaignWarningsNamingNoneOrSeveralRecordsOnlyMergeExactRepeats) {
  std::vector<RecordWarnings> recs = {{"a.csv", "", {}}, {"b.csv", "", {}}};
  const auto groups =
      GroupWarnings({"band above Nyquist of a.csv 5000 Hz, b.csv 4000 Hz", "not identifiable: eps",
                     "not identifiable: eps", "not identifiable: xi"},
                    recs);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_TRUE(groups[0].records.empty());
  EXPECT_EQ(groups[1].count, 2u);
  EXPECT_EQ(WarningLine(groups[1], 2), "not identifiable: eps");
  EXPECT_EQ(WarningLine(groups[2], 2), "not identifiable: xi");
}

TEST(GroupWarnings, ANameInsideTheTextIsWrittenTheRecording) {
  std::vector<RecordWarnings> recs = {{"a.csv", "", {}}, {"b.csv", "", {}}, {"c.csv", "", {}}};
  const auto lines = Lines({"rough-surface ensemble at a.csv (F = 0.3 N) failed",
                            "rough-surface ensemble at b.csv (F = 0.45 N) failed"},
                           recs);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "in 2 of 3 recordings (a.csv, b.csv): rough-surface ensemble at the recording (F = "
            "0.3 to 0.45 N) failed");
}

TEST(GroupWarnings, NoWarningsNoGroups) { EXPECT_TRUE(GroupWarnings({}, {{"a", "", {}}}).empty()); }

using report::internal::AxisLabel;
using report::internal::ChooseDisplayUnit;

TEST(DisplayUnit, PrefixFitsTheValues) {
  struct Case {
    const char* si;
    double max_abs;
    const char* unit;
    double scale;
  };
  // The largest prefix under which max_abs reads >= 2 (header); the paper's gauge data, up to
  // 1.3 mm, stays in um.
  const Case cases[] = {
      {"m", 1.28e-3, "um", 1e6},  {"m", 2.5e-3, "mm", 1e3},
      {"m", 7e-6, "um", 1e6},     {"m", 1.5e-6, "nm", 1e9},
      {"m", 1e-12, "nm", 1e9},    {"m/s", 5e-3, "mm/s", 1e3},
      {"m/s", 3.0, "m/s", 1},     {"m/s", 1e-5, "um/s", 1e6},
      {"m/s^2", 3.0, "m/s^2", 1}, {"m/s^2", 0.5, "mm/s^2", 1e3},
      {"V", 0.01, "mV", 1e3},     {"V", 4, "V", 1},
      {"", 3e-3, "", 1},          {"1", 3e-3, "1", 1},
      {"N", 3e-3, "N", 1},
  };
  for (const Case& c : cases) {
    const auto u = ChooseDisplayUnit(c.si, c.max_abs);
    EXPECT_EQ(u.unit, c.unit) << c.si << " " << c.max_abs;
    EXPECT_EQ(u.scale, c.scale) << c.si << " " << c.max_abs;
  }
  EXPECT_EQ(ChooseDisplayUnit("m", 0).unit, "m");  // no values: SI as it is
  EXPECT_EQ(AxisLabel("acceleration", ChooseDisplayUnit("m/s^2", 0.5)), "acceleration [mm/s^2]");
  EXPECT_EQ(AxisLabel("signal", ChooseDisplayUnit("", 1)), "signal");
  EXPECT_EQ(AxisLabel("signal", ChooseDisplayUnit("1", 1)), "signal");
}

TEST(ChannelQuantity, NamesTheQuantityOfTheSiUnit) {
  EXPECT_EQ(campaign::ChannelQuantity("m"), "displacement");
  EXPECT_EQ(campaign::ChannelQuantity("m/s"), "velocity");
  EXPECT_EQ(campaign::ChannelQuantity("m/s^2"), "acceleration");
  EXPECT_EQ(campaign::ChannelQuantity("V"), campaign::kNoStatedQuantity);
  EXPECT_EQ(campaign::ChannelQuantity(""), campaign::kNoStatedQuantity);
  EXPECT_EQ(campaign::ChannelQuantity("furlongs"), campaign::kNoStatedQuantity);
}

}  // namespace
}  // namespace roughvib
