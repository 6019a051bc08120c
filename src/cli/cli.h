// Public header of the command-line layer: builds the `roughvib` application and runs it. The top
// of the dependency order (cli -> report -> campaign -> study -> fit, sim, signal -> io -> model ->
// common): it parses flags, calls the libraries and formats what they return; no analysis lives
// here. One file per subcommand; progress.cpp draws library progress on a terminal.
#pragma once
#include <iosfwd>

namespace roughvib::cli {

// Parses argv, runs the chosen subcommand and returns the process exit code:
// 0 success, 1 unexpected failure, 2 bad input or usage (the message names what was wrong).
int Run(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace roughvib::cli
