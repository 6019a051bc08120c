// Public header of the command-line layer: builds the `roughvib` application and runs it. The top
// of the dependency order (cli -> report -> campaign -> study -> fit, sim, signal -> io -> model ->
// common): it parses flags, calls the libraries and formats what they return; no analysis lives
// here. One file per subcommand; progress.cpp draws library progress on a terminal.
#pragma once
#include <iosfwd>
#include <string>

namespace roughvib::cli {

// Parses argv, runs the chosen subcommand and returns the process exit code:
// 0 success, 1 unexpected failure, 2 bad input or usage (the message names what was wrong).
int Run(int argc, char** argv, std::ostream& out, std::ostream& err);

// FFTW wisdom kept between runs, so that a short run does not spend more on FFTW's planner
// than on its work (signal::FftPlanCache::SetWisdom). The file: $ROUGHVIB_FFTW_WISDOM if set
// ("" or "off": none), else $XDG_CACHE_HOME/roughvib/fftw-wisdom, else
// $HOME/.cache/roughvib/fftw-wisdom. A cache only: a missing, unreadable or foreign file is
// ignored, and a failure to store it is silent.
struct FftWisdom {
  std::string path;    // "" when off
  std::string loaded;  // the file's text as read
};
FftWisdom LoadFftWisdom();
// Stores what the planner knows when it differs from what was loaded (an atomic replace).
void SaveFftWisdom(const FftWisdom& wisdom);

}  // namespace roughvib::cli
