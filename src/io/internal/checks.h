// Gauge clipping detection, shared by CheckRecord and the streaming importer.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace roughvib::io::internal {

// Finds runs of >= min_run consecutive samples with |x| >= range (within 1e-9 relative: the
// gauge's output pinned at its limit). Feed the samples in order, in any number of pieces.
class ClipScanner {
 public:
  ClipScanner(std::string file, std::string channel, double range_m, std::size_t min_run);
  void Feed(const double* x, std::size_t n);
  // Closes an open run; returns the warnings (at most 10 spelled out, then a count).
  std::vector<std::string> Finish();

 private:
  void Close();
  std::string file_, channel_;
  double limit_;
  double range_;
  std::size_t min_run_;
  std::size_t index_ = 0, run_ = 0, run_start_ = 0;
  double run_value_ = 0;
  std::size_t runs_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace roughvib::io::internal
