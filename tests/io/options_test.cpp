// Reader options (io/options.h): each rule of Validate with its message, the one sample-rate rule
// (GivenRate), and the one mapping of the user's reading choices onto settings.
#include "io/options.h"

#include <cmath>
#include <limits>

#include "io/import.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;

TEST(ImportOptions, DefaultsAreValid) {
  ImportOptions o;
  EXPECT_NO_THROW(o.Validate("run.csv"));
  EXPECT_EQ(o.max_time_jitter, 0.25);
  EXPECT_FALSE(o.rate_Hz);
  EXPECT_FALSE(o.calibration);
}

TEST(ImportOptions, ValidateNamesFileFieldValueAndRule) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {0.0, -1.0, inf, std::nan("")}) {
    ImportOptions o;
    o.rate_Hz = bad;
    ExpectError([&] { o.Validate("rig.tdms"); },
                "^rig.tdms: rate_Hz = (0|-1|inf|nan|-nan): must be finite and > 0 \\(--rate-Hz, "
                "campaign key \"rate_Hz\"\\)$");
  }
  ImportOptions j;
  j.max_time_jitter = 0;
  ExpectError([&] { j.Validate("run.csv"); },
              "^run.csv: max_time_jitter = 0: must be finite and > 0");
  ImportOptions c;
  c.calibration = 0;
  ExpectError([&] { c.Validate("a.wav"); },
              "^a.wav: calibration = 0: must be finite and non-zero$");
  c.calibration = 50;
  c.calibration_unit = "furlong";
  ExpectError([&] { c.Validate("a.wav"); },
              "^a.wav: calibration unit \"furlong\" is not a unit roughvib knows$");
  c.calibration_unit = "degC";
  ExpectError([&] { c.Validate("a.wav"); },
              "^a.wav: calibration unit \"degC\" has an offset; give it in an absolute unit$");
  c.calibration_unit = "um";
  EXPECT_NO_THROW(c.Validate("a.wav"));
  ImportOptions unit_only;  // the unit is read only with a calibration
  unit_only.calibration_unit = "furlong";
  EXPECT_NO_THROW(unit_only.Validate("a.wav"));
}

TEST(GivenRate, OneRuleByFormatClass) {
  ImportOptions none, given;
  given.rate_Hz = 2500;
  // A table without a time base takes it; one that states its own keeps it.
  EXPECT_EQ(GivenRate(given, RateUse::kWhenAbsent, false), 2500.0);
  EXPECT_EQ(GivenRate(given, RateUse::kWhenAbsent, true), std::nullopt);
  // MAT, TDMS, MDF: over whatever the file states.
  EXPECT_EQ(GivenRate(given, RateUse::kOverrides, true), 2500.0);
  EXPECT_EQ(GivenRate(given, RateUse::kOverrides, false), 2500.0);
  // Formats whose time base is part of the format.
  EXPECT_EQ(GivenRate(given, RateUse::kUnused, false), std::nullopt);
  for (RateUse u : {RateUse::kWhenAbsent, RateUse::kOverrides, RateUse::kUnused})
    EXPECT_EQ(GivenRate(none, u, false), std::nullopt);
}

TEST(ImportSettingsFor, OneRateOptionAndEveryChoiceMapped) {
  ReadChoices c;
  c.rate_Hz = 100;
  c.decimal_comma = true;
  c.resample = true;
  c.format = "csv";
  c.units = "um";
  c.names = {"t", "gap [um]"};
  const ImportSettings s = ImportSettingsFor(c);
  EXPECT_EQ(s.read.rate_Hz, 100.0);
  EXPECT_TRUE(s.read.decimal_comma);
  EXPECT_TRUE(s.read.resample);
  EXPECT_EQ(s.read.format, "csv");
  EXPECT_EQ(s.units, "um");
  EXPECT_EQ(s.read.column_names, c.names);
  const ImportSettings d = ImportSettingsFor({});
  EXPECT_FALSE(d.read.rate_Hz);
  EXPECT_FALSE(d.read.decimal_comma);
  EXPECT_TRUE(d.units.empty());
}

}  // namespace
}  // namespace roughvib::io
