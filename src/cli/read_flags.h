// The reading flags every command that opens a recording shares (import, info, peaks, spectrum,
// analyze): one definition of each flag and its help text, onto io::ReadChoices, so a file that
// imports with `roughvib import FILE FLAGS` reads the same way everywhere.
#pragma once
#include <CLI/CLI.hpp>

#include "io/import.h"

namespace roughvib::cli {

// The flags' values (io::ReadChoices: --rate-Hz, --decimal-comma, --resample, --format, --units,
// --names); io::ImportSettingsFor turns them into the settings a command reads with.
using ReadFlags = io::ReadChoices;

// Registers --rate-Hz, --decimal-comma, --resample, --format, --units and --names on `sub`.
void AddReadFlags(CLI::App* sub, ReadFlags& flags);

}  // namespace roughvib::cli
