// The one unit table (io/units.h) and the text importers reading the spellings they share now.
#include <algorithm>
#include <map>
#include <set>

#include "io/format.h"
#include "io/formats/readers.h"
#include "io/import.h"
#include "io/units.h"
#include "test_util.h"

namespace roughvib::io {
namespace {

using test::ExpectError;

TEST(Units, EverySpellingOnceAndOneSiUnitPerQuantity) {
  std::set<std::string_view> names;
  std::map<Quantity, std::string_view> si_of;
  for (const UnitSpelling& u : KnownUnits()) {
    EXPECT_TRUE(names.insert(u.name).second) << "\"" << u.name << "\" listed twice";
    const auto [it, fresh] = si_of.emplace(u.quantity, u.si_unit);
    EXPECT_EQ(it->second, u.si_unit) << "\"" << u.name << "\": " << QuantityName(u.quantity)
                                     << " is in " << it->second << " elsewhere";
    EXPECT_GT(u.scale, 0) << u.name;
    // The SI unit itself is a spelling of the table with factor 1 and no offset.
    const auto si = ToSi(u.si_unit);
    ASSERT_TRUE(si) << u.si_unit;
    EXPECT_EQ(si->scale, 1.0) << u.si_unit;
    EXPECT_EQ(si->offset, 0.0) << u.si_unit;
    EXPECT_EQ(si->quantity, u.quantity) << u.si_unit;
  }
  std::set<std::string_view> quantity_names;
  for (const auto& [q, si] : si_of) EXPECT_TRUE(quantity_names.insert(QuantityName(q)).second);
}

// Spellings that only the text importers (CSV, LVM, UFF58, --units) or only the binary ones
// (TDMS, MDF, WAV calibration) knew before they shared the table, with the factors they had.
TEST(Units, SpellingsOfBothFormerTablesWithTheirFactors) {
  struct Want {
    const char* name;
    const char* si;
    double scale, offset;
    Quantity q;
  };
  const Want want[] = {
      // formerly text only
      {"inch", "m", 0.0254, 0, Quantity::kDisplacement},
      {"meters", "m", 1, 0, Quantity::kDisplacement},
      {"um/s", "m/s", 1e-6, 0, Quantity::kVelocity},
      {"ips", "m/s", 0.0254, 0, Quantity::kVelocity},
      {"mm/s²", "m/s^2", 1e-3, 0, Quantity::kAcceleration},
      {"lbf", "N", 4.4482216152605, 0, Quantity::kForce},
      {"newton", "N", 1, 0, Quantity::kForce},
      {"min", "s", 60, 0, Quantity::kTime},
      {"µs", "s", 1e-6, 0, Quantity::kTime},
      {"MHz", "1/s", 1e6, 0, Quantity::kRotationSpeed},
      {"RPM", "1/s", 1.0 / 60, 0, Quantity::kRotationSpeed},
      {"rad/s", "rad/s", 1, 0, Quantity::kAngularVelocity},
      {"µrad", "rad", 1e-6, 0, Quantity::kAngle},
      {"mg", "kg", 1e-6, 0, Quantity::kMass},
      {"l", "m^3", 1e-3, 0, Quantity::kVolume},
      {"W", "W", 1, 0, Quantity::kPower},
      // formerly binary only
      {"Volt", "V", 1, 0, Quantity::kVoltage},
      {"kV", "V", 1e3, 0, Quantity::kVoltage},
      {"Amps", "A", 1, 0, Quantity::kCurrent},
      {"km/h", "m/s", 1 / 3.6, 0, Quantity::kVelocity},
      {"deg C", "K", 1, 273.15, Quantity::kTemperature},
      {"Nm", "N*m", 1, 0, Quantity::kTorque},
      {"N*m", "N*m", 1, 0, Quantity::kTorque},
      {"%", "1", 0.01, 0, Quantity::kRatio},
      {"-", "1", 1, 0, Quantity::kRatio},
      {"1", "1", 1, 0, Quantity::kRatio},
      // both, with the same factor; "Hz" now in 1/s for every importer
      {"Hz", "1/s", 1, 0, Quantity::kRotationSpeed},
      {"kHz", "1/s", 1e3, 0, Quantity::kRotationSpeed},
      {"rpm", "1/s", 1.0 / 60, 0, Quantity::kRotationSpeed},
      {"deg", "rad", 3.14159265358979323846 / 180, 0, Quantity::kAngle},
      {"g", "m/s^2", 9.80665, 0, Quantity::kAcceleration},
      {"uin", "m", 25.4e-9, 0, Quantity::kDisplacement},
      {"°C", "K", 1, 273.15, Quantity::kTemperature},
  };
  for (const Want& w : want) {
    const auto si = ToSi(w.name);
    ASSERT_TRUE(si) << w.name;
    EXPECT_EQ(si->si_unit, w.si) << w.name;
    EXPECT_EQ(si->scale, w.scale) << w.name;  // the same double: factors are exact constants
    EXPECT_EQ(si->offset, w.offset) << w.name;
    EXPECT_EQ(si->quantity, w.q) << w.name;
  }
}

TEST(Units, TrimsBlanksAndNulsCaseMatters) {
  EXPECT_EQ(ToSi(" mm\t")->scale, 1e-3);
  EXPECT_EQ(ToSi("mV\r\n")->si_unit, "V");                 // a line end (TDMS strings)
  EXPECT_EQ(ToSi(std::string("um\0\0", 4))->scale, 1e-6);  // NUL padding (MDF, TDMS)
  EXPECT_FALSE(ToSi("Mm"));
  EXPECT_FALSE(ToSi("G"));
  EXPECT_FALSE(ToSi(""));
  EXPECT_FALSE(ToSi("furlong"));
  EXPECT_FALSE(ToSi("(1/N)*(m/s²)"));
}

TEST(Units, HeadingSuffixesNameUnitsButNotRatios) {
  std::string name, unit;
  SplitNameUnit("torque_Nm", &name, &unit);
  EXPECT_EQ(name, "torque");
  EXPECT_EQ(unit, "Nm");
  SplitNameUnit("speed_km_h", &name, &unit);
  EXPECT_EQ(name, "speed");
  EXPECT_EQ(unit, "km/h");
  SplitNameUnit("ch_1", &name, &unit);  // a channel number, not the unit "1"
  EXPECT_EQ(name, "ch_1");
  EXPECT_EQ(unit, "");
  SplitNameUnit("load [%]", &name, &unit);  // brackets name a unit whatever it is
  EXPECT_EQ(name, "load");
  EXPECT_EQ(unit, "%");
}

Record Csv(const std::string& text) { return test::ReadText(CsvFormat(), text, "run.csv", {}); }

// A tachometer column in Hz is a rotation speed in 1/s (as in TDMS and MDF), so the analysis
// channel is the one other column.
TEST(Units, CsvTachometerInHz) {
  const Record r = Csv("time_s,gap [um],tach [Hz]\n0,1,60\n0.5,2,61\n");
  const Channel& tach = r.channel("tach");
  EXPECT_EQ(tach.unit, "1/s");
  EXPECT_EQ(tach.original_unit, "Hz");
  EXPECT_EQ(tach.samples, (std::vector<double>{60, 61}));
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "run.csv", "").channel->name, "gap");
}

