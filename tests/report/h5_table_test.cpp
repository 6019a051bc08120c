#include "report/internal/h5_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign/outputs.h"

namespace roughvib::report::internal {
namespace {

std::vector<std::string> Names(const std::vector<Column>& cols) {
  std::vector<std::string> n;
  for (const auto& c : cols) n.push_back(c.name);
  return n;
}

const Column& Named(const std::vector<Column>& cols, const std::string& name) {
  for (const auto& c : cols)
    if (c.name == name) return c;
  throw std::runtime_error("no column " + name);
}

// /peaks: the amplitude's unit is its record's channel unit, stated once when the rows agree.
TEST(TableColumns, ChannelUnitFromTheRows) {
  const auto& s = *campaign::PeakRowFields().schema();
  TableOptions o;
  o.row_units = {"m", "m"};
  const auto cols = TableColumns(s, o, 2);
  EXPECT_THAT(Names(cols),
              ::testing::ElementsAre("record", "frequency_Hz", "frequency_sigma_Hz", "amplitude",
                                     "snr_dB", "width_Hz", "label", "order", "main"));
  EXPECT_EQ(Named(cols, "amplitude").units, "m");
  EXPECT_EQ(Named(cols, "frequency_Hz").units, "Hz");
  EXPECT_EQ(Named(cols, "main").kind, output::Kind::kBoolean);
  EXPECT_EQ(Named(cols, "record").units, "");
  o.row_units = {"m/s^2", "m/s^2"};  // an accelerometer campaign: its unit, not the writer's "m"
  EXPECT_EQ(Named(TableColumns(s, o, 2), "amplitude").units, "m/s^2");
}

// Rows of records of different units: each row says its own, in a column beside.
TEST(TableColumns, MixedUnitsGetAColumnOfTheirOwn) {
  const auto& s = *campaign::PeakRowFields().schema();
  TableOptions o;
  o.row_units = {"m", "m/s^2"};
  const auto cols = TableColumns(s, o, 2);
  EXPECT_EQ(Named(cols, "amplitude").units, "per row: see amplitude_units");
  const Column& u = Named(cols, "amplitude_units");
  EXPECT_EQ(u.kind, output::Kind::kString);
  EXPECT_TRUE(u.key.empty());  // written from the rows' units
  o.row_units.clear();
  o.unit_without_rows = "m";
  EXPECT_EQ(Named(TableColumns(s, o, 0), "amplitude").units, "m");
  EXPECT_THROW(TableColumns(s, o, 3), std::logic_error);  // rows without their units
}

// /operating_points: the rough-ensemble columns only when the manifest asks for the ensembles.
TEST(TableColumns, ConditionalColumns) {
  const auto& s = *campaign::OperatingPointFields().schema();
  EXPECT_EQ(TableColumns(s, {}, 3).size(), 9u);
  TableOptions o;
  o.holds = [](const std::string& c) { return c == campaign::kWhenRough; };
  const auto cols = TableColumns(s, o, 3);
  EXPECT_EQ(cols.size(), 13u);
  EXPECT_EQ(Named(cols, "predicted_rough_worn_sigma_Hz").units, "Hz");
}

// /records: scalars are columns; the plot's arrays go to each record's group, renamed there.
TEST(TableColumns, ArraysAreNotColumns) {
  const auto cols = TableColumns(*campaign::RecordFields().schema(), {}, 1);
  EXPECT_THAT(Names(cols),
              ::testing::ElementsAre("file", "hash", "unit", "quantity", "mode", "samples",
                                     "sample_rate_Hz", "duration_s", "spindle_rpm"));
  bool renamed = false;
  for (const auto& f : campaign::RecordPlotFields().schema()->fields)
    renamed = renamed || (f.key == "spectrum_amp" && f.TableKey() == "spectrum_amplitude");
  EXPECT_TRUE(renamed);
}

}  // namespace
}  // namespace roughvib::report::internal
