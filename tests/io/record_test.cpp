// The canonical record's channel helpers (io/record.h): quantities from the unit table, and the
// analysis channel chosen by them.
#include "io/record.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace roughvib::io {
namespace {

Channel Ch(const std::string& name, const std::string& unit, const std::string& original = "") {
  Channel c;
  c.name = name;
  c.unit = unit;
  c.original_unit = original.empty() ? unit : original;
  c.samples = {1, 2, 1, 3};
  c.dt_s = 1e-3;
  return c;
}

TEST(Channel, QuantityComesFromTheUnitTable) {
  EXPECT_EQ(Ch("tach", "1/s", "rpm").quantity(), Quantity::kRotationSpeed);
  EXPECT_EQ(Ch("gap", "m", "um").quantity(), Quantity::kDisplacement);
  EXPECT_EQ(Ch("a", "m/s^2", "g").quantity(), Quantity::kAcceleration);
  EXPECT_EQ(Ch("x", "").quantity(), std::nullopt);
  EXPECT_EQ(Ch("x", "furlong").quantity(), std::nullopt);  // kept as written, not in the table
}

TEST(ChooseAnalysisChannel, NeverATachometerByItsQuantity) {
  Record r;
  r.source_file = "rig.h5";
  r.channels = {Ch("speed", "1/s", "RPM"), Ch("shaft", "1/s", "Hz"), Ch("volts", "V")};
  // Every per-time unit is a rotation speed: "RPM" and "Hz" as well as "rpm".
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "rig.h5", "").channel->name, "volts");
  // A record written by another tool: the file's "rpm" with no SI unit beside it.
  r.channels = {Ch("n", "", "rpm"), Ch("gap", "", "")};
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "rig.h5", "").channel->name, "gap");
  r.channels = {Ch("n", "1/s", "1/min")};
  test::ExpectError([&] { ChooseAnalysisChannel(r, "", "rig.h5", "pass --channel NAME"); },
                    "rig.h5: which channel\\? none of the channels \\(\"n\"\\) is a vibration "
                    "signal .*; pass --channel NAME");
}

}  // namespace
}  // namespace roughvib::io
