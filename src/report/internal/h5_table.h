// Rows described by an output::Description (common/output.h) written as results.h5 columns: one
// 1-D dataset per scalar field that reaches output::kTable (float64 numbers with their @units,
// NaN for null; int64 integers and booleans; strings), in one group; and a row's arrays as
// datasets of a group of its own (WriteArrays). Internal to src/report.
//
// Units given as output::kChannelUnit are the rows' channel units: one @units when every row has
// the same, else @units "per row: see NAME_units" and a string column NAME_units beside NAME
// (data_schema/results.md says so).
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/output.h"
#include "io/hdf5_tree.h"

namespace roughvib::report::internal {

struct TableOptions {
  std::vector<std::string> row_units;  // the channel unit of each row (kChannelUnit fields)
  std::string unit_without_rows;       // the channel unit to state when there are no rows
  std::function<bool(const std::string& condition)> holds;  // a field's When(); null: none does
};

// A dataset of a table as written.
struct Column {
  std::string name;  // dataset name (Field::TableKey(), or NAME_units)
  output::Kind kind = output::Kind::kNumber;
  std::string units;  // @units ("" = none)
  std::string key;    // the field's key in a row's JSON; "" for a NAME_units column
};

// Whether `f` is a column of its table (a scalar), rather than an array of its row's group.
bool IsColumn(const output::Field& f);

// The columns `WriteColumns` writes for `n_rows` rows described by `s` with options `o`.
std::vector<Column> TableColumns(const output::Schema& s, const TableOptions& o,
                                 std::size_t n_rows);

// Creates group `group` (its parent must exist) and writes the columns of `rows`, each row as
// its description wrote it for output::kTable.
void WriteColumns(io::Hdf5Tree& t, const std::string& group, const output::Schema& s,
                  const std::vector<nlohmann::json>& rows, const TableOptions& o = {});

// The arrays of one row (array-of-numbers fields, nested objects' included) as datasets of the
// existing group `group`, kChannelUnit ones in `channel_unit`.
void WriteArrays(io::Hdf5Tree& t, const std::string& group, const output::Schema& s,
                 const nlohmann::json& row, const std::string& channel_unit);

// Each row as `d` writes it for results.h5.
template <class Row>
std::vector<nlohmann::json> TableRows(const output::Description<Row>& d,
                                      const std::vector<Row>& rows) {
  std::vector<nlohmann::json> out;
  out.reserve(rows.size());
  for (const Row& r : rows) out.push_back(d.Write(r, output::kTable));
  return out;
}

}  // namespace roughvib::report::internal
