// The reading flags every command that opens a recording shares (import, info, peaks, spectrum,
// analyze): one definition of each flag, its help text and its mapping onto io::ImportSettings,
// so a file that imports with `roughvib import FILE FLAGS` reads the same way everywhere.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "io/import.h"

namespace roughvib::cli {

struct ReadFlags {
  std::optional<double> rate_Hz;   // --rate-Hz: a record without a time base (or overriding it)
  bool decimal_comma = false;      // --decimal-comma
  bool resample = false;           // --resample
  std::string format;              // --format: force a reader
  std::string units;               // --units: unit of channels whose file states none
  std::vector<std::string> names;  // --names: column names of a headerless table
};

// Registers --rate-Hz, --decimal-comma, --resample, --format, --units and --names on `sub`.
void AddReadFlags(CLI::App* sub, ReadFlags& flags);

// The flags given, over what `s` holds (a flag not given leaves `s` as it is).
void ApplyReadFlags(const ReadFlags& flags, io::ImportSettings& s);

}  // namespace roughvib::cli
