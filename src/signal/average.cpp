#include "signal/average.h"

#include <cmath>
#include <string>

#include "common/errors.h"

namespace roughvib::signal {

void SpectrumAverager::Add(std::span<const double> frequency_Hz, std::span<const double> values) {
  if (frequency_Hz.size() != values.size()) {
    throw Error("spectrum " + std::to_string(count_) + ": " + std::to_string(values.size()) +
                " values for " + std::to_string(frequency_Hz.size()) + " frequencies");
  }
  if (values.empty()) throw Error("spectrum " + std::to_string(count_) + " is empty");
  if (count_ == 0) {
    frequency_Hz_.assign(frequency_Hz.begin(), frequency_Hz.end());
    mean_.assign(values.size(), 0.0);
    m2_.assign(values.size(), 0.0);
  } else {
    if (frequency_Hz.size() != frequency_Hz_.size()) {
      throw Error("spectrum " + std::to_string(count_) + " has " +
                  std::to_string(frequency_Hz.size()) + " bins; the first had " +
                  std::to_string(frequency_Hz_.size()) + " (average spectra on one axis)");
    }
    for (std::size_t k = 0; k < frequency_Hz.size(); ++k) {
      const double tol = 1e-9 * std::max(1.0, std::abs(frequency_Hz_[k]));
      if (std::abs(frequency_Hz[k] - frequency_Hz_[k]) > tol) {
        throw Error("spectrum " + std::to_string(count_) + ": bin " + std::to_string(k) +
                    " is at " + std::to_string(frequency_Hz[k]) +
                    " Hz; the first spectrum's is at " + std::to_string(frequency_Hz_[k]) + " Hz");
      }
    }
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      throw Error("spectrum " + std::to_string(count_) + ": bin " + std::to_string(k) +
                  " is not finite");
    }
  }
  ++count_;
  const double n = static_cast<double>(count_);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double d = values[k] - mean_[k];
    mean_[k] += d / n;
    m2_[k] += d * (values[k] - mean_[k]);
  }
}

SpectrumAverageResult SpectrumAverager::Result() const {
  if (count_ == 0) throw Error("no spectra were averaged (0 added)");
  SpectrumAverageResult r;
  r.frequency_Hz = frequency_Hz_;
  r.mean = mean_;
  r.count = count_;
  r.std_dev.resize(mean_.size());
  r.std_error.resize(mean_.size());
  for (std::size_t k = 0; k < mean_.size(); ++k) {
    r.std_dev[k] = count_ > 1 ? std::sqrt(m2_[k] / static_cast<double>(count_ - 1)) : 0.0;
    r.std_error[k] = r.std_dev[k] / std::sqrt(static_cast<double>(count_));
  }
  return r;
}

}  // namespace roughvib::signal
