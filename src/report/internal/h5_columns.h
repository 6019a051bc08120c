// A list of rows (operating points, peaks, impacts, ...) written as HDF5 columns: one 1-D
// dataset per field, in one group, numeric ones with their @units. Internal to src/report.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/hdf5_tree.h"

namespace roughvib::report::internal {

template <class Row>
class H5Columns {
 public:
  // Creates group `group` of `t` (its parent must exist); `rows` must outlive this.
  H5Columns(io::Hdf5Tree& t, std::string group, const std::vector<Row>& rows)
      : t_(t), group_(std::move(group)), rows_(rows) {
    t_.Group(group_);
  }
  const std::string& group() const { return group_; }

  // group/name = field(row) for every row; `field` is a member pointer or a callable. An empty
  // std::optional<double> is written as NaN (data_schema/results.md: NaN marks a missing value).
  template <class Field>
  void Doubles(const std::string& name, Field field, const std::string& units) {
    std::vector<double> v;
    v.reserve(rows_.size());
    for (const Row& row : rows_) v.push_back(AsDouble(std::invoke(field, row)));
    t_.Doubles(group_ + "/" + name, v, units);
  }
  template <class Field>
  void Ints(const std::string& name, Field field) {
    std::vector<std::int64_t> v;
    v.reserve(rows_.size());
    for (const Row& row : rows_) v.push_back(static_cast<std::int64_t>(std::invoke(field, row)));
    t_.Ints(group_ + "/" + name, v);
  }
  template <class Field>
  void Strings(const std::string& name, Field field) {
    std::vector<std::string> v;
    v.reserve(rows_.size());
    for (const Row& row : rows_) v.push_back(std::invoke(field, row));
    t_.Strings(group_ + "/" + name, v);
  }

 private:
  static double AsDouble(double v) { return v; }
  static double AsDouble(const std::optional<double>& v) {
    return v.value_or(std::numeric_limits<double>::quiet_NaN());
  }

  io::Hdf5Tree& t_;
  std::string group_;
  const std::vector<Row>& rows_;
};

}  // namespace roughvib::report::internal
