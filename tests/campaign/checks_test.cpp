// Issue 27: the campaign-level checks (campaign/checks.h) and the mains family (campaign/lines.h)
// on hand-made records: each expected number is computed here from Eq. (40), not by roughvib.
#include "campaign/checks.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign/lines.h"

namespace roughvib::campaign {
namespace {

using ::testing::HasSubstr;

// Eq. (40), f_m = K_lr F K_eps / (4 m v_s tan(xi)), for the paper's slider (k_l 0.2, k_r 0.25).
double Eq40(double F, double v, double m, double eps, double xi_deg) {
  const double K_lr = (1 + 0.04 + 12 * 0.0625) / 1.04, K_eps = (1 - eps) / (1 + eps);
  return K_lr * F * K_eps / (4 * m * v * std::tan(xi_deg * std::numbers::pi / 180));
}

Campaign Slider(double mass_kg) {
  Campaign c;
  c.manifest = "lab/campaign.json";
  c.slider.mass_kg = mass_kg, c.slider.kl = 0.2, c.slider.kr = 0.25;
  c.fit.free = {"xi_deg"};
  c.fit.fixed = {{"eps", 0.1}};
  c.analysis.band_lo_Hz = 20, c.analysis.band_hi_Hz = 1000;
  return c;
}

// A steady record at (F, v) whose main peak is at f (from the manifest: nothing filled).
RecordResult Record(const std::string& file, double F, double v, double f) {
  RecordResult r;
  r.file = file, r.mode = "steady", r.load_N = F, r.speed_m_s = v, r.duration_s = 2;
  r.peaks.push_back({f, 0.05, 1.0, 30, 0.5, "unknown", 0});
  r.main_peak = MainPeak{0, std::nullopt, f, 0.05, 0};
  return r;
}

void AddRecording(Campaign& c, const std::string& file) {
  CampaignRecording cr;
  cr.file = file;
  cr.location = "lab/campaign.json: recordings[" + std::to_string(c.recordings.size()) + "]";
  c.recordings.push_back(cr);
}

TEST(Plausibility, TrueInputsPass) {
  Campaign c = Slider(0.002);
  AddRecording(c, "a.csv");
  const auto r = CheckPlausibility(c, {Record("a.csv", 0.45, 16, Eq40(0.45, 16, 0.002, 0.1, 2))});
  EXPECT_FALSE(r.implausible) << r.message;
}

// The mass written in g as kg: Eq. (40) is 1000x lower than the line; the highest admissible
// prediction (xi = 0.05 deg) is tan(1 deg) / tan(0.05 deg) = 20x higher than at a true xi of
// 1 deg, so the line is 1000 / 20 = 50x above it: caught (at a true xi above 1.66 deg, where
// 1000 tan(0.05 deg) / tan(xi) > 1 / 30, it is not: the fit then ends at its bound, said).
TEST(Plausibility, MassInGramsWrittenAsKilograms) {
  Campaign c = Slider(2.0);
  AddRecording(c, "a.csv");
  AddRecording(c, "b.csv");
  const auto r = CheckPlausibility(c, {Record("a.csv", 0.45, 16, Eq40(0.45, 16, 0.002, 0.1, 1)),
                                       Record("b.csv", 0.6, 16, Eq40(0.6, 16, 0.002, 0.1, 1))});
  ASSERT_TRUE(r.implausible);
  EXPECT_THAT(r.message, HasSubstr("most likely a unit: lab/campaign.json: slider.mass_kg = 2 kg: "
                                   "did you mean 2 g? write \"mass_kg\": 0.002"));
  EXPECT_THAT(r.message, HasSubstr("(the same for the other 1 record(s))"));
}

// The speed in mm/s written as m/s (16 m/s as 16000; true xi 1 deg, 50x off as above): the mass
// is plausible, the speed is not and 16 m/s is, so mm/s leads although a mass in g or a speed in
// cm/s (160 m/s, itself unlikely) would explain the factor too.
TEST(Plausibility, SpeedInMillimetresPerSecond) {
  Campaign c = Slider(0.002);
  AddRecording(c, "a.csv");
  const auto r =
      CheckPlausibility(c, {Record("a.csv", 0.45, 16000, Eq40(0.45, 16, 0.002, 0.1, 1))});
  ASSERT_TRUE(r.implausible);
  EXPECT_THAT(r.message,
              HasSubstr("most likely a unit: lab/campaign.json: recordings[0].speed_m_s "
                        "= 16000 m/s: did you mean 16000 mm/s? write \"speed_m_s\": 16"));
}

// 450 N meant as 450 mN, true xi 2 deg, eps fixed: the lowest admissible prediction (xi = 45 deg)
// is 1000 tan(2 deg) / tan(45 deg) = 34.9x the line, beyond 30x: caught.
TEST(Plausibility, LoadInMilliNewtonFromTheManifest) {
  Campaign c = Slider(0.002);
  AddRecording(c, "a.csv");
  const auto r = CheckPlausibility(c, {Record("a.csv", 450, 16, Eq40(0.45, 16, 0.002, 0.1, 2))});
  ASSERT_TRUE(r.implausible);
  EXPECT_THAT(r.message, HasSubstr("recordings[0].load_N = 450 N on a 2 g slider: did you mean "
                                   "450 mN? write \"load_N\": 0.45"));
}

// eps free over [0, 1): an elastic contact makes any frequency small, so a too-large load
// cannot be told from it (no lower end); the check stays silent rather than guess.
TEST(Plausibility, FreeEpsHasNoLowerEnd) {
  Campaign c = Slider(0.002);
  c.fit.fixed.clear();
  c.fit.free = {"eps", "xi_deg"};
  AddRecording(c, "a.csv");
  EXPECT_FALSE(
      CheckPlausibility(c, {Record("a.csv", 450, 16, Eq40(0.45, 16, 0.002, 0.1, 2))}).implausible);
}

TEST(RecordLength, ShortRecordSaysItsBinsAndTheLengthItNeeds) {
  Campaign c = Slider(0.002);
  RecordResult r = Record("short.csv", 0.45, 16, 120);
  r.duration_s = 0.2;
  std::vector<std::string> w;
  CheckRecordLengths(c, {Record("long.csv", 0.45, 16, 120), r}, w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("1 record(s) too short for the band (short.csv 0.2 s): 0.2 s gives "
                              "5 Hz bins"));
  EXPECT_THAT(w[0], HasSubstr("record at least 1 s (for 1 Hz bins), or raise "
                              "analysis.band_lo_Hz to 100 Hz"));
}

// Records at three loads with a 60 Hz family (60, 180 Hz) and a line at 300 Hz (5 x 60 = 6 x 50):
// the 60 Hz family is chosen (two lines against one), 300 Hz belongs to it.
TEST(Mains, SixtyHertzFamilyChosenOverFifty) {
  Campaign c = Slider(0.002);
  std::vector<RecordResult> rs;
  for (double F : {0.3, 0.45, 0.6}) {
    RecordResult r = Record("F" + std::to_string(F), F, 16, Eq40(F, 16, 0.002, 0.1, 2));
    for (double f : {60.02, 180.1, 299.8}) r.peaks.push_back({f, 0.01, 5.0, 40, 0.5, "unknown", 0});
    rs.push_back(r);
  }
  // The strongest line is mains: the main peak moves to the roughness line (peak 0).
  rs[0].main_peak = MainPeak{1, std::nullopt, 60.02, 0.01, 0};
  std::vector<std::string> w;
  const auto fam = LabelMains(c, rs, w);
  ASSERT_TRUE(fam);
  EXPECT_EQ(fam->base_Hz, 60.0);
  EXPECT_EQ(fam->harmonics_Hz, (std::vector<double>{60, 180, 300}));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("mains 60 Hz family: 60, 180, 300 Hz in 3/3 records, excluded"));
  ASSERT_TRUE(rs[0].main_peak);
  EXPECT_EQ(rs[0].main_peak->peak, 0u);
  for (const auto& r : rs)
    for (std::size_t p = 1; p < r.peaks.size(); ++p) EXPECT_EQ(r.peaks[p].label, "mains");
}

// A single line at 150 Hz (not the fundamental) is no family; a line off 50 Hz by 0.5% is none.
TEST(Mains, OneHarmonicOrAnOffLineIsNoFamily) {
  Campaign c = Slider(0.002);
  std::vector<RecordResult> rs;
  for (double F : {0.3, 0.6}) {
    RecordResult r = Record("F" + std::to_string(F), F, 16, Eq40(F, 16, 0.002, 0.1, 2));
    r.peaks.push_back({150.0, 0.01, 5.0, 40, 0.5, "unknown", 0});
    r.peaks.push_back({50.25, 0.01, 5.0, 40, 0.5, "unknown", 0});  // 0.5% > kMainsTolerance
    rs.push_back(r);
  }
  std::vector<std::string> w;
  EXPECT_FALSE(LabelMains(c, rs, w));
  EXPECT_TRUE(w.empty());
}

// A fit pressed against xi's upper bound (the 450 N case before the check) says so; a fixed
// parameter at its value and a free one inside its range say nothing.
// A point whose line the fitted law puts on a spindle order: said, with the order and the fix;
// a point whose prediction is off every order (by more than 3 x the fit's RMS residual and 0.5 %)
// and a point with a main peak are not.
TEST(LinesOnOrders, PointWithoutPeakWhoseLineIsOnAnOrderIsNamed) {
  std::vector<RecordResult> records(3);
  records[0].file = "a.csv", records[0].mode = "steady";
  records[0].peaks.push_back({119.9, 0.05, 1.0, 30, 0.5, "order-2", 2});  // 3597 rpm x 2 / 60
  records[1].file = "b.csv", records[1].mode = "steady";
  records[1].peaks.push_back({125.0, 0.05, 1.0, 30, 0.5, "order-2", 2});
  records[2].file = "c.csv", records[2].mode = "steady";
  std::vector<OperatingPointResult> points(3);
  for (std::size_t i = 0; i < 3; ++i)
    points[i].record = i, points[i].file = records[i].file, points[i].mode = "steady";
  points[0].predicted_closed_form_Hz = 120.0;  // 0.1 Hz from the order: on it
  points[1].predicted_closed_form_Hz = 120.0;  // 5 Hz (4 %) from it: off
  points[2].main_peak_Hz = 160.0, points[2].predicted_closed_form_Hz = 160.2;
  points[2].residual_Hz = -0.2;  // RMS 0.2 Hz: tolerance max(0.6, 0.15, 0.6) = 0.6 Hz
  std::vector<std::string> warnings;
  WarnLinesOnOrders(points, records, warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("a.csv: the fitted law puts its roughness line at 120 Hz, "
                                     "on spindle order-2 (119.9 Hz)"));
  EXPECT_THAT(warnings[0], HasSubstr("moves the line off the orders"));
}

TEST(FitAtBound, SaysWhichBoundAndWhatToCheck) {
  fit::FitResult f;
  fit::ParameterEstimate xi, eps;
  xi.name = "xi_deg", xi.unit = "deg", xi.role = fit::ParameterEstimate::Role::kFree;
  xi.value = 45, xi.lower = 0, xi.upper = 45, xi.at_bound = true;
  eps.name = "eps", eps.role = fit::ParameterEstimate::Role::kFixed, eps.value = 0.1;
  f.parameters = {xi, eps};
  std::vector<std::string> w;
  WarnFitAtBound(f, w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0],
              HasSubstr("the fit ends at a bound: xi_deg = 45 deg at its upper bound 45 deg"));
  EXPECT_THAT(w[0], HasSubstr("check the units of the load, the slider's mass and the speed"));
  f.parameters[0].at_bound = false, f.parameters[0].value = 2;
  w.clear();
  WarnFitAtBound(f, w);
  EXPECT_TRUE(w.empty());
}

}  // namespace
}  // namespace roughvib::campaign
