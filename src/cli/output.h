// Output helpers shared by the subcommands: aligned text tables, percentages (numbers by
// common/format.h).
#pragma once
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/format.h"
#include "common/provenance.h"
#include "io/atomic_file.h"

namespace roughvib::cli {

// A plain-text table: text columns left-aligned, numeric columns right-aligned.
class Table {
 public:
  enum class Align { kLeft, kRight };
  explicit Table(std::vector<std::string> headers, std::vector<Align> align = {});
  void AddRow(std::vector<std::string> cells);
  void Print(std::ostream& os) const;

 private:
  std::vector<std::string> headers_;
  std::vector<Align> align_;
  std::vector<std::vector<std::string>> rows_;
};

// Relative difference (ours - ref) / |ref| as a signed percentage string, "-" if ref == 0.
std::string Percent(double ours, double ref);

using io::WriteFileAtomic;

// Number checks for flags that say the rule as a person would ("--rate-Hz: must be > 0, got 0"),
// where CLI11's PositiveNumber prints a 310-digit range that includes the value refused.
// The whole of `text` as a finite number (std::stod, nothing left over), else nullopt.
std::optional<double> ParseFinite(const std::string& text);
std::string MustBePositive(std::string& text);
std::string MustBeNonNegative(std::string& text);

}  // namespace roughvib::cli
