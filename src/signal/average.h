// Averaging spectra across realisations or records (the paper's Fig. 11: mean |Xdot| of 30
// simulations with a +-1 standard deviation band), per frequency bin.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

namespace roughvib::signal {

struct SpectrumAverageResult {
  std::vector<double> frequency_Hz;
  std::vector<double> mean;
  std::vector<double> std_dev;  // sample standard deviation (n - 1 in the denominator); 0 if n = 1
  std::vector<double> std_error;  // std_dev / sqrt(n): uncertainty of the mean
  std::size_t count = 0;
};

// Running per-bin mean and variance (Welford's update: stable for many records of similar
// values, unlike sum-of-squares). Every added spectrum must have the axis of the first.
class SpectrumAverager {
 public:
  // Throws roughvib::Error if the axis differs from the first spectrum's (naming the bin, the
  // two frequencies or the two lengths), or on NaN/Inf values (naming the bin).
  void Add(std::span<const double> frequency_Hz, std::span<const double> values);
  std::size_t count() const { return count_; }
  // Throws roughvib::Error when nothing was added.
  SpectrumAverageResult Result() const;

 private:
  std::vector<double> frequency_Hz_, mean_, m2_;
  std::size_t count_ = 0;
};

}  // namespace roughvib::signal
