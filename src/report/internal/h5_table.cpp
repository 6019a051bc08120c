#include "report/internal/h5_table.h"

#include <cstdint>
#include <limits>
#include <stdexcept>

namespace roughvib::report::internal {
namespace {

using output::Kind;

double AsDouble(const nlohmann::json& x) {
  return x.is_null() ? std::numeric_limits<double>::quiet_NaN() : x.get<double>();
}

std::vector<double> Doubles(const nlohmann::json& array) {
  std::vector<double> v;
  v.reserve(array.size());
  for (const auto& x : array) v.push_back(AsDouble(x));
  return v;
}

}  // namespace

bool IsColumn(const output::Field& f) {
  return f.kind == Kind::kNumber || f.kind == Kind::kInteger || f.kind == Kind::kBoolean ||
         f.kind == Kind::kString;
}

std::vector<Column> TableColumns(const output::Schema& s, const TableOptions& o,
                                 std::size_t n_rows) {
  std::vector<Column> cols;
  for (const output::Field& f : s.fields) {
    if (!(f.targets & output::kTable) || !IsColumn(f)) continue;
    if (!f.condition.empty() && !(o.holds && o.holds(f.condition))) continue;
    Column c{f.TableKey(), f.kind, f.unit, f.key};
    if (f.unit == output::kChannelUnit) {
      if (o.row_units.size() != n_rows)
        throw std::logic_error("table column " + c.name + ": a channel unit per row is needed");
      bool same = true;
      for (const auto& u : o.row_units) same = same && u == o.row_units.front();
      if (n_rows == 0) {
        c.units = o.unit_without_rows;
      } else if (same) {
        c.units = o.row_units.front();
      } else {  // rows of records of different units: each row says its own
        c.units = "per row: see " + c.name + "_units";
        cols.push_back(c);
        c = Column{c.name + "_units", Kind::kString, "", ""};
      }
    }
    cols.push_back(c);
  }
  return cols;
}

void WriteColumns(io::Hdf5Tree& t, const std::string& group, const output::Schema& s,
                  const std::vector<nlohmann::json>& rows, const TableOptions& o) {
  t.Group(group);
  for (const Column& c : TableColumns(s, o, rows.size())) {
    const std::string path = group + "/" + c.name;
    if (c.key.empty()) {
      t.Strings(path, o.row_units);
    } else if (c.kind == Kind::kNumber) {
      std::vector<double> v;
      for (const auto& r : rows) v.push_back(AsDouble(r.at(c.key)));
      t.Doubles(path, v, c.units);
    } else if (c.kind == Kind::kString) {
      std::vector<std::string> v;
      for (const auto& r : rows) v.push_back(r.at(c.key).get<std::string>());
      t.Strings(path, v);
    } else {  // integers, and booleans as 0 / 1
      std::vector<std::int64_t> v;
      for (const auto& r : rows) {
        const auto& x = r.at(c.key);
        v.push_back(x.is_boolean() ? (x.get<bool>() ? 1 : 0) : x.get<std::int64_t>());
      }
      t.Ints(path, v, c.units);
    }
  }
}

void WriteArrays(io::Hdf5Tree& t, const std::string& group, const output::Schema& s,
                 const nlohmann::json& row, const std::string& channel_unit) {
  for (const output::Field& f : s.fields) {
    if (!(f.targets & output::kTable) || !row.contains(f.key)) continue;
    if (f.kind == Kind::kNumbers)
      t.Doubles(group + "/" + f.TableKey(), Doubles(row[f.key]),
                f.unit == output::kChannelUnit ? channel_unit : f.unit);
    else if (f.kind == Kind::kObject && f.object && row[f.key].is_object())
      WriteArrays(t, group, *f.object, row[f.key], channel_unit);
  }
}

}  // namespace roughvib::report::internal