TEST(Units, CsvFormerlyBinaryOnlySpellings) {
  const Record r = Csv("time_s,load [%],v [km/h],torque_Nm,u [kV]\n0,50,36,2,1.5\n1,25,72,3,2\n");
  EXPECT_EQ(r.channel("load").unit, "1");
  EXPECT_EQ(r.channel("load").samples, (std::vector<double>{0.5, 0.25}));  // / 100: exact divisor
  EXPECT_EQ(r.channel("v").unit, "m/s");
  EXPECT_EQ(r.channel("v").samples[0], 36 * (1 / 3.6));
  EXPECT_EQ(r.channel("torque").unit, "N*m");
  EXPECT_EQ(r.channel("u").samples, (std::vector<double>{1500, 2000}));
  // A units row of former binary spellings is a units row, not a data row that fails.
  const Record row = Csv("t,a,b\ns,Volt,-\n0,1,2\n1,3,4\n");
  EXPECT_EQ(row.channel("a").unit, "V");
  EXPECT_EQ(row.channel("b").unit, "1");
  // The time column in minutes (formerly text only; the MDF master gained it too).
  EXPECT_EQ(Csv("time [min],x\n0,1\n0.5,2\n").channels[0].dt_s, 30.0);
}

TEST(Units, CsvUnknownUnitKeptAsWrittenAndTimeColumnChecked) {
  const Record r = Csv("time_s,x [furlong]\n0,1\n1,2\n");
  EXPECT_EQ(r.channels[0].unit, "furlong");
  EXPECT_EQ(r.channels[0].si_scale, 1.0);
  ExpectError([] { Csv("time,x\nkV,um\n0,1\n1,2\n"); },
              "run.csv:2: time column unit \"kV\" is not a unit of time");
}

TEST(Units, LvmFormerlyBinaryOnlySpellings) {
  const std::string text =
      "LabVIEW "
      "Measurement\t\nSeparator\tTab\nDecimal_Separator\t.\nX_Columns\tNo\n***End_of_Header***"
      "\t\n\n"
      "Channels\t3\t\t\nY_Unit_Label\tVolt\tAmps\tHz\t\nDelta_X\t0.5\t0.5\t0.5\t\n***End_of_Header*"
      "**\t\t\t\t\n"
      "X_Value\tu\ti\tf\tComment\n\t1\t2\t3\n\t4\t5\t6\n";
  const Record r = test::ReadText(LvmFormat(), text, "mem.lvm", {});
  EXPECT_EQ(r.channel("u").unit, "V");
  EXPECT_EQ(r.channel("u").original_unit, "Volt");
  EXPECT_EQ(r.channel("i").unit, "A");
  EXPECT_EQ(r.channel("f").unit, "1/s");
}

// --units for a file that states none: the flag knows every spelling of the table.
TEST(Units, UnitsFlagKnowsFormerlyBinaryOnlySpellings) {
  ImportOptions o;
  o.rate_Hz = 10;
  Record r = test::ReadText(CsvFormat(), "x\n1\n2\n", "nounit.csv", o);
  ImportSettings s;
  s.units = "Volt";
  ApplySettings(r, s);
  EXPECT_EQ(r.channels[0].unit, "V");
  EXPECT_EQ(r.channels[0].original_unit, "Volt");
  Record bad = test::ReadText(CsvFormat(), "x\n1\n2\n", "nounit.csv", o);
  s.units = "furlong";
  ExpectError([&] { ApplySettings(bad, s); }, "--units furlong: unknown unit \\(known: m, mm, um");
}

}  // namespace
}  // namespace roughvib::io
